# Held-out style (issue 27). Two boxes of other sizes and masses, from the far side of the
# table of scenario (a) to its two near corners, crossing over: the heavy brick to the -y
# corner, the flat tile to the +y corner. The plate is in the scene but not in the goal.
extends: ../../../../tasks/plate_transport.yaml
name: two_boxes_swap_corners
scene:
  objects:
    brick: {box: [0.04, 0.04, 0.09], mass: 0.45, pose: {xyz: [1.0, 0.35, 0.796]}, color: [0.6, 0.3, 0.1, 1]}
    tile: {box: [0.07, 0.05, 0.04], mass: 0.15, pose: {xyz: [1.0, -0.3, 0.771]}, color: [0.2, 0.3, 0.8, 1]}
  regions:
    corner_left: {center: [0.45, 0.4, 0.8], size: [0.12, 0.12, 0.1]}
    corner_right: {center: [0.45, -0.4, 0.8], size: [0.12, 0.12, 0.1]}
goal:
  all:
    - object_in_region: {object: brick, region: corner_right}
    - object_in_region: {object: tile, region: corner_left}
planner: {time_limit_s: 180}
