<?xml version="1.0"?>
<robot name="ur5_diffdrive">
  <!--
  ur5_diffdrive: arm example-robot-data:ur5 mounted on a differential-drive base by mmplan.robots.mount_arm.
  Generalised coordinates, in Pinocchio's order:
    x_c, y_c [m]   planar position of the axle midpoint (prismatic joints from the world)
    theta [rad]    platform heading (continuous joint about z)
    phi_1 [rad]    right wheel angle (y = -a), positive = rolling forward
    phi_2 [rad]    left wheel angle  (y = +a), positive = rolling forward
    arm [rad/m]    shoulder_pan_joint, shoulder_lift_joint, elbow_joint, wrist_1_joint, wrist_2_joint, wrist_3_joint
  Base: r = 0.1 m, a = 0.25 m, body 0.6 x 0.4 x 0.2 m at x = 0.1 m.
  Mount (platform_arm_mount): xyz = 0.25 0 0.25, rpy = 0 0 0.
  Locked joints: none.
  Meshes: package://example-robot-data/... resolve against mmplan.robots.package_dirs().
-->
  <link name="world"/>
  <link name="x_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <link name="y_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <link name="base_link">
    <inertial>
      <origin xyz="0.1 0 0.15" rpy="0 0 0"/>
      <mass value="30"/>
      <inertia ixx="0.5" ixy="0" ixz="0" iyy="1" iyz="0" izz="1.3"/>
    </inertial>
    <visual name="platform_body">
      <geometry>
        <box size="0.6 0.4 0.2"/>
      </geometry>
      <origin xyz="0.1 0 0.15" rpy="0 0 0"/>
      <material name="mmplan_body"/>
    </visual>
    <collision name="platform_body">
      <geometry>
        <box size="0.6 0.4 0.2"/>
      </geometry>
      <origin xyz="0.1 0 0.15" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="wheel_right">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00263333333333" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.00263333333333"/>
    </inertial>
    <visual name="wheel_right_tyre">
      <geometry>
        <cylinder radius="0.1" length="0.04"/>
      </geometry>
      <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
      <material name="mmplan_wheel"/>
    </visual>
    <visual name="wheel_right_spoke">
      <geometry>
        <box size="0.17 0.004 0.02"/>
      </geometry>
      <origin xyz="0 -0.021 0" rpy="0 0 0"/>
      <material name="mmplan_joint"/>
    </visual>
    <collision name="wheel_right_tyre">
      <geometry>
        <cylinder radius="0.1" length="0.04"/>
      </geometry>
      <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
    </collision>
  </link>
  <link name="wheel_left">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00263333333333" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.00263333333333"/>
    </inertial>
    <visual name="wheel_left_tyre">
      <geometry>
        <cylinder radius="0.1" length="0.04"/>
      </geometry>
      <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
      <material name="mmplan_wheel"/>
    </visual>
    <visual name="wheel_left_spoke">
      <geometry>
        <box size="0.17 0.004 0.02"/>
      </geometry>
      <origin xyz="0 0.021 0" rpy="0 0 0"/>
      <material name="mmplan_joint"/>
    </visual>
    <collision name="wheel_left_tyre">
      <geometry>
        <cylinder radius="0.1" length="0.04"/>
      </geometry>
      <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
    </collision>
  </link>
  <link name="arm_base_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="4"/>
      <inertia ixx="0.00443333156" ixy="0" ixz="0" iyy="0.00443333156" iyz="0" izz="0.0072"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/ur_description/meshes/ur5/visual/base.dae"/>
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/ur_description/meshes/ur5/collision/base.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="3.7"/>
      <inertia ixx="0.010267495893" ixy="0" ixz="0" iyy="0.010267495893" iyz="0" izz="0.00666"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/ur_description/meshes/ur5/visual/shoulder.dae"/>
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/ur_description/meshes/ur5/collision/shoulder.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="upper_arm_link">
    <inertial>
      <origin xyz="0 0 0.28" rpy="0 0 0"/>
      <mass value="8.393"/>
      <inertia ixx="0.22689067591" ixy="0" ixz="0" iyy="0.22689067591" iyz="0" izz="0.0151074"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/ur_description/meshes/ur5/visual/upperarm.dae"/>
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/ur_description/meshes/ur5/collision/upperarm.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="forearm_link">
    <inertial>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <mass value="2.275"/>
      <inertia ixx="0.049443313556" ixy="0" ixz="0" iyy="0.049443313556" iyz="0" izz="0.004095"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/ur_description/meshes/ur5/visual/forearm.dae"/>
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/ur_description/meshes/ur5/collision/forearm.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="wrist_1_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.219"/>
      <inertia ixx="0.111172755531" ixy="0" ixz="0" iyy="0.111172755531" iyz="0" izz="0.21942"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/ur_description/meshes/ur5/visual/wrist1.dae"/>
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/ur_description/meshes/ur5/collision/wrist1.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="wrist_2_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.219"/>
      <inertia ixx="0.111172755531" ixy="0" ixz="0" iyy="0.111172755531" iyz="0" izz="0.21942"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/ur_description/meshes/ur5/visual/wrist2.dae"/>
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/ur_description/meshes/ur5/collision/wrist2.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="wrist_3_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.1879"/>
      <inertia ixx="0.0171364731454" ixy="0" ixz="0" iyy="0.0171364731454" iyz="0" izz="0.033822"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/ur_description/meshes/ur5/visual/wrist3.dae"/>
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/ur_description/meshes/ur5/collision/wrist3.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="ee_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <collision>
      <geometry>
        <box size="0.01 0.01 0.01"/>
      </geometry>
      <origin xyz="-0.01 0 0" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="base">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="tool0">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="x_c" type="prismatic">
    <parent link="world"/>
    <child link="x_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="1000" velocity="10" lower="-1000" upper="1000"/>
  </joint>
  <joint name="y_c" type="prismatic">
    <parent link="x_link"/>
    <child link="y_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="1000" velocity="10" lower="-1000" upper="1000"/>
  </joint>
  <joint name="theta" type="continuous">
    <parent link="y_link"/>
    <child link="base_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="phi_1" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_right"/>
    <origin xyz="0 -0.25 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="phi_2" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_left"/>
    <origin xyz="0 0.25 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="platform_arm_mount" type="fixed">
    <parent link="base_link"/>
    <child link="arm_base_link"/>
    <origin xyz="0.25 0 0.25" rpy="0 0 0"/>
  </joint>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="arm_base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0.089159" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="150" velocity="3.15" lower="-6.28318530718" upper="6.28318530718"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0.13585 0" rpy="0 1.57079632679 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="150" velocity="3.15" lower="-6.28318530718" upper="6.28318530718"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="0 -0.1197 0.425" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="150" velocity="3.15" lower="-3.14159265359" upper="3.14159265359"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="0 0 0.39225" rpy="0 1.57079632679 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="28" velocity="3.2" lower="-6.28318530718" upper="6.28318530718"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0.093 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="28" velocity="3.2" lower="-6.28318530718" upper="6.28318530718"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.09465" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="28" velocity="3.2" lower="-6.28318530718" upper="6.28318530718"/>
    <dynamics damping="0" friction="0"/>
  </joint>
  <joint name="ee_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="ee_link"/>
    <origin xyz="0 0.0823 0" rpy="0 0 1.57079632679"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="base_link-base_fixed_joint" type="fixed">
    <parent link="arm_base_link"/>
    <child link="base"/>
    <origin xyz="0 0 0" rpy="0 0 3.14159265359"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="wrist_3_link-tool0_fixed_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="tool0"/>
    <origin xyz="0 0.0823 0" rpy="-1.57079632679 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <material name="mmplan_body">
    <color rgba="0.25 0.45 0.75 1"/>
  </material>
  <material name="mmplan_wheel">
    <color rgba="0.15 0.15 0.15 1"/>
  </material>
  <material name="mmplan_joint">
    <color rgba="0.6 0.6 0.6 1"/>
  </material>
</robot>
