# expect: invalid_value 8:25
name: out_of_range
scene:
  objects:
    plate:
      cylinder: {radius: 0.12, length: 0.02}
goal: {grasped: {object: plate}}
planner: {time_limit_s: -5}
skills: lib.yaml
