# expect: invalid_value 7:7
name: both_rotations
scene:
  objects:
    plate:
      cylinder: {radius: 0.12, length: 0.02}
      pose: {rpy_deg: [0, 0, 90], quaternion_wxyz: [1, 0, 0, 0]}
goal: {grasped: {object: plate}}
skills: lib.yaml
