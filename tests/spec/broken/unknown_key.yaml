# expect: unknown_key 8:7
name: unknown_key
scene:
  objects:
    plate:
      cylinder: {radius: 0.12, length: 0.02}
      mass: 0.3
      fricton: 0.6
goal: {grasped: {object: plate}}
skills: lib.yaml
