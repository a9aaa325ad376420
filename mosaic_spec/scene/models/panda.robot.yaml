# The Franka Emika Panda with its hand, from the PyPI distribution example-robot-data
# (install with `pip install 'mosaic-spec[robots]'`). The model file is that
# distribution's own URDF, unchanged: its STL collision and DAE visual meshes are
# converted to OBJ once (mosaic_spec.scene.meshes).
#
# panda_hand_tcp is 0.1034 m beyond the hand flange, between the finger pads: +z
# points out of the hand (the approach), the fingers slide along its y (the closing
# axis). Each finger joint is 0 when closed and opens to 0.04 m; panda_finger_joint2
# mimics panda_finger_joint1 in the URDF, and Drake couples them.
name: panda
description: Franka Emika Panda (7 DOF) with the Franka hand, from example-robot-data 6.0.0
packages:
  example-robot-data: {distribution: example-robot-data}
file: package://example-robot-data/robots/panda_description/urdf/panda.urdf
base_link: panda_link0
arm_joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4,
             panda_joint5, panda_joint6, panda_joint7]
gripper:
  joints: [panda_finger_joint1, panda_finger_joint2]
  # The Franka hand's continuous force is 70 N for both fingers together.
  force_n: 35.0
tcp: {frame: panda_hand_tcp}
approach_axis: "+z"
closing_axis: "+y"
# The "ready" pose of Franka's own examples, elbow up and the hand pointing down.
home_deg: [0.0, -45.0, 0.0, -135.0, 0.0, 90.0, 45.0]
