# yaml-language-server: $schema=../../mosaic_spec/data/schemas/task.schema.json
# A small end-to-end task for the test suite: the plate already overhangs the
# table edge beside the bin, so the plan is pick -> transport.
extends: ../../tasks/plate_transport.yaml
name: plate_at_edge
description: The plate overhangs the -y edge by 7 cm; pick it up and put it into the bin.
scene:
  objects:
    plate:
      cylinder: {radius: 0.12, length: 0.02}
      mass: 0.3
      pose: {xyz: [0.8, -0.45, 0.76]}
      friction: 0.4
      color: [0.93, 0.93, 0.9, 1]
skills:
  library: edge_and_bin
  skills:
    pick:
      type: edge_pick
      roles: [generator]
      params: {object: plate, fixture: table, edges: ["-y"]}
    transport:
      type: transport
      roles: [connector]
      params: {object: plate}
planner:
  time_limit_s: 120
  seed: 0
