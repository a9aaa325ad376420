# expect: unknown_key 8:34
name: unknown_key_in_condition
scene:
  objects:
    plate:
      cylinder: {radius: 0.12, length: 0.02}
goal:
  not: {grasped: {object: plate, objet: plate}}
skills: lib.yaml
