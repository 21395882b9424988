# Digital Test 1 with realistic sensors (configs/digital/test1_1khz.yaml) over the desired
# stiffness K_d, B_d = the least whole N s/m meeting condition (12) b ≥ sqrt(4 k m) with
# M_d = 2 kg, ten noise seeds a point: how small a stiffness stops the free-space drift of x_fe
# (docs/digital-controller.md, "Free space with a noisy force sensor").
base: ../digital/test1_1khz.yaml
set:
  output.content: summary               # the table needs no time series
combine: zip
parameters:
  controller.impedance.stiffness:       # K_d (N/m)
    values: [1.0, 10.0, 100.0, 1000.0, 10000.0]
    broadcast: 2
  controller.impedance.damping:         # B_d (N s/m) ≥ sqrt(8 K_d): 2.83, 8.94, 28.3, 89.4, 283
    values: [3.0, 9.0, 29.0, 90.0, 283.0]
    broadcast: 2
verdict:
  max_rms_tracking_error_last_quarter: 0.005  # x̃ ≤ 5 mm, Test 1's bound (configs/paper/)
  max_saturation_fraction: 0.05         # the torque saturated ≤ 5 % of the time
replicates: 10                          # sensors.seed = 1..10
