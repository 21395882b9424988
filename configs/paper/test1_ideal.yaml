# Test 1 of Bonilla et al. (Section 5.1) under the assumptions of the stability proof: exact joint
# acceleration, exact kinematics (θ̂k(0) = θk, Γ_k = 0), no friction, no torque saturation, free
# space. Along such a run V of eq. (31) must not increase (eq. 32). Γ_d is smaller than the
# paper's so that the estimates move slowly; it is not from the paper.
arm:
  model: planar2r                       # 2-DOF direct-drive arm of Table 1 (q = 0 hangs down)
  kinematic_parameters: [0.45, 0.45]    # θk = [l1, l2] (m), Table 1
  dynamic_parameters: [2.351, 0.084, 0.102, 38.465, 1.825]  # θd (N m s²/rad ×3, N m ×2), Table 1
  friction:                             # the proof has no unmodelled dynamics
    enabled: false
  torque_limits: [150.0, 15.0]          # T1, T2 (N m), Section 5 (not applied here)
  saturate_torque: false                # the proof assumes τ is applied unclipped
  initial:
    task_position: [0.45, -0.45]        # x(0) (m)
    elbow: negative                     # sign of q2 in the inverse kinematics (as Test 1)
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
    dynamic_gain: [2.0, 0.00007, 0.008, 2.0, 0.015]  # Γ_d: Test 1's /100 (θd1 /1000), so M − M̂ + M̂0 stays PD
    kinematic_gain: [0.0, 0.0]                       # Γ_k = 0: θ̂k stays at the true θk
    kinematic_filter_weight: [50.0, 50.0]            # Λ_k, diagonal
  kinematic_filter_cutoff: 10.0         # λ (rad/s) of z and W_k, eq. (5)
  acceleration_source: exact            # the plant's q̈, as the proof assumes
  initial_estimates:
    kinematic: [0.45, 0.45]             # θ̂k(0) = θk (m)
    dynamic: [2.0, 0.15, 0.15, 30.0, 1.0]  # θ̂d(0), as Test 1

simulation:
  duration: 10.0                        # s
  time_step: 1.0e-4                     # RK4 step h (s)

output:
  decimation: 10                        # log every 10th step
  compression: 0                        # deflate level 0-9 (0: none, the fastest; see README)

verdict:                                # what "works" means for this run (docs/scenario.md)
  max_rms_tracking_error_last_quarter: 0.005  # x̃ ≤ 5 mm once adapted: measured 0.3-1.7 mm here; the drifting digital runs are 22-121 mm
  max_saturation_fraction: 0.05         # ≤ 5 % of the time: the start saturates 0-0.2 %; a chattering law saturates 59-99 %
