# expect: bad_directive 10:9
extends: base.yaml
name: directive_key_misspelt
scene:
  directives:
    - add_model:
        name: side_table
        file: package://drake/examples/kuka_iiwa_arm/models/objects/folding_table.urdf
    - add_wled:
        parent: world
        child: side_table::table_surface_center
