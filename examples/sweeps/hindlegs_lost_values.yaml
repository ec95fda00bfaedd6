# Which of the hind legs' lost values matter (docs/tutorial.md section 8): the three values the
# paper does not give (circuits/hindlegs.circuit, docs/deviations.md), one at a time around the
# experiment as it stands.   npgc sweep examples/sweeps/hindlegs_lost_values.yaml
sweep: hindlegs-lost-values
target: hindlegs
design: one-at-a-time            # the scenario's own values, then each parameter alone
duration: 8 s
settle: 2 s
parameters:
  moss_gate: [-1.0, -4.0]        # the IP -> MOSS weight (-2 in the circuit)
  fb_tau: [2 ms, 20 ms]          # the Table 5 sensory neurons' time constant (5 ms)
  ip_drive: [2.2, 3.2]           # the tonic drive TI -> IP (2.71)
metrics: [speed_mean, fell, cycle_period, duty_factor, phase_left_right, legs.LH.swing_duration]
