# issue 4, with `npgc tune` (issue 5): the hind start state, tuned for a wider range of start
# speeds. The body and the circuit stay as tools/tune_gait.py left them (npgc tune sets only
# scenario parameters and circuit symbols); the remaining hind failure of the acceptance scan is
# a start faster than 0.6 m/s (docs/walking.md, robustness ranges), a start-state matter.
#   npgc tune circuits/tuning/hindlegs_startup.yaml --workers 2 --out runs/hind-startup
tune: hindlegs-startup
target: hindlegs
duration: 8 s
settle: 2 s
parameters:
  RH.hip:      {low: -6 deg, high: 10 deg}
  LH.ankle:    {low: -68 deg, high: -54 deg}
  RH.ankle:    {low: -54 deg, high: -40 deg}
  start_pitch: {low: -4 deg, high: -1 deg}
objective:
  terms:
    - {expr: "abs(speed_mean - 0.6) / 0.03", weight: 1}        # speed error (1 at the goal's edge)
    - {expr: "fell", weight: 10}                               # fall penalty
    - {expr: "max(0, cycle_period_cv - 0.05)", weight: 20}     # regular stepping
    - {expr: "abs(phase_left_right - 0.5) / 0.1", weight: 1}   # alternation
  aggregate: mean
  failed: 20
battery:
  - {name: nominal}
  - {name: start_0.7, set: {start_speed: 0.7 m/s}}
  - {name: start_0.8, set: {start_speed: 0.8 m/s}}
  - {name: start_1.0, set: {start_speed: 1.0 m/s}}
  - {name: start_0.3, set: {start_speed: 0.3 m/s}}
  - {name: support_high, add: {support_height: 1 cm, start_pitch: -2.047 deg, LH.hip: 2.047 deg, RH.hip: 2.047 deg}}
population: 6
generations: 5
seed: 1
