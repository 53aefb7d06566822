# UFACTORY xArm7 (7 joints) on a differential-drive base, 3-D position task, generator Eq. (20).
# The same task as xarm7_position_eq13.yaml except the generator (for comparison).
# The tool starts 0.49 m from a circle of radius 0.1 m in a tilted plane, within the
# arm's reach once the platform has moved: the platform helps while the error is
# large, then stops under Eq. (20) (gamma = 0.5) while it keeps moving under Eq. (13).
name: xarm7_position_eq20
robot:
  base: {wheel_radius: 0.1, half_axle: 0.25}   # the base of robots/xarm7_diffdrive.urdf
  arm: xarm7                                   # example-robot-data catalogue name
  mount: {xyz: [0.25, 0.0, 0.25], rpy: [0.0, 0.0, 0.0]}
platform:
  type: differential_drive
  wheels: [phi_1, phi_2]
task:
  type: position
  frame: link_eef
  components: [x, y, z]
reference:
  type: circle
  center: [0.9800, 0.2000, 0.5791]
  radius: 0.1
  angular_rate: 0.5
  axes: [[1.0, 0.0, 0.0], [0.0, 0.8, 0.6]]
generator:
  type: eq20
  gains: {Ll: 1.0, Lv: 2.0, Lc: 3.0}
  gamma: 0.5
initial_state:
  q: {x_c: 0.0, y_c: 0.0, theta: 0.0, joint1: 0, joint2: -0.3, joint3: 0, joint4: 0.8, joint5: 0, joint6: 1.1, joint7: 0}
simulation:
  duration: 20.0
  dt: 0.01
  integrator: rk4
metrics:
  tracking_threshold: 1.0e-4
