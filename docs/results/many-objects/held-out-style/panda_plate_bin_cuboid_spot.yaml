# Held-out style (issue 27), on the Panda. panda_plate_transport with Drake's simple cuboid
# as well: the plate into the bin (push, pick by the rim, carry) and the cuboid from the
# near -y corner to a spot on the far side. The Panda library names the plate for push,
# pick and transport, so only its Rearrange (a connector there) may move the cuboid.
extends: ../../../../tasks/panda_plate_transport.yaml
name: panda_plate_bin_cuboid_spot
scene:
  directives:
    - add_model:
        name: cuboid
        file: package://drake/examples/kuka_iiwa_arm/models/objects/simple_cuboid.urdf
        default_free_body_pose:
          base_link: {translation: [0.3, -0.15, 0.7801]}
  regions:
    spot: {center: [0.62, -0.14, 0.8], size: [0.1, 0.1, 0.1]}
goal:
  all:
    - object_in_region: {object: plate, region: bin_interior}
    - not: {grasped: {object: plate}}
    - object_in_region: {object: cuboid, region: spot}
planner: {time_limit_s: 180}
