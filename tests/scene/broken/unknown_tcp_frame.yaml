# expect: unknown_frame 12:20
extends: base.yaml
name: unknown_tcp_frame
scene:
  robot:
    description:
      name: my_ur10e
      file: pkg:mosaic-spec/scene/models/ur10e_gripper.urdf
      base_link: ur_base_link
      arm_joints: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint]
      gripper: {joints: [left_jaw_joint, right_jaw_joint]}
      tcp: {frame: tool_center}
      home_deg: [0, -90, 90, -90, -90, 0]
