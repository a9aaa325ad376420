mosaic: 1
name: side_pick
description: The plate overhangs the bin side of the table; side_pick lifts it, transport drops it in.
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
      box: [0.8, 1.0, 0.05]
      pose: {xyz: [0.75, 0.0, 0.725]}
      friction: 0.4
    bin_stand:
      box: [0.44, 0.44, 0.4]
      pose: {xyz: [0.3, -0.8, 0.2]}
    bin:
      open_box: {size: [0.44, 0.44, 0.2], wall: 0.01}
      pose: {xyz: [0.3, -0.8, 0.4]}
  objects:
    plate:
      cylinder: {radius: 0.12, length: 0.02}
      mass: 0.3
      pose: {xyz: [0.8, -0.45, 0.76]}
      friction: 0.4
  regions:
    bin_interior: {center: [0.3, -0.8, 0.51], size: [0.42, 0.42, 0.2]}
goal:
  all:
    - object_in_region: {object: plate, region: bin_interior}
    - not: {grasped: {object: plate}}
skills: ../skills/extras.yaml
planner:
  time_limit_s: 120
  seed: 0
