# K_P x K_D grid on Test 1 (docs/sweeps.md, worked example). The gains are diagonal; each value
# is given once and broadcast to both task coordinates. The paper's gains are 15000 and 2000.
base: ../paper/test1_unconstrained.yaml
set:
  simulation.duration: 20.0             # s: the paper's Test 1 run (about three Lissajous periods)
parameters:
  controller.proportional_gain:         # K_P (1/s² scaled by M_d)
    values: [5000.0, 10000.0, 15000.0, 20000.0]
    broadcast: true                     # length of the base value (2)
  controller.derivative_gain:           # K_D; condition (20): min K_D > max M_d = 2
    values: [1000.0, 2000.0, 3000.0]
    broadcast: true
