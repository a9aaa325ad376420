# The shipped UR10e with a parallel-jaw gripper (ur10e_gripper.urdf, beside this file).
#
# Frames: ur_base_link is standard-DH frame 0, z up along shoulder_pan_joint, the
# mounting face at z = 0; at q = 0 the arm stretches along the base's -x. flange is
# DH frame 6 (the URDF reproduces the standard-DH forward kinematics to 1e-6 m).
# tcp is the flange moved 0.111 m along its +z: +z is the approach, +y the closing
# axis (the left jaw sits on +y), midway between the jaw pads. Jaw joints: q = 0 is
# closed (pads touch the tcp's x-z plane), 0.05 fully open; the pad gap is 2 q.
name: ur10e_gripper
description: UR10e (published DH parameters, primitive collision geometry) with a 2-jaw gripper
file: ur10e_gripper.urdf
base_link: ur_base_link
arm_joints: [shoulder_pan_joint, shoulder_lift_joint, elbow_joint,
             wrist_1_joint, wrist_2_joint, wrist_3_joint]
gripper:
  joints: [left_jaw_joint, right_jaw_joint]
  stroke_m: 0.05
  # Measured: the rim pinch held the plate at about 50 N per jaw.
  force_n: 50.0
  # With the jaws commanded fully closed on a 2 cm block, kp = 1e4 saturates at the
  # 50 N effort limit with 5 mm of squeeze left: 8 pad contacts, 50 N per jaw, jaws
  # steady to 0.01 mm. kd overdamps the 0.08 kg jaw.
  kp: 10000.0
  kd: 150.0
  # Measured with the plate pick and push of the tabletop scenarios (were skill constants):
  # the jaws open 2.5 cm each to approach a rim (half the stroke; the release, 0.8 of it, is
  # the derived default);
  # the pads stay 1.5 cm beyond an edge (the tips reach 1.4 cm beyond the tcp);
  # the wrist is a 4.5 cm cylinder and the palm 6 cm wide, so a horizontal approach needs
  # a 5 cm half-wide corridor; pointing down, the palm is 15 cm long across the closed jaws
  # (7.5 cm each side) and IK keeps 1 cm more: a can 9 cm from the first contact point
  # left no collision-free IK above it.
  approach_opening_m: 0.025
  edge_clearance_m: 0.015
  corridor_m: 0.05
  hand_radius_m: 0.09
tcp: {frame: tcp}
# The URDF filters its own link pairs; the wrist against the upper arm must stay checked.
ignore_collisions_within_joints: 1
approach_axis: "+z"
closing_axis: "+y"
home_deg: [0.0, -90.0, 90.0, -90.0, -90.0, 0.0]
gains:
  # Tuned on a discrete plant (2e-3 s, SAP, Hunt-Crossley dissipation 5) with gravity
  # feed-forward: 2 s cubic moves from home to four poses tracked within 0.9-2.2 mm at
  # the tcp, no ringing, home held to 0.005 mm. Halving the gains raised the worst
  # tracking error to 6.6 mm. kd is at or above critical damping for the bare arm, so a
  # held plate keeps the wrists overdamped.
  kp: [10000.0, 10000.0, 5000.0, 2000.0, 2000.0, 1000.0]
  kd: [700.0, 700.0, 300.0, 60.0, 50.0, 30.0]
