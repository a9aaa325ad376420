# Probe (issue 27): Drake's mid-size pick-and-place block (contact box 5.9 x 8.9 cm) and its
# black box (16.4 x 5.4 cm) to spots. Each is narrower than the UR10e's 10 cm jaws across
# its short side, so a top grasp across that side could take it.
extends: ../../../../tasks/plate_transport.yaml
name: probe_drake_narrow_blocks
scene:
  directives:
    - add_model:
        name: mid_block
        file: package://drake/examples/kuka_iiwa_arm/models/objects/block_for_pick_and_place_mid_size.urdf
        default_free_body_pose:
          base_link: {translation: [0.5, 0.3, 0.8501]}
    - add_model:
        name: black_box
        file: package://drake/examples/kuka_iiwa_arm/models/objects/black_box.urdf
        default_free_body_pose:
          base_link: {translation: [0.5, -0.3, 0.8401]}
  regions:
    spot_a: {center: [1.0, 0.3, 0.8], size: [0.14, 0.14, 0.25]}
    spot_b: {center: [1.0, -0.3, 0.8], size: [0.2, 0.14, 0.25]}
goal:
  all:
    - object_in_region: {object: mid_block, region: spot_a}
    - object_in_region: {object: black_box, region: spot_b}
planner: {time_limit_s: 180}
