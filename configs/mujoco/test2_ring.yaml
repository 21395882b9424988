# Test 2 of Bonilla et al. (configs/paper/test2_physical_arm.yaml, the ring as printed) on a MuJoCo
# plant: the arm as a MuJoCo model (paper_2r.xml), the ring as a polygon of capsules that the
# tip's sphere touches, MuJoCo's contact set to the ring's k_e = 5000 N/m (docs/mujoco.md,
# "Contact"). MuJoCo's contact force depends on the torque that acts, so the controller is the
# sampled one, reading its sensors under the torque it holds, at every RK4 step (T_s = h = 50 µs,
# ideal sensors); docs/mujoco.md compares it with the spring model under the same controller.
arm:
  model: planar2r                       # 2-DOF direct-drive arm of Table 1 (q = 0 hangs down)
  # The physical description of Reyes and Kelly's direct-drive arm (Reyes and Kelly,
  # Mechatronics 11 (2001) 267-282; Kelly, Santibáñez and Loría, Control of Robot Manipulators in
  # Joint Space, Springer 2005), from which θk and θd are derived (docs/model.md): θd =
  # [2.3516, 0.0838, 0.1019, 38.4658, 1.8270] against Table 1's [2.351, 0.084, 0.102, 38.465,
  # 1.825], within 0.0025 (the published values are rounded; see docs/model.md).
  physical:
    link_lengths: [0.45, 0.45]          # l1, l2 (m)
    link_masses: [23.902, 3.880]        # m1, m2 (kg)
    centers_of_mass: [0.091, 0.048]     # lc1, lc2 (m), from joint i along link i
    link_inertias: [1.266, 0.093]       # I1, I2 (kg m²), about each centre of mass
    gravity: 9.81                       # g (m/s²)
    payload:                            # at the tip: none here; the Monte Carlo sweeps draw it
      mass: 0.0                         # m_p (kg)
      inertia: 0.0                      # I_p (kg m²) about the tip; 0: a point mass
  friction:                             # unmodelled dynamics, acts on the plant only (Section 5)
    enabled: true
    viscous: [2.288, 0.175]             # f_v (N m s/rad)
    coulomb_positive: [7.17, 1.734]     # f_c for q̇ > 0 (N m)
    coulomb_negative: [8.049, 1.734]    # f_c for q̇ < 0 (N m)
  torque_limits: [150.0, 15.0]          # T1, T2 (N m), Section 5
  saturate_torque: true                 # clip τ to ±T before the plant (the paper does not say)
  initial:
    task_position: [0.5, -0.64]         # x(0) (m), Section 5.2
    elbow: negative                     # sign of q2 in the inverse kinematics (paper: open; see README)
    joint_velocity: [0.0, 0.0]          # q̇(0) (rad/s)

plant:
  type: mujoco
  model: paper_2r.xml                   # relative to this file's folder

environment:
  type: ring                            # eqs. (42)-(43)
  center: [0.5, -0.4]                   # x_o (m), the centre of the desired circle
  radius: 0.24                          # ρ_e (m), ring surface measured from x_o
  stiffness: 5000.0                     # k_e (N/m)
  damping: 0.0                          # surface damping (N s/m); the paper has none
  law: unilateral                       # the ring only pushes (eq. 42 as printed is bilateral)

path:
  type: circle                          # eq. (41): x_d = x_o + ρ [cos ωt, -sin ωt]
  center: [0.5, -0.4]                   # x_o (m)
  radius: 0.25                          # ρ (m)
  angular_velocity: 0.7853981633974483  # ω = π/4 (rad/s): 8 s a revolution

controller:
  potential: pd                         # U_P = ½ ξ̃ᵀ K_P ξ̃ (Remark 1, eq. 34)
  proportional_gain: [15000.0, 15000.0] # K_P (N/m), diagonal, as Test 1
  derivative_gain: [2000.0, 2000.0]     # K_D (N s/m), diagonal; condition (20): min K_D > max M_d
  impedance:
    inertia: [2.0, 2.0]                 # M_d (kg), diagonal, as Test 1
    damping: [50.0, 50.0]               # B_d (N s/m), diagonal; condition (12): b ≥ sqrt(4 k m)
    stiffness: [150.0, 150.0]           # K_d (N/m), diagonal
  adaptation:
    dynamic_gain: [30000.0, 0.1, 5.0, 500.0, 2.5]    # Γ_d, diagonal
    kinematic_gain: [5.0, 5.0]                       # Γ_k, diagonal
    kinematic_filter_weight: [50.0, 50.0]            # Λ_k, diagonal, as Test 1
  kinematic_filter_cutoff: 10.0         # λ (rad/s) of z and W_k, eq. (5), as Test 1
  acceleration_source: filtered         # α = s/(λ_a s + 1) q̇ (Section 5.1); or: exact
  sample_period: 5.0e-5                 # T_s = h: a sample at every RK4 step
  acceleration_filter_time_constant: 0.016666666666666666  # λ_a = 1/60 (s), as Test 1
  initial_estimates:
    kinematic: [0.5, 0.6]               # θ̂k(0) (m), as Test 1
    dynamic: [2.0, 0.15, 0.15, 30.0, 1.0]  # θ̂d(0), as Test 1

simulation:
  duration: 24.0                        # s: three revolutions of 8 s (paper: open)
  time_step: 5.0e-5                     # RK4 step h (s) (paper: open; halving it moves no metric by 0.1%, see README)

output:
  decimation: 20                        # log every 20th step (1 ms)
  compression: 0                        # deflate level 0-9 (0: none, the fastest; see README)

verdict:                                # what "works" means for this run (docs/scenario.md)
  max_rms_impedance_error_last_quarter: 0.005  # ξ̃ ≤ 5 mm once adapted: measured 0.8-1.0 mm here (x̃ is ~10 mm by design: x_d is beyond the ring)
  max_saturation_fraction: 0.05         # ≤ 5 % of the time: measured 0-0.2 %; the heavy-payload runs saturate 13-55 %
  min_contact_fraction: 0.9             # in contact ≥ 90 % of the time: measured 95-100 %; a run that bounces off the ring is not Test 2
