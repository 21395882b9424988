# Tolerances of golden.serial_urdf_reproduces_planar2r_*: the paper's arm read from
# configs/arms/paper_2r.urdf through the generic serial-arm model (aic::chain::SerialArm<2>)
# against the closed-form planar2r with the same physical parameters. The two models compute the
# same functions with a different order of operations, so the runs differ by rounding only.
# Measured when set (Release, g++ 12): positions and errors 1e-14 m, joint velocities 4e-12 rad/s,
# estimates 1e-9, V 7e-12, the contact force 2e-11 N and the torque command 5e-8 N m of Test 2
# (whose stiff contact and K_P = 15000 amplify rounding most). The values below leave about 100x
# and fail at any difference of model: m2 changed by 1e-6 of itself in the URDF fails 10 of Test 1's
# 15 datasets (θ̂d moves by 3e-4, the joint positions by 2e-8 rad).
# golden.serial_dh_reproduces_urdf_test1 uses them too: the same arm as a DH table in the scenario
# (configs/serial/test1_paper_arm_dh.yaml) against the URDF. Measured when set: positions 2e-15 m,
# joint velocities 4e-14 rad/s, estimates 1.3e-12, V 2e-13, the torque command 2e-11 N m; m2 of
# the table changed by 1e-6 of itself fails.
default:
  atol: 1.0e-9
  rtol: 1.0e-9
  time_tolerance: 0.0
datasets:
  - pattern: /estimate/*
    atol: 1.0e-7
  - pattern: /joint/acceleration_estimate
    atol: 1.0e-7
  - pattern: /joint/velocity
    atol: 1.0e-9
  - pattern: /control/*
    atol: 1.0e-5
  - pattern: /contact/force
    atol: 1.0e-8
