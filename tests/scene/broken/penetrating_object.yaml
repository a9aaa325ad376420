# expect: start_in_collision 8:13
extends: base.yaml
name: penetrating_object
scene:
  objects:
    plate:
      cylinder: {radius: 0.12, length: 0.02}
      pose: {xyz: [0.75, 0.05, 0.74]}
