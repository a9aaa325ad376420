<?xml version="1.0"?>
<!--
  UR10e-class arm with a parallel-jaw gripper, for mosaic-spec (Drake).

  Written for this project from the published UR10e numbers only: standard DH
  d1=0.1807, a2=-0.6127, a3=-0.57155, d4=0.17415, d5=0.11985, d6=0.11655,
  alpha=[pi/2, 0, 0, pi/2, -pi/2, 0]; joint position/velocity/effort limits; link
  masses. Geometry is primitive (cylinders, capsules, boxes, spheres) and the inertias
  are those of the primitives scaled to the published masses.

  Frame convention: the URDF frame of link i is DH frame i-1 turned by joint i, so each
  joint origin holds the fixed part Tz(d) Tx(a) Rx(alpha) of the previous DH row and
  every arm joint turns about its local z. `flange` is DH frame 6 exactly.
  `tcp` is the flange translated along +z to the centre of the jaw pads; its +y is the
  closing axis (left jaw on +y).

  The root link ur_base_link is welded to the world by the scene compiler.
  Generated once by a throw-away script; edit by hand from here on.
-->
<robot name="ur10e_gripper" xmlns:drake="http://drake.mit.edu">
  <material name="ur_grey"><color rgba="0.75 0.76 0.78 1"/></material>
  <material name="ur_blue"><color rgba="0.36 0.55 0.78 1"/></material>
  <material name="gripper_dark"><color rgba="0.18 0.18 0.2 1"/></material>
  <material name="gripper_light"><color rgba="0.55 0.56 0.6 1"/></material>

  <!-- Base: DH frame 0, z up along shoulder_pan_joint. Mounting face at z=0. -->
  <link name="ur_base_link">
    <inertial>
      <origin xyz="0 0 0.0425" rpy="0 0 0"/>
      <mass value="4.4"/>
      <inertia ixx="0.0125767" ixy="0" ixz="0" iyy="0.0125767" iyz="0" izz="0.019855"/>
    </inertial>
    <visual name="ur_base_link_visual_0">
      <origin xyz="0 0 0.0425" rpy="0 0 0"/>
      <geometry><cylinder radius="0.095" length="0.085"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <collision name="ur_base_link_collision_0">
      <origin xyz="0 0 0.0425" rpy="0 0 0"/>
      <geometry><cylinder radius="0.095" length="0.085"/></geometry>
    </collision>
  </link>
  <!-- Rotates with shoulder_pan_joint about z; shoulder_lift_joint sits at z=d1, axis -y. -->
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0 0 0.17135" rpy="0 0 0"/>
      <mass value="7.369"/>
      <inertia ixx="0.028956" ixy="0" ixz="0" iyy="0.028956" iyz="0" izz="0.0212817"/>
    </inertial>
    <visual name="shoulder_link_visual_0">
      <origin xyz="0 0 0.17135" rpy="0 0 0"/>
      <geometry><cylinder radius="0.076" length="0.1727"/></geometry>
      <material name="ur_blue"/>
    </visual>
    <collision name="shoulder_link_collision_0">
      <origin xyz="0 0 0.17135" rpy="0 0 0"/>
      <geometry><cylinder radius="0.076" length="0.1727"/></geometry>
    </collision>
  </link>
  <!-- Frame: DH frame 1 turned by shoulder_lift_joint; elbow_joint at x=a2. -->
  <link name="upper_arm_link">
    <inertial>
      <origin xyz="-0.255308 0 0.169401" rpy="0 0 0"/>
      <mass value="13.051"/>
      <inertia ixx="0.0314421" ixy="0" ixz="0.0219874" iyy="0.752664" iyz="0" izz="0.747009"/>
    </inertial>
    <visual name="upper_arm_link_visual_0">
      <origin xyz="0 0 0.155" rpy="0 0 0"/>
      <geometry><cylinder radius="0.076" length="0.17"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <collision name="upper_arm_link_collision_0">
      <origin xyz="0 0 0.155" rpy="0 0 0"/>
      <geometry><cylinder radius="0.076" length="0.17"/></geometry>
    </collision>
    <visual name="upper_arm_link_visual_1">
      <origin xyz="-0.30635 0 0.176" rpy="0 1.5707963267948966 0"/>
      <geometry><drake:capsule radius="0.054" length="0.5047"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <collision name="upper_arm_link_collision_1">
      <origin xyz="-0.30635 0 0.176" rpy="0 1.5707963267948966 0"/>
      <geometry><drake:capsule radius="0.054" length="0.5047"/></geometry>
    </collision>
    <visual name="upper_arm_link_visual_2">
      <origin xyz="-0.6127 0 0.176" rpy="0 0 0"/>
      <geometry><cylinder radius="0.062" length="0.12"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <collision name="upper_arm_link_collision_2">
      <origin xyz="-0.6127 0 0.176" rpy="0 0 0"/>
      <geometry><cylinder radius="0.062" length="0.12"/></geometry>
    </collision>
  </link>
  <!-- Frame: DH frame 2 turned by elbow_joint; wrist_1_joint at x=a3. -->
  <link name="forearm_link">
    <inertial>
      <origin xyz="-0.198226 0 0.043983" rpy="0 0 0"/>
      <mass value="3.989"/>
      <inertia ixx="0.00573596" ixy="0" ixz="-0.00314916" iyy="0.141186" iyz="0" izz="0.1406"/>
    </inertial>
    <visual name="forearm_link_visual_0">
      <origin xyz="0 0 0.053" rpy="0 0 0"/>
      <geometry><cylinder radius="0.062" length="0.126"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <collision name="forearm_link_collision_0">
      <origin xyz="0 0 0.053" rpy="0 0 0"/>
      <geometry><cylinder radius="0.062" length="0.126"/></geometry>
    </collision>
    <visual name="forearm_link_visual_1">
      <origin xyz="-0.285775 0 0.04" rpy="0 1.5707963267948966 0"/>
      <geometry><drake:capsule radius="0.045" length="0.48155"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <collision name="forearm_link_collision_1">
      <origin xyz="-0.285775 0 0.04" rpy="0 1.5707963267948966 0"/>
      <geometry><drake:capsule radius="0.045" length="0.48155"/></geometry>
    </collision>
  </link>
  <!-- Frame: DH frame 3 turned by wrist_1_joint; wrist_2_joint at z=d4, axis -y. -->
  <link name="wrist_1_link">
    <inertial>
      <origin xyz="0 0 0.0585" rpy="0 0 0"/>
      <mass value="2.1"/>
      <inertia ixx="0.0044443" ixy="0" ixz="0" iyy="0.0044443" iyz="0" izz="0.00231945"/>
    </inertial>
    <visual name="wrist_1_link_visual_0">
      <origin xyz="0 0 0.0585" rpy="0 0 0"/>
      <geometry><cylinder radius="0.047" length="0.137"/></geometry>
      <material name="ur_blue"/>
    </visual>
    <collision name="wrist_1_link_collision_0">
      <origin xyz="0 0 0.0585" rpy="0 0 0"/>
      <geometry><cylinder radius="0.047" length="0.137"/></geometry>
    </collision>
  </link>
  <!-- Frame: DH frame 4 turned by wrist_2_joint; wrist_3_joint at z=d5, axis +y. -->
  <link name="wrist_2_link">
    <inertial>
      <origin xyz="0 0 0.014" rpy="0 0 0"/>
      <mass value="1.98"/>
      <inertia ixx="0.00354932" ixy="0" ixz="0" iyy="0.00354932" iyz="0" izz="0.00218691"/>
    </inertial>
    <visual name="wrist_2_link_visual_0">
      <origin xyz="0 0 0.014" rpy="0 0 0"/>
      <geometry><cylinder radius="0.047" length="0.122"/></geometry>
      <material name="ur_blue"/>
    </visual>
    <collision name="wrist_2_link_collision_0">
      <origin xyz="0 0 0.014" rpy="0 0 0"/>
      <geometry><cylinder radius="0.047" length="0.122"/></geometry>
    </collision>
  </link>
  <!-- Frame: DH frame 5 turned by wrist_3_joint; the tool flange face is at z=d6. -->
  <link name="wrist_3_link">
    <inertial>
      <origin xyz="0 0 0.034775" rpy="0 0 0"/>
      <mass value="0.615"/>
      <inertia ixx="0.00168221" ixy="0" ixz="0" iyy="0.00168221" iyz="0" izz="0.000622687"/>
    </inertial>
    <visual name="wrist_3_link_visual_0">
      <origin xyz="0 0 0.034775" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.16355"/></geometry>
      <material name="ur_grey"/>
    </visual>
    <collision name="wrist_3_link_collision_0">
      <origin xyz="0 0 0.034775" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.16355"/></geometry>
    </collision>
  </link>

  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="ur_base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="330" velocity="2.0944"/>
  </joint>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0.1807" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="330" velocity="2.0944"/>
  </joint>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.6127 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="150" velocity="3.1416"/>
  </joint>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.57155 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="56" velocity="3.1416"/>
  </joint>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0 0.17415" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="56" velocity="3.1416"/>
  </joint>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.11985" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="56" velocity="3.1416"/>
  </joint>

  <!-- Tool flange: DH frame 6, z out of the flange face. Massless. -->
  <link name="flange"/>
  <joint name="flange_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="flange"/>
    <origin xyz="0 0 0.11655" rpy="0 0 0"/>
  </joint>

  <!-- Parallel-jaw gripper palm, frame = flange frame; jaws close along y. -->
  <link name="gripper_palm">
    <inertial>
      <origin xyz="0 0 0.034673" rpy="0 0 0"/>
      <mass value="0.7"/>
      <inertia ixx="0.00138436" ixy="0" ixz="0" iyy="0.000430951" iyz="0" izz="0.00139234"/>
    </inertial>
    <visual name="gripper_palm_visual_0">
      <origin xyz="0 0 0.007" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.014"/></geometry>
      <material name="gripper_dark"/>
    </visual>
    <collision name="gripper_palm_collision_0">
      <origin xyz="0 0 0.007" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.014"/></geometry>
    </collision>
    <visual name="gripper_palm_visual_1">
      <origin xyz="0 0 0.039" rpy="0 0 0"/>
      <geometry><box size="0.06 0.15 0.05"/></geometry>
      <material name="gripper_dark"/>
    </visual>
    <collision name="gripper_palm_collision_1">
      <origin xyz="0 0 0.039" rpy="0 0 0"/>
      <geometry><box size="0.06 0.15 0.05"/></geometry>
    </collision>
  </link>
  <!-- left jaw: at q=0 its pads touch the centre plane y=0; q opens it by q along +y. -->
  <link name="left_jaw">
    <inertial>
      <origin xyz="0 0.009501 0.095246" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="2.7391e-05" ixy="0" ixz="0" iyy="3.28107e-05" iyz="6.28654e-07" izz="7.0591e-06"/>
    </inertial>
    <visual name="left_jaw_visual_0">
      <origin xyz="0 0.01 0.0935" rpy="0 0 0"/>
      <geometry><box size="0.03 0.01 0.063"/></geometry>
      <material name="gripper_light"/>
    </visual>
    <collision name="left_jaw_collision_0">
      <origin xyz="0 0.01 0.0935" rpy="0 0 0"/>
      <geometry><box size="0.03 0.01 0.063"/></geometry>
    </collision>
    <visual name="left_jaw_visual_1">
      <origin xyz="-0.01 0.005 0.103" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <material name="gripper_light"/>
    </visual>
    <collision name="jaw_pad_left_0">
      <origin xyz="-0.01 0.005 0.103" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <drake:proximity_properties>
        <drake:mu_dynamic value="1.0"/>
        <drake:mu_static value="1.0"/>
      </drake:proximity_properties>
    </collision>
    <visual name="left_jaw_visual_2">
      <origin xyz="0.01 0.005 0.103" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <material name="gripper_light"/>
    </visual>
    <collision name="jaw_pad_left_1">
      <origin xyz="0.01 0.005 0.103" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <drake:proximity_properties>
        <drake:mu_dynamic value="1.0"/>
        <drake:mu_static value="1.0"/>
      </drake:proximity_properties>
    </collision>
    <visual name="left_jaw_visual_3">
      <origin xyz="-0.01 0.005 0.119" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <material name="gripper_light"/>
    </visual>
    <collision name="jaw_pad_left_2">
      <origin xyz="-0.01 0.005 0.119" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <drake:proximity_properties>
        <drake:mu_dynamic value="1.0"/>
        <drake:mu_static value="1.0"/>
      </drake:proximity_properties>
    </collision>
    <visual name="left_jaw_visual_4">
      <origin xyz="0.01 0.005 0.119" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <material name="gripper_light"/>
    </visual>
    <collision name="jaw_pad_left_3">
      <origin xyz="0.01 0.005 0.119" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <drake:proximity_properties>
        <drake:mu_dynamic value="1.0"/>
        <drake:mu_static value="1.0"/>
      </drake:proximity_properties>
    </collision>
  </link>
  <!-- right jaw: at q=0 its pads touch the centre plane y=0; q opens it by q along -y. -->
  <link name="right_jaw">
    <inertial>
      <origin xyz="0 -0.009501 0.095246" rpy="0 0 0"/>
      <mass value="0.08"/>
      <inertia ixx="2.7391e-05" ixy="0" ixz="0" iyy="3.28107e-05" iyz="-6.28654e-07" izz="7.0591e-06"/>
    </inertial>
    <visual name="right_jaw_visual_0">
      <origin xyz="0 -0.01 0.0935" rpy="0 0 0"/>
      <geometry><box size="0.03 0.01 0.063"/></geometry>
      <material name="gripper_light"/>
    </visual>
    <collision name="right_jaw_collision_0">
      <origin xyz="0 -0.01 0.0935" rpy="0 0 0"/>
      <geometry><box size="0.03 0.01 0.063"/></geometry>
    </collision>
    <visual name="right_jaw_visual_1">
      <origin xyz="-0.01 -0.005 0.103" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <material name="gripper_light"/>
    </visual>
    <collision name="jaw_pad_right_0">
      <origin xyz="-0.01 -0.005 0.103" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <drake:proximity_properties>
        <drake:mu_dynamic value="1.0"/>
        <drake:mu_static value="1.0"/>
      </drake:proximity_properties>
    </collision>
    <visual name="right_jaw_visual_2">
      <origin xyz="0.01 -0.005 0.103" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <material name="gripper_light"/>
    </visual>
    <collision name="jaw_pad_right_1">
      <origin xyz="0.01 -0.005 0.103" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <drake:proximity_properties>
        <drake:mu_dynamic value="1.0"/>
        <drake:mu_static value="1.0"/>
      </drake:proximity_properties>
    </collision>
    <visual name="right_jaw_visual_3">
      <origin xyz="-0.01 -0.005 0.119" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <material name="gripper_light"/>
    </visual>
    <collision name="jaw_pad_right_2">
      <origin xyz="-0.01 -0.005 0.119" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <drake:proximity_properties>
        <drake:mu_dynamic value="1.0"/>
        <drake:mu_static value="1.0"/>
      </drake:proximity_properties>
    </collision>
    <visual name="right_jaw_visual_4">
      <origin xyz="0.01 -0.005 0.119" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <material name="gripper_light"/>
    </visual>
    <collision name="jaw_pad_right_3">
      <origin xyz="0.01 -0.005 0.119" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <drake:proximity_properties>
        <drake:mu_dynamic value="1.0"/>
        <drake:mu_static value="1.0"/>
      </drake:proximity_properties>
    </collision>
  </link>
  <joint name="gripper_mount_joint" type="fixed">
    <parent link="flange"/>
    <child link="gripper_palm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="left_jaw_joint" type="prismatic">
    <parent link="gripper_palm"/>
    <child link="left_jaw"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="0.05" effort="50" velocity="0.2"/>
  </joint>
  <joint name="right_jaw_joint" type="prismatic">
    <parent link="gripper_palm"/>
    <child link="right_jaw"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.05" effort="50" velocity="0.2"/>
  </joint>

  <!-- Tool centre point: midway between the pads (0.111 m out of the flange, on the jaw axis). Massless. -->
  <link name="tcp"/>
  <joint name="tcp_joint" type="fixed">
    <parent link="gripper_palm"/>
    <child link="tcp"/>
    <origin xyz="0 0 0.111" rpy="0 0 0"/>
  </joint>

  <!-- One actuator per joint: Drake makes a JointActuator per transmission; its effort limit is the joint's effort limit. -->
  <transmission name="shoulder_pan_joint_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="shoulder_pan_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="shoulder_pan_motor">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="shoulder_lift_joint_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="shoulder_lift_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="shoulder_lift_motor">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="elbow_joint_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="elbow_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="elbow_motor">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="wrist_1_joint_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="wrist_1_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="wrist_1_motor">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="wrist_2_joint_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="wrist_2_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="wrist_2_motor">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="wrist_3_joint_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="wrist_3_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="wrist_3_motor">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="left_jaw_joint_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="left_jaw_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="left_jaw_motor">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>
  <transmission name="right_jaw_joint_trans">
    <type>transmission_interface/SimpleTransmission</type>
    <joint name="right_jaw_joint">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
    </joint>
    <actuator name="right_jaw_motor">
      <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      <mechanicalReduction>1</mechanicalReduction>
    </actuator>
  </transmission>

  <!-- Collision filters: each pair of links joined by a joint, and the whole
       gripper with wrist_3. Non-adjacent pairs (wrist vs upper arm, gripper
       vs forearm, ...) stay live so planners see real self-collisions. -->
  <drake:collision_filter_group name="ur_base__shoulder">
    <drake:member link="ur_base_link"/>
    <drake:member link="shoulder_link"/>
    <drake:ignored_collision_filter_group name="ur_base__shoulder"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="shoulder__upper_arm">
    <drake:member link="shoulder_link"/>
    <drake:member link="upper_arm_link"/>
    <drake:ignored_collision_filter_group name="shoulder__upper_arm"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="upper_arm__forearm">
    <drake:member link="upper_arm_link"/>
    <drake:member link="forearm_link"/>
    <drake:ignored_collision_filter_group name="upper_arm__forearm"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="forearm__wrist_1">
    <drake:member link="forearm_link"/>
    <drake:member link="wrist_1_link"/>
    <drake:ignored_collision_filter_group name="forearm__wrist_1"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="wrist_1__wrist_2">
    <drake:member link="wrist_1_link"/>
    <drake:member link="wrist_2_link"/>
    <drake:ignored_collision_filter_group name="wrist_1__wrist_2"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="wrist_2__wrist_3">
    <drake:member link="wrist_2_link"/>
    <drake:member link="wrist_3_link"/>
    <drake:ignored_collision_filter_group name="wrist_2__wrist_3"/>
  </drake:collision_filter_group>
  <drake:collision_filter_group name="gripper">
    <drake:member link="wrist_3_link"/>
    <drake:member link="gripper_palm"/>
    <drake:member link="left_jaw"/>
    <drake:member link="right_jaw"/>
    <drake:ignored_collision_filter_group name="gripper"/>
  </drake:collision_filter_group>
</robot>
