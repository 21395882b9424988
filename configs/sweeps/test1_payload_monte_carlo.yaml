# Monte Carlo over a payload at the tip, Test 1 (README, "Physical uncertainty: a payload"):
# the plant carries a point mass m_p ~ U(0, 5) kg at the tip, so θd follows from the physical
# description (docs/model.md); the controller's initial estimates stay the paper's. Seeded: the
# same seed draws the same payloads. The table only: output.content summary.
base: ../paper/test1_physical_arm.yaml
set:
  output.content: summary
parameters:
  arm.physical.payload.mass:            # m_p (kg)
    random: {distribution: uniform, low: 0.0, high: 5.0, samples: 100, seed: 13}
