# Test 2 (ring contact) against the ring's stiffness k_e, on a log scale around the paper's
# 5000 N/m: how the contact force and the impedance error respond.
base: ../paper/test2_ring_contact.yaml
set:
  simulation.duration: 8.0              # s: one revolution of the circle
parameters:
  environment.stiffness:                # k_e (N/m)
    range: {start: 500.0, stop: 50000.0, num: 5, scale: log}
