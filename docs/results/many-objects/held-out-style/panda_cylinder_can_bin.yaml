# Held-out style (issue 27), on the Panda. Drake's simple cylinder and a short can, both
# into the Panda's bin beside the table (rim at 0.6 m), with the shipped library.
mosaic: 1
name: panda_cylinder_can_bin
scene:
  robot:
    model: panda
    base: {xyz: [0.0, 0.0, 0.45]}
  fixtures:
    pedestal: {box: [0.2, 0.2, 0.45], pose: {xyz: [0.0, 0.0, 0.225]}}
    table: {box: [0.5, 0.44, 0.05], pose: {xyz: [0.45, 0.0, 0.725]}, friction: 0.4}
    bin_stand: {box: [0.3, 0.3, 0.45], pose: {xyz: [-0.05, -0.45, 0.225]}}
    bin:
      open_box: {size: [0.3, 0.3, 0.15], wall: 0.01}
      pose: {xyz: [-0.05, -0.45, 0.45]}
  objects:
    can: {cylinder: {radius: 0.03, length: 0.08}, mass: 0.2, pose: {xyz: [0.55, 0.1, 0.7901]}, color: [0.1, 0.6, 0.2, 1]}
  directives:
    - add_model:
        name: cylinder
        file: package://drake/examples/kuka_iiwa_arm/models/objects/simple_cylinder.urdf
        default_free_body_pose:
          cylinder_base: {translation: [0.35, -0.1, 0.816]}
  regions:
    bin_interior: {center: [-0.05, -0.45, 0.54], size: [0.28, 0.28, 0.16]}
goal:
  all:
    - object_in_region: {object: cylinder, region: bin_interior}
    - object_in_region: {object: can, region: bin_interior}
    - not: {grasped: {object: cylinder}}
    - not: {grasped: {object: can}}
skills: pkg:mosaic-spec/data/skills/tabletop.yaml
planner: {algorithm: mosaic, time_limit_s: 180, seed: 0}
