# Tolerances of the golden regression (tests/golden/CMakeLists.txt), format in docs/compare.md.
# A sample r passes when some candidate value c within [t - time_tolerance, t + time_tolerance]
# has |c - r| <= atol + rtol |r|. The first rule whose pattern matches a dataset decides.
#
# The values admit the floating-point differences between compilers, optimisation levels and
# instruction sets (which reorder arithmetic) and little more: any change of the controller, a
# model or a default setting should break them. Measured when they were set: a build with
# -march=native -ffp-contract=fast (FMA, AVX) against a plain Release build moved no dataset by
# more than 1e-8 (torques 6e-9, dynamic estimates 1e-9, positions 1e-13), while changing one
# kinematic adaptation gain by 1% failed 11 of the 14 datasets. Events (contact onset, torque
# saturation, the sign change of Coulomb friction) may move by an integrator step or two, hence
# a tube of 2e-4 s (2 steps of Test 1, 4 of Test 2) on the signals that jump at such events.
default:
  atol: 1.0e-6
  rtol: 1.0e-5
  time_tolerance: 0.0
datasets:
  - pattern: /joint/acceleration_estimate   # rad/s^2, filtered difference of q-dot
    atol: 1.0e-4
    time_tolerance: 2.0e-4
  - pattern: /joint/*                       # rad, rad/s
    atol: 1.0e-6
  - pattern: /error/*                       # m; errors are small, rtol would not help
    atol: 1.0e-7
    rtol: 0.0
  - pattern: /task/*                        # m
    atol: 1.0e-7
  - pattern: /estimate/*                    # m and mixed dynamic-parameter units
    atol: 1.0e-6
  - pattern: /contact/force                 # N; k_e = 5000 N/m turns 0.2 um into 1 mN
    atol: 1.0e-3
    time_tolerance: 2.0e-4
  - pattern: /control/*                     # N m; K_P = 15000 amplifies the errors
    atol: 1.0e-3
    time_tolerance: 2.0e-4
  - pattern: /lyapunov/V
    atol: 1.0e-6
