# Unitree Z1 (6 joints, gripper locked closed) on an Ackermann-steered car (platform type
# car_like with steering: [delta_l, delta_r]), 3-D position task, generator Eq. (20) with
# the steering objective: the tool follows a path that turns left by 90 degrees (1.5 m
# straight ahead, a quarter circle of radius 2 m, 1.5 m along y; a clamped C2 spline, at
# rest at t = 0 s and at the last point from t = 26 s on), far beyond the arm's reach, so
# the car must drive and steer round the corner. Robot: mmplan mount z1 --base ackermann
# -o robots/z1_ackermann.urdf. The car starts straight (delta_l = delta_r = 0) with the
# tool at the path's first point; the steering objective turns both hinges toward the
# pure-pursuit curvature of the reference (they stay on the Ackermann condition).
name: z1_ackermann_turn_eq20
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
  type: waypoints
  points: [[0.4749, 0.0, 0.8605], [1.9749, 0.0, 0.8605], [2.9749, 0.2679, 0.8605], [3.7070, 1.0, 0.8605], [3.9749, 2.0, 0.8605], [3.9749, 3.5, 0.8605]]
  times: [0.0, 8.0, 12.0, 16.0, 20.0, 26.0]
  interpolation: spline
generator:
  type: eq20
  gains: {Ll: 1.0, Lv: 2.0, Lc: 3.0}
  gamma: 0.5
  objectives:
    - type: manipulability
    - type: platform_damping
    - type: steering            # pure pursuit of the reference (the default list, written out)
initial_state:
  q: {x_c: 0.0, y_c: 0.0, theta: 0.0, delta_l: 0.0, delta_r: 0.0, joint1: 0, joint2: 1.2, joint3: -1.4, joint4: -0.3, joint5: 0, joint6: 0}
simulation:
  duration: 32.0
  dt: 0.01
  integrator: rk4
metrics:
  tracking_threshold: 1.0e-3
