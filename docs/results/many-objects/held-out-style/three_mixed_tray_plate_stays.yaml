# Held-out style (issue 27). Three different objects (Drake's simple cylinder, a small box,
# a short can) from three corners of the table into a long tray along its +y edge; the
# plate must stay on the table.
extends: ../../../../tasks/plate_transport.yaml
name: three_mixed_tray_plate_stays
scene:
  objects:
    box: {box: [0.05, 0.05, 0.07], mass: 0.12, pose: {xyz: [0.5, -0.3, 0.786]}, color: [0.1, 0.6, 0.6, 1]}
    can: {cylinder: {radius: 0.035, length: 0.09}, mass: 0.2, pose: {xyz: [1.0, -0.35, 0.796]}, color: [0.7, 0.1, 0.1, 1]}
  directives:
    - add_model:
        name: cylinder
        file: package://drake/examples/kuka_iiwa_arm/models/objects/simple_cylinder.urdf
        default_free_body_pose:
          cylinder_base: {translation: [0.45, 0.15, 0.816]}
  regions:
    long_tray: {center: [0.75, 0.4, 0.8], size: [0.32, 0.16, 0.1]}
goal:
  all:
    - object_in_region: {object: cylinder, region: long_tray}
    - object_in_region: {object: box, region: long_tray}
    - object_in_region: {object: can, region: long_tray}
    - object_in_region: {object: plate, region: table_top}
planner: {time_limit_s: 180}
