# Unitree Z1 (6 joints, gripper locked closed) on a differential-drive base, 3-D position task, generator Eq. (20).
# The same task as z1_position_eq13.yaml except the generator (for comparison).
# The tool starts 0.57 m from a circle of radius 0.1 m in a tilted plane, within the
# arm's reach once the platform has moved: the platform helps while the error is
# large, then stops under Eq. (20) (gamma = 0.5) while it keeps moving under Eq. (13).
name: z1_position_eq20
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
  type: circle
  center: [0.8675, 0.2000, 0.6593]
  radius: 0.1
  angular_rate: 0.5
  axes: [[1.0, 0.0, 0.0], [0.0, 0.8, 0.6]]
generator:
  type: eq20
  gains: {Ll: 1.0, Lv: 2.0, Lc: 3.0}
  gamma: 0.5
initial_state:
  # joint3 starts at -1.4 (was -1.0, 1.0 rad from its upper limit 0): from -1.0 the
  # plan runs joint3 into that limit and the platform moves until 17 s.
  q: {x_c: 0.0, y_c: 0.0, theta: 0.0, joint1: 0, joint2: 1.2, joint3: -1.4, joint4: -0.3, joint5: 0, joint6: 0}
simulation:
  duration: 20.0
  dt: 0.01
  integrator: rk4
metrics:
  tracking_threshold: 1.0e-4
