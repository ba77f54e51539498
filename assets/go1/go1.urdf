<?xml version="1.0"?>
<!--
  Unitree Go1, written for ftcpg from published figures, with primitive geometry only.

  Sources of the figures (DESIGN.md, "Reference numbers from elsewhere"):
  [UR] unitree_ros, go1_description: link masses (trunk 4.8 kg, hip 0.510 kg, thigh 0.899 kg,
       calf 0.158 kg, foot 0.06 kg), trunk box 0.3762 x 0.0935 x 0.114 m, foot sphere r 0.02 m,
       hip joints at (+-0.1881, +-0.04675, 0), thigh offset +-0.08 m, thigh and calf 0.213 m,
       joint limits hip +-0.863, thigh -0.686..4.501, calf -2.818..-0.888 rad.
  [MJ] MuJoCo Menagerie unitree_go1: torque limits 23.7 / 23.7 / 35.55 N m (the `effort`
       attributes), hip cylinder r 0.046 m.
  [PR] primitive geometry chosen by ftcpg: thigh box 0.0245 x 0.034 x 0.213 m, calf box
       0.016 x 0.016 x 0.213 m, hip cylinder length 0.04 m. Inertias are those of uniform
       solids of these shapes and the [UR] masses, so they are approximations of the real
       robot's (which has its motors inside the trunk and hip).
  Velocity limits 30.1 / 30.1 / 20.06 rad/s are [UR]'s.

  Frames: x forward, y left, z up. Joint order FL, FR, HL, HR x hip, thigh, calf.
  Each foot is a fixed child of its calf: the simulation merges it into the calf.
-->
<robot name="go1">
  <!-- [UR] mass and box; [PR] inertia of a uniform box: m/12 (b^2 + c^2) -->
  <link name="trunk">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="4.8"/>
      <inertia ixx="0.008695" ixy="0" ixz="0" iyy="0.061811" iyz="0" izz="0.060107"/>
    </inertial>
    <collision><geometry><box size="0.3762 0.0935 0.114"/></geometry></collision>
  </link>

  <!-- ===================== front left ===================== -->
  <link name="FL_hip">
    <!-- [UR] mass; [MJ] radius; [PR] length, uniform cylinder about its y axis -->
    <inertial><origin xyz="0 0.045 0"/><mass value="0.510"/>
      <inertia ixx="0.000338" ixy="0" ixz="0" iyy="0.000540" iyz="0" izz="0.000338"/></inertial>
    <visual><origin xyz="0 0.045 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.046" length="0.04"/></geometry></visual>
  </link>
  <link name="FL_thigh">
    <!-- [UR] mass and length; [PR] section, uniform box -->
    <inertial><origin xyz="0 0 -0.1065"/><mass value="0.899"/>
      <inertia ixx="0.003485" ixy="0" ixz="0" iyy="0.003444" iyz="0" izz="0.000132"/></inertial>
    <visual><origin xyz="0 0 -0.1065"/><geometry><box size="0.0245 0.034 0.213"/></geometry></visual>
  </link>
  <link name="FL_calf">
    <!-- [UR] mass and length; [PR] section, uniform box -->
    <inertial><origin xyz="0 0 -0.1065"/><mass value="0.158"/>
      <inertia ixx="0.000601" ixy="0" ixz="0" iyy="0.000601" iyz="0" izz="0.0000067"/></inertial>
    <visual><origin xyz="0 0 -0.1065"/><geometry><box size="0.016 0.016 0.213"/></geometry></visual>
  </link>
  <link name="FL_foot">
    <!-- [UR] mass and radius; uniform sphere: 2/5 m r^2 -->
    <inertial><origin xyz="0 0 0"/><mass value="0.06"/>
      <inertia ixx="0.0000096" ixy="0" ixz="0" iyy="0.0000096" iyz="0" izz="0.0000096"/></inertial>
    <collision><geometry><sphere radius="0.02"/></geometry></collision>
  </link>
  <joint name="FL_hip_joint" type="revolute">
    <parent link="trunk"/><child link="FL_hip"/>
    <origin xyz="0.1881 0.04675 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.863" upper="0.863" effort="23.7" velocity="30.1"/>
  </joint>
  <joint name="FL_thigh_joint" type="revolute">
    <parent link="FL_hip"/><child link="FL_thigh"/>
    <origin xyz="0 0.08 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.686" upper="4.501" effort="23.7" velocity="30.1"/>
  </joint>
  <joint name="FL_calf_joint" type="revolute">
    <parent link="FL_thigh"/><child link="FL_calf"/>
    <origin xyz="0 0 -0.213"/><axis xyz="0 1 0"/>
    <limit lower="-2.818" upper="-0.888" effort="35.55" velocity="20.06"/>
  </joint>
  <joint name="FL_foot_fixed" type="fixed">
    <parent link="FL_calf"/><child link="FL_foot"/>
    <origin xyz="0 0 -0.213"/>
  </joint>

  <!-- ===================== front right (mirror of FL in y) ===================== -->
  <link name="FR_hip">
    <inertial><origin xyz="0 -0.045 0"/><mass value="0.510"/>
      <inertia ixx="0.000338" ixy="0" ixz="0" iyy="0.000540" iyz="0" izz="0.000338"/></inertial>
    <visual><origin xyz="0 -0.045 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.046" length="0.04"/></geometry></visual>
  </link>
  <link name="FR_thigh">
    <inertial><origin xyz="0 0 -0.1065"/><mass value="0.899"/>
      <inertia ixx="0.003485" ixy="0" ixz="0" iyy="0.003444" iyz="0" izz="0.000132"/></inertial>
    <visual><origin xyz="0 0 -0.1065"/><geometry><box size="0.0245 0.034 0.213"/></geometry></visual>
  </link>
  <link name="FR_calf">
    <inertial><origin xyz="0 0 -0.1065"/><mass value="0.158"/>
      <inertia ixx="0.000601" ixy="0" ixz="0" iyy="0.000601" iyz="0" izz="0.0000067"/></inertial>
    <visual><origin xyz="0 0 -0.1065"/><geometry><box size="0.016 0.016 0.213"/></geometry></visual>
  </link>
  <link name="FR_foot">
    <inertial><origin xyz="0 0 0"/><mass value="0.06"/>
      <inertia ixx="0.0000096" ixy="0" ixz="0" iyy="0.0000096" iyz="0" izz="0.0000096"/></inertial>
    <collision><geometry><sphere radius="0.02"/></geometry></collision>
  </link>
  <joint name="FR_hip_joint" type="revolute">
    <parent link="trunk"/><child link="FR_hip"/>
    <origin xyz="0.1881 -0.04675 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.863" upper="0.863" effort="23.7" velocity="30.1"/>
  </joint>
  <joint name="FR_thigh_joint" type="revolute">
    <parent link="FR_hip"/><child link="FR_thigh"/>
    <origin xyz="0 -0.08 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.686" upper="4.501" effort="23.7" velocity="30.1"/>
  </joint>
  <joint name="FR_calf_joint" type="revolute">
    <parent link="FR_thigh"/><child link="FR_calf"/>
    <origin xyz="0 0 -0.213"/><axis xyz="0 1 0"/>
    <limit lower="-2.818" upper="-0.888" effort="35.55" velocity="20.06"/>
  </joint>
  <joint name="FR_foot_fixed" type="fixed">
    <parent link="FR_calf"/><child link="FR_foot"/>
    <origin xyz="0 0 -0.213"/>
  </joint>

  <!-- ===================== hind left ===================== -->
  <link name="HL_hip">
    <inertial><origin xyz="0 0.045 0"/><mass value="0.510"/>
      <inertia ixx="0.000338" ixy="0" ixz="0" iyy="0.000540" iyz="0" izz="0.000338"/></inertial>
    <visual><origin xyz="0 0.045 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.046" length="0.04"/></geometry></visual>
  </link>
  <link name="HL_thigh">
    <inertial><origin xyz="0 0 -0.1065"/><mass value="0.899"/>
      <inertia ixx="0.003485" ixy="0" ixz="0" iyy="0.003444" iyz="0" izz="0.000132"/></inertial>
    <visual><origin xyz="0 0 -0.1065"/><geometry><box size="0.0245 0.034 0.213"/></geometry></visual>
  </link>
  <link name="HL_calf">
    <inertial><origin xyz="0 0 -0.1065"/><mass value="0.158"/>
      <inertia ixx="0.000601" ixy="0" ixz="0" iyy="0.000601" iyz="0" izz="0.0000067"/></inertial>
    <visual><origin xyz="0 0 -0.1065"/><geometry><box size="0.016 0.016 0.213"/></geometry></visual>
  </link>
  <link name="HL_foot">
    <inertial><origin xyz="0 0 0"/><mass value="0.06"/>
      <inertia ixx="0.0000096" ixy="0" ixz="0" iyy="0.0000096" iyz="0" izz="0.0000096"/></inertial>
    <collision><geometry><sphere radius="0.02"/></geometry></collision>
  </link>
  <joint name="HL_hip_joint" type="revolute">
    <parent link="trunk"/><child link="HL_hip"/>
    <origin xyz="-0.1881 0.04675 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.863" upper="0.863" effort="23.7" velocity="30.1"/>
  </joint>
  <joint name="HL_thigh_joint" type="revolute">
    <parent link="HL_hip"/><child link="HL_thigh"/>
    <origin xyz="0 0.08 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.686" upper="4.501" effort="23.7" velocity="30.1"/>
  </joint>
  <joint name="HL_calf_joint" type="revolute">
    <parent link="HL_thigh"/><child link="HL_calf"/>
    <origin xyz="0 0 -0.213"/><axis xyz="0 1 0"/>
    <limit lower="-2.818" upper="-0.888" effort="35.55" velocity="20.06"/>
  </joint>
  <joint name="HL_foot_fixed" type="fixed">
    <parent link="HL_calf"/><child link="HL_foot"/>
    <origin xyz="0 0 -0.213"/>
  </joint>

  <!-- ===================== hind right ===================== -->
  <link name="HR_hip">
    <inertial><origin xyz="0 -0.045 0"/><mass value="0.510"/>
      <inertia ixx="0.000338" ixy="0" ixz="0" iyy="0.000540" iyz="0" izz="0.000338"/></inertial>
    <visual><origin xyz="0 -0.045 0" rpy="1.5708 0 0"/><geometry><cylinder radius="0.046" length="0.04"/></geometry></visual>
  </link>
  <link name="HR_thigh">
    <inertial><origin xyz="0 0 -0.1065"/><mass value="0.899"/>
      <inertia ixx="0.003485" ixy="0" ixz="0" iyy="0.003444" iyz="0" izz="0.000132"/></inertial>
    <visual><origin xyz="0 0 -0.1065"/><geometry><box size="0.0245 0.034 0.213"/></geometry></visual>
  </link>
  <link name="HR_calf">
    <inertial><origin xyz="0 0 -0.1065"/><mass value="0.158"/>
      <inertia ixx="0.000601" ixy="0" ixz="0" iyy="0.000601" iyz="0" izz="0.0000067"/></inertial>
    <visual><origin xyz="0 0 -0.1065"/><geometry><box size="0.016 0.016 0.213"/></geometry></visual>
  </link>
  <link name="HR_foot">
    <inertial><origin xyz="0 0 0"/><mass value="0.06"/>
      <inertia ixx="0.0000096" ixy="0" ixz="0" iyy="0.0000096" iyz="0" izz="0.0000096"/></inertial>
    <collision><geometry><sphere radius="0.02"/></geometry></collision>
  </link>
  <joint name="HR_hip_joint" type="revolute">
    <parent link="trunk"/><child link="HR_hip"/>
    <origin xyz="-0.1881 -0.04675 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.863" upper="0.863" effort="23.7" velocity="30.1"/>
  </joint>
  <joint name="HR_thigh_joint" type="revolute">
    <parent link="HR_hip"/><child link="HR_thigh"/>
    <origin xyz="0 -0.08 0"/><axis xyz="0 1 0"/>
    <limit lower="-0.686" upper="4.501" effort="23.7" velocity="30.1"/>
  </joint>
  <joint name="HR_calf_joint" type="revolute">
    <parent link="HR_thigh"/><child link="HR_calf"/>
    <origin xyz="0 0 -0.213"/><axis xyz="0 1 0"/>
    <limit lower="-2.818" upper="-0.888" effort="35.55" velocity="20.06"/>
  </joint>
  <joint name="HR_foot_fixed" type="fixed">
    <parent link="HR_calf"/><child link="HR_foot"/>
    <origin xyz="0 0 -0.213"/>
  </joint>
</robot>
