# yaml-language-server: $schema=../../mosaic_spec/data/schemas/task.schema.json
# Scenario (a)'s robot and bin at a table from the installed Drake wheel, named the way a
# Drake user names it (package://drake/..., no packages: entry): the table is welded, a
# cube from the wheel stands free on it, and the plate overhangs the table's -y edge.
mosaic: 1
name: drake_table
description: >
  A plate overhanging the -y edge of Drake's heavy-duty table, beside a cube from the
  Drake wheel; pick the plate up and put it into the bin.
scene:
  robot:
    model: ur10e_gripper
    base: {xyz: [0.0, 0.0, 0.75], rpy_deg: [0, 0, 180]}
    home_deg: [0, -90, 90, -90, -90, 0]
  fixtures:
    pedestal:
      box: [0.2, 0.2, 0.75]
      pose: {xyz: [0.0, 0.0, 0.375]}
    bin_stand:
      box: [0.44, 0.44, 0.4]
      pose: {xyz: [0.3, -0.8, 0.2]}
    bin:
      open_box: {size: [0.44, 0.44, 0.2], wall: 0.01}
      pose: {xyz: [0.3, -0.8, 0.4]}
  objects:
    plate:
      cylinder: {radius: 0.12, length: 0.02}
      mass: 0.3
      pose: {xyz: [0.8, -0.331, 0.76]}       # 7 cm beyond the table's -y edge (y = -0.381)
      friction: 0.4
  directives:
    - add_model:
        name: table
        file: package://drake/examples/kuka_iiwa_arm/models/table/extra_heavy_duty_table_surface_only_collision.sdf
    - add_weld:
        parent: world
        child: table::link
        X_PC: {translation: [0.75, 0.0, -0.0145]}   # its top (0.7645 m above the link) at z = 0.75
    - add_model:
        name: cube
        file: package://drake/examples/kuka_iiwa_arm/models/objects/simple_cuboid.urdf
        default_free_body_pose:
          base_link: {translation: [0.75, 0.2, 0.78]}
  regions:
    bin_interior: {center: [0.3, -0.8, 0.51], size: [0.42, 0.42, 0.2]}
    table_top: {on: table}
goal:
  all:
    - object_in_region: {object: plate, region: bin_interior}
    - not: {grasped: {object: plate}}
skills: pkg:mosaic-spec/data/skills/tabletop.yaml
planner:
  algorithm: mosaic
  time_limit_s: 120
  seed: 0
