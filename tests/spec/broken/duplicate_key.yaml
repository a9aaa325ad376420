# expect: duplicate_key 8:7
name: duplicate_key
scene:
  objects:
    plate:
      cylinder: {radius: 0.12, length: 0.02}
      mass: 0.3
      mass: 0.4
goal: {grasped: {object: plate}}
skills: lib.yaml
