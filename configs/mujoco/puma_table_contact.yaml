# The PUMA 560 pressing on a table (configs/puma/test2_table_contact.yaml) on a MuJoCo plant: the
# arm as a MuJoCo model (puma560_3dof.xml, whose link 3 inertia differs from the URDF's: see that
# file), the table as a MuJoCo plane that the tip's sphere touches, MuJoCo's contact set to the
# table's k_e = 5000 N/m (docs/mujoco.md, "Contact"). The controller models the URDF's arm, as in
# the spring-model scenario; it is the sampled one, reading its sensors under the torque it holds,
# at every RK4 step (T_s = h = 0.1 ms, ideal sensors).
arm:
  model: serial                         # a chain read from a URDF (docs/arms.md)
  description:
    urdf: ../arms/puma560_3dof.urdf     # relative to this file: the controller's model
    split_axes: true                    # θk = [a2, d3, a3, d4]: one length per offset component
    gravity: [0.0, 0.0, -9.81]          # g (m/s²): z up along the waist axis
  torque_limits: [1000.0, 1000.0, 1000.0]  # T (N m): the model gives none; never reached here
  saturate_torque: false
  initial:
    joint_position: [0.4, -0.5, 0.8]    # q(0) (rad): upper arm 0.5 rad below level, forearm up; |det J| > 0.02
    joint_velocity: [0.0, 0.0, 0.0]     # q̇(0) (rad/s)

plant:
  type: mujoco
  model: puma560_3dof.xml               # relative to this file

environment:
  type: plane                           # a table: a flat surface bounding a half-space
  point: [0.3078, -0.0328, 0.2115]      # a point of its surface (m): through x(q(0)), 0.1 mm off
  normal: [0.0, 0.0, -1.0]              # n, from free space into the table: free space above
  stiffness: 5000.0                     # k_e (N/m), Test 2's ring
  damping: 0.0                          # surface damping (N s/m)
  law: unilateral                       # the table only pushes

path:
  type: circle3                         # x_d = x_o + ρ (u cos(φ_0 − ωt) + v sin(φ_0 − ωt))
  center: [0.2278, -0.0328, 0.1815]     # x_o (m): x_d(0) = x_o + ρ u lies 3 cm under x(q(0))
  axis_u: [1.0, 0.0, 0.0]               # u: a horizontal circle
  axis_v: [0.0, 1.0, 0.0]               # v
  radius: 0.08                          # ρ (m)
  angular_velocity: 0.7853981633974483  # ω = π/4 (rad/s): 8 s a revolution, Test 2's
  start_angle: 0.0                      # φ_0 (rad)

controller:
  potential: pd
  proportional_gain: [15000.0, 15000.0, 15000.0]  # K_P (N/m), Test 1's
  derivative_gain: [2000.0, 2000.0, 2000.0]       # K_D (N s/m); condition (20): 2000 > max M_d = 2
  impedance:
    inertia: [2.0, 2.0, 2.0]            # M_d (kg), Test 2's
    damping: [50.0, 50.0, 50.0]         # B_d (N s/m); condition (12): 50 ≥ sqrt(4·150·2) = 34.6
    stiffness: [150.0, 150.0, 150.0]    # K_d (N/m), Test 2's
  adaptation:
    # Γ_d: 0.5 for every θd (θd spans 0.004 to 37; a larger gain on the gravity terms θd14-θd17
    # is the obvious tuning, left for a sweep)
    dynamic_gain: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5]
    # Γ_k: a tenth of Test 1's. On a horizontal circle pressed on the table the four lengths are not
    # identifiable and the contact term drives θ̂k; with Test 1's 5.0 Ĵ turns singular at t = 20.2 s
    kinematic_gain: [0.5, 0.5, 0.5, 0.5]
    kinematic_filter_weight: [50.0, 50.0, 50.0]  # Λ_k, Test 1's
  kinematic_filter_cutoff: 10.0         # λ (rad/s), Test 1's
  acceleration_source: filtered         # α = s/(λ_a s + 1) q̇, as Section 5.1
  sample_period: 1.0e-4                 # T_s = h: a sample at every RK4 step
  acceleration_filter_time_constant: 0.016666666666666666  # λ_a = 1/60 s
  initial_estimates:
    kinematic: [0.4618, 0.18, 0.0503, 0.4618]   # θ̂k(0): every length 3 cm long
    # θ̂d(0) = 0.8 θd, rounded to 4 decimals: M̂0 = 0.8 M is positive definite at every q
    dynamic: [2.0059, 0.6407, -0.1238, -0.0088, -0.0057, -0.019, -0.5523, -0.1089, -0.003, 1.673, 0.0088, -0.3025, 0.2745, 29.7878, -0.8193, 0.1991, -6.8729]

simulation:
  duration: 24.0                        # s: three revolutions, as Test 2
  time_step: 1.0e-4                     # RK4 step h (s)

output:
  decimation: 10                        # log every 10th step (1 ms)
