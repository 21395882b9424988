# Test 1 of Bonilla et al., Section 5.1: unconstrained tracking of a Lissajous curve.
# Every value below is the paper's except where a comment says the paper leaves it open.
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
    task_position: [0.45, -0.45]        # x(0) (m)
    elbow: negative                     # sign of q2 in the inverse kinematics (paper: open; see README)
    joint_velocity: [0.0, 0.0]          # q̇(0) (rad/s)

environment:
  type: free                            # no contact: f_e ≡ 0

path:
  type: lissajous                       # eq. (39)
  center: [0.35, -0.4]                  # x_o (m)
  amplitude: 0.25                       # ρ (m)
  frequencies: [3.0, 2.0]               # ω_a, ω_b (rad/s)

controller:
  potential: pd                         # U_P = ½ ξ̃ᵀ K_P ξ̃ (Remark 1, eq. 34)
  proportional_gain: [15000.0, 15000.0] # K_P (N/m), diagonal
  derivative_gain: [2000.0, 2000.0]     # K_D (N s/m), diagonal; condition (20): min K_D > max M_d
  impedance:
    inertia: [2.0, 2.0]                 # M_d (kg), diagonal
  adaptation:
    dynamic_gain: [2000.0, 0.007, 0.8, 200.0, 1.5]   # Γ_d, diagonal
    kinematic_gain: [1.2, 1.2]                       # Γ_k, diagonal
    kinematic_filter_weight: [50.0, 50.0]            # Λ_k, diagonal
  kinematic_filter_cutoff: 10.0         # λ (rad/s) of z and W_k, eq. (5)
  acceleration_source: filtered         # α = s/(λ_a s + 1) q̇ (Section 5.1); or: exact
  acceleration_filter_time_constant: 0.016666666666666666  # λ_a = 1/60 (s)
  initial_estimates:
    kinematic: [0.5, 0.6]               # θ̂k(0) (m)
    dynamic: [2.0, 0.15, 0.15, 30.0, 1.0]  # θ̂d(0)

simulation:
  duration: 20.0                        # s (paper: open; the Lissajous repeats every 2π s)
  time_step: 1.0e-4                     # RK4 step h (s) (paper: open; see README)

output:
  decimation: 10                        # log every 10th step
  compression: 0                        # deflate level 0-9 (0: none, the fastest; see README)

verdict:                                # what "works" means for this run (docs/scenario.md)
  max_rms_tracking_error_last_quarter: 0.005  # x̃ ≤ 5 mm once adapted: measured 0.3-1.7 mm here; the drifting digital runs are 22-121 mm
  max_saturation_fraction: 0.05         # ≤ 5 % of the time: the start saturates 0-0.2 %; a chattering law saturates 59-99 %
