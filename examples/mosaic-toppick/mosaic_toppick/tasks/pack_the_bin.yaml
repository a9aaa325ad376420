mosaic: 1
name: pack_the_bin
description: >
  A bar of soap and a can stand on the table, and a dinner plate lies at its far side.
  The soap and the can must end in the bin beside the table; the plate must stay where
  it is. top_pick fits the soap (5 cm across its narrow side) and the can (6.6 cm
  across), not the plate (24 cm across, 2 cm tall), which nothing need move.
scene:
  robot:
    model: ur10e_gripper
    base: {xyz: [0.0, 0.0, 0.75], rpy_deg: [0, 0, 180]}
    home_deg: [0, -90, 90, -90, -90, 0]
  fixtures:
    pedestal:
      box: [0.2, 0.2, 0.75]
      pose: {xyz: [0.0, 0.0, 0.375]}
    table:
      box: [0.8, 1.0, 0.05]                   # x from 0.35 to 1.15, y from -0.5 to 0.5
      pose: {xyz: [0.75, 0.0, 0.725]}         # top face at z = 0.75
      friction: 0.4
    bin_stand:
      box: [0.44, 0.44, 0.4]
      pose: {xyz: [0.3, -0.8, 0.2]}
    bin:
      open_box: {size: [0.44, 0.44, 0.2], wall: 0.01}
      pose: {xyz: [0.3, -0.8, 0.4]}           # floor on the stand, rim at z = 0.6
      color: [0.2, 0.4, 0.7, 1]
  objects:
    soap:
      box: [0.09, 0.05, 0.07]
      mass: 0.15
      pose: {xyz: [0.65, -0.25, 0.785], rpy_deg: [0, 0, 30]}
      friction: 0.6
      color: [0.9, 0.8, 0.3, 1]
    can:
      cylinder: {radius: 0.033, length: 0.11}
      mass: 0.25
      pose: {xyz: [0.6, 0.15, 0.805]}
      friction: 0.6
      color: [0.75, 0.1, 0.1, 1]
    plate:
      cylinder: {radius: 0.12, length: 0.02}
      mass: 0.3
      pose: {xyz: [0.95, 0.25, 0.76]}
      friction: 0.4
      color: [0.93, 0.93, 0.9, 1]
  regions:
    bin_interior: {center: [0.3, -0.8, 0.51], size: [0.42, 0.42, 0.2]}
    plate_spot: {center: [0.95, 0.25, 0.76], size: [0.1, 0.1, 0.04]}
goal:
  all:
    - object_in_region: {object: soap, region: bin_interior}
    - object_in_region: {object: can, region: bin_interior}
    - object_in_region: {object: plate, region: plate_spot}
    - not: {grasped: {object: soap}}
    - not: {grasped: {object: can}}
skills: ../skills/toppick.yaml
planner:
  time_limit_s: 120
  seed: 0
