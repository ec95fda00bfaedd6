# Tune the hind legs with the walking verdict of issue 4 (npgdsl.analysis.walks), the score that
# tools/tune_gait.py used, now as `npgc tune` metrics (docs/sweeps.md, "The walks metrics"):
# each battery run scores -1 if it walks, else -0.1 x its partial credit; the sum over the battery
# is -(runs that walk); the distance from the cat bands of the nominal gait is added on every run.
# The battery is tools/gaitlib.py's BATTERY (docs/walking.md), in npgc tune's syntax. Hours of CPU
# at full size: run it on a cluster (npgc tune FILE --scheduler tcp://HOST:8786).
tune: hindlegs-walks
target: hindlegs
duration: 10 s
settle: 2 s
parameters:
  body.leg_types.hind.muscles.IP.fmax:  {low: 30 N, high: 70 N, log: true}
  body.leg_types.hind.muscles.Sol.fmax: {low: 60 N, high: 140 N, log: true}
  support_damping:                      {low: 1 N*s/m, high: 3 N*s/m, log: true}
  LH.hip:                               {low: -40 deg, high: -25 deg}
objective:
  terms:
    - {expr: "walk_score", weight: 1}                                   # -1 per run that walks
    - {expr: "0.5 * walk_error / 14 if walks else 0", weight: 1}         # the cat bands (14 runs)
  aggregate: sum
  failed: 1
battery:
  - {name: nominal}
  - {name: dt_half,         dt: 0.25 ms}
  - {name: support_high,    add: {support_height: 1 cm, start_pitch: -2.0468 deg, LH.hip: 2.0468 deg, RH.hip: 2.0468 deg}}
  - {name: support_low,     add: {support_height: -1 cm, start_pitch: 2.0468 deg, LH.hip: -2.0468 deg, RH.hip: -2.0468 deg}}
  - {name: fmax_low,        set: {fmax_scale: 0.9}}
  - {name: fmax_high,       set: {fmax_scale: 1.1}}
  - {name: v0_0.3,          set: {start_speed: 0.3 m/s}}
  - {name: v0_0.6,          set: {start_speed: 0.6 m/s}}
  - {name: v0_0.8,          set: {start_speed: 0.8 m/s}}
  - {name: damping_low,     scale: {support_damping: 0.75}}
  - {name: damping_high,    scale: {support_damping: 1.33}}
  - {name: pitch_minus,     add: {start_pitch: -1.5 deg}}
  - {name: stance_hip_minus, add: {LH.hip: -4 deg}}
  - {name: stance_hip_plus,  add: {LH.hip: 4 deg}}
population: 8
generations: 6
seed: 4
