# The second search of the hind top terms (docs/speed.md "The top of the range"): from the first
# (speed_hindlegs_top2_tune.yaml) with the circuit's threshold 2 and step 0.2, over drives at the
# scenario's step and at half of it (the first search's top walks fell at dt/2).
#   npgc tune examples/sweeps/speed_hindlegs_top3_tune.yaml -j 1 --out runs/tune-hind-top3
tune: hind-top3
target: hindlegs
duration: 12 s
settle: 2 s
parameters:
  hind_swing_ip:    {low: 0.0, high: 0.939, start: 0.8596}
  hind_hold:        {low: 0.0, high: 4.0, start: 3.993}
  hind_land:        {low: 0.1, high: 5.0, start: 0.1845}
  hind_push_top:    {low: -0.2, high: 0.4, start: 0.09615}
  hind_retract_top: {low: 0.0, high: 0.4, start: 0.1213}
  hind_aep_top:     {low: 0.001, high: 0.6, start: 0.1597}
  hind_pb_top:      {low: 0.0, high: 1.261, start: 0.635}
  hind_touchdown_top: {low: 0.0, high: 0.4, start: 0.04113}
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
  - {name: d3,      set: {hind_drive: 3.0}}
  - {name: d45,     set: {hind_drive: 4.5}}
  - {name: d6,      set: {hind_drive: 6.0}}
  - {name: d4_half, set: {hind_drive: 4.0, dt: 0.25 ms}}
  - {name: d6_half, set: {hind_drive: 6.0, dt: 0.25 ms}}
population: 10
generations: 8
seed: 7
sigma: 0.1
