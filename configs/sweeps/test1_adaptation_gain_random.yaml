# Random search over the kinematic adaptation gain Γ_k and the filter weight Λ_k of Test 1:
# log-uniform samples, reproducible from the seeds; `combine: zip` pairs the i-th samples.
base: ../paper/test1_unconstrained.yaml
set:
  simulation.duration: 10.0
combine: zip
parameters:
  controller.adaptation.kinematic_gain:            # Γ_k, around the paper's 1.2
    random: {distribution: log-uniform, low: 0.1, high: 10.0, samples: 16, seed: 1}
    broadcast: true
  controller.adaptation.kinematic_filter_weight:   # Λ_k, around the paper's 50
    random: {distribution: log-uniform, low: 5.0, high: 500.0, samples: 16, seed: 2}
    broadcast: true
