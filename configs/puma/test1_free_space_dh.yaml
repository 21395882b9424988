# configs/puma/test1_free_space.yaml with the PUMA 560's first three joints given as the standard
# DH table of Corke's mdl_puma560 (Corke and Armstrong-Hélouvry 1994) instead of
# configs/arms/puma560_3dof.urdf: the same chain, so θk and θd are the URDF's to rounding
# (tests/io/dh_arm_test.cpp) and the run is the URDF scenario's. Rows 1-3 are the toolbox's a,
# alpha, d, m, r (in DH frame i) and I (about the centre of mass, frame i); the locked wrist's
# links 4-6 (0.82 + 0.34 + 0.09 = 1.25 kg) are a point mass at the wrist centre (0, 0, d4) of
# frame 3, lumped into row 3: m3 = 4.8 + 1.25 = 6.05 kg, r3 the joint centre of mass, I3 the
# toolbox's I3 plus both parallel-axis terms about it (6 values: Ixx Iyy Izz Ixy Iyz Ixz). The
# friction is the URDF's (the toolbox's motor-side values times the gear ratio).
arm:
  model: serial                         # a chain read from a URDF (docs/arms.md)
  description:
    dh:                                 # one row per joint, from the base (standard DH)
      - name: waist
        a: 0.0                          # a1 (m)
        alpha: 1.5707963267948966       # α1 = π/2 (rad)
        d: 0.0                          # d1 (m): the base frame on the shoulder axis
        mass: 0.0                       # link 1's mass does not move with any joint but the waist
        center_of_mass: [0.0, 0.0, 0.0]
        inertia: [0.0, 0.35, 0.0]       # [Ixx, Iyy, Izz] (kg m²)
        viscous: 5.801822               # (N m s/rad), as the URDF
        coulomb: 25.983607              # (N m)
      - name: shoulder
        a: 0.4318                       # a2 (m)
        alpha: 0.0
        d: 0.0
        mass: 17.4                      # m2 (kg)
        center_of_mass: [-0.3638, 0.006, 0.2275]
        inertia: [0.13, 0.524, 0.539]
        viscous: 9.496869
        coulomb: 10.619777
      - name: elbow
        a: 0.0203                       # a3 (m)
        alpha: -1.5707963267948966      # α3 = −π/2
        d: 0.15005                      # d3 (m)
        mass: 6.05                      # 4.8 + the wrist's 1.25 (kg)
        center_of_mass: [-0.016105785123966942, -0.011186776859504132, 0.1447520661157025]
        inertia: [0.1960145950413223, 0.21622611239669418, 0.013105851239669418, -0.00028386446280991733, -0.0050592198347107434, -0.007283841322314048]
        viscous: 3.980426
        coulomb: 6.364197
    dh_tip:                             # the wrist centre: d4 along z3
      d: 0.4318                         # d4 (m)
      a: 0.0
    gravity: [0.0, 0.0, -9.81]          # g (m/s²) in DH frame 0: z up along the waist axis
  torque_limits: [1000.0, 1000.0, 1000.0]  # T (N m): the model gives none; never reached here
  saturate_torque: false
  initial:
    joint_position: [0.4, -0.5, 0.8]    # q(0) (rad): upper arm 0.5 rad below level, forearm up; |det J| > 0.02
    joint_velocity: [0.0, 0.0, 0.0]     # q̇(0) (rad/s)

environment:
  type: free

path:
  type: lissajous3                      # x_d,i = x_o,i + a_i sin(ω_i t + ψ_i)
  center: [0.3078, -0.0328, 0.2115]     # x_o (m): x(q(0)) to 0.1 mm
  amplitudes: [0.08, 0.08, 0.06]        # a (m)
  frequencies: [3.0, 2.0, 2.5]          # ω (rad/s): incommensurate, persistently exciting
  phases: [0.0, 0.0, 0.0]               # ψ (rad)

controller:
  potential: pd
  proportional_gain: [15000.0, 15000.0, 15000.0]  # K_P (N/m), Test 1's
  derivative_gain: [2000.0, 2000.0, 2000.0]       # K_D (N s/m); condition (20): 2000 > max M_d = 2
  impedance:
    inertia: [2.0, 2.0, 2.0]            # M_d (kg); in free space B_d, K_d play no part
  adaptation:
    # Γ_d: 0.5 for every θd (θd spans 0.004 to 37; a larger gain on the gravity terms θd14-θd17
    # is the obvious tuning, left for a sweep)
    dynamic_gain: [0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5, 0.5]
    kinematic_gain: [5.0, 5.0, 5.0, 5.0]  # Γ_k
    kinematic_filter_weight: [50.0, 50.0, 50.0]  # Λ_k, Test 1's
  kinematic_filter_cutoff: 10.0         # λ (rad/s), Test 1's
  acceleration_source: filtered         # α = s/(λ_a s + 1) q̇, as Section 5.1
  acceleration_filter_time_constant: 0.016666666666666666  # λ_a = 1/60 s
  initial_estimates:
    kinematic: [0.4618, 0.18, 0.0503, 0.4618]   # θ̂k(0): every length 3 cm long
    # θ̂d(0) = 0.8 θd, rounded to 4 decimals: M̂0 = 0.8 M is positive definite at every q
    dynamic: [2.0059, 0.6407, -0.1238, -0.0088, -0.0057, -0.019, -0.5523, -0.1089, -0.003, 1.673, 0.0088, -0.3025, 0.2745, 29.7878, -0.8193, 0.1991, -6.8729]

simulation:
  duration: 20.0                        # s
  time_step: 1.0e-4                     # RK4 step h (s)

output:
  decimation: 10                        # log every 10th step (1 ms)
