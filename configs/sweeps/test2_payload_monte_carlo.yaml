# Monte Carlo over a payload at the tip, Test 2 (README, "Physical uncertainty: a payload"):
# the plant carries a point mass m_p ~ U(0, 5) kg at the tip while it presses on the ring; the
# controller's initial estimates stay the paper's. The heavier payloads saturate the 15 N m of
# joint 2 and the run diverges (README). Seeded; the table only.
base: ../paper/test2_physical_arm.yaml
set:
  output.content: summary
parameters:
  arm.physical.payload.mass:            # m_p (kg)
    random: {distribution: uniform, low: 0.0, high: 5.0, samples: 100, seed: 14}
