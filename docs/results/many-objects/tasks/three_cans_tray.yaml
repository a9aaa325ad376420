# Three cans into one 22 x 36 cm tray area on the table of scenario (a), the plate not
# named by the goal (a task the shipped library once refused: push and pick fit no can).
extends: ../../../../tasks/plate_transport.yaml
name: three_cans_tray
scene:
  objects:
    can_a: {cylinder: {radius: 0.04, length: 0.12}, mass: 0.3, pose: {xyz: [0.5, 0.25, 0.81]}}
    can_b: {cylinder: {radius: 0.04, length: 0.12}, mass: 0.3, pose: {xyz: [0.5, -0.1, 0.81]}}
    can_c: {cylinder: {radius: 0.04, length: 0.12}, mass: 0.3, pose: {xyz: [0.42, 0.08, 0.81]}}
  regions:
    tray: {center: [0.97, 0.0, 0.8], size: [0.22, 0.36, 0.1]}
goal:
  all:
    - object_in_region: {object: can_a, region: tray}
    - object_in_region: {object: can_b, region: tray}
    - object_in_region: {object: can_c, region: tray}
planner: {time_limit_s: 180}
