# expect: remote_package 8:15
extends: base.yaml
name: drake_models
scene:
  directives:
    - add_model:
        name: mug
        file: package://drake_models/ycb/sdf/003_cracker_box.sdf
