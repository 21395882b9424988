# The 40-point benchmark sweep of docs/sweeps.md ("Speed of a sweep"): 8 K_P x 5 K_D values,
# 2 s Test 1 runs.
base: ../../configs/paper/test1_unconstrained.yaml
set:
  simulation.duration: 2.0
parameters:
  controller.proportional_gain:
    values: [5000.0, 7500.0, 10000.0, 12500.0, 15000.0, 17500.0, 20000.0, 22500.0]
    broadcast: true
  controller.derivative_gain:
    values: [1000.0, 1500.0, 2000.0, 2500.0, 3000.0]
    broadcast: true
