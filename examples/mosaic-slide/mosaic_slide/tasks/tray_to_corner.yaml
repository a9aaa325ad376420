mosaic: 1
name: tray_to_corner
description: >
  A serving tray, 26 by 20 cm and 4 cm high, lies on the table; it must end at the
  near corner, 45 cm away on a diagonal. The jaws open 5 cm, so no built-in skill can
  grasp it, and the built-in push moves round plates only: slide pushes it there, one
  axis after the other.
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
  objects:
    tray:
      box: [0.26, 0.2, 0.04]
      mass: 0.5
      pose: {xyz: [0.8, 0.1, 0.77]}
      friction: 0.4
      color: [0.55, 0.35, 0.2, 1]
  regions:
    corner: {center: [0.6, -0.25, 0.77], size: [0.1, 0.1, 0.06]}
goal:
  object_in_region: {object: tray, region: corner}
skills: ../skills/slide.yaml
planner:
  time_limit_s: 120
  seed: 0
