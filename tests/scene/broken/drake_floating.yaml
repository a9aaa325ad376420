# expect: object_not_at_rest 11:11
extends: base.yaml
name: drake_floating
scene:
  directives:
    - add_model:
        name: cube
        file: package://drake/examples/kuka_iiwa_arm/models/objects/simple_cuboid.urdf
        # 12 cm above the table top (z = 0.75): it falls
        default_free_body_pose:
          base_link: {translation: [0.6, -0.3, 0.9]}
