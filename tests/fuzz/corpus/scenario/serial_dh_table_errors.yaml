# A seed of fuzz_scenario: configs/serial/test1_paper_arm_dh.yaml with a row that is not a map,
# an inertia that is not positive semidefinite, both urdf and dh, a tip that is not a number and
# the URDF's tip key beside the table.
# Test 1 (configs/paper/test1_physical_arm.yaml) with the paper's arm given as a standard DH table
# (docs/arms.md, "DH table") instead of configs/arms/paper_2r.urdf: the same chain, so θk and θd
# derived from it are the URDF's to rounding and the run reproduces
# configs/serial/test1_paper_arm_urdf.yaml (tests/golden checks it with aic-compare). The DH
# frame i sits at the far end of link i with x_i along the link; offset -π/2 makes q = 0 hang
# straight down along -y, as the URDF's does. The centre of mass r_i is in frame i, so lc_i lies
# at l_i - lc_i behind it: r1 = [0.091 - 0.45, 0, 0], r2 = [0.048 - 0.45, 0, 0]. I = [Ixx, Iyy,
# Izz] about the centre of mass: a rod along x_i (only Izz, the paper's I_i, enters this planar
# chain). The effort limits, viscous and Coulomb values are the URDF's; the measured asymmetric
# friction below overrides them, as in the URDF scenario.
arm:
  model: serial                         # a chain given as a DH table (docs/arms.md)
  description:
    urdf: ../arms/paper_2r.urdf
    dh:                                 # one row per joint, from the base
      - name: shoulder
        a: 0.45                         # a1 = l1 (m)
        alpha: 0.0                      # α1 (rad)
        d: 0.0                          # d1 (m)
        offset: -1.5707963267948966     # θ1 = q1 - π/2 (rad): q = 0 hangs down
        mass: 23.902                    # m1 (kg)
        center_of_mass: [-0.359, 0.0, 0.0]   # r1 (m) in DH frame 1
        inertia: [0.0, 1.266, 1.266]    # [Ixx, Iyy, Izz] (kg m²) about the centre of mass
        effort_limit: 150.0             # T1 (N m)
        viscous: 2.288                  # f_v1 (N m s/rad)
        coulomb: 7.6095                 # f_c1 (N m), the URDF's mean of both directions
      - 0.45
      - name: elbow
        a: 0.45                         # a2 = l2 (m)
        alpha: 0.0
        d: 0.0
        mass: 3.880                     # m2 (kg)
        center_of_mass: [-0.402, 0.0, 0.0]   # r2 (m) in DH frame 2
        inertia: [0.093, 0.093, 0.093, 0.1, 0.0, 0.0]  # (kg m²)
        effort_limit: 15.0              # T2 (N m)
        viscous: 0.175
        coulomb: 1.734
    dh_tip: {d: 0.1, a: .nan}
    tip: link2
    gravity: [0.0, -9.81, 0.0]          # g (m/s²) in DH frame 0 (the base): q = 0 hangs down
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
