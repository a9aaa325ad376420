# Probe (issue 27): the ball no skill can grasp already lies in its spot at the start, and a
# box goes to another spot. Every part is served (the ball's holds already): should validate.
extends: ../../../../tasks/plate_transport.yaml
name: probe_ball_already_there
scene:
  objects:
    ball: {sphere: {radius: 0.03}, mass: 0.1, pose: {xyz: [1.0, 0.0, 0.7805]}}
    box: {box: [0.05, 0.05, 0.05], mass: 0.2, pose: {xyz: [1.0, -0.3, 0.776]}}
  regions:
    spot_ball: {center: [1.0, 0.0, 0.8], size: [0.12, 0.12, 0.1]}
    spot_box: {center: [0.5, -0.1, 0.8], size: [0.12, 0.12, 0.1]}
goal:
  all:
    - object_in_region: {object: box, region: spot_box}
    - object_in_region: {object: ball, region: spot_ball}
planner: {time_limit_s: 120}
