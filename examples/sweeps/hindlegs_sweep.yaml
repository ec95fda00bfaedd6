# The hind-leg experiment (npgc sim hindlegs) over support heights and start speeds:
# where does the gait hold?   npgc sweep examples/sweeps/hindlegs_sweep.yaml
sweep: hindlegs-support
target: hindlegs                 # circuits/scenarios/hindlegs.yaml; the circuit is circuits/hindlegs.circuit
duration: 6 s
settle: 2 s
parameters:
  support_height: {grid: [0.224 m, 0.229 m, 0.234 m, 0.239 m]}   # the scenario is at 0.234 m; at 0.244 m the
                                                                  # start posture cannot reach the ground (B055)
  start_speed:    {grid: [0.3 m/s, 0.5 m/s, 0.7 m/s]}
metrics: [speed_mean, fell, diverged, cycle_period, cycle_period_cv, duty_factor, phase_left_right, effort,
          legs.LH.cycles, joints.LH.hip.range]
trace: false                     # true: one NPZ trace per run in DIR/traces/
