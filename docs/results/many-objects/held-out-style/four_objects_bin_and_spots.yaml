# Held-out style (issue 27). Four objects, three places: the plate (moved towards the bin's
# side) and a can into the bin, Drake's tall pick-and-place block to a spot on the far side
# and Drake's simple cuboid to a spot near the robot.
extends: ../../../../tasks/plate_transport.yaml
name: four_objects_bin_and_spots
scene:
  objects:
    plate: {cylinder: {radius: 0.12, length: 0.02}, mass: 0.3, pose: {xyz: [0.8, -0.08, 0.76]}, friction: 0.4}
    can: {cylinder: {radius: 0.04, length: 0.12}, mass: 0.3, pose: {xyz: [1.0, 0.35, 0.81]}, color: [0.75, 0.1, 0.1, 1]}
  directives:
    - add_model:
        name: block
        file: package://drake/examples/kuka_iiwa_arm/models/objects/block_for_pick_and_place.urdf
        default_free_body_pose:
          base_link: {translation: [0.5, 0.3, 0.8501]}
    - add_model:
        name: cuboid
        file: package://drake/examples/kuka_iiwa_arm/models/objects/simple_cuboid.urdf
        default_free_body_pose:
          base_link: {translation: [0.45, 0.05, 0.7801]}
  regions:
    spot_far: {center: [1.02, 0.1, 0.8], size: [0.14, 0.14, 0.25]}
    spot_near: {center: [0.48, -0.38, 0.8], size: [0.14, 0.14, 0.1]}
goal:
  all:
    - object_in_region: {object: plate, region: bin_interior}
    - object_in_region: {object: can, region: bin_interior}
    - object_in_region: {object: block, region: spot_far}
    - object_in_region: {object: cuboid, region: spot_near}
    - not: {grasped: {object: plate}}
    - not: {grasped: {object: can}}
planner: {time_limit_s: 180}
