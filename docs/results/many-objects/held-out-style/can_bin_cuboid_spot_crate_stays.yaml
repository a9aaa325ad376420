# Held-out style (issue 27). A fat can into the bin and Drake's simple cuboid to a spot
# near the robot, while a crate standing between them must not move; the plate is in the
# scene, not in the goal.
extends: ../../../../tasks/plate_transport.yaml
name: can_bin_cuboid_spot_crate_stays
scene:
  objects:
    can: {cylinder: {radius: 0.045, length: 0.11}, mass: 0.35, pose: {xyz: [0.55, -0.3, 0.806]}, color: [0.8, 0.1, 0.5, 1]}
    crate: {box: [0.06, 0.06, 0.06], mass: 0.3, pose: {xyz: [0.5, 0.05, 0.781]}, color: [0.4, 0.4, 0.1, 1]}
  directives:
    - add_model:
        name: cuboid
        file: package://drake/examples/kuka_iiwa_arm/models/objects/simple_cuboid.urdf
        default_free_body_pose:
          base_link: {translation: [1.0, 0.3, 0.7801]}
  regions:
    spot_near: {center: [0.5, 0.35, 0.8], size: [0.12, 0.12, 0.1]}
goal:
  all:
    - object_in_region: {object: can, region: bin_interior}
    - not: {grasped: {object: can}}
    - object_in_region: {object: cuboid, region: spot_near}
    - object_not_moved: {objects: [crate]}
planner: {time_limit_s: 180}
