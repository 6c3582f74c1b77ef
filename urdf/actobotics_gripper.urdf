<?xml version="1.0"?>
<!--
  Actobotics parallel gripper (637092) with its HS-422 servo, see shared/HARDWARE.md.

  Frames: gripper_base is the mounting flange (it coincides with Sawyer's right_hand
  frame); +z is the tool axis, pointing away from the arm.  The palm/servo housing fills
  z in [0, 0.045] m.  The parallelogram jaws are modelled, as usual, as two mirrored
  prismatic joints with origin at the gripper_base origin.  The joint value q is the
  half-aperture: each plate's INNER face lies at x = +q (left) / x = -q (right) in
  gripper_base, so q = 0 is closed and q = 0.03556 is the 71.12 mm maximum aperture.
  Each plate link frame therefore sits on its inner face: the left plate box extends to
  +x from it, the right plate (axis -x) box to -x.  Plates are 3 x 25 x 40 mm and hang
  below the palm, z in [0.045, 0.085]; tool_tip is the centre between the plate tips.

  Masses (EST): palm 0.113 kg + 2 plates x 0.008 kg (3 mm aluminium) + tool_tip 0.001 kg
  = 0.130 kg total (HARDWARE.md: 110-150 g).  Inertias are those of solid boxes of that
  mass about their centres (Ixx = m(b^2+c^2)/12 etc.); tool_tip is a 2 mm solid sphere
  with no geometry, kept only so that PyBullet keeps the frame.
  Joint effort/velocity: 20 N and 0.12 m/s per jaw (full stroke in about 0.3 s).
-->
<robot name="actobotics_gripper">
  <link name="gripper_base">
    <inertial>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <mass value="0.113"/>
      <inertia ixx="3.41354e-05" ixy="0" ixz="0" iyy="9.53438e-05" iyz="0" izz="9.13417e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><box size="0.09 0.04 0.045"/></geometry>
      <material name="actobotics_black"><color rgba="0.15 0.15 0.15 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><box size="0.09 0.04 0.045"/></geometry>
    </collision>
  </link>

  <joint name="left_plate_joint" type="prismatic">
    <parent link="gripper_base"/>
    <child link="left_plate"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.03556" effort="20" velocity="0.12"/>
  </joint>
  <link name="left_plate">
    <inertial>
      <origin xyz="0.0015 0 0.065" rpy="0 0 0"/>
      <mass value="0.008"/>
      <inertia ixx="1.48333e-06" ixy="0" ixz="0" iyy="1.07267e-06" iyz="0" izz="4.22667e-07"/>
    </inertial>
    <visual>
      <origin xyz="0.0015 0 0.065" rpy="0 0 0"/>
      <geometry><box size="0.003 0.025 0.04"/></geometry>
      <material name="aluminium"><color rgba="0.75 0.75 0.78 1"/></material>
    </visual>
    <collision>
      <origin xyz="0.0015 0 0.065" rpy="0 0 0"/>
      <geometry><box size="0.003 0.025 0.04"/></geometry>
    </collision>
  </link>

  <joint name="right_plate_joint" type="prismatic">
    <parent link="gripper_base"/>
    <child link="right_plate"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.03556" effort="20" velocity="0.12"/>
  </joint>
  <link name="right_plate">
    <inertial>
      <origin xyz="-0.0015 0 0.065" rpy="0 0 0"/>
      <mass value="0.008"/>
      <inertia ixx="1.48333e-06" ixy="0" ixz="0" iyy="1.07267e-06" iyz="0" izz="4.22667e-07"/>
    </inertial>
    <visual>
      <origin xyz="-0.0015 0 0.065" rpy="0 0 0"/>
      <geometry><box size="0.003 0.025 0.04"/></geometry>
      <material name="aluminium"><color rgba="0.75 0.75 0.78 1"/></material>
    </visual>
    <collision>
      <origin xyz="-0.0015 0 0.065" rpy="0 0 0"/>
      <geometry><box size="0.003 0.025 0.04"/></geometry>
    </collision>
  </link>

  <joint name="tool_tip_joint" type="fixed">
    <parent link="gripper_base"/>
    <child link="tool_tip"/>
    <origin xyz="0 0 0.085" rpy="0 0 0"/>
  </joint>
  <link name="tool_tip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1.6e-09" ixy="0" ixz="0" iyy="1.6e-09" iyz="0" izz="1.6e-09"/>
    </inertial>
  </link>
</robot>
