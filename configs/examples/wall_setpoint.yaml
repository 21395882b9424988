# Example: regulation to a setpoint 2 cm inside a flat wall. The wall x1 ≥ 0.6 m stops the arm;
# at rest the desired impedance gives a contact force f_e = K_d x_fe with x_fe = x_d - x.
# Not from the paper: the gains are those of its Test 2, the adaptation gains those of Test 1.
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
  saturate_torque: true                 # clip τ to ±T before the plant
  initial:
    task_position: [0.5, -0.45]         # x(0) (m)
    elbow: negative                     # sign of q2 in the inverse kinematics (as the paper configs)
    joint_velocity: [0.0, 0.0]          # q̇(0) (rad/s)

environment:
  type: wall                            # half plane (x - point)·normal > 0 is inside the wall
  point: [0.6, -0.4]                    # a point on the surface (m)
  normal: [1.0, 0.0]                    # n, from free space into the wall
  stiffness: 5000.0                     # k_e (N/m)
  damping: 0.0                          # surface damping (N s/m)
  law: unilateral                       # the wall only pushes

path:
  type: setpoint                        # constant x_d
  position: [0.62, -0.4]                # x_d (m), 2 cm into the wall

controller:
  potential: pd                         # U_P = ½ ξ̃ᵀ K_P ξ̃ (Remark 1, eq. 34)
  proportional_gain: [15000.0, 15000.0] # K_P (N/m), diagonal
  derivative_gain: [2000.0, 2000.0]     # K_D (N s/m), diagonal; condition (20): min K_D > max M_d
  impedance:
    inertia: [2.0, 2.0]                 # M_d (kg), diagonal
    damping: [50.0, 50.0]               # B_d (N s/m), diagonal; condition (12): b ≥ sqrt(4 k m)
    stiffness: [150.0, 150.0]           # K_d (N/m), diagonal
  adaptation:
    dynamic_gain: [2000.0, 0.007, 0.8, 200.0, 1.5]   # Γ_d, diagonal (Test 1; Test 2's diverge here)
    kinematic_gain: [1.2, 1.2]                       # Γ_k, diagonal (Test 1)
    kinematic_filter_weight: [50.0, 50.0]            # Λ_k, diagonal
  kinematic_filter_cutoff: 10.0         # λ (rad/s) of z and W_k, eq. (5)
  acceleration_source: filtered         # α = s/(λ_a s + 1) q̇ (Section 5.1); or: exact
  acceleration_filter_time_constant: 0.016666666666666666  # λ_a = 1/60 (s)
  initial_estimates:
    kinematic: [0.5, 0.6]               # θ̂k(0) (m)
    dynamic: [2.0, 0.15, 0.15, 30.0, 1.0]  # θ̂d(0)

simulation:
  duration: 5.0                         # s
  time_step: 1.0e-4                     # RK4 step h (s)

output:
  decimation: 10                        # log every 10th step
  compression: 0                        # deflate level 0-9 (0: none, the fastest; see README)
