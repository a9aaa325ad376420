# expect: forbidden_tag 3:8
name: custom_tag
scene: !include scene.yaml
goal: {grasped: {object: plate}}
skills: lib.yaml
