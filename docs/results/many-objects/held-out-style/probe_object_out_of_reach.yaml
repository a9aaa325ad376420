# Probe (issue 27): the region is on the table, but the can starts on a far table 2.2 m
# away: should be refused at its goal part (the object, not its region, out of reach).
extends: ../../../../tasks/plate_transport.yaml
name: probe_object_out_of_reach
scene:
  fixtures:
    far_table: {box: [0.6, 0.6, 0.05], pose: {xyz: [0.3, 2.2, 0.725]}}
  objects:
    can: {cylinder: {radius: 0.04, length: 0.12}, mass: 0.3, pose: {xyz: [0.3, 2.2, 0.81]}}
  regions:
    spot: {center: [1.0, 0.3, 0.8], size: [0.14, 0.14, 0.1]}
goal:
  all:
    - object_in_region: {object: plate, region: bin_interior}
    - object_in_region: {object: can, region: spot}
