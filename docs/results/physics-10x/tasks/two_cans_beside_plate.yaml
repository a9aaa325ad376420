# A scene of our own for the skills bench: scenario (a)'s plate with two movable cans
# beside it, one to go to a spot at the table's far corner. Push, Pick and Transport act
# on the plate; Rearrange on the cans.
extends: ../../../../tasks/plate_transport.yaml
name: two_cans_beside_plate
scene:
  objects:
    can_a: {cylinder: {radius: 0.035, length: 0.11}, mass: 0.25, pose: {xyz: [0.55, 0.32, 0.805]}}
    can_b: {cylinder: {radius: 0.035, length: 0.11}, mass: 0.25, pose: {xyz: [0.5, -0.3, 0.805]}}
  regions:
    spot: {center: [1.0, 0.35, 0.8], size: [0.14, 0.14, 0.1]}
goal:
  all:
    - object_in_region: {object: plate, region: bin_interior}
    - object_in_region: {object: can_a, region: spot}
    - not: {grasped: {object: plate}}
