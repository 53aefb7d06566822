# Unitree Z1 (6 joints, gripper locked closed) on an Ackermann-steered car (platform type
# car_like with steering: [delta_l, delta_r]: each front wheel spins under its own hinge,
# the hinges tied by the Ackermann condition), 3-D position task, generator Eq. (20).
# Robot: mmplan mount z1 --base ackermann -o robots/z1_ackermann.urdf. The car starts
# steered (delta_l = 0.3 rad, delta_r on the Ackermann condition), so it drives an arc;
# the task of z1_car_like_position_eq20.yaml.
name: z1_ackermann_position_eq20
robot:
  urdf: ../robots/z1_ackermann.urdf         # mmplan mount z1 --base ackermann -o robots/z1_ackermann.urdf
platform:
  type: car_like
  steering: [delta_l, delta_r]  # left, right hinge; front wheels phi_3, phi_4 under them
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
  q: {x_c: 0.0, y_c: 0.0, theta: 0.0, delta_l: 0.3, delta_r: 0.24115219106270502, joint1: 0, joint2: 1.2, joint3: -1.4, joint4: -0.3, joint5: 0, joint6: 0}
simulation:
  duration: 20.0
  dt: 0.01
  integrator: rk4
metrics:
  tracking_threshold: 1.0e-4
