<?xml version="1.0"?>
<!--
  The acceptance robot of Pajak (2015), Section 4: a differential-drive platform (class (2,0))
  carrying a planar SCARA-type two-link arm.

  Generalised coordinates, in Pinocchio's order (= the paper's order):
    x_c, y_c [m]   planar position of the axle midpoint (prismatic joints from the world)
    theta [rad]    platform heading (continuous joint about z)
    phi_1 [rad]    right wheel angle (y = -a), positive = rolling forward
    phi_2 [rad]    left wheel angle  (y = +a), positive = rolling forward
    q_1, q_2 [rad] arm joints about z
  so that theta' = r/(2a) (phi_1' - phi_2') as in the paper's Pfaffian matrix.

  Parameters: l1 = l2 = 1.0 m, a = 0.3 m (half axle), r = 0.075 m (wheel radius),
  arm mounted at (x_r, y_r) = (0.75, 0) in the platform frame. End-effector frame: ee.

  Masses and inertias (about each link's centre of mass; used only by the dynamic model of
  `mmplan vibration`, the kinematic plan ignores them): platform 20 kg (an aluminium frame with
  batteries, 1.15 x 0.5 x 0.12 m, centre 0.375 m ahead of the axle, 0.15 m up), wheels 1 kg
  (solid discs r = 0.075 m, 0.04 m wide: I_axle = m r^2 / 2), arm links 2 kg and 1.5 kg (1 m
  beams, I = m l^2 / 12 about their vertical and lateral axes). x_link and y_link carry 1 g
  so that Pinocchio's chain has no massless bodies; they are not carried by the chassis.
-->
<robot name="unicycle_scara">
  <material name="body"><color rgba="0.25 0.45 0.75 1"/></material>
  <material name="wheel"><color rgba="0.15 0.15 0.15 1"/></material>
  <material name="link"><color rgba="0.9 0.55 0.1 1"/></material>
  <material name="joint"><color rgba="0.6 0.6 0.6 1"/></material>
  <material name="tool"><color rgba="0.85 0.1 0.1 1"/></material>

  <link name="world"/>

  <link name="x_link">
    <inertial><mass value="0.001"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
  </link>
  <link name="y_link">
    <inertial><mass value="0.001"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
  </link>

  <joint name="x_c" type="prismatic">
    <parent link="world"/><child link="x_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-1000" upper="1000" effort="1000" velocity="10"/>
  </joint>
  <joint name="y_c" type="prismatic">
    <parent link="x_link"/><child link="y_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1000" upper="1000" effort="1000" velocity="10"/>
  </joint>
  <joint name="theta" type="continuous">
    <parent link="y_link"/><child link="base_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
  </joint>

  <!-- Platform frame: origin on the floor under the axle midpoint, x forward, z up. -->
  <link name="base_link">
    <inertial>
      <origin xyz="0.375 0 0.15"/><mass value="20"/>
      <inertia ixx="0.5" ixy="0" ixz="0" iyy="1.5" iyz="0" izz="2"/>
    </inertial>
    <visual name="platform_body">
      <origin xyz="0.375 0 0.15" rpy="0 0 0"/>
      <geometry><box size="1.15 0.5 0.12"/></geometry>
      <material name="body"/>
    </visual>
    <visual name="arm_pedestal">
      <origin xyz="0.75 0 0.26" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
      <material name="joint"/>
    </visual>
  </link>

  <joint name="phi_1" type="continuous">
    <parent link="base_link"/><child link="wheel_right"/>
    <origin xyz="0 -0.3 0.075" rpy="0 0 0"/><axis xyz="0 1 0"/>
  </joint>
  <link name="wheel_right">
    <inertial><mass value="1"/><inertia ixx="0.0015" ixy="0" ixz="0" iyy="0.0028" iyz="0" izz="0.0015"/></inertial>
    <visual name="wheel_right_tyre">
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.075" length="0.04"/></geometry>
      <material name="wheel"/>
    </visual>
    <visual name="wheel_right_spoke">
      <origin xyz="0 -0.021 0" rpy="0 0 0"/>
      <geometry><box size="0.13 0.004 0.02"/></geometry>
      <material name="joint"/>
    </visual>
  </link>

  <joint name="phi_2" type="continuous">
    <parent link="base_link"/><child link="wheel_left"/>
    <origin xyz="0 0.3 0.075" rpy="0 0 0"/><axis xyz="0 1 0"/>
  </joint>
  <link name="wheel_left">
    <inertial><mass value="1"/><inertia ixx="0.0015" ixy="0" ixz="0" iyy="0.0028" iyz="0" izz="0.0015"/></inertial>
    <visual name="wheel_left_tyre">
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.075" length="0.04"/></geometry>
      <material name="wheel"/>
    </visual>
    <visual name="wheel_left_spoke">
      <origin xyz="0 0.021 0" rpy="0 0 0"/>
      <geometry><box size="0.13 0.004 0.02"/></geometry>
      <material name="joint"/>
    </visual>
  </link>

  <!-- SCARA arm: two revolute joints about z, link lengths l1 = l2 = 1.0 m.
       The paper gives no joint limits. The <limit> numbers are placeholders wide enough
       for both of the paper's plans (Eq. (13) reaches |q_1| = 28 rad and 41 rad/s,
       Eq. (20) 9.8 rad/s), so the plans stay within this file's limits; the paper's task
       files set `limits: enabled: false` because the plans command accelerations (up to
       280 rad/s^2 in Eq. (20)) that any default acceleration limit would cut. -->
  <joint name="q_1" type="revolute">
    <parent link="base_link"/><child link="link_1"/>
    <origin xyz="0.75 0 0.31" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-100" upper="100" effort="100" velocity="100"/>
  </joint>
  <link name="link_1">
    <inertial><origin xyz="0.5 0 0.03"/><mass value="2"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.17" iyz="0" izz="0.17"/></inertial>
    <visual name="link_1_beam">
      <origin xyz="0.5 0 0.03" rpy="0 0 0"/>
      <geometry><box size="1.0 0.08 0.05"/></geometry>
      <material name="link"/>
    </visual>
    <visual name="link_1_hub">
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.06"/></geometry>
      <material name="joint"/>
    </visual>
  </link>

  <joint name="q_2" type="revolute">
    <parent link="link_1"/><child link="link_2"/>
    <origin xyz="1.0 0 0.06" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-100" upper="100" effort="100" velocity="100"/>
  </joint>
  <link name="link_2">
    <inertial><origin xyz="0.5 0 0.025"/><mass value="1.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.125" iyz="0" izz="0.125"/></inertial>
    <visual name="link_2_beam">
      <origin xyz="0.5 0 0.025" rpy="0 0 0"/>
      <geometry><box size="1.0 0.06 0.04"/></geometry>
      <material name="link"/>
    </visual>
    <visual name="link_2_hub">
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.05"/></geometry>
      <material name="joint"/>
    </visual>
  </link>

  <joint name="ee_joint" type="fixed">
    <parent link="link_2"/><child link="ee"/>
    <origin xyz="1.0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="ee">
    <visual name="ee_tool">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
      <material name="tool"/>
    </visual>
  </link>
</robot>
