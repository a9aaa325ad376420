# expect: invalid_value 8:26
name: bad_quaternion
scene:
  objects:
    plate:
      cylinder: {radius: 0.12, length: 0.02}
      pose:
        quaternion_wxyz: [1, 1, 0, 0]
goal: {grasped: {object: plate}}
skills: lib.yaml
