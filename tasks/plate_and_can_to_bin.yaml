# yaml-language-server: $schema=../mosaic_spec/data/schemas/task.schema.json
extends: plate_transport_movable.yaml
name: plate_and_can_to_bin
description: >
  Scenario (e): scenario (c) with the can in the bin as well. The can stands between
  the plate and the nearest table edge; both must end in the bin. The shipped library
  serves it unchanged: Transport acts on either object (one instance each), Push and
  Pick fit only the plate, and Rearrange's top grasp fits only the can, which it can
  put aside or drop into the bin over its rim.

goal:
  all:
    - object_in_region: {object: plate, region: bin_interior}
    - object_in_region: {object: can, region: bin_interior}
    - not: {grasped: {object: plate}}
    - not: {grasped: {object: can}}
