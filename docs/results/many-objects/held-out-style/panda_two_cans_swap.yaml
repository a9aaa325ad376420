# Held-out style (issue 27), on the Panda. The Panda layout of panda_plate_transport without
# the plate: two small cans (5 cm across) swap sides of the table, each to a spot on the far
# half. The shipped tabletop library, unchanged (push and pick fit no can).
mosaic: 1
name: panda_two_cans_swap
scene:
  robot:
    model: panda
    base: {xyz: [0.0, 0.0, 0.45]}
  fixtures:
    pedestal: {box: [0.2, 0.2, 0.45], pose: {xyz: [0.0, 0.0, 0.225]}}
    table: {box: [0.5, 0.44, 0.05], pose: {xyz: [0.45, 0.0, 0.725]}, friction: 0.4}
  objects:
    can_red: {cylinder: {radius: 0.025, length: 0.09}, mass: 0.15, pose: {xyz: [0.32, 0.13, 0.7951]}, color: [0.8, 0.1, 0.1, 1]}
    can_blue: {cylinder: {radius: 0.025, length: 0.09}, mass: 0.15, pose: {xyz: [0.32, -0.13, 0.7951]}, color: [0.1, 0.1, 0.8, 1]}
  regions:
    spot_a: {center: [0.58, -0.12, 0.8], size: [0.1, 0.1, 0.1]}
    spot_b: {center: [0.58, 0.12, 0.8], size: [0.1, 0.1, 0.1]}
goal:
  all:
    - object_in_region: {object: can_red, region: spot_a}
    - object_in_region: {object: can_blue, region: spot_b}
skills: pkg:mosaic-spec/data/skills/tabletop.yaml
planner: {algorithm: mosaic, time_limit_s: 180, seed: 0}
