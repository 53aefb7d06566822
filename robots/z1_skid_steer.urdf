<?xml version="1.0"?>
<robot name="z1_skid_steer">
  <!--
  z1_skid_steer: arm example-robot-data:z1 mounted on a four-wheel skid-steer base (platform type differential_drive) by mmplan.robots.mount_arm.
  Generalised coordinates, in Pinocchio's order:
    x_c, y_c [m]   planar position of the base centre (prismatic joints from the world)
    theta [rad]    platform heading (continuous joint about z)
    phi_1..phi_4   wheel angles (front left, front right, rear left, rear right), positive = rolling forward; skid steer (platform type differential_drive, wheels {right: [phi_2, phi_4], left: [phi_1, phi_3]})
    arm [rad/m]    joint1, joint2, joint3, joint4, joint5, joint6
  Base: r = 0.1 m, wheels at x = +-0.25, y = +-0.25 m.
  Mount (platform_arm_mount): xyz = 0.25 0 0.25, rpy = 0 0 0.
  Locked joints: jointGripper = 0.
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
      <mass value="20"/>
      <inertia ixx="0.333333333333" ixy="0" ixz="0" iyy="0.666666666667" iyz="0" izz="0.866666666667"/>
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
  <link name="wheel_front_left">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00263333333333" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.00263333333333"/>
    </inertial>
    <visual name="wheel_front_left_tyre">
      <geometry>
        <cylinder radius="0.1" length="0.04"/>
      </geometry>
      <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
      <material name="mmplan_wheel"/>
    </visual>
    <visual name="wheel_front_left_spoke">
      <geometry>
        <box size="0.17 0.044 0.02"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="mmplan_joint"/>
    </visual>
    <collision name="wheel_front_left_tyre">
      <geometry>
        <cylinder radius="0.1" length="0.04"/>
      </geometry>
      <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
    </collision>
  </link>
  <link name="wheel_front_right">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00263333333333" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.00263333333333"/>
    </inertial>
    <visual name="wheel_front_right_tyre">
      <geometry>
        <cylinder radius="0.1" length="0.04"/>
      </geometry>
      <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
      <material name="mmplan_wheel"/>
    </visual>
    <visual name="wheel_front_right_spoke">
      <geometry>
        <box size="0.17 0.044 0.02"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="mmplan_joint"/>
    </visual>
    <collision name="wheel_front_right_tyre">
      <geometry>
        <cylinder radius="0.1" length="0.04"/>
      </geometry>
      <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
    </collision>
  </link>
  <link name="wheel_rear_left">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00263333333333" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.00263333333333"/>
    </inertial>
    <visual name="wheel_rear_left_tyre">
      <geometry>
        <cylinder radius="0.1" length="0.04"/>
      </geometry>
      <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
      <material name="mmplan_wheel"/>
    </visual>
    <visual name="wheel_rear_left_spoke">
      <geometry>
        <box size="0.17 0.044 0.02"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="mmplan_joint"/>
    </visual>
    <collision name="wheel_rear_left_tyre">
      <geometry>
        <cylinder radius="0.1" length="0.04"/>
      </geometry>
      <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
    </collision>
  </link>
  <link name="wheel_rear_right">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.00263333333333" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.00263333333333"/>
    </inertial>
    <visual name="wheel_rear_right_tyre">
      <geometry>
        <cylinder radius="0.1" length="0.04"/>
      </geometry>
      <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
      <material name="mmplan_wheel"/>
    </visual>
    <visual name="wheel_rear_right_spoke">
      <geometry>
        <box size="0.17 0.044 0.02"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="mmplan_joint"/>
    </visual>
    <collision name="wheel_rear_right_tyre">
      <geometry>
        <cylinder radius="0.1" length="0.04"/>
      </geometry>
      <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
    </collision>
  </link>
  <link name="link00">
    <inertial>
      <origin xyz="-0.00334984 -0.00013615 0.02495843" rpy="0 0 0"/>
      <mass value="0.47247481"/>
      <inertia ixx="0.00037937" ixy="-3.5e-07" ixz="-1.037e-05" iyy="0.00041521" iyz="-9.9e-07" izz="0.00053066"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/z1_description/meshes/visual/z1_Link00.dae" scale="1 1 1"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="light_blue"/>
    </visual>
    <collision>
      <geometry>
        <cylinder radius="0.0325" length="0.051"/>
      </geometry>
      <origin xyz="0 0 0.0255" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="link01">
    <inertial>
      <origin xyz="2.47e-06 -0.00025198 0.02317169" rpy="0 0 0"/>
      <mass value="0.67332551"/>
      <inertia ixx="0.00128328" ixy="-6e-08" ixz="-4e-07" iyy="0.00071931" iyz="5e-07" izz="0.00083936"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/z1_description/meshes/visual/z1_Link01.dae" scale="1 1 1"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="light_blue"/>
    </visual>
  </link>
  <link name="link02">
    <inertial>
      <origin xyz="-0.11012601 0.00240029 0.00158266" rpy="0 0 0"/>
      <mass value="1.19132258"/>
      <inertia ixx="0.00102138" ixy="0.00062358" ixz="5.13e-06" iyy="0.02429457" iyz="-2.1e-06" izz="0.02466114"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/z1_description/meshes/visual/z1_Link02.dae" scale="1 1 1"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="light_blue"/>
    </visual>
    <collision>
      <geometry>
        <cylinder radius="0.0325" length="0.102"/>
      </geometry>
      <origin xyz="0 0 0" rpy="1.57079632679 0 0"/>
    </collision>
    <collision>
      <geometry>
        <cylinder radius="0.0225" length="0.235"/>
      </geometry>
      <origin xyz="-0.1625 0 0" rpy="0 1.57079632679 0"/>
    </collision>
    <collision>
      <geometry>
        <cylinder radius="0.0325" length="0.051"/>
      </geometry>
      <origin xyz="-0.35 0 0" rpy="1.57079632679 0 0"/>
    </collision>
  </link>
  <link name="link03">
    <inertial>
      <origin xyz="0.10609208 -0.00541815 0.03476383" rpy="0 0 0"/>
      <mass value="0.83940874"/>
      <inertia ixx="0.00108061" ixy="-8.669e-05" ixz="-0.00208102" iyy="0.00954238" iyz="-1.332e-05" izz="0.00886621"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/z1_description/meshes/visual/z1_Link03.dae" scale="1 1 1"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="light_blue"/>
    </visual>
    <collision>
      <geometry>
        <cylinder radius="0.02" length="0.116"/>
      </geometry>
      <origin xyz="0.128 0 0.055" rpy="0 1.57079632679 0"/>
    </collision>
    <collision>
      <geometry>
        <cylinder radius="0.0325" length="0.059"/>
      </geometry>
      <origin xyz="0.2205 0 0.055" rpy="0 1.57079632679 1.57079632679"/>
    </collision>
  </link>
  <link name="link04">
    <inertial>
      <origin xyz="0.04366681 0.00364738 -0.00170192" rpy="0 0 0"/>
      <mass value="0.56404563"/>
      <inertia ixx="0.00031576" ixy="8.13e-05" ixz="4.091e-05" iyy="0.00092996" iyz="-5.96e-06" izz="0.00097912"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/z1_description/meshes/visual/z1_Link04.dae" scale="1 1 1"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="light_blue"/>
    </visual>
    <collision>
      <geometry>
        <cylinder radius="0.0325" length="0.067"/>
      </geometry>
      <origin xyz="0.072 0 0" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="link05">
    <inertial>
      <origin xyz="0.03121533 0 0.00646316" rpy="0 0 0"/>
      <mass value="0.38938492"/>
      <inertia ixx="0.00017605" ixy="4e-07" ixz="5.689e-05" iyy="0.00055896" iyz="-1.3e-07" izz="0.0005386"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/z1_description/meshes/visual/z1_Link05.dae" scale="1 1 1"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="light_blue"/>
    </visual>
  </link>
  <link name="link06">
    <inertial>
      <origin xyz="0.0241569 -0.00017355 -0.00143876" rpy="0 0 0"/>
      <mass value="0.28875807"/>
      <inertia ixx="0.00018328" ixy="1.22e-06" ixz="5.4e-07" iyy="0.0001475" iyz="8e-08" izz="0.0001468"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/z1_description/meshes/visual/z1_Link06.dae" scale="1 1 1"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="light_blue"/>
    </visual>
    <collision>
      <geometry>
        <cylinder radius="0.0325" length="0.051"/>
      </geometry>
      <origin xyz="0.0255 0 0" rpy="0 1.57079632679 0"/>
    </collision>
  </link>
  <link name="gripperStator">
    <inertial>
      <origin xyz="0.04764427 -0.00035819 -0.00249162" rpy="0 0 0"/>
      <mass value="0.52603655"/>
      <inertia ixx="0.00038683" ixy="-3.59e-06" ixz="7.662e-05" iyy="0.00068614" iyz="2.09e-06" izz="0.00066293"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/z1_description/meshes/visual/z1_GripperStator.dae" scale="1 1 1"/>
      </geometry>
      <material name="dark_blue"/>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/z1_description/meshes/collision/z1_GripperStator.STL" scale="1 1 1"/>
      </geometry>
    </collision>
  </link>
  <link name="gripperMover">
    <inertial>
      <origin xyz="0.01320633 0.00476708 0.00380534" rpy="0 0 0"/>
      <mass value="0.27621302"/>
      <inertia ixx="0.00017716" ixy="1.683e-05" ixz="-1.786e-05" iyy="0.00026787" iyz="2.62e-06" izz="0.00035728"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/z1_description/meshes/visual/z1_GripperMover.dae" scale="1 1 1"/>
      </geometry>
      <material name="dark_blue"/>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/z1_description/meshes/collision/z1_GripperMover.STL" scale="1 1 1"/>
      </geometry>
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
    <child link="wheel_front_left"/>
    <origin xyz="0.25 0.25 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="phi_2" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_front_right"/>
    <origin xyz="0.25 -0.25 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="phi_3" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_rear_left"/>
    <origin xyz="-0.25 0.25 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="phi_4" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_rear_right"/>
    <origin xyz="-0.25 -0.25 0.1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <joint name="platform_arm_mount" type="fixed">
    <parent link="base_link"/>
    <child link="link00"/>
    <origin xyz="0.25 0 0.25" rpy="0 0 0"/>
  </joint>
  <joint name="joint1" type="revolute">
    <parent link="link00"/>
    <child link="link01"/>
    <origin xyz="0 0 0.0585" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="30" velocity="3.1415" lower="-2.61799387799" upper="2.61799387799"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link01"/>
    <child link="link02"/>
    <origin xyz="0 0 0.045" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="60" velocity="3.1415" lower="0" upper="2.96705972839"/>
    <dynamics damping="2" friction="2"/>
  </joint>
  <joint name="joint3" type="revolute">
    <parent link="link02"/>
    <child link="link03"/>
    <origin xyz="-0.35 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="30" velocity="3.1415" lower="-2.87979326579" upper="0"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <joint name="joint4" type="revolute">
    <parent link="link03"/>
    <child link="link04"/>
    <origin xyz="0.218 0 0.057" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit effort="30" velocity="3.1415" lower="-1.51843644924" upper="1.51843644924"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <joint name="joint5" type="revolute">
    <parent link="link04"/>
    <child link="link05"/>
    <origin xyz="0.07 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="30" velocity="3.1415" lower="-1.34390352404" upper="1.34390352404"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <joint name="joint6" type="revolute">
    <parent link="link05"/>
    <child link="link06"/>
    <origin xyz="0.0492 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit effort="30" velocity="3.1415" lower="-2.79252680319" upper="2.79252680319"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <joint name="gripperStator_joint" type="fixed">
    <parent link="link06"/>
    <child link="gripperStator"/>
    <origin xyz="0.051 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="jointGripper" type="fixed">
    <parent link="gripperStator"/>
    <child link="gripperMover"/>
    <origin xyz="0.049 0 0" rpy="0 0 0"/>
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
  <material name="light_blue">
    <color rgba="0.698 0.7529 0.8392 1"/>
  </material>
  <material name="dark_blue">
    <color rgba="0.5569 0.6313 0.7479 1"/>
  </material>
</robot>
