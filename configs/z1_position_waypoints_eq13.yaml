# Unitree Z1 (6 joints, gripper locked closed) on a differential-drive base, 3-D position
# task along waypoints (a clamped C2 spline through 4 points, at rest at t = 0 s and at
# the last point from t = 12 s on), generator Eq. (13); z1_position_waypoints_eq20.yaml
# is the same task with the other generator. The path runs about 1 m ahead, beyond the
# arm's reach from the start, so the platform must drive, then stop at the end point.
name: z1_position_waypoints_eq13
robot:
  base: {wheel_radius: 0.1, half_axle: 0.25}   # the base of robots/z1_diffdrive.urdf
  arm: z1                                   # example-robot-data catalogue name
  mount: {xyz: [0.25, 0.0, 0.25], rpy: [0.0, 0.0, 0.0]}
platform:
  type: differential_drive
  wheels: [phi_1, phi_2]
task:
  type: position
  frame: gripperStator
  components: [x, y, z]
reference:
  type: waypoints
  points: [[0.6175, 0.0500, 0.7093], [1.0175, 0.3000, 0.6093], [1.3175, 0.1000, 0.7593], [1.5175, -0.2000, 0.7093]]
  times: [0.0, 4.0, 8.0, 12.0]
  interpolation: spline
generator:
  type: eq13
  gains: {Ll: 1.0, Lv: 2.0, Lc: 3.0}
initial_state:
  q: {x_c: 0.0, y_c: 0.0, theta: 0.0, joint1: 0, joint2: 1.2, joint3: -1.0, joint4: -0.3, joint5: 0, joint6: 0}
simulation:
  duration: 20.0
  dt: 0.01
  integrator: rk4
metrics:
  tracking_threshold: 1.0e-4
