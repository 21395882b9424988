# Digital Test 1 with realistic sensors and the remedy for its free-space drift
# (configs/digital/test1_1khz_impedance_stiffness.yaml: K_d = 1000 N/m, B_d = 90 N s/m) against
# its sample period, ten noise seeds per point: the README's figure beside
# test1_sample_period_seeds.yaml (the paper's K_d = B_d = 0), judged on x̃ as Test 1 is.
base: ../digital/test1_1khz_impedance_stiffness.yaml
set:
  output.content: summary               # the table needs no time series
parameters:
  controller.sample_period:             # T_s (s), a whole multiple of simulation.time_step (0.1 ms)
    range: {start: 0.0002, stop: 0.002, step: 0.0002}
replicates: 10                          # sensors.seed = 1..10
