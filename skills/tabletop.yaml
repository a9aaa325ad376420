# yaml-language-server: $schema=../schemas/skill_library.schema.json
library: tabletop
description: >
  The paper's four-skill library for putting a plate into a bin: Push (generator and
  connector), Pick (generator), Transport (connector) and Rearrange (connector).
skills:
  push:
    type: push
    roles: [generator, connector]
    params:
      object: plate
      fixture: table
      policy: diffusion             # or scripted: the MPC expert that made the demonstrations
      checkpoint: push_policy.pt    # written by `mosaic train push`, beside this file
      tolerance_m: 0.02
  pick:
    type: edge_pick
    roles: [generator]
    params:
      object: plate
      fixture: table
      overhang_m: [0.05, 0.08]
  transport:
    type: transport
    roles: [connector]
    params:
      object: plate
  rearrange:
    type: rearrange
    roles: [connector]
