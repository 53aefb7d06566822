# Unitree Z1 (6 joints, gripper locked closed) on a car-like base (platform type car_like,
# class (1,1): steering delta, driven rear wheels phi_1, phi_2), 3-D position task,
# generator Eq. (13); z1_car_like_position_eq20.yaml is the same task with the other generator. Robot: mmplan
# mount z1 --base car_like -o robots/z1_car_like.urdf (steering range +-0.6 rad from the
# URDF's limits). The car starts steered at delta = 0.3 rad, so it drives an arc; the tool
# starts 0.49 m from a circle of radius 0.1 m in a tilted plane (the task of
# z1_position_eq20.yaml): the base helps while the error is large, then stops under
# Eq. (20) while it keeps moving under Eq. (13).
name: z1_car_like_position_eq13
robot:
  urdf: ../robots/z1_car_like.urdf          # mmplan mount z1 --base car_like -o robots/z1_car_like.urdf
platform:
  type: car_like                # steering delta, rear wheels phi_1, phi_2: from the URDF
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
  type: eq13
  gains: {Ll: 1.0, Lv: 2.0, Lc: 3.0}
initial_state:
  q: {x_c: 0.0, y_c: 0.0, theta: 0.0, delta: 0.3, joint1: 0, joint2: 1.2, joint3: -1.0, joint4: -0.3, joint5: 0, joint6: 0}
simulation:
  duration: 20.0
  dt: 0.01
  integrator: rk4
metrics:
  tracking_threshold: 1.0e-4
