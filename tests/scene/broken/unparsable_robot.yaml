# expect: robot_model_rejected 6:11
extends: base.yaml
name: unparsable_robot
scene:
  robot:
    file: not_a_robot.urdf
