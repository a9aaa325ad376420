# expect: unknown_package 11:13
name: unknown_package
packages:
  example-robot-data: {distribution: example-robot-data}
scene:
  objects:
    mug: {cylinder: {radius: 0.04, length: 0.1}}
  robot:
    description:
      name: ur10
      file: package://example-robt-data/robots/ur_description/urdf/ur10_robot.urdf
      base_link: base_link
      arm_joints: [shoulder_pan_joint]
      gripper: {joints: [wrist_3_joint]}
      tcp: {frame: tool0}
      home_deg: [0]
goal: {grasped: {object: mug}}
skills: lib.yaml
