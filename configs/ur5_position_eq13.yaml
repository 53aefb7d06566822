# Universal Robots UR5 (6 joints) on a differential-drive base, 3-D position task, generator Eq. (13).
# The same task as ur5_position_eq20.yaml except the generator (for comparison).
# The tool starts 0.49 m from a circle of radius 0.1 m in a tilted plane, within the
# arm's reach once the platform has moved: the platform helps while the error is
# large, then stops under Eq. (20) (gamma = 0.5) while it keeps moving under Eq. (13).
name: ur5_position_eq13
robot:
  base: {wheel_radius: 0.1, half_axle: 0.25}   # the base of robots/ur5_diffdrive.urdf
  arm: ur5                                   # example-robot-data catalogue name
  mount: {xyz: [0.25, 0.0, 0.25], rpy: [0.0, 0.0, 0.0]}
platform:
  type: differential_drive
  wheels: [phi_1, phi_2]
task:
  type: position
  frame: tool0
  components: [x, y, z]
reference:
  type: circle
  center: [1.2257, 0.3092, 0.4899]
  radius: 0.1
  angular_rate: 0.5
  axes: [[1.0, 0.0, 0.0], [0.0, 0.8, 0.6]]
generator:
  type: eq13
  gains: {Ll: 1.0, Lv: 2.0, Lc: 3.0}
initial_state:
  q: {x_c: 0.0, y_c: 0.0, theta: 0.0, shoulder_pan_joint: 0, shoulder_lift_joint: -1.2, elbow_joint: 1.5, wrist_1_joint: -1.9, wrist_2_joint: -1.57, wrist_3_joint: 0}
simulation:
  duration: 20.0
  dt: 0.01
  integrator: rk4
metrics:
  tracking_threshold: 1.0e-4
