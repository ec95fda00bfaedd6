# The hind legs' PFCM support and touchdown gains (issue 11, docs/speed.md), searched for a wide speed
# span with a speed-independent swing. Its best (k_support 0.055, k_touchdown 0.986) is NOT adopted:
# 0.41-0.79 m/s with the swing -28 %, against 0.31-0.77 m/s with k = 0 (docs/speed.md).
#   npgc tune examples/sweeps/speed_hindlegs_tune.yaml -j 1 --out runs/tune-hind-swing
tune: hind-swing
target: hindlegs
duration: 10 s
settle: 3 s
parameters:
  hind_k_support:   {low: -0.3, high: 0.3, start: 0.0}
  hind_k_touchdown: {low: -0.5, high: 1.0, start: 0.0}
objective:
  terms:
    - {expr: "-abs(speed_mean - 0.6)", weight: 1}
    - {expr: "max(0, abs(swing_duration - 0.27) - 0.03)", weight: 2}
    - {expr: "fell", weight: 2}
    - {expr: "0 if cycles >= 4 else 1", weight: 2}
    - {expr: "max(0, cycle_period_cv - 0.04)", weight: 10}
    - {expr: "max(0, abs(phase_left_right - 0.5) - 0.1)", weight: 5}
  aggregate: mean
  failed: 3
# hind_drive_top: 100 keeps the third version's top terms off (X = 0), as when this search ran.
battery:
  - {name: d01,  set: {hind_drive: 0.1, hind_drive_top: 100.0}}
  - {name: d03,  set: {hind_drive: 0.3, hind_drive_top: 100.0}}
  - {name: d225, set: {hind_drive: 2.25, hind_drive_top: 100.0}}
population: 8
generations: 8
seed: 1
sigma: 0.3
