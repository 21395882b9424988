# The analogue of Test 1 on a real robot: the first three joints of the PUMA 560
# (configs/arms/puma560_3dof.urdf: Corke and Armstrong-Hélouvry 1994, the wrist locked and its
# mass at the wrist centre) tracks a Lissajous curve in space with its wrist centre, in free
# space, while θk (the four lengths of the chain) and θd (its 17 base inertial parameters) adapt.
# The plant has the URDF's joint friction (viscous and Coulomb, from the toolbox's motor-side
# values), which the controller does not model, as Section 5's arm has its measured friction.
# The gains are Test 1's per axis (README, "A real robot").
arm:
  model: serial                         # a chain read from a URDF (docs/arms.md)
  description:
    urdf: ../arms/puma560_3dof.urdf     # relative to this file
    split_axes: true                    # θk = [a2, d3, a3, d4]: one length per offset component
    gravity: [0.0, 0.0, -9.81]          # g (m/s²): z up along the waist axis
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
