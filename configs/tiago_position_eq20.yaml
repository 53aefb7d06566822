# PAL TIAGo (example-robot-data, no hand): a whole mobile manipulator whose wheels are
# URDF joints. mmplan adds x_c, y_c, theta at its root (planar_root) and detects the
# wheels (continuous joints whose link carries a cylinder; r and a read from the URDF).
# Arm coordinates: torso lift (prismatic) and the 7 arm joints; head locked.
# 3-D position task of arm_tool_link, generator Eq. (20); tiago_position_eq13.yaml is
# the same task with the other generator. The tool starts 0.49 m from a circle of
# radius 0.1 m in a tilted plane.
name: tiago_position_eq20
robot:
  urdf: tiago                       # example-robot-data catalogue name (or a URDF path)
  planar_root: true
  locked_joints: {head_1_joint: 0.0, head_2_joint: 0.0}
platform:
  type: differential_drive          # wheels, wheel_radius, half_axle: from the URDF
task:
  type: position
  frame: arm_tool_link
  components: [x, y, z]
reference:
  type: circle
  center: [1.0122, 0.1998, 0.8713]
  radius: 0.1
  angular_rate: 0.5
  axes: [[1.0, 0.0, 0.0], [0.0, 0.8, 0.6]]
generator:
  type: eq20
  gains: {Ll: 1.0, Lv: 2.0, Lc: 3.0}
  # 2.0 (was 0.5): with joint limits the manipulability gradient drives arm_4..6 into
  # their ranges' ends and the torso (0.07 m/s) saturates; weaker platform damping lets
  # the base settle first, and the platform stops at 14 s instead of 18.7 s.
  gamma: 2.0
initial_state:
  q: {torso_lift_joint: 0.15, arm_1_joint: 0.8, arm_2_joint: 0.3, arm_3_joint: -1.5, arm_4_joint: 1.6, arm_5_joint: -1.5, arm_6_joint: 0.5, arm_7_joint: 0.0}
simulation:
  duration: 20.0
  dt: 0.01
  integrator: rk4
metrics:
  tracking_threshold: 1.0e-4
collision:
  # The hulls of arm_5_link and of the wrist (arm_tool_link, wrist_ft_link) are 4.5 and
  # 5.5 mm apart at the initial state, below the default 10 mm: a 3 mm margin between
  # TIAGo's own links keeps those pairs checked. torso_fixed_column_link and arm_1_link
  # stay checked too (their meshes overlap once torso_lift_joint is below about 0.15 m):
  # the constraint keeps the torso up rather than an SRDF disabling a pair that can
  # really touch.
  self_security_distance: 0.003
