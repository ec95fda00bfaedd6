# The forelegs' PFCM support and touchdown gains (issue 11, docs/speed.md): how much the rest of the
# stance (S) and the touchdown synergy (T) follow the drive, searched for the fastest steady walk at
# high drive, the push set by the paper's rule (1.8 N*s/m x the speed reached, ~0.8 m/s).
#   npgc tune examples/sweeps/speed_forelegs_tune.yaml -j 1 --out runs/tune-fore-speed
tune: fore-speed-top
target: forelegs
duration: 10 s
settle: 3 s
parameters:
  fore_k_support:   {low: -0.5, high: 0.5, start: 0.0}
  fore_k_touchdown: {low: -0.5, high: 1.0, start: 0.0}
objective:
  terms:
    - {expr: "-speed_mean", weight: 1}                               # fast ...
    - {expr: "fell", weight: 2}                                      # ... and steady
    - {expr: "0 if cycles >= 4 else 1", weight: 2}
    - {expr: "max(0, cycle_period_cv - 0.04)", weight: 10}
    - {expr: "max(0, abs(phase_left_right - 0.5) - 0.1)", weight: 5}
  aggregate: mean
  failed: 3
# fore_drive_top: 100 keeps the third version's top terms off (X = 0), as when this search ran.
battery:
  - {name: drive2,   set: {fore_drive: 2.0, push: 1.35 N, fore_drive_top: 100.0}}
  - {name: drive2_5, set: {fore_drive: 2.5, push: 1.45 N, fore_drive_top: 100.0}}
population: 8
generations: 8
seed: 1
sigma: 0.3
