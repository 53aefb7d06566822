# Franka Emika Panda (7 joints, fingers locked open) on a differential-drive base,
# 6-D pose task (position, and orientation error log(R R_d^T) on SO(3)), generator
# Eq. (20); panda_pose_eq13.yaml is the same task with the other generator.
# The reference lies about 2 m away (0.35 rad in orientation): the platform drives there,
# then the arm tracks a circle of radius 0.08 m in a tilted plane, while the orientation turns from
# start_rpy to end_rpy along a quintic timing law between t = 2 s and 10 s.
name: panda_pose_eq20
robot:
  base: {wheel_radius: 0.1, half_axle: 0.25}
  arm: panda
  mount: {xyz: [0.25, 0.0, 0.25], rpy: [0.0, 0.0, 0.0]}
platform:
  type: differential_drive
  wheels: [phi_1, phi_2]
task:
  type: pose
  frame: panda_hand_tcp
reference:
  type: pose
  position:
    type: circle
    center: [2.8054, 0.6000, 0.7410]
    radius: 0.08
    angular_rate: 0.5
    axes: [[1.0, 0.0, 0.0], [0.0, 0.8, 0.6]]
  orientation:
    type: slerp
    start_rpy: [pi - 0.2, 0.1, 0.2]
    end_rpy: [pi, -0.2, -0.4]
    start_time: 2.0
    duration: 8.0
    timing: quintic
generator:
  type: eq20
  gains: {Ll: 1.0, Lv: 2.0, Lc: 3.0}
  gamma: 0.5
initial_state:
  q: {x_c: 0.0, y_c: 0.0, theta: 0.0, panda_joint1: 0, panda_joint2: -0.3, panda_joint3: 0, panda_joint4: -2.0, panda_joint5: 0, panda_joint6: 1.8, panda_joint7: 0.785}
simulation:
  duration: 20.0
  dt: 0.01
  integrator: rk4
metrics:
  tracking_threshold: 1.0e-4
limits:
  # Keep 0.1 rad from every end of range: without it panda_joint2 reaches its limit at
  # 17.9 s, where the acceleration bounds leave no way to hold the 6-D task for one
  # sample (relaxed, summary.json limits.task_relaxation) and the error is 1e-2 at 20 s.
  margin: 0.1
