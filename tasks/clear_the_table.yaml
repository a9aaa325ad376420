# yaml-language-server: $schema=../mosaic_spec/data/schemas/task.schema.json
extends: plate_transport.yaml
name: clear_the_table
description: >
  Scenario (f). The plate of scenario (a) goes into the bin, and two cans into a tray
  area marked on the far side of the table. No object can be put away in one step: the
  plate must be pushed to an edge, picked and carried, each can picked from above and
  set down in the tray, so a plan has five steps or more, and a can set down in the tray
  must stay there while the rest is done. The shipped library serves it unchanged.

scene:
  objects:
    can_a:
      cylinder: {radius: 0.04, length: 0.12}
      mass: 0.3
      pose: {xyz: [0.5, 0.25, 0.81]}
      color: [0.75, 0.1, 0.1, 1]
    can_b:
      cylinder: {radius: 0.04, length: 0.12}
      mass: 0.3
      pose: {xyz: [0.5, -0.1, 0.81]}
      color: [0.1, 0.5, 0.2, 1]
  regions:
    tray: {center: [0.97, 0.0, 0.8], size: [0.2, 0.36, 0.1]}   # on the table, x 0.87-1.07

goal:
  all:
    - object_in_region: {object: plate, region: bin_interior}
    - object_in_region: {object: can_a, region: tray}
    - object_in_region: {object: can_b, region: tray}
    - not: {grasped: {object: plate}}
