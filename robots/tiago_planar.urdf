<?xml version="1.0"?>
<robot name="tiago">
  <!--
  tiago: example-robot-data:tiago with planar coordinates added by mmplan.robots.add_planar_root.
  x_c, y_c [m], theta [rad]: pose of platform_link (floor, under the axle midpoint).
  Wheels (right, left): wheel_right_joint, wheel_left_joint; r = 0.0985 m, a = 0.2022 m.
  Locked joints: head_1_joint = 0, head_2_joint = 0.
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
  <link name="platform_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <link name="base_link">
    <inertial>
      <origin xyz="-1.06e-06 1.09e-06 3.87e-05" rpy="0 0 0"/>
      <mass value="28.26649"/>
      <inertia ixx="0.465408937" ixy="0.002160024" ixz="-0.001760255" iyy="0.483193291" iyz="-0.000655952" izz="0.550939703"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/pmb2/base/base.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="White"/>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/pmb2/base/base_collision.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="base_footprint">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <link name="base_cover_link">
    <inertial>
      <origin xyz="0.22414 2e-05 0.04681" rpy="0 0 0"/>
      <mass value="0.25821"/>
      <inertia ixx="0.00023719188" ixy="6.119e-08" ixz="-1.1799e-07" iyy="0.00028335052" iyz="7.74e-09" izz="0.00038497063"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/pmb2/base/base_ring.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="Orange"/>
    </visual>
  </link>
  <link name="base_antenna_left_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1e-06"/>
      <inertia ixx="2.371e-08" ixy="6.119e-08" ixz="1.179e-08" iyy="2.833e-08" iyz="7.74e-09" izz="3.849e-08"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/pmb2/objects/antenna.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="Black"/>
    </visual>
    <collision>
      <geometry>
        <cylinder radius="0.005" length="0.17"/>
      </geometry>
      <origin xyz="0 0 0.085" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="base_antenna_right_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1e-06"/>
      <inertia ixx="2.371e-08" ixy="6.119e-08" ixz="1.179e-08" iyy="2.833e-08" iyz="7.74e-09" izz="3.849e-08"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/pmb2/objects/antenna.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="Black"/>
    </visual>
    <collision>
      <geometry>
        <cylinder radius="0.005" length="0.17"/>
      </geometry>
      <origin xyz="0 0 0.085" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="base_imu_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
  </link>
  <link name="wheel_right_link">
    <inertial>
      <origin xyz="0 0 -0.00207" rpy="0 0 0"/>
      <mass value="1.82362"/>
      <inertia ixx="0.00499743171" ixy="4.464e-08" ixz="-2.245e-08" iyy="0.00499741733" iyz="-1.64e-09" izz="0.00839239692"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/pmb2/wheels/wheel.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="DarkGrey"/>
    </visual>
    <collision>
      <geometry>
        <cylinder radius="0.0985" length="0.04"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="wheel_left_link">
    <inertial>
      <origin xyz="0 0 0.00207" rpy="0 0 0"/>
      <mass value="1.82362"/>
      <inertia ixx="0.00499743171" ixy="-4.464e-08" ixz="-2.245e-08" iyy="0.00499741733" iyz="1.64e-09" izz="0.00839239692"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/pmb2/wheels/wheel.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="3.14159265359 0 0"/>
      <material name="DarkGrey"/>
    </visual>
    <collision>
      <geometry>
        <cylinder radius="0.0985" length="0.04"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="caster_front_right_1_link">
    <inertial>
      <origin xyz="-0.01108 3e-05 -0.03" rpy="0 0 0"/>
      <mass value="0.101"/>
      <inertia ixx="2.779423e-05" ixy="-1.384e-08" ixz="7.4479e-06" iyy="2.767062e-05" iyz="-2.774e-08" izz="1.727605e-05"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/pmb2/wheels/caster_1.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="Grey"/>
    </visual>
  </link>
  <link name="caster_front_right_2_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.03677"/>
      <inertia ixx="7.55221e-06" ixy="0" ixz="0" iyy="7.55221e-06" iyz="0" izz="1.281996e-05"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/pmb2/wheels/caster_2.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="DarkGrey"/>
    </visual>
    <collision>
      <geometry>
        <sphere radius="0.025"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="caster_front_left_1_link">
    <inertial>
      <origin xyz="-0.01108 3e-05 -0.03" rpy="0 0 0"/>
      <mass value="0.101"/>
      <inertia ixx="2.779423e-05" ixy="-1.384e-08" ixz="7.4479e-06" iyy="2.767062e-05" iyz="-2.774e-08" izz="1.727605e-05"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/pmb2/wheels/caster_1.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="Grey"/>
    </visual>
  </link>
  <link name="caster_front_left_2_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.03677"/>
      <inertia ixx="7.55221e-06" ixy="0" ixz="0" iyy="7.55221e-06" iyz="0" izz="1.281996e-05"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/pmb2/wheels/caster_2.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="DarkGrey"/>
    </visual>
    <collision>
      <geometry>
        <sphere radius="0.025"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="caster_back_right_1_link">
    <inertial>
      <origin xyz="-0.01108 3e-05 -0.03" rpy="0 0 0"/>
      <mass value="0.101"/>
      <inertia ixx="2.779423e-05" ixy="-1.384e-08" ixz="7.4479e-06" iyy="2.767062e-05" iyz="-2.774e-08" izz="1.727605e-05"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/pmb2/wheels/caster_1.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="Grey"/>
    </visual>
  </link>
  <link name="caster_back_right_2_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.03677"/>
      <inertia ixx="7.55221e-06" ixy="0" ixz="0" iyy="7.55221e-06" iyz="0" izz="1.281996e-05"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/pmb2/wheels/caster_2.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="DarkGrey"/>
    </visual>
    <collision>
      <geometry>
        <sphere radius="0.025"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="caster_back_left_1_link">
    <inertial>
      <origin xyz="-0.01108 3e-05 -0.03" rpy="0 0 0"/>
      <mass value="0.101"/>
      <inertia ixx="2.779423e-05" ixy="-1.384e-08" ixz="7.4479e-06" iyy="2.767062e-05" iyz="-2.774e-08" izz="1.727605e-05"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/pmb2/wheels/caster_1.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="Grey"/>
    </visual>
  </link>
  <link name="caster_back_left_2_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.03677"/>
      <inertia ixx="7.55221e-06" ixy="0" ixz="0" iyy="7.55221e-06" iyz="0" izz="1.281996e-05"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/pmb2/wheels/caster_2.stl"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="DarkGrey"/>
    </visual>
    <collision>
      <geometry>
        <sphere radius="0.025"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="torso_fixed_link">
    <inertial>
      <origin xyz="0.02435 -0.00464 0.159" rpy="0 0 0"/>
      <mass value="14.0136"/>
      <inertia ixx="0.383411" ixy="0.000364" ixz="-0.024389" iyy="0.405773" iyz="-0.000782" izz="0.076998"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/torso/torso_fix.stl" scale="1 1 1"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="LightGrey"/>
    </visual>
    <collision>
      <geometry>
        <box size="0.4 0.25 0.04"/>
      </geometry>
      <origin xyz="0.085 0 0.02" rpy="0 0 0"/>
    </collision>
    <collision>
      <geometry>
        <box size="0.25 0.25 0.1"/>
      </geometry>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="torso_fixed_column_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-06" ixy="0" ixz="0" iyy="1e-06" iyz="0" izz="1e-06"/>
    </inertial>
    <visual>
      <geometry>
        <box size="0.18 0.2 0.55"/>
      </geometry>
      <origin xyz="0 0 0.275" rpy="0 0 0"/>
      <material name="DarkGrey"/>
    </visual>
    <collision>
      <geometry>
        <box size="0.23 0.23 0.55"/>
      </geometry>
      <origin xyz="0 0 0.275" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="torso_lift_link">
    <inertial>
      <origin xyz="0.04361 -0.00116 -0.17334" rpy="0 0 0"/>
      <mass value="6.93198"/>
      <inertia ixx="0.24487" ixy="-0.001456" ixz="-0.009742" iyy="0.249269" iyz="0.008281" izz="0.090395"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/torso/torso_lift_with_arm.stl" scale="1 1 1"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="White"/>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/torso/torso_lift_collision_core.dae" scale="1 1 1"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </collision>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/torso/torso_lift_collision_shoulder.dae" scale="1 1 1"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </collision>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/torso/torso_lift_collision_neck.dae" scale="1 1 1"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="head_1_link">
    <inertial>
      <origin xyz="-0.00508 0.00237 0.07229" rpy="0 0 0"/>
      <mass value="0.6222"/>
      <inertia ixx="0.001192" ixy="-7e-06" ixz="9.6e-05" iyy="0.001402" iyz="4e-06" izz="0.000889"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/head/head_1.stl" scale="1 1 1"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="White"/>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/head/head_1_collision.dae" scale="1 1 1"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="head_2_link">
    <inertial>
      <origin xyz="0.047 0.05542 0.00022" rpy="0 0 0"/>
      <mass value="0.66123"/>
      <inertia ixx="0.00462" ixy="0.000689" ixz="6e-06" iyy="0.004861" iyz="6e-06" izz="0.003132"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/head/head_2.stl" scale="1 1 1"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="White"/>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/head/head_2_collision.dae" scale="1 1 1"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="xtion_link">
    <inertial>
      <origin xyz="-0.00936 -3e-05 -0.00273" rpy="0 0 0"/>
      <mass value="0.2197"/>
      <inertia ixx="4.29247e-06" ixy="0" ixz="2.565e-08" iyy="8.027e-08" iyz="0" izz="4.27339e-06"/>
    </inertial>
  </link>
  <link name="xtion_optical_frame">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
  </link>
  <link name="xtion_depth_frame">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
  </link>
  <link name="xtion_depth_optical_frame">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
  </link>
  <link name="xtion_rgb_frame">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
  </link>
  <link name="xtion_rgb_optical_frame">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.001"/>
      <inertia ixx="1e-05" ixy="0" ixz="0" iyy="1e-05" iyz="0" izz="1e-05"/>
    </inertial>
  </link>
  <link name="arm_1_link">
    <inertial>
      <origin xyz="0.063989 0.022546 -0.014608" rpy="0 0 0"/>
      <mass value="2.083078"/>
      <inertia ixx="0.00306050457245" ixy="0.00236472318602" ixz="0.00149524568944" iyy="0.00863032600424" iyz="0.000522540423519" izz="0.00934775753007"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/arm/arm_1.stl" scale="1 1 1"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="White"/>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/arm/arm_1_collision.dae" scale="1 1 1"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="arm_2_link">
    <inertial>
      <origin xyz="0.035264 0.000327 0.008489" rpy="0 0 0"/>
      <mass value="1.792499"/>
      <inertia ixx="0.001683" ixy="-1e-05" ixz="-0.000387" iyy="0.004708" iyz="-2.8e-05" izz="0.00478"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/arm/arm_2.stl" scale="1 1 1"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="DarkGrey"/>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/arm/arm_2_collision.dae" scale="1 1 1"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="arm_3_link">
    <inertial>
      <origin xyz="-0.007956 0.005368 -0.13632" rpy="0 0 0"/>
      <mass value="2.27586"/>
      <inertia ixx="0.018178" ixy="-0.000143" ixz="0.001379" iyy="0.018552" iyz="-0.000888" izz="0.002774"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/arm/arm_3.stl" scale="1 1 1"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="DarkGrey"/>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/arm/arm_3_collision.dae" scale="1 1 1"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="arm_4_link">
    <inertial>
      <origin xyz="-0.095658 0.014666 0.018133" rpy="0 0 0"/>
      <mass value="1.892788"/>
      <inertia ixx="0.002542" ixy="-0.000956" ixz="-0.001457" iyy="0.011789" iyz="0.000229" izz="0.012058"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/arm/arm_4.stl" scale="1 1 1"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="DarkGrey"/>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/arm/arm_4_collision.dae" scale="1 1 1"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="arm_5_link">
    <inertial>
      <origin xyz="3e-05 -0.00028 0.07831" rpy="0 0 0"/>
      <mass value="1.07424"/>
      <inertia ixx="0.00168" ixy="1e-06" ixz="-1.5e-05" iyy="0.001603" iyz="-1.9e-05" izz="0.000404"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/arm/arm_5.stl" scale="1 1 1"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="LightGrey"/>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/arm/arm_5_collision.dae" scale="1 1 1"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="arm_6_link">
    <inertial>
      <origin xyz="0.00531 0.00021 2e-05" rpy="0 0 0"/>
      <mass value="0.28722"/>
      <inertia ixx="5.9e-05" ixy="0" ixz="0" iyy="0.000106" iyz="0" izz="0.000126"/>
    </inertial>
    <visual>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/arm/arm_6.stl" scale="1 1 1"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="LightGrey"/>
    </visual>
    <collision>
      <geometry>
        <mesh filename="package://example-robot-data/robots/tiago_description/meshes/arm/arm_6_collision.dae" scale="1 1 1"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="arm_7_link">
    <inertial>
      <origin xyz="0.00011 -0.00034 0.02405" rpy="0 0 0"/>
      <mass value="0.05935"/>
      <inertia ixx="1.4e-05" ixy="0" ixz="0" iyy="1.4e-05" iyz="0" izz="4e-06"/>
    </inertial>
  </link>
  <link name="arm_tool_link">
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <visual>
      <geometry>
        <cylinder radius="0.005" length="0.005"/>
      </geometry>
      <origin xyz="0.001 0 0" rpy="0 1.57079632679 0"/>
      <material name="LightGrey"/>
    </visual>
    <collision>
      <geometry>
        <cylinder radius="0.005" length="0.005"/>
      </geometry>
      <origin xyz="0.001 0 0" rpy="0 1.57079632679 0"/>
    </collision>
  </link>
  <link name="wrist_ft_link">
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <visual>
      <geometry>
        <cylinder radius="0.0225" length="0.0157"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <material name="LightGrey"/>
    </visual>
    <collision>
      <geometry>
        <cylinder radius="0.0225" length="0.0157"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </collision>
  </link>
  <link name="wrist_ft_tool_link">
    <inertial>
      <mass value="0.1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
    <visual>
      <geometry>
        <cylinder radius="0.025" length="0.00975"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 1.57079632679 0"/>
      <material name="FlatBlack"/>
    </visual>
    <collision>
      <geometry>
        <cylinder radius="0.025" length="0.00975"/>
      </geometry>
      <origin xyz="0 0 0" rpy="0 1.57079632679 0"/>
    </collision>
  </link>
  <link name="rgbd_laser_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.0001"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/>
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
    <child link="platform_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="platform_root_joint" type="fixed">
    <parent link="platform_link"/>
    <child link="base_footprint"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="base_footprint_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_link"/>
    <origin xyz="0 0 0.0985" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="cover_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="base_cover_link"/>
    <origin xyz="0 0 0.13" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="base_antenna_left_joint" type="fixed">
    <parent link="base_link"/>
    <child link="base_antenna_left_link"/>
    <origin xyz="-0.201 0.1062 0.195" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="base_antenna_right_joint" type="fixed">
    <parent link="base_link"/>
    <child link="base_antenna_right_link"/>
    <origin xyz="-0.201 -0.1062 0.195" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="base_imu_joint" type="fixed">
    <parent link="base_link"/>
    <child link="base_imu_link"/>
    <origin xyz="0.10171 0 0.11282" rpy="3.14159265359 -2.0682310711e-13 -1.5707963268"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="wheel_right_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_right_link"/>
    <origin xyz="0 -0.2022 0" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="6" velocity="10.152284264"/>
  </joint>
  <joint name="wheel_left_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_left_link"/>
    <origin xyz="0 0.2022 0" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="6" velocity="10.152284264"/>
  </joint>
  <joint name="caster_front_right_1_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_front_right_1_link"/>
    <origin xyz="0.1695 -0.102 -0.0335" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="caster_front_right_2_joint" type="fixed">
    <parent link="caster_front_right_1_link"/>
    <child link="caster_front_right_2_link"/>
    <origin xyz="-0.016 0 -0.04" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="caster_front_left_1_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_front_left_1_link"/>
    <origin xyz="0.1695 0.102 -0.0335" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="caster_front_left_2_joint" type="fixed">
    <parent link="caster_front_left_1_link"/>
    <child link="caster_front_left_2_link"/>
    <origin xyz="-0.016 0 -0.04" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="caster_back_right_1_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_back_right_1_link"/>
    <origin xyz="-0.1735 -0.102 -0.0335" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="caster_back_right_2_joint" type="fixed">
    <parent link="caster_back_right_1_link"/>
    <child link="caster_back_right_2_link"/>
    <origin xyz="-0.016 0 -0.04" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="caster_back_left_1_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_back_left_1_link"/>
    <origin xyz="-0.1735 0.102 -0.0335" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="caster_back_left_2_joint" type="fixed">
    <parent link="caster_back_left_1_link"/>
    <child link="caster_back_left_2_link"/>
    <origin xyz="-0.016 0 -0.04" rpy="-1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="torso_fixed_joint" type="fixed">
    <parent link="base_link"/>
    <child link="torso_fixed_link"/>
    <origin xyz="-0.062 0 0.193" rpy="0 0 0"/>
    <axis xyz="0 0 0"/>
  </joint>
  <joint name="torso_fixed_column_joint" type="fixed">
    <parent link="base_link"/>
    <child link="torso_fixed_column_link"/>
    <origin xyz="-0.062 0 0.195" rpy="0 0 0"/>
    <axis xyz="0 0 0"/>
  </joint>
  <joint name="torso_lift_joint" type="prismatic">
    <parent link="torso_fixed_link"/>
    <child link="torso_lift_link"/>
    <origin xyz="0 0 0.597" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="2000" velocity="0.07" lower="0" upper="0.35"/>
    <dynamics damping="1000"/>
  </joint>
  <joint name="head_1_joint" type="fixed">
    <parent link="torso_lift_link"/>
    <child link="head_1_link"/>
    <origin xyz="0.182 0 0" rpy="0 0 0"/>
  </joint>
  <joint name="head_2_joint" type="fixed">
    <parent link="head_1_link"/>
    <child link="head_2_link"/>
    <origin xyz="0.005 0 0.098" rpy="1.57079632679 0 0"/>
  </joint>
  <joint name="xtion_joint" type="fixed">
    <parent link="head_2_link"/>
    <child link="xtion_link"/>
    <origin xyz="0.0908 0.08 0" rpy="-1.57079632679 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="xtion_optical_joint" type="fixed">
    <parent link="xtion_link"/>
    <child link="xtion_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.57079632679 0 -1.57079632679"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="xtion_depth_joint" type="fixed">
    <parent link="xtion_link"/>
    <child link="xtion_depth_frame"/>
    <origin xyz="0 0.047 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="xtion_depth_optical_joint" type="fixed">
    <parent link="xtion_depth_frame"/>
    <child link="xtion_depth_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.57079632679 0 -1.57079632679"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="xtion_rgb_joint" type="fixed">
    <parent link="xtion_link"/>
    <child link="xtion_rgb_frame"/>
    <origin xyz="0 0.022 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="xtion_rgb_optical_joint" type="fixed">
    <parent link="xtion_rgb_frame"/>
    <child link="xtion_rgb_optical_frame"/>
    <origin xyz="0 0 0" rpy="-1.57079632679 0 -1.57079632679"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="arm_1_joint" type="revolute">
    <parent link="torso_lift_link"/>
    <child link="arm_1_link"/>
    <origin xyz="0.15505 0.014 -0.151" rpy="0 0 -1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit effort="39" velocity="2.7" lower="0" upper="2.74889357189"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <joint name="arm_2_joint" type="revolute">
    <parent link="arm_1_link"/>
    <child link="arm_2_link"/>
    <origin xyz="0.125 0.0165 -0.031" rpy="1.57079632679 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="39" velocity="3.66" lower="-1.57079632679" upper="1.0908307825"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <joint name="arm_3_joint" type="revolute">
    <parent link="arm_2_link"/>
    <child link="arm_3_link"/>
    <origin xyz="0.0895 0 0.0015" rpy="-1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit effort="17.86" velocity="4.58" lower="-3.53429173529" upper="1.57079632679"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <joint name="arm_4_joint" type="revolute">
    <parent link="arm_3_link"/>
    <child link="arm_4_link"/>
    <origin xyz="-0.02 -0.027 -0.222" rpy="-1.57079632679 -1.57079632679 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="17.86" velocity="4.58" lower="-0.392699081699" upper="2.35619449019"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <joint name="arm_5_joint" type="revolute">
    <parent link="arm_4_link"/>
    <child link="arm_5_link"/>
    <origin xyz="-0.162 0.02 0.027" rpy="0 -1.57079632679 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="3" velocity="1.95" lower="-2.09439510239" upper="2.09439510239"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <joint name="arm_6_joint" type="revolute">
    <parent link="arm_5_link"/>
    <child link="arm_6_link"/>
    <origin xyz="0 0 0.15" rpy="0 -1.57079632679 -1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit effort="6.6" velocity="1.76" lower="-1.41371669412" upper="1.41371669412"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <joint name="arm_7_joint" type="revolute">
    <parent link="arm_6_link"/>
    <child link="arm_7_link"/>
    <origin xyz="0 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="0 0 1"/>
    <limit effort="6.6" velocity="1.76" lower="-2.09439510239" upper="2.09439510239"/>
    <dynamics damping="1" friction="1"/>
  </joint>
  <joint name="arm_tool_joint" type="fixed">
    <parent link="arm_7_link"/>
    <child link="arm_tool_link"/>
    <origin xyz="0 0 0.046" rpy="1.57079632679 -1.57079632679 -3.14159265359"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="wrist_ft_joint" type="fixed">
    <parent link="arm_tool_link"/>
    <child link="wrist_ft_link"/>
    <origin xyz="0.00785 0 0" rpy="1.57079632679 0 1.57079632679"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="wrist_tool_joint" type="fixed">
    <parent link="wrist_ft_link"/>
    <child link="wrist_ft_tool_link"/>
    <origin xyz="0 0 0.012725" rpy="-1.57079632679 -1.57079632679 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <joint name="rgbd_laser_joint" type="fixed">
    <parent link="base_footprint"/>
    <child link="rgbd_laser_link"/>
    <origin xyz="-0.9 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <material name="Hey5DarkGrey">
    <color rgba="0.1 0.1 0.1 1"/>
  </material>
  <material name="Black">
    <color rgba="0 0 0 1"/>
  </material>
  <material name="FlatBlack">
    <color rgba="0.1 0.1 0.1 1"/>
  </material>
  <material name="Orange">
    <color rgba="1 0.5088 0.0468 1"/>
  </material>
  <material name="Blue">
    <color rgba="0 0 0.8 1"/>
  </material>
  <material name="Green">
    <color rgba="0 0.8 0 1"/>
  </material>
  <material name="Grey">
    <color rgba="0.7 0.7 0.7 1"/>
  </material>
  <material name="LightGrey">
    <color rgba="0.9 0.9 0.9 1"/>
  </material>
  <material name="DarkGrey">
    <color rgba="0.1 0.1 0.1 1"/>
  </material>
  <material name="Red">
    <color rgba="0.8 0 0 1"/>
  </material>
  <material name="White">
    <color rgba="1 1 1 1"/>
  </material>
  <material name="Yellow">
    <color rgba="0.96 0.88 0.14 1"/>
  </material>
</robot>
