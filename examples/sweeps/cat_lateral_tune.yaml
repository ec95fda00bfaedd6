# The whole cat (issue 10, docs/quadruped.md #57): a search for the lateral-sequence walk, as
# `npgc tune`. The score of a 12 s run of `cat`: 3 per second lost to a fall and 5 for falling,
# 1 per 0.1 m/s off 0.6 m/s, and the gait: 20 per cycle of mean phase error of LF, RH and RF
# against the walk's 0.25, 0.5 and 0.75 of LH's cycle, each leg's circular distance weighted by
# its vector strength (a phase that drifts counts as 0.25 off; a run too short for phases, 0.5).
# A trot scores 3.3 there, about a second of fall; a lateral-sequence walk 0.
#   nice -n 10 npgc tune examples/sweeps/cat_lateral_tune.yaml -j 2 --out runs/tune-cat-lateral
tune: cat-lateral
target: cat
duration: 12 s
settle: 1 s
set: {stop_height: 0.12 m, stop_tilt: 35 deg}   # a run ends once a girdle is below 12 cm or the trunk tilts past 35 deg (a fallen cat)
parameters:
  fore_drive:          {low: 0.4, high: 1.2}
  hind_drive:          {low: 0.2, high: 1.5}
  coord_release:       {low: 0, high: 2}
  coord_release_delay: {low: 50 ms, high: 350 ms}
  coord_ipsi:          {low: 0, high: 4}
  coord_swing_delay:   {low: 40 ms, high: 200 ms}
  coord_fore_hold:     {low: 0, high: 1}
  coord_hind_hold:     {low: 0, high: 1}
  coord_diag:          {low: 0, high: 1}
  coord_contra:        {low: 0, high: 1}
  coord_contra_fore:   {low: 0, high: 1}
  coord_unload:        {low: 0, high: 2}
  coord_unload_force:  {low: 1 N, high: 15 N}
  roll_k_swing:        {low: 0, high: 3}
  roll_kv:             {low: 0 s, high: 1 s}
  roll_place:          {low: 0, high: 3}
  pitch_k_fore:        {low: 0, high: 2}
  pitch_k_hind:        {low: 0, high: 2}
objective:
  terms:
    - {expr: "(duration - fall_time) if fell else 0", weight: 3}
    - {expr: "fell", weight: 5}
    - {expr: "abs(speed_mean - 0.6)", weight: 10}
    - expr: >-
        default((phases.LF.strength * abs((phases.LF.mean - 0.25 + 0.5) % 1 - 0.5) + (1 - phases.LF.strength) * 0.25 +
        phases.RH.strength * abs((phases.RH.mean - 0.5 + 0.5) % 1 - 0.5) + (1 - phases.RH.strength) * 0.25 +
        phases.RF.strength * abs((phases.RF.mean - 0.75 + 0.5) % 1 - 0.5) + (1 - phases.RF.strength) * 0.25) / 3, 0.5)
      weight: 20
  aggregate: mean
  failed: 100
population: 12
generations: 12
seed: 41
sigma: 0.1
