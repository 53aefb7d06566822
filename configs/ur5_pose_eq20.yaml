# Universal Robots UR5 (6 joints) on a differential-drive base,
# 6-D pose task (position, and orientation error log(R R_d^T) on SO(3)), generator
# Eq. (20); ur5_pose_eq13.yaml is the same task with the other generator.
# The reference lies about 1.2 m away (0.35 rad in orientation): the platform drives there,
# then the arm tracks a circle of radius 0.08 m in a tilted plane, while the orientation turns from
# start_rpy to end_rpy along a quintic timing law between t = 2 s and 10 s.
name: ur5_pose_eq20
robot:
  base: {wheel_radius: 0.1, half_axle: 0.25}
  arm: ur5
  mount: {xyz: [0.25, 0.0, 0.25], rpy: [0.0, 0.0, 0.0]}
platform:
  type: differential_drive
  wheels: [phi_1, phi_2]
task:
  type: pose
  frame: tool0
reference:
  type: pose
  position:
    type: circle
    center: [1.9457, 0.8092, 0.5399]
    radius: 0.08
    angular_rate: 0.5
    axes: [[1.0, 0.0, 0.0], [0.0, 0.8, 0.6]]
  orientation:
    type: slerp
    start_rpy: [-2.9, 0.2, -1.4]
    end_rpy: [-3.1, -0.2, -1.9]
    start_time: 2.0
    duration: 8.0
    timing: quintic
generator:
  type: eq20
  gains: {Ll: 1.0, Lv: 2.0, Lc: 3.0}
  gamma: 0.5
initial_state:
  q: {x_c: 0.0, y_c: 0.0, theta: 0.0, shoulder_pan_joint: 0, shoulder_lift_joint: -1.2, elbow_joint: 1.5, wrist_1_joint: -1.9, wrist_2_joint: -1.57, wrist_3_joint: 0}
simulation:
  duration: 20.0
  dt: 0.01
  integrator: rk4
metrics:
  tracking_threshold: 1.0e-4
