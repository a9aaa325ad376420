# Should be REFUSED (issue 27): a ball (no skill grasps a sphere: not flat, not upright) and
# a can marked movable: false, each to a spot; a third object, a box, is servable.
extends: ../../../../tasks/plate_transport.yaml
name: refuse_ball_and_fixed_can
scene:
  objects:
    ball: {sphere: {radius: 0.03}, mass: 0.1, pose: {xyz: [0.5, -0.3, 0.7805]}}
    fixed_can: {cylinder: {radius: 0.04, length: 0.12}, mass: 0.3, movable: false, pose: {xyz: [0.5, 0.3, 0.81]}}
    box: {box: [0.05, 0.05, 0.05], mass: 0.2, pose: {xyz: [1.0, -0.3, 0.776]}}
  regions:
    spot_ball: {center: [1.0, 0.0, 0.8], size: [0.12, 0.12, 0.1]}
    spot_can: {center: [1.0, 0.35, 0.8], size: [0.12, 0.12, 0.1]}
    spot_box: {center: [0.5, -0.1, 0.8], size: [0.12, 0.12, 0.1]}
goal:
  all:
    - object_in_region: {object: box, region: spot_box}
    - object_in_region: {object: ball, region: spot_ball}
    - object_in_region: {object: fixed_can, region: spot_can}
