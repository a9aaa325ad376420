# expect: unknown_condition 9:7
name: unknown_condition
scene:
  objects:
    plate:
      cylinder: {radius: 0.12, length: 0.02}
goal:
  all:
    - object_in_regoin: {object: plate, region: bin}
skills: lib.yaml
