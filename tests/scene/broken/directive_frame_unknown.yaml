# expect: directives_rejected 11:16
extends: base.yaml
name: directive_frame_unknown
scene:
  directives:
    - add_model:
        name: side_table
        file: package://drake/examples/kuka_iiwa_arm/models/objects/folding_table.urdf
    - add_weld:
        parent: world
        child: side_table::table_surface
        X_PC: {translation: [0.0, 0.9, 0.4]}
