# The hind legs' PFCM above the reference drive (issue 11, docs/speed.md): the slopes of P, S and T
# above drive 1 and the weight of the retraction (AB before touchdown, on the drive's excess), searched
# for the fastest steady walk at high drive. Below drive 1 nothing of these acts (docs/speed.md).
#   npgc tune examples/sweeps/speed_hindlegs_top_tune.yaml -j 1 --out runs/tune-hind-top
tune: hind-top
target: hindlegs
duration: 10 s
settle: 3 s
parameters:
  hind_k_high:           {low: 0.3, high: 1.5, start: 1.0}
  hind_k_support_high:   {low: -0.3, high: 0.5, start: 0.0}
  hind_k_touchdown_high: {low: -0.5, high: 0.5, start: 0.0}
  hind_retract:          {low: 0.0, high: 0.1, start: 0.02}
objective:
  terms:
    - {expr: "-speed_mean", weight: 1}                               # fast ...
    - {expr: "fell", weight: 2}                                      # ... and steady
    - {expr: "0 if cycles >= 4 else 1", weight: 2}
    - {expr: "max(0, cycle_period_cv - 0.04)", weight: 10}
    - {expr: "max(0, abs(phase_left_right - 0.5) - 0.1)", weight: 5}
  aggregate: mean
  failed: 3
# hind_drive_top: 100 keeps the third version's top terms off (X = 0), as when this search ran.
battery:
  - {name: d25, set: {hind_drive: 2.5, hind_drive_top: 100.0}}
  - {name: d3,  set: {hind_drive: 3.0, hind_drive_top: 100.0}}
  - {name: d35, set: {hind_drive: 3.5, hind_drive_top: 100.0}}
population: 10
generations: 12
seed: 1
sigma: 0.3
