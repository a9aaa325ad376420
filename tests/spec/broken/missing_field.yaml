# expect: missing_field 2:1
name: missing_goal
scene:
  objects:
    plate:
      cylinder: {radius: 0.12, length: 0.02}
skills: lib.yaml
