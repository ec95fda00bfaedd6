# The hind legs past the paper-gait range (issue 11, docs/speed.md "The top of the range"): the
# terms on the PFCM's X (std/pfcm.circuit TopExcess), searched for the fastest steady walk over six
# drives. The search ran with X's threshold at drive 3 and no step (the battery sets both); the circuit
# then moved the threshold to 2 with a step of 0.25 (measured in docs/speed.md). The start is the best
# of a first search on drives 4.5 and 6 alone (it walked at 1.16 m/s at 4.5 but fell at 3.25-4 and 5).
#   npgc tune examples/sweeps/speed_hindlegs_top2_tune.yaml -j 1 --out runs/tune-hind-top2
tune: hind-top2
target: hindlegs
duration: 12 s
settle: 2 s
parameters:
  hind_swing_ip:    {low: 0.0, high: 0.939, start: 0.6262}
  hind_hold:        {low: 0.0, high: 4.0, start: 0.0697}
  hind_land:        {low: 0.1, high: 5.0, start: 0.1369}
  hind_push_top:    {low: -0.2, high: 0.4, start: 0.2398}
  hind_retract_top: {low: 0.0, high: 0.4, start: 0.1327}
  hind_aep_top:     {low: 0.001, high: 0.6, start: 0.1612}
  hind_pb_top:      {low: 0.0, high: 1.261, start: 0.8404}
  hind_touchdown_top: {low: 0.0, high: 0.4, start: 0.0976}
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
  - {name: d325, set: {hind_drive: 3.25, hind_drive_top: 3.0, hind_top_offset: 0.0}}
  - {name: d35, set: {hind_drive: 3.5, hind_drive_top: 3.0, hind_top_offset: 0.0}}
  - {name: d4, set: {hind_drive: 4.0, hind_drive_top: 3.0, hind_top_offset: 0.0}}
  - {name: d45, set: {hind_drive: 4.5, hind_drive_top: 3.0, hind_top_offset: 0.0}}
  - {name: d5, set: {hind_drive: 5.0, hind_drive_top: 3.0, hind_top_offset: 0.0}}
  - {name: d6, set: {hind_drive: 6.0, hind_drive_top: 3.0, hind_top_offset: 0.0}}
population: 12
generations: 14
seed: 5
sigma: 0.2
