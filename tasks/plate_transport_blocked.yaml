# yaml-language-server: $schema=../mosaic_spec/data/schemas/task.schema.json
extends: plate_transport.yaml
name: plate_transport_blocked
description: >
  Scenario (d). A short side table: a welded rail runs along its +y edge, so the plate
  can overhang only the -y edge, and a movable can stands there, in the way of every
  grasp the robot can reach along it. A plan must move the can before the plate can be
  pushed to that edge, picked and put into the bin.

scene:
  fixtures:
    table:
      box: [0.5, 1.0, 0.05]                   # x from 0.35 to 0.85, y from -0.5 to 0.5
      pose: {xyz: [0.6, 0.0, 0.725]}          # top face at z = 0.75
      friction: 0.4
      color: [0.72, 0.56, 0.38, 1]
    rail:
      box: [0.5, 0.03, 0.04]                  # along the +y edge, 4 cm high
      pose: {xyz: [0.6, 0.485, 0.77]}
      color: [0.35, 0.35, 0.4, 1]
  objects:
    plate:
      cylinder: {radius: 0.12, length: 0.02}
      mass: 0.3
      pose: {xyz: [0.6, 0.12, 0.76]}
      friction: 0.4
      color: [0.93, 0.93, 0.9, 1]
    can:
      cylinder: {radius: 0.04, length: 0.12}
      mass: 0.3
      pose: {xyz: [0.6, -0.44, 0.81]}         # 2 cm from the -y edge, mid-way along it
      movable: true
      color: [0.75, 0.1, 0.1, 1]
