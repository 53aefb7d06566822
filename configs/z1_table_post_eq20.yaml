# Unitree Z1 on a differential-drive base tracing the circle of z1_position_eq20.yaml
# over a table, next to a post: the collision limit's obstacle example.
# The table is a solid box (floor to its top at z = 0.40 m, front edge at x = 0.55 m),
# the tool's circle 0.2 m above it; the post (radius 0.04 m) stands beside the base's
# path. The base drives up to the table (its body comes within 24 mm of the edge, the rows of
# base_link and the table in force), the arm reaches over the edge with the rows of its
# links keeping 20 mm from the table, and the post stays clear of the base.
name: z1_table_post_eq20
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
obstacles:
  - {name: table, type: box, size: [0.6, 0.8, 0.4], xyz: [0.85, 0.2, 0.2]}
  - {name: post, type: cylinder, radius: 0.04, length: 1.2, xyz: [0.55, -0.35, 0.6]}
