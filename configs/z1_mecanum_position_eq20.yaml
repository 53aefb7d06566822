# Unitree Z1 (6 joints, gripper locked closed) on a four-wheel mecanum base (platform type
# omnidirectional, class (3,0)), 3-D position task, generator Eq. (20); z1_mecanum_position_eq13.yaml is the
# same task with the other generator. Robot: mmplan mount z1 --base mecanum -o
# robots/z1_mecanum.urdf (rollers at -pi/4 sign(x y); radius and wheel positions read from
# the URDF). The tool starts 0.49 m from a circle of radius 0.1 m in a tilted plane (the
# task of z1_position_eq20.yaml): the base helps while the error is large. Under Eq. (20)
# joint3 then sits on its upper bound and the base does not stop (README, "Shipped task
# files": from joint3 = -1.4 it stops at 13.3 s); under Eq. (13) it keeps moving.
name: z1_mecanum_position_eq20
robot:
  urdf: ../robots/z1_mecanum.urdf           # mmplan mount z1 --base mecanum -o robots/z1_mecanum.urdf
platform:
  type: omnidirectional         # wheels phi_1..phi_4, r and positions from the URDF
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
  q: {x_c: 0.0, y_c: 0.0, theta: 0.0, joint1: 0, joint2: 1.2, joint3: -1.0, joint4: -0.3, joint5: 0, joint6: 0}
simulation:
  duration: 20.0
  dt: 0.01
  integrator: rk4
metrics:
  tracking_threshold: 1.0e-4
