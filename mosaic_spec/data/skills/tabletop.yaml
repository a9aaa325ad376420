# yaml-language-server: $schema=../schemas/skill_library.schema.json
library: tabletop
description: >
  The paper's four-skill library for putting a plate into a bin: Push (generator and
  connector), Pick (generator), Transport (connector) and Rearrange (generator and
  connector). No skill names a scene thing: the plate is the object the goal puts in a
  region, the table the fixture it rests on, the bin the goal's region (each choice is
  logged, and shown by `mosaic show`), so the library serves tasks it was not written for.
skills:
  push:
    type: push
    roles: [generator, connector]
    params:
      policy: diffusion             # or scripted: the MPC expert that made the demonstrations
      checkpoint: push_policy.pt    # written by `mosaic train push`, beside this file
      tolerance_m: 0.02
  pick:
    type: edge_pick
    roles: [generator]
    params:
      overhang_m: [0.05, 0.08]
  transport:
    type: transport
    roles: [connector]
  rearrange:
    type: rearrange
    roles: [generator, connector]   # generator: cleared worlds (a blocking can put aside)
