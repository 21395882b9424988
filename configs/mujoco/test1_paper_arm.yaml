# Test 1 of Bonilla et al. (configs/paper/test1_physical_arm.yaml) on a MuJoCo plant: the same
# arm as a MuJoCo model (paper_2r.xml), MuJoCo's forward dynamics integrated by aic's RK4, the
# same continuous controller, friction and saturation. In free space the two plants are the same
# physics: docs/mujoco.md compares their traces.
arm:
  model: planar2r
  physical:
    link_lengths: [0.45, 0.45]
    link_masses: [23.902, 3.880]
    centers_of_mass: [0.091, 0.048]
    link_inertias: [1.266, 0.093]
    gravity: 9.81
  friction:
    enabled: true
    viscous: [2.288, 0.175]
    coulomb_positive: [7.17, 1.734]
    coulomb_negative: [8.049, 1.734]
  torque_limits: [150.0, 15.0]
  saturate_torque: true
  initial:
    task_position: [0.45, -0.45]
    elbow: negative
    joint_velocity: [0.0, 0.0]

plant:
  type: mujoco
  model: paper_2r.xml                   # relative to this file's folder

environment:
  type: free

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
