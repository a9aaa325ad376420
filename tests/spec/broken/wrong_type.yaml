# expect: wrong_type 7:13
name: wrong_type
scene:
  objects:
    plate:
      cylinder: {radius: 0.12, length: 0.02}
      mass: heavy
goal: {grasped: {object: plate}}
skills: lib.yaml
