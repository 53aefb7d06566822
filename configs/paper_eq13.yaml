# The paper's numerical example (Pajak 2015, Section 4) with the vibration-reducing
# pseudo-inverse generator of Eq. (13) (no null-space term): differential drive + SCARA arm tracking a circle.
name: paper_eq13
robot:
  urdf: ../robots/unicycle_scara.urdf
platform:
  type: differential_drive
  wheels: [phi_1, phi_2]      # right, left: theta' = r/(2a) (phi_1' - phi_2')
  wheel_radius: 0.075         # r [m]
  half_axle: 0.3              # a [m]
task:
  type: position
  frame: ee
  components: [x, y]          # planar task, orientation ignored
reference:
  type: circle                # d(t) = (4.0 + 0.4 cos t, 3.0 + 0.4 sin t)
  center: [4.0, 3.0]
  radius: 0.4
  angular_rate: 1.0
generator:
  type: eq13
  gains: {Ll: 1.0, Lv: 2.0, Lc: 3.0}
  damping: 0.0
initial_state:
  q: {x_c: 0.0, y_c: 0.0, theta: pi/2, phi_1: 0.0, phi_2: 0.0, q_1: pi/4, q_2: -pi/4}
simulation:
  duration: 30.0
  dt: 0.01
  integrator: rk4
limits:
  enabled: false              # the paper's plan has no joint limits (robots/unicycle_scara.urdf)
