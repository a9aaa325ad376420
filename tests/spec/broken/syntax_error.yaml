# expect: yaml_syntax 4:17
name: syntax_error
scene:
  objects: plate: {}
goal: {grasped: {object: plate}}
skills: lib.yaml
