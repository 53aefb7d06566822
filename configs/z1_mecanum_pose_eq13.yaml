# Unitree Z1 (6 joints, gripper locked closed) on a four-wheel mecanum base (platform type
# omnidirectional, class (3,0)), 6-D pose task of gripperStator, generator Eq. (13);
# z1_mecanum_pose_eq20.yaml is the same task with the other generator.
# Robot: mmplan mount z1 --base mecanum -o robots/z1_mecanum.urdf (wheels phi_1..phi_4,
# rollers at -pi/4 sign(x y), radius and wheel positions read from the URDF).
# The tool starts 0.48 m from a circle of radius 0.08 m in a tilted plane, while the
# orientation turns from roll-pitch-yaw (0, -0.1, 0) to (0.2, 0.1, 0.3) between 2 s and
# 10 s: the base moves sideways as well as forward, Eq. (20) then stops it, Eq. (13) does not.
name: z1_mecanum_pose_eq13
robot:
  urdf: ../robots/z1_mecanum.urdf
platform:
  type: omnidirectional
task:
  type: pose
  frame: gripperStator
reference:
  type: pose
  position:
    type: circle
    center: [0.8675, 0.2000, 0.6593]
    radius: 0.08
    angular_rate: 0.5
    axes: [[1.0, 0.0, 0.0], [0.0, 0.8, 0.6]]
  orientation:
    type: slerp
    start_rpy: [0.0, -0.1, 0.0]
    end_rpy: [0.2, 0.1, 0.3]
    start_time: 2.0
    duration: 8.0
    timing: quintic
generator:
  type: eq13
  gains: {Ll: 1.0, Lv: 2.0, Lc: 3.0}
  gamma: 0.5
initial_state:
  q: {x_c: 0.0, y_c: 0.0, theta: 0.0, joint1: 0, joint2: 1.2, joint3: -1.0, joint4: -0.3, joint5: 0, joint6: 0}
simulation:
  duration: 20.0
  dt: 0.01
  integrator: rk4
metrics:
  tracking_threshold: 1.0e-4
limits:
  # Keep 0.3 rad from every end of range: without limits this plan drove joint3 to -3.6
  # rad (its URDF range is [-2.88, 0]); held at the bound itself, the base still moves at
  # 14 s, with the margin it stops by then.
  margin: 0.3
