# A first tuning run toward issue 4: hind legs at 0.6 m/s without falling, scored on a battery
# of perturbed runs (walking-robustness.md: tuning on such a battery is what makes a gait
# robust and dt-converged). Hours of CPU at full size: run it on a cluster
#   npgc tune examples/sweeps/hindlegs_tune.yaml --scheduler tcp://HOST:8786
tune: hindlegs-walk
target: hindlegs
duration: 8 s
settle: 2 s
parameters:
  support_height:  {low: 0.22 m, high: 0.25 m}
  support_damping: {low: 0.5 N*s/m, high: 3 N*s/m, log: true}
  LH.hip:          {low: -60 deg, high: -40 deg}
  moss_gate:       {low: -3, high: -1}
objective:
  terms:
    - {expr: "abs(speed_mean - 0.6) / 0.6", weight: 1}          # speed error
    - {expr: "fell", weight: 5}                                 # fall penalty
    - {expr: "max(0, cycle_period_cv - 0.05)", weight: 2}       # regular stepping
    - {expr: "abs(phase_left_right - 0.5)", weight: 1}          # alternation
    - {expr: "effort", weight: 0.1}                             # muscle effort
  aggregate: mean
  failed: 10
battery:                          # walking-robustness.md's battery, at one dt plus a dt-halved run
  - {name: nominal}
  - {name: dt_half,       dt: 0.25 ms}
  - {name: support_low,   add: {support_height: -1 cm}}
  - {name: support_high,  add: {support_height: 1 cm}}
  - {name: fmax_low,      set: {fmax_scale: 0.9}}
  - {name: fmax_high,     set: {fmax_scale: 1.1}}
  - {name: start_slow,    set: {start_speed: 0.3 m/s}}
  - {name: start_fast,    set: {start_speed: 0.7 m/s}}
population: 10
generations: 30
seed: 1
