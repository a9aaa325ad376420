# Should be REFUSED (issue 27): a 16 x 16 cm crate to a spot. Push and Pick take flat
# cylinders, Rearrange's top grasp takes at most 10 cm, and Transport only carries what
# something else has grasped: no skill can act on the crate.
extends: ../../../../tasks/plate_transport.yaml
name: refuse_wide_crate
scene:
  objects:
    crate: {box: [0.16, 0.16, 0.1], mass: 0.5, pose: {xyz: [0.5, 0.3, 0.801]}}
  regions:
    spot: {center: [1.0, 0.3, 0.8], size: [0.2, 0.2, 0.1]}
goal:
  all:
    - object_in_region: {object: plate, region: bin_interior}
    - not: {grasped: {object: plate}}
    - object_in_region: {object: crate, region: spot}
