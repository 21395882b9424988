# Monte Carlo over the arm itself, Test 1: link masses within ±10 % and link lengths within
# ±5 % of Reyes and Kelly's arm, drawn independently (combine: zip pairs the i-th samples), with
# θk and θd derived from each draw (docs/model.md); the controller's initial estimates stay the
# paper's. Seeded; the table only.
base: ../paper/test1_physical_arm.yaml
set:
  output.content: summary
combine: zip
parameters:
  arm.physical.link_masses:             # m1, m2 (kg), per component
    random: {distribution: uniform, low: [21.512, 3.492], high: [26.292, 4.268], samples: 40,
             seed: 21}
  arm.physical.link_lengths:            # l1, l2 (m), per component
    random: {distribution: uniform, low: [0.4275, 0.4275], high: [0.4725, 0.4725], samples: 40,
             seed: 22}
