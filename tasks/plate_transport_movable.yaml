# yaml-language-server: $schema=../mosaic_spec/data/schemas/task.schema.json
extends: plate_transport.yaml
name: plate_transport_movable
description: >
  Scenario (c). A can stands between the plate and the nearest table edge, on the
  bin's side. The planner must find out whether to move it out of the way first
  or to work around it.

scene:
  objects:
    plate:
      cylinder: {radius: 0.12, length: 0.02}
      mass: 0.3
      pose: {xyz: [0.75, -0.1, 0.76]}        # 0.28 m from the -y edge, 0.4 m from the others
      friction: 0.4
      color: [0.93, 0.93, 0.9, 1]
    can:
      cylinder: {radius: 0.04, length: 0.12}
      mass: 0.3
      pose: {xyz: [0.75, -0.4, 0.81]}
      movable: true
      color: [0.75, 0.1, 0.1, 1]
  regions:
    can_parking: {center: [0.45, 0.3, 0.81], size: [0.15, 0.3, 0.14]}
