# Test 1 run by the digital controller with realistic sensors (configs/digital/) against its
# sample period T_s (10 kHz down to 500 Hz) and one sample of computation delay:
# where the paper's gains stop working (README, "Digital controller"), ten noise seeds per point.
base: ../digital/test1_1khz.yaml
set:
  simulation.time_step: 5.0e-5          # s: h = 50 µs, so that 4 kHz is a whole number of steps
parameters:
  controller.sample_period:             # T_s (s), a whole multiple of simulation.time_step
    values: [1.0e-4, 2.5e-4, 5.0e-4, 1.0e-3, 2.0e-3]
  controller.sample_delay:              # samples
    values: [0, 1]
replicates: 10                          # sensors.seed = 1..10: median, quartiles, min, max
