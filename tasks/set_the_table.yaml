# yaml-language-server: $schema=../mosaic_spec/data/schemas/task.schema.json
extends: plate_transport.yaml
name: set_the_table
description: >
  Scenario (g). Five objects, five places: the plate of scenario (a) into the bin (push it
  to an edge, pick it by the rim, carry it), and four small objects each to a spot of its
  own on the table: a can, a box, and two of Drake's own models, its simple cylinder and
  its simple cuboid (package://drake/..., free bodies of the directives). A plan has seven
  steps or more, and each object set on its spot must stay there while the rest is done.
  The shipped library serves it unchanged.

scene:
  objects:
    can:
      cylinder: {radius: 0.035, length: 0.1}
      mass: 0.25
      pose: {xyz: [0.5, 0.3, 0.801]}
      color: [0.8, 0.2, 0.1, 1]
    box:
      box: [0.05, 0.05, 0.05]
      mass: 0.2
      pose: {xyz: [0.5, -0.25, 0.776]}
      color: [0.2, 0.6, 0.3, 1]
  directives:
    - add_model:
        name: cylinder
        file: package://drake/examples/kuka_iiwa_arm/models/objects/simple_cylinder.urdf
        default_free_body_pose:
          cylinder_base: {translation: [0.45, 0.05, 0.816]}
    - add_model:
        name: cuboid
        file: package://drake/examples/kuka_iiwa_arm/models/objects/simple_cuboid.urdf
        default_free_body_pose:
          base_link: {translation: [0.45, -0.08, 0.7801]}
  regions:
    spot_can: {center: [0.95, 0.3, 0.8], size: [0.14, 0.14, 0.1]}
    spot_box: {center: [0.95, -0.3, 0.8], size: [0.14, 0.14, 0.1]}
    spot_cylinder: {center: [1.02, 0.05, 0.8], size: [0.14, 0.14, 0.1]}
    spot_cuboid: {center: [0.62, 0.38, 0.8], size: [0.14, 0.14, 0.1]}

goal:
  all:
    - object_in_region: {object: plate, region: bin_interior}
    - object_in_region: {object: can, region: spot_can}
    - object_in_region: {object: box, region: spot_box}
    - object_in_region: {object: cylinder, region: spot_cylinder}
    - object_in_region: {object: cuboid, region: spot_cuboid}
    - not: {grasped: {object: plate}}

planner:
  time_limit_s: 300
