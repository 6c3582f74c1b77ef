<?xml version="1.0"?>
<!--
  Rethink Sawyer arm on a pedestal, built from the kinematic table in shared/HARDWARE.md
  (public sawyer_description kinematics); primitive geometry only, no meshes.

  Inertials: every link is treated as a uniform-density solid made of its collision
  primitives (cylinders along the link z axis, spheres).  The table mass is split between
  a link's primitives in proportion to their volumes (overlaps ignored); the inertial
  origin is the combined centre of mass and the tensor is about that point, in link axes
  (solid cylinder: Ixx=Iyy=m(3r^2+L^2)/12, Izz=mr^2/2; solid sphere: I=2mr^2/5; parallel-axis
  theorem for the composites).  Generated numerically; values rounded to 6 significant digits.

  pedestal: not in the table; a 0.91 m column (cylinder r 0.1) of 60 kg standing on z=0.
  right_hand: the table lists no mass; 0.05 kg is assumed so that the link carries an inertial.
  No <dynamics>: joint damping/friction are left to the position controller (kp/kd).
-->
<robot name="sawyer">
  <link name="pedestal">
    <inertial>
      <origin xyz="0 0 0.455" rpy="0 0 0"/>
      <mass value="60"/>
      <inertia ixx="4.2905" ixy="0" ixz="0" iyy="4.2905" iyz="0" izz="0.3"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.455" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.91"/></geometry>
      <material name="dark_grey"><color rgba="0.2 0.2 0.2 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.455" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.91"/></geometry>
    </collision>
  </link>
  <joint name="pedestal_mount" type="fixed">
    <parent link="pedestal"/>
    <child link="right_arm_base_link"/>
    <origin xyz="0 0 0.91" rpy="0 0 0"/>
  </joint>
  <link name="right_arm_base_link">
    <inertial>
      <origin xyz="0 0 0.12" rpy="0 0 0"/>
      <mass value="2.0687"/>
      <inertia ixx="0.0132397" ixy="0" ixz="0" iyy="0.0132397" iyz="0" izz="0.00661984"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.12" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.24"/></geometry>
      <material name="sawyer_red"><color rgba="0.7 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.12" rpy="0 0 0"/>
      <geometry><cylinder radius="0.08" length="0.24"/></geometry>
    </collision>
  </link>
  <link name="right_l0">
    <inertial>
      <origin xyz="0.08 0 0.23" rpy="0 0 0"/>
      <mass value="5.3213"/>
      <inertia ixx="0.0104297" ixy="0" ixz="0" iyy="0.0104297" iyz="0" izz="0.0104297"/>
    </inertial>
    <visual>
      <origin xyz="0.08 0 0.23" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
      <material name="sawyer_red"><color rgba="0.7 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0.08 0 0.23" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
  </link>
  <joint name="right_j0" type="revolute">
    <parent link="right_arm_base_link"/>
    <child link="right_l0"/>
    <origin xyz="0 0 0.08" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0503" upper="3.0503" velocity="1.74" effort="80"/>
  </joint>
  <link name="right_l1">
    <inertial>
      <origin xyz="0 0 0.07" rpy="0 0 0"/>
      <mass value="4.505"/>
      <inertia ixx="0.0195359" ixy="0" ixz="0" iyy="0.0195359" iyz="0" izz="0.0101543"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.1225" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
      <material name="sawyer_red"><color rgba="0.7 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.1225" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.14"/></geometry>
      <material name="sawyer_red"><color rgba="0.7 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.035" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.14"/></geometry>
    </collision>
  </link>
  <joint name="right_j1" type="revolute">
    <parent link="right_l0"/>
    <child link="right_l1"/>
    <origin xyz="0.081 0.05 0.237" rpy="-1.5707963267948966 1.5707963267948966 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.8095" upper="2.2736" velocity="1.328" effort="80"/>
  </joint>
  <link name="right_l2">
    <inertial>
      <origin xyz="0 0 0.114286" rpy="0 0 0"/>
      <mass value="1.745"/>
      <inertia ixx="0.0240761" ixy="0" ixz="0" iyy="0.0240761" iyz="0" izz="0.00302134"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.34"/></geometry>
      <material name="sawyer_red"><color rgba="0.7 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.34"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0 0.26" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
      <material name="sawyer_red"><color rgba="0.7 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.26" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
  <joint name="right_j2" type="revolute">
    <parent link="right_l1"/>
    <child link="right_l2"/>
    <origin xyz="0 -0.14 0.1425" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0426" upper="3.0426" velocity="1.957" effort="40"/>
  </joint>
  <link name="right_l3">
    <inertial>
      <origin xyz="0 -0.01 -0.12" rpy="0 0 0"/>
      <mass value="2.5097"/>
      <inertia ixx="0.00361397" ixy="0" ixz="0" iyy="0.00361397" iyz="0" izz="0.00361397"/>
    </inertial>
    <visual>
      <origin xyz="0 -0.01 -0.12" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
      <material name="sawyer_red"><color rgba="0.7 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 -0.01 -0.12" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
  <joint name="right_j3" type="revolute">
    <parent link="right_l2"/>
    <child link="right_l3"/>
    <origin xyz="0 -0.042 0.26" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0439" upper="3.0439" velocity="1.957" effort="40"/>
  </joint>
  <link name="right_l4">
    <inertial>
      <origin xyz="0 0.00321608 0.158241" rpy="0 0 0"/>
      <mass value="1.1136"/>
      <inertia ixx="0.012055" ixy="0" ixz="0" iyy="0.0120307" iyz="-0.000364442" izz="0.00130492"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.11" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.3"/></geometry>
      <material name="sawyer_red"><color rgba="0.7 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.11" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.3"/></geometry>
    </collision>
    <visual>
      <origin xyz="0 0.01 0.26" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
      <material name="sawyer_red"><color rgba="0.7 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0.01 0.26" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
  <joint name="right_j4" type="revolute">
    <parent link="right_l3"/>
    <child link="right_l4"/>
    <origin xyz="0 -0.125 -0.1265" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9761" upper="2.9761" velocity="3.485" effort="9"/>
  </joint>
  <link name="right_l5">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="1.5625"/>
      <inertia ixx="0.00225" ixy="0" ixz="0" iyy="0.00225" iyz="0" izz="0.00225"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
      <material name="sawyer_red"><color rgba="0.7 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
  <joint name="right_j5" type="revolute">
    <parent link="right_l4"/>
    <child link="right_l5"/>
    <origin xyz="0 0.031 0.275" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9761" upper="2.9761" velocity="3.485" effort="9"/>
  </joint>
  <link name="right_l6">
    <inertial>
      <origin xyz="0 0.015 -0.01" rpy="0 0 0"/>
      <mass value="0.3292"/>
      <inertia ixx="0.000317541" ixy="0" ixz="0" iyy="0.000317541" iyz="0" izz="0.000497915"/>
    </inertial>
    <visual>
      <origin xyz="0 0.015 -0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.05"/></geometry>
      <material name="sawyer_red"><color rgba="0.7 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0.015 -0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.055" length="0.05"/></geometry>
    </collision>
  </link>
  <joint name="right_j6" type="revolute">
    <parent link="right_l5"/>
    <child link="right_l6"/>
    <origin xyz="0 -0.11 0.1053" rpy="-1.5707963267948966 -0.17453 3.1416"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.7124" upper="4.7124" velocity="4.545" effort="9"/>
  </joint>
  <link name="right_hand">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="1.90625e-05" ixy="0" ixz="0" iyy="1.90625e-05" iyz="0" izz="3.0625e-05"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.03"/></geometry>
      <material name="black"><color rgba="0.1 0.1 0.1 1"/></material>
    </visual>
    <collision>
      <origin xyz="0 0 0.02" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.03"/></geometry>
    </collision>
  </link>
  <joint name="right_hand" type="fixed">
    <parent link="right_l6"/>
    <child link="right_hand"/>
    <origin xyz="0 0 0.0245" rpy="0 0 1.5707963267948966"/>
  </joint>
</robot>
