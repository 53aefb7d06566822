<?xml version="1.0"?>
<robot name="xarm7_diffdrive">
  <!--
  xarm7_diffdrive: arm example-robot-data:xarm7 mounted on a differential-drive base by mmplan.robots.mount_arm.
  Generalised coordinates, in Pinocchio's order:
    x_c, y_c [m]   planar position of the axle midpoint (prismatic joints from the world)
    theta [rad]    platform heading (continuous joint about z)
    phi_1 [rad]    right wheel angle (y = -a), positive = rolling forward
    phi_2 [rad]    left wheel angle  (y = +a), positive = rolling forward
    arm [rad/m]    joint1, joint2, joint3, joint4, joint5, joint6, joint7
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
  <link name="link_base">
    <inertial>
      <origin xyz="-0.021131 -0.0016302 0.056488" rpy="0 0 0"/>
      <mass value="0.88556"/>
      <inertia ixx="0.0030595" ixy="0.00012259" ixz="-0.00062705" iyy="0.0037783" iyz="0.00027023" izz="0.0020125"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/xarm_description/meshes/xarm7/visual/link_base.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="White"/>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/xarm_description/meshes/xarm7/visual/link_base.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="link1">
    <inertial>
      <origin xyz="-0.0002 0.02905 -0.01233" rpy="0 0 0"/>
      <mass value="2.382"/>
      <inertia ixx="0.0056905" ixy="-1.579e-05" ixz="5.125e-06" iyy="0.0049566" iyz="-0.000873378" izz="0.003316654"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/xarm_description/meshes/xarm7/visual/link1.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="White"/>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/xarm_description/meshes/xarm7/visual/link1.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0.00022 -0.12856 0.01735" rpy="0 0 0"/>
      <mass value="1.869"/>
      <inertia ixx="0.0095989" ixy="1.541e-06" ixz="5.56e-06" iyy="0.00382472" iyz="-0.00317156" izz="0.007565669"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/xarm_description/meshes/xarm7/visual/link2.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="White"/>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/xarm_description/meshes/xarm7/visual/link2.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="0.0466 -0.02463 -0.00768" rpy="0 0 0"/>
      <mass value="1.6383"/>
      <inertia ixx="0.00310955" ixy="0.00030837" ixz="-0.00058453" iyy="0.00264483" iyz="0.000338893" izz="0.0026624"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/xarm_description/meshes/xarm7/visual/link3.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="White"/>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/xarm_description/meshes/xarm7/visual/link3.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="link4">
    <inertial>
      <origin xyz="0.07047 -0.11575 0.012" rpy="0 0 0"/>
      <mass value="1.7269"/>
      <inertia ixx="0.005889" ixy="0.00137112" ixz="0.00088143" iyy="0.00359703" iyz="-0.001762155" izz="0.00543244"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/xarm_description/meshes/xarm7/visual/link4.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="White"/>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/xarm_description/meshes/xarm7/visual/link4.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="link5">
    <inertial>
      <origin xyz="-0.00032 0.01604 -0.026" rpy="0 0 0"/>
      <mass value="1.3203"/>
      <inertia ixx="0.00534665" ixy="1.5117e-05" ixz="-3.69e-07" iyy="0.0049779" iyz="-0.00022132" izz="0.0013624"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/xarm_description/meshes/xarm7/visual/link5.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="White"/>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/xarm_description/meshes/xarm7/visual/link5.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="link6">
    <inertial>
      <origin xyz="0.06469 0.03278 0.02141" rpy="0 0 0"/>
      <mass value="1.325"/>
      <inertia ixx="0.0014745" ixy="-0.000488" ixz="0.0002953" iyy="0.0019037" iyz="0.00014749" izz="0.0023652"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/xarm_description/meshes/xarm7/visual/link6.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="White"/>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/xarm_description/meshes/xarm7/visual/link6.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="link7">
    <inertial>
      <origin xyz="0 -0.00677 -0.01098" rpy="0 0 0"/>
      <mass value="0.17"/>
      <inertia ixx="9.3e-05" ixy="0" ixz="0" iyy="5.87e-05" iyz="-3.6e-06" izz="0.000132"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/xarm_description/meshes/xarm7/visual/link7.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="Silver"/>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/xarm_description/meshes/xarm7/visual/link7.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="link_eef"/>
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
    <child link="link_base"/>
    <origin xyz="0.25 0 0.25" rpy="0 0 0"/>
  </joint>
  <joint name="joint1" type="revolute">
    <parent link="link_base"/>
    <child link="link1"/>
    <origin xyz="0 0 0.267" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="50" velocity="3.14" lower="-6.28318530718" upper="6.28318530718"/>
    <dynamics damping="10" friction="1"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="-1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="50" velocity="3.14" lower="-2.059" upper="2.0944"/>
    <dynamics damping="10" friction="1"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0 -0.293 0" rpy="1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="30" velocity="3.14" lower="-6.28318530718" upper="6.28318530718"/>
    <dynamics damping="5" friction="1"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.0525 0 0" rpy="1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="30" velocity="3.14" lower="-0.19198" upper="3.927"/>
    <dynamics damping="5" friction="1"/>
  </joint>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0.0775 -0.3425 0" rpy="1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="30" velocity="3.14" lower="-6.28318530718" upper="6.28318530718"/>
    <dynamics damping="5" friction="1"/>
  </joint>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0" rpy="1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="20" velocity="3.14" lower="-1.69297" upper="3.14159265359"/>
    <dynamics damping="2" friction="1"/>
  </joint>
  <joint name="joint7" type="revolute">
    <parent link="link6"/>
    <child link="link7"/>
    <origin xyz="0.076 0.097 0" rpy="-1.5708 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="20" velocity="3.14" lower="-6.28318530718" upper="6.28318530718"/>
    <dynamics damping="2" friction="1"/>
  </joint>
  <joint name="joint_eef" type="fixed">
    <parent link="link7"/>
    <child link="link_eef"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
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
  <material name="Black">
    <color rgba="0 0 0 1"/>
  </material>
  <material name="Red">
    <color rgba="0.8 0 0 1"/>
  </material>
  <material name="White">
    <color rgba="1 1 1 1"/>
  </material>
  <material name="Silver">
    <color rgba="0.753 0.753 0.753 1"/>
  </material>
</robot>
