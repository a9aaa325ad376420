# expect: moving_joint 8:15
extends: base.yaml
name: directive_moving_joint
scene:
  # Drake's desk: its top slides on its base (a prismatic joint), neither welded nor free.
  directives:
    - add_model:
        name: desk
        file: package://drake/examples/kuka_iiwa_arm/models/desk/transcendesk55inch.sdf
    - add_weld:
        parent: world
        child: desk::table_base
        X_PC: {translation: [1.6, 0.0, 0.0]}
