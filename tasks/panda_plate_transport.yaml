# yaml-language-server: $schema=../mosaic_spec/data/schemas/task.schema.json
mosaic: 1
name: panda_plate_transport
description: >
  Scenario (a) for a Franka Panda with its hand (from example-robot-data, shipped as
  the registered robot `panda`). The table, bin and plate are laid out for the Panda's
  0.86 m reach: the plate lies farther from every table edge than a rim pinch can
  reach, so it is pushed until it overhangs a side edge, picked by the rim and put
  into the bin beside the table.

scene:
  robot:
    model: panda
    # On a 0.45 m pedestal: the shoulder (0.333 m above the base) is level with the table
    # top, which is where the Panda reaches farthest with its hand horizontal.
    base: {xyz: [0.0, 0.0, 0.45]}
  fixtures:
    pedestal:
      box: [0.2, 0.2, 0.45]
      pose: {xyz: [0.0, 0.0, 0.225]}
      color: [0.3, 0.3, 0.35, 1]
    table:
      box: [0.5, 0.44, 0.05]                    # x from 0.2 to 0.7, y from -0.22 to 0.22
      pose: {xyz: [0.45, 0.0, 0.725]}           # top face at z = 0.75
      friction: 0.4
      color: [0.72, 0.56, 0.38, 1]
    bin_stand:
      box: [0.3, 0.3, 0.45]
      pose: {xyz: [-0.05, -0.45, 0.225]}
      color: [0.3, 0.3, 0.35, 1]
    bin:
      open_box: {size: [0.3, 0.3, 0.15], wall: 0.01}
      pose: {xyz: [-0.05, -0.45, 0.45]}         # floor on the stand, rim at z = 0.6
      color: [0.2, 0.4, 0.7, 1]
  objects:
    plate:
      cylinder: {radius: 0.09, length: 0.015}   # an 18 cm plate, 1.5 cm thick
      mass: 0.2
      pose: {xyz: [0.45, 0.02, 0.7575]}         # 0.20 and 0.24 m from the side edges
      friction: 0.4
      color: [0.93, 0.93, 0.9, 1]
  regions:
    bin_interior: {center: [-0.05, -0.45, 0.54], size: [0.28, 0.28, 0.16]}
    table_top: {on: table}

goal:
  all:
    - object_in_region: {object: plate, region: bin_interior}
    - not: {grasped: {object: plate}}

skills:
  library: panda_tabletop
  description: The shipped tabletop library with the Panda's layout in its parameters.
  skills:
    push:
      type: push
      roles: [generator, connector]
      params:
        object: plate
        fixture: table
        policy: diffusion
        checkpoint: pkg:mosaic-spec/data/skills/push_policy.pt
        tolerance_m: 0.02
        overhang_edges: ["+y"]                  # the side Pick grasps from
    pick:
      type: edge_pick
      roles: [generator]
      params:
        object: plate
        fixture: table
        # The +y side only: from the -y side the arm reaches across the bin beside the table.
        edges: ["+y"]
        overhang_m: [0.045, 0.065]
        along_range_m: [0.3, 0.55]
    transport:
      type: transport
      roles: [connector]
      params:
        object: plate
    rearrange:
      type: rearrange
      roles: [connector]

planner:
  algorithm: mosaic
  time_limit_s: 300
  seed: 0
