# Unitree Z1 (6 joints, gripper locked closed) on a four-wheel skid-steer base (platform
# type differential_drive, wheels grouped by side), 3-D position task, generator Eq. (20).
# Robot: mmplan mount z1 --base skid_steer -o robots/z1_skid_steer.urdf. Both wheels of a
# side turn together; the base does not slide sideways at its centre (the wheels skid
# sideways while it turns). The task of z1_position_eq20.yaml.
name: z1_skid_steer_position_eq20
robot:
  urdf: ../robots/z1_skid_steer.urdf        # mmplan mount z1 --base skid_steer -o robots/z1_skid_steer.urdf
platform:
  type: differential_drive
  wheels: {right: [phi_2, phi_4], left: [phi_1, phi_3]}   # detected the same when omitted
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
  q: {x_c: 0.0, y_c: 0.0, theta: 0.0, joint1: 0, joint2: 1.2, joint3: -1.4, joint4: -0.3, joint5: 0, joint6: 0}
simulation:
  duration: 20.0
  dt: 0.01
  integrator: rk4
metrics:
  tracking_threshold: 1.0e-4
