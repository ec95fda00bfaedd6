# The forelegs past fore_drive_top (issue 11, docs/speed.md "The top of the range"): the terms on the
# PFCM's X (std/pfcm.circuit TopExcess), searched for the fastest steady walk at four drives, each
# with a push near the paper's rule for the speed it should reach (1.8 N*s/m x 0.85 ... 1.0 m/s).
#   npgc tune examples/sweeps/speed_forelegs_top_tune.yaml -j 1 --out runs/tune-fore-top
tune: fore-top
target: forelegs
duration: 12 s
settle: 2 s
parameters:
  fore_swing_top:   {low: 0.0, high: 0.6, start: 0.1}
  fore_push_top:    {low: -0.2, high: 0.4, start: 0.05}
  fore_retract_top: {low: 0.0, high: 0.2, start: 0.02}
  fore_support_top: {low: -0.2, high: 0.4, start: 0.05}
  fore_aep_top:     {low: 0.001, high: 0.5, start: 0.05}
  fore_land:        {low: 0.1, high: 5.0, start: 1.0}
  fore_hold:        {low: 0.0, high: 4.0, start: 1.0}
objective:
  terms:
    - {expr: "-speed_mean", weight: 1}
    - {expr: "fell", weight: 2}
    - {expr: "0 if cycles >= 4 else 1", weight: 2}
    - {expr: "max(0, cycle_period_cv - 0.04)", weight: 10}
    - {expr: "max(0, abs(phase_left_right - 0.5) - 0.1)", weight: 5}
  aggregate: mean
  failed: 3
battery:
  - {name: d25, set: {fore_drive: 2.5, push: 1.53 N}}
  - {name: d3,  set: {fore_drive: 3.0, push: 1.62 N}}
  - {name: d35, set: {fore_drive: 3.5, push: 1.71 N}}
  - {name: d4,  set: {fore_drive: 4.0, push: 1.80 N}}
population: 12
generations: 12
seed: 1
sigma: 0.3
