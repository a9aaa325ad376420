# Held-out style (issue 27). A full scene of our own: the UR10e, the main table, no plate and
# no bin, and a lower side table to the robot's left (top at 0.70 m). Drake's tall
# pick-and-place block (6 x 6 x 20 cm, 0.1 kg) and its simple cylinder go from the main
# table onto the side table's top.
mosaic: 1
name: drake_block_cylinder_side_table
scene:
  robot:
    model: ur10e_gripper
    base: {xyz: [0.0, 0.0, 0.75], rpy_deg: [0, 0, 180]}
    home_deg: [0, -90, 90, -90, -90, 0]
  fixtures:
    pedestal: {box: [0.2, 0.2, 0.75], pose: {xyz: [0.0, 0.0, 0.375]}}
    table: {box: [0.8, 1.0, 0.05], pose: {xyz: [0.75, 0.0, 0.725]}, friction: 0.4}
    side_table: {box: [0.4, 0.4, 0.05], pose: {xyz: [0.15, 0.8, 0.675]}, friction: 0.5}
  directives:
    - add_model:
        name: block
        file: package://drake/examples/kuka_iiwa_arm/models/objects/block_for_pick_and_place.urdf
        default_free_body_pose:
          base_link: {translation: [0.6, 0.2, 0.8501]}
    - add_model:
        name: cylinder
        file: package://drake/examples/kuka_iiwa_arm/models/objects/simple_cylinder.urdf
        default_free_body_pose:
          cylinder_base: {translation: [0.8, -0.2, 0.816]}
  regions:
    side_top: {on: side_table, margin: 0.05, height: 0.25}
goal:
  all:
    - object_in_region: {object: block, region: side_top}
    - object_in_region: {object: cylinder, region: side_top}
skills: pkg:mosaic-spec/data/skills/tabletop.yaml
planner: {algorithm: mosaic, time_limit_s: 180, seed: 0}
