# yaml-language-server: $schema=../mosaic_spec/data/schemas/task.schema.json
mosaic: 1
name: plate_transport
description: >
  Scenario (a). The plate lies farther from every table edge than a pinch grasp of
  its rim can reach. Push it until it overhangs an edge, pick it up by the rim and
  put it into the bin beside the table.

scene:
  robot:
    model: ur10e_gripper
    base: {xyz: [0.0, 0.0, 0.75], rpy_deg: [0, 0, 180]}  # on the pedestal, facing the table
    home_deg: [0, -90, 90, -90, -90, 0]
  fixtures:
    pedestal:
      box: [0.2, 0.2, 0.75]
      pose: {xyz: [0.0, 0.0, 0.375]}
      color: [0.3, 0.3, 0.35, 1]
    table:
      box: [0.8, 1.0, 0.05]                   # x from 0.35 to 1.15, y from -0.5 to 0.5
      pose: {xyz: [0.75, 0.0, 0.725]}         # top face at z = 0.75
      friction: 0.4
      color: [0.72, 0.56, 0.38, 1]
    bin_stand:
      box: [0.44, 0.44, 0.4]
      pose: {xyz: [0.3, -0.8, 0.2]}
      color: [0.3, 0.3, 0.35, 1]
    bin:
      open_box: {size: [0.44, 0.44, 0.2], wall: 0.01}
      pose: {xyz: [0.3, -0.8, 0.4]}           # floor on the stand, rim at z = 0.6
      color: [0.2, 0.4, 0.7, 1]
  objects:
    plate:
      cylinder: {radius: 0.12, length: 0.02}
      mass: 0.3
      pose: {xyz: [0.75, 0.05, 0.76]}         # 0.4 m from the near and far edges
      friction: 0.4
      color: [0.93, 0.93, 0.9, 1]
  regions:
    bin_interior: {center: [0.3, -0.8, 0.51], size: [0.42, 0.42, 0.2]}
    table_top: {on: table}

goal:
  all:
    - object_in_region: {object: plate, region: bin_interior}
    - not: {grasped: {object: plate}}

skills: pkg:mosaic-spec/data/skills/tabletop.yaml

planner:
  algorithm: mosaic
  time_limit_s: 300
  seed: 0
