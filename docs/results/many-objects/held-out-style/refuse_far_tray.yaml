# Should be REFUSED (issue 27): a can into a tray on a second table 2.4 m from the robot,
# far beyond the UR10e's reach (about 1.3 m), beside a plate to the bin that is servable.
extends: ../../../../tasks/plate_transport.yaml
name: refuse_far_tray
scene:
  fixtures:
    far_table: {box: [0.6, 0.6, 0.05], pose: {xyz: [0.3, 2.4, 0.725]}}
  objects:
    can: {cylinder: {radius: 0.04, length: 0.12}, mass: 0.3, pose: {xyz: [0.5, 0.3, 0.81]}}
  regions:
    far_tray: {center: [0.3, 2.4, 0.8], size: [0.3, 0.3, 0.1]}
goal:
  all:
    - object_in_region: {object: plate, region: bin_interior}
    - not: {grasped: {object: plate}}
    - object_in_region: {object: can, region: far_tray}
