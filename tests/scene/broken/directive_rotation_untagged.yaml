# expect: bad_directive 12:56
extends: base.yaml
name: directive_rotation_untagged
scene:
  directives:
    - add_model:
        name: side_table
        file: package://drake/examples/kuka_iiwa_arm/models/objects/folding_table.urdf
    - add_weld:
        parent: world
        child: side_table::table_surface_center
        X_PC: {translation: [0.0, 0.9, 0.4], rotation: {deg: [0, 0, 90]}}
