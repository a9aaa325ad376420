# expect: path_outside_root 8:15
extends: base.yaml
name: directive_outside_root
scene:
  directives:
    - add_model:
        name: crate
        file: file:///etc/crate.sdf
