# expect: object_not_at_rest 10:11
extends: base.yaml
name: floating_directive
scene:
  directives:
    - add_model:
        name: crate
        file: box.sdf
        default_free_body_pose:
          box_link: {translation: [0.6, -0.3, 0.95]}
