# yaml-language-server: $schema=../mosaic_spec/data/schemas/task.schema.json
extends: plate_transport.yaml
name: plate_transport_clutter
description: >
  Scenario (b). The plate of scenario (a), among static clutter. The arm must
  thread between the obstacles without touching them, and the goal requires
  them not moved.

scene:
  objects:
    mug_a:
      cylinder: {radius: 0.045, length: 0.1}
      mass: 0.35
      pose: {xyz: [0.5, -0.2, 0.8]}
      movable: false
      color: [0.8, 0.3, 0.2, 1]
    mug_b:
      cylinder: {radius: 0.045, length: 0.1}
      mass: 0.35
      pose: {xyz: [1.0, -0.2, 0.8]}
      movable: false
      color: [0.8, 0.3, 0.2, 1]
    box_a:
      box: [0.1, 0.1, 0.12]
      mass: 0.5
      pose: {xyz: [0.6, 0.3, 0.81]}
      movable: false
      color: [0.3, 0.6, 0.3, 1]
    box_b:
      box: [0.1, 0.1, 0.12]
      mass: 0.5
      pose: {xyz: [0.95, 0.28, 0.81]}
      movable: false
      color: [0.3, 0.6, 0.3, 1]

goal:
  all:
    - object_in_region: {object: plate, region: bin_interior}
    - not: {grasped: {object: plate}}
    - object_not_moved: {objects: [mug_a, mug_b, box_a, box_b], position_tol: 0.02}
