<?xml version="1.0"?>
<robot name="panda_diffdrive">
  <!--
  panda_diffdrive: arm example-robot-data:panda mounted on a differential-drive base by mmplan.robots.mount_arm.
  Generalised coordinates, in Pinocchio's order:
    x_c, y_c [m]   planar position of the axle midpoint (prismatic joints from the world)
    theta [rad]    platform heading (continuous joint about z)
    phi_1 [rad]    right wheel angle (y = -a), positive = rolling forward
    phi_2 [rad]    left wheel angle  (y = +a), positive = rolling forward
    arm [rad/m]    panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7
  Base: r = 0.1 m, a = 0.25 m, body 0.6 x 0.4 x 0.2 m at x = 0.1 m.
  Mount (platform_arm_mount): xyz = 0.25 0 0.25, rpy = 0 0 0.
  Locked joints: panda_finger_joint1 = 0.04, panda_finger_joint2 = 0.04.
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
  <link name="panda_link0">
    <inertial>
      <origin xyz="-0.041018 -0.00014 0.049974" rpy="0 0 0"/>
      <mass value="0.629769"/>
      <inertia ixx="0.00315" ixy="8.2904e-07" ixz="0.00015" iyy="0.00388" iyz="8.2299e-06" izz="0.004285"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/panda_description/meshes/visual/link0.dae"/>
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/panda_description/meshes/collision/link0.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="panda_link1">
    <inertial>
      <origin xyz="0.003875 0.002081 -0.04762" rpy="0 0 0"/>
      <mass value="4.970684"/>
      <inertia ixx="0.70337" ixy="-0.000139" ixz="0.006772" iyy="0.70661" iyz="0.019169" izz="0.009117"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/panda_description/meshes/visual/link1.dae"/>
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/panda_description/meshes/collision/link1.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="panda_link2">
    <inertial>
      <origin xyz="-0.003141 -0.02872 0.003495" rpy="0 0 0"/>
      <mass value="0.646926"/>
      <inertia ixx="0.007962" ixy="-0.003925" ixz="0.010254" iyy="0.02811" iyz="0.000704" izz="0.025995"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/panda_description/meshes/visual/link2.dae"/>
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/panda_description/meshes/collision/link2.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="panda_link3">
    <inertial>
      <origin xyz="0.027518 0.039252 -0.066502" rpy="0 0 0"/>
      <mass value="3.228604"/>
      <inertia ixx="0.037242" ixy="-0.004761" ixz="-0.011396" iyy="0.036155" iyz="-0.012805" izz="0.01083"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/panda_description/meshes/visual/link3.dae"/>
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/panda_description/meshes/collision/link3.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="panda_link4">
    <inertial>
      <origin xyz="-0.05317 0.104419 0.027454" rpy="0 0 0"/>
      <mass value="3.587895"/>
      <inertia ixx="0.025853" ixy="0.007796" ixz="-0.001332" iyy="0.019552" iyz="0.008641" izz="0.028323"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/panda_description/meshes/visual/link4.dae"/>
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/panda_description/meshes/collision/link4.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="panda_link5">
    <inertial>
      <origin xyz="-0.011953 0.041065 -0.038437" rpy="0 0 0"/>
      <mass value="1.225946"/>
      <inertia ixx="0.035549" ixy="-0.002117" ixz="-0.004037" iyy="0.029474" iyz="0.000229" izz="0.008627"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/panda_description/meshes/visual/link5.dae"/>
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/panda_description/meshes/collision/link5.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="panda_link6">
    <inertial>
      <origin xyz="0.060149 -0.014117 -0.010517" rpy="0 0 0"/>
      <mass value="1.666555"/>
      <inertia ixx="0.001964" ixy="0.000109" ixz="-0.001158" iyy="0.004354" iyz="0.000341" izz="0.005433"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/panda_description/meshes/visual/link6.dae"/>
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/panda_description/meshes/collision/link6.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="panda_link7">
    <inertial>
      <origin xyz="0.010517 -0.004252 0.061597" rpy="0 0 0"/>
      <mass value="0.735522"/>
      <inertia ixx="0.012516" ixy="-0.000428" ixz="-0.001196" iyy="0.010027" iyz="-0.000741" izz="0.004815"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/panda_description/meshes/visual/link7.dae"/>
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/panda_description/meshes/collision/link7.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="panda_link8">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="panda_hand">
    <inertial>
      <origin xyz="-0.01 0 0.03" rpy="0 0 0"/>
      <mass value="0.73"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.0025" iyz="0" izz="0.0017"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/panda_description/meshes/visual/hand.dae"/>
      </geometry>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/panda_description/meshes/collision/hand.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="panda_hand_tcp">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="panda_leftfinger">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="2.375e-06" ixy="0" ixz="0" iyy="2.375e-06" iyz="0" izz="7.5e-07"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/panda_description/meshes/visual/finger.dae"/>
      </geometry>
    </visual>
    <collision>
      <geometry>
        <box size="0.022 0.015 0.02"/>
      </geometry>
      <origin xyz="0 0.0185 0.011" rpy="0 0 0"/>
    </collision>
    <collision>
      <geometry>
        <box size="0.022 0.0088 0.0038"/>
      </geometry>
      <origin xyz="0 0.0068 0.0022" rpy="0 0 0"/>
    </collision>
    <collision>
      <geometry>
        <box size="0.0175 0.007 0.0235"/>
      </geometry>
      <origin xyz="0 0.0159 0.02835" rpy="0.523598775598 0 0"/>
    </collision>
    <collision>
      <geometry>
        <box size="0.0175 0.0152 0.0185"/>
      </geometry>
      <origin xyz="0 0.00758 0.04525" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="panda_rightfinger">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.015"/>
      <inertia ixx="2.375e-06" ixy="0" ixz="0" iyy="2.375e-06" iyz="0" izz="7.5e-07"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/panda_description/meshes/visual/finger.dae"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 3.14159265359"/>
    </visual>
    <collision>
      <geometry>
        <box size="0.022 0.015 0.02"/>
      </geometry>
      <origin xyz="0 -0.0185 0.011" rpy="0 0 0"/>
    </collision>
    <collision>
      <geometry>
        <box size="0.022 0.0088 0.0038"/>
      </geometry>
      <origin xyz="0 -0.0068 0.0022" rpy="0 0 0"/>
    </collision>
    <collision>
      <geometry>
        <box size="0.0175 0.007 0.0235"/>
      </geometry>
      <origin xyz="0 -0.0159 0.02835" rpy="-0.523598775598 0 0"/>
    </collision>
    <collision>
      <geometry>
        <box size="0.0175 0.0152 0.0185"/>
      </geometry>
      <origin xyz="0 -0.00758 0.04525" rpy="0 0 0"/>
    </collision>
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
    <child link="panda_link0"/>
    <origin xyz="0.25 0 0.25" rpy="0 0 0"/>
  </joint>
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="87" velocity="2.175" lower="-2.8973" upper="2.8973"/>
    <dynamics damping="0.003" friction="0"/>
  </joint>
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="87" velocity="2.175" lower="-1.7628" upper="1.7628"/>
    <dynamics damping="0.003" friction="0"/>
  </joint>
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="87" velocity="2.175" lower="-2.8973" upper="2.8973"/>
    <dynamics damping="0.003" friction="0"/>
  </joint>
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="87" velocity="2.175" lower="-3.0718" upper="-0.0698"/>
    <dynamics damping="0.003" friction="0"/>
  </joint>
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="12" velocity="2.61" lower="-2.8973" upper="2.8973"/>
    <dynamics damping="0.003" friction="0"/>
  </joint>
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="12" velocity="2.61" lower="-0.0175" upper="3.7525"/>
    <dynamics damping="0.003" friction="0"/>
  </joint>
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="12" velocity="2.61" lower="-2.8973" upper="2.8973"/>
    <dynamics damping="0.003" friction="0"/>
  </joint>
  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="panda_hand_joint" type="fixed">
    <parent link="panda_link8"/>
    <child link="panda_hand"/>
    <origin xyz="0 0 0" rpy="0 0 -0.785398163397"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="panda_hand_tcp_joint" type="fixed">
    <parent link="panda_hand"/>
    <child link="panda_hand_tcp"/>
    <origin xyz="0 0 0.1034" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="panda_finger_joint1" type="fixed">
    <parent link="panda_hand"/>
    <child link="panda_leftfinger"/>
    <origin xyz="0 0.04 0.0584" rpy="0 0 0"/>
  </joint>
  <joint name="panda_finger_joint2" type="fixed">
    <parent link="panda_hand"/>
    <child link="panda_rightfinger"/>
    <origin xyz="0 -0.04 0.0584" rpy="0 0 0"/>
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
