# Digital Test 1 at 1 kHz with realistic sensors (configs/digital/test1_1khz.yaml) and the
# remedy for its free-space drift: a small desired stiffness and damping. With the paper's
# K_d = B_d = 0, F(s) = 1/(M_d s²) integrates the force sensor's noise twice and x_fe wanders off
# (RMS x̃ over the last quarter 77 mm at 1 ms, median of ten seeds); with K_d = 1000 N/m,
# F(s) = 1/(M_d s² + B_d s + K_d) is a low pass of DC gain 1 mm/N, so the noise (σ = 0.06 N)
# moves x_fe by micrometres and a bias b by b/K_d only (docs/digital-controller.md, "Free space
# with a noisy force sensor"; measured with scripts/free-space-drift). Everything else is
# test1_1khz.yaml.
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
    stiffness: [1000.0, 1000.0]         # K_d (N/m): the arm yields 1 mm per newton of f_e
    damping: [90.0, 90.0]               # B_d (N s/m): condition (12), b ≥ sqrt(4 k m) = 89.4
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
  sample_period: 0.001                  # T_s (s): the controller runs at 1 kHz
  sample_delay: 0                       # samples of computation delay

sensors:
  # A 20-bit absolute encoder (1048576 counts/rev, a common resolution of current servo-drive
  # encoders) on each joint; the velocity is its backward difference over T_s, as a robot
  # without tachometers measures it.
  encoder_counts: 1048576
  joint_velocity: difference
  # A 6-axis force/torque sensor of the ATI Mini45 class: its datasheet resolution in Fx, Fy is
  # of the order of 1/16 to 1/8 N; the noise (σ) is assumed of the same order. The sensor is
  # tared before the run: a bias left in drives x_fe without bound where K_d = B_d = 0, as in
  # Test 1 (README, "Digital controller").
  force_noise: [0.06, 0.06]             # σ per axis (N)
  force_bias: [0.0, 0.0]                # N
  force_resolution: 0.0625              # N (1/16 N)
  seed: 1

simulation:
  duration: 20.0                        # s (paper: open; the Lissajous repeats every 2π s)
  time_step: 1.0e-4                     # RK4 step h (s) (paper: open; see README)

output:
  decimation: 10                        # log every 10th step
  compression: 0                        # deflate level 0-9 (0: none, the fastest; see README)

verdict:                                # what "works" means (docs/scenario.md)
  max_rms_tracking_error_last_quarter: 0.005  # x̃ ≤ 5 mm, Test 1's bound (configs/paper/)
  max_saturation_fraction: 0.05         # the torque saturated ≤ 5 % of the time
