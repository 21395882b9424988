# Baseline for Test 2 (Section 5.2, unilateral ring): the known-model ideal. The same law with
# the true parameters of Table 1 and no adaptation (Γ_d = 0, Γ_k = 0): what the controller does
# when the model is exact, apart from the friction the controller never models. Everything else
# is configs/paper/test2_ring_contact.yaml.
arm:
  model: planar2r                       # 2-DOF direct-drive arm of Table 1 (q = 0 hangs down)
  kinematic_parameters: [0.45, 0.45]    # θk = [l1, l2] (m), Table 1
  dynamic_parameters: [2.351, 0.084, 0.102, 38.465, 1.825]  # θd (N m s²/rad ×3, N m ×2), Table 1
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
    dynamic_gain: [0.0, 0.0, 0.0, 0.0, 0.0]          # Γ_d = 0: θ̂d frozen
    kinematic_gain: [0.0, 0.0]                       # Γ_k = 0: θ̂k frozen
    kinematic_filter_weight: [50.0, 50.0]            # Λ_k, diagonal, as Test 1
  kinematic_filter_cutoff: 10.0         # λ (rad/s) of z and W_k, eq. (5), as Test 1
  acceleration_source: filtered         # α = s/(λ_a s + 1) q̇ (Section 5.1); or: exact
  acceleration_filter_time_constant: 0.016666666666666666  # λ_a = 1/60 (s), as Test 1
  initial_estimates:
    kinematic: [0.45, 0.45]             # θ̂k = the true θ (Table 1), held
    dynamic: [2.351, 0.084, 0.102, 38.465, 1.825]  # θ̂d = the true θ (Table 1), held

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
