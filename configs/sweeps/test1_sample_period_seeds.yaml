# Digital Test 1 with realistic sensors (configs/digital/test1_1khz.yaml) against its sample
# period, ten noise seeds per point: each point's median, quartiles and fraction passing in
# OUT/points.csv, the figure of docs/sweeps.md ("Verdicts, replicates and boundaries").
base: ../digital/test1_1khz.yaml
set:
  output.content: summary               # the table needs no time series
parameters:
  controller.sample_period:             # T_s (s), a whole multiple of simulation.time_step (0.1 ms)
    range: {start: 0.0002, stop: 0.002, step: 0.0002}
verdict:
  max_rms_impedance_error_last_quarter: 0.005  # ξ̃ ≤ 5 mm, the metric of the README's digital table
  max_saturation_fraction: 0.05         # the torque saturated ≤ 5 % of the time
replicates: 10                          # sensors.seed = 1..10
