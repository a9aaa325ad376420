# Held-out style (issue 27). A smaller, lighter plate (20 cm, 0.2 kg) elsewhere on the
# table, and a slim tall can (6 cm across, 15 cm tall) on the far side: both into the bin.
extends: ../../../../tasks/plate_transport.yaml
name: small_plate_slim_can_bin
scene:
  objects:
    plate: {cylinder: {radius: 0.10, length: 0.015}, mass: 0.2, pose: {xyz: [0.7, 0.22, 0.7575]}, friction: 0.4}
    slim_can: {cylinder: {radius: 0.03, length: 0.15}, mass: 0.2, pose: {xyz: [0.95, -0.2, 0.826]}, color: [0.9, 0.7, 0.1, 1]}
goal:
  all:
    - object_in_region: {object: plate, region: bin_interior}
    - object_in_region: {object: slim_can, region: bin_interior}
    - not: {grasped: {object: plate}}
    - not: {grasped: {object: slim_can}}
planner: {time_limit_s: 180}
