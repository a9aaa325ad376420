# expect: directives_rejected 12:16
extends: base.yaml
name: directive_static_weld
scene:
  # This table is <static> in its file: Drake welds it already, so a second weld is refused.
  directives:
    - add_model:
        name: big_table
        file: package://drake/examples/kuka_iiwa_arm/models/table/extra_heavy_duty_table.sdf
    - add_weld:
        parent: world
        child: big_table::link
