# Franka Emika Panda (7 joints, fingers locked open) on a differential-drive base, 3-D position task, generator Eq. (20).
# The same task as panda_position_eq13.yaml except the generator (for comparison).
# The tool starts 0.49 m from a circle of radius 0.1 m in a tilted plane, within the
# arm's reach once the platform has moved: the platform helps while the error is
# large, then stops under Eq. (20) (gamma = 0.5) while it keeps moving under Eq. (13).
name: panda_position_eq20
robot:
  base: {wheel_radius: 0.1, half_axle: 0.25}   # the base of robots/panda_diffdrive.urdf
  arm: panda                                   # example-robot-data catalogue name
  mount: {xyz: [0.25, 0.0, 0.25], rpy: [0.0, 0.0, 0.0]}
platform:
  type: differential_drive
  wheels: [phi_1, phi_2]
task:
  type: position
  frame: panda_hand_tcp
  components: [x, y, z]
reference:
  type: circle
  center: [1.0854, 0.2000, 0.6910]
  radius: 0.1
  angular_rate: 0.5
  axes: [[1.0, 0.0, 0.0], [0.0, 0.8, 0.6]]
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
