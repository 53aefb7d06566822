# Unitree Z1 (6 joints, gripper locked closed) on a car-like base (platform type car_like,
# class (1,1): steering delta, driven rear wheels phi_1, phi_2), 6-D pose task of
# gripperStator, generator Eq. (13); z1_car_like_pose_eq20.yaml is the same task with the other
# generator. Robot: mmplan mount z1 --base car_like -o robots/z1_car_like.urdf.
# The car starts steered at delta = 0.3 rad; the tool starts 0.48 m from a circle of radius
# 0.08 m in a tilted plane while the orientation turns from roll-pitch-yaw (0, -0.1, 0) to
# (0.2, 0.1, 0.3) between 2 s and 10 s (the task of z1_mecanum_pose_eq20.yaml). gamma = 0.1:
# with two platform degrees of freedom the base needs the stronger damping to stop by 14 s.
name: z1_car_like_pose_eq13
robot:
  urdf: ../robots/z1_car_like.urdf
platform:
  type: car_like
task:
  type: pose
  frame: gripperStator
reference:
  type: pose
  position:
    type: circle
    center: [0.8675, 0.2000, 0.6593]
    radius: 0.08
    angular_rate: 0.5
    axes: [[1.0, 0.0, 0.0], [0.0, 0.8, 0.6]]
  orientation:
    type: slerp
    start_rpy: [0.0, -0.1, 0.0]
    end_rpy: [0.2, 0.1, 0.3]
    start_time: 2.0
    duration: 8.0
    timing: quintic
generator:
  type: eq13
  gains: {Ll: 1.0, Lv: 2.0, Lc: 3.0}
  gamma: 0.1
initial_state:
  q: {x_c: 0.0, y_c: 0.0, theta: 0.0, delta: 0.3, joint1: 0, joint2: 1.2, joint3: -1.0, joint4: -0.3, joint5: 0, joint6: 0}
simulation:
  duration: 20.0
  dt: 0.01
  integrator: rk4
metrics:
  tracking_threshold: 1.0e-4
limits:
  # Keep 0.3 rad from every end of range: without limits this plan drove joint3 to -3.6
  # rad (its URDF range is [-2.88, 0]); held at the bound itself, the base still moves at
  # 14 s, with the margin it stops by then.
  margin: 0.3
