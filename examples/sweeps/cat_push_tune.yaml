# The whole cat (issue 10, docs/quadruped.md #70): a search for the acceptance's pushes and its dt/2
# criterion together. Each candidate runs the acceptance's 16 pushes (tools/acceptance.py cat: the
# body's mass 3.030 kg times +-0.1 m/s sideways and +-0.15 m/s fore-aft, at four moments of the
# committed cat's cycle from its first LH touchdown after 6 s), a nominal run and a dt/2 run (20 s).
#   nice -n 10 npgc tune examples/sweeps/cat_push_tune.yaml -j 2 --out runs/tune-cat-push
# The score, per run: 3 per second of the run lost to a fall and 5 for falling; after a push, 5 if
# the gait is not back within 3 strides (the acceptance's criterion) and half a point per stride it
# takes; on the nominal and dt/2 runs 1 per 0.1 m/s off 0.6 m/s; on the nominal run 0.5 a leg per
# 0.01 of duty factor below 0.58 and 1 per 0.1 rad of heading drift beyond 0.1 rad; on the dt/2 run
# 3 points per 1 % by which its speed, a leg's period or a leg's duty factor moves from the nominal
# run's beyond 4 % (the acceptance's limit is 5 %): `runs.nominal.X` reads the candidate's own
# nominal run, and `runs:` says which runs a term scores.
tune: cat-push
target: cat
duration: 20 s
settle: 2 s
set: {stop_height: 0.12 m, stop_tilt: 35 deg}   # a fallen cat's run ends there
parameters:
  hind_drive:                  {low: 0.2, high: 1.5}
  fore_drive:                  {low: 0.4, high: 1.2}
  body.girdles.shoulder.pitch: {low: -8 deg, high: 4 deg}
  trunk_com:                   {low: 0 cm, high: 3 cm}
  land_soft_hind:              {low: 0, high: 0.15}
  land_soft_fore:              {low: 0, high: 0.3}
  roll_place:                  {low: 0, high: 3}
  roll_place_gain:             {low: 1 s/m, high: 10 s/m}
  roll_tone:                   {low: 0, high: 0.5}
  roll_k_swing:                {low: 0, high: 3}
  roll_kp:                     {low: 0, high: 60}
  roll_kv:                     {low: 0 s, high: 1 s}
  roll_k_len:                  {low: 2, high: 120}
  roll_kv_len:                 {low: 0 s, high: 0.5 s}
  coord_contra:                {low: 0, high: 1}
  coord_contra_fore:           {low: 0, high: 1}
  coord_touch:                 {low: 0, high: 2}
  coord_unload:                {low: 0, high: 2}
  coord_unload_force:          {low: 1 N, high: 15 N}
  coord_fore_hold:             {low: 0, high: 1}
  coord_land_delay:            {low: 20 ms, high: 400 ms}
  coord_land_force:            {low: 0.5 N, high: 10 N}
  pitch_k_fore:                {low: 0, high: 2}
  pitch_k_hind:                {low: 0, high: 2}
  pitch_kp:                    {low: 1, high: 30}
  pitch_kv:                    {low: 0 s, high: 1 s}
objective:
  terms:
    - {expr: "(duration - fall_time) if fell else 0", weight: 3}
    - {expr: "fell", weight: 5}
    - {expr: "abs(speed_mean - 0.6)", weight: 10, runs: [nominal, dt_half]}
    - expr: "0 if fell else (0 if recovered and recovery_strides <= 3 else 5) + 0.5 * default(recovery_strides, 0)"
      runs: [left0, left1, left2, left3, right0, right1, right2, right3, fwd0, fwd1, fwd2, fwd3, back0, back1, back2, back3]
    - expr: >-
        0 if fell else max(0, 0.58 - default(legs.LH.duty_factor, 0)) + max(0, 0.58 - default(legs.RH.duty_factor, 0)) +
        max(0, 0.58 - default(legs.LF.duty_factor, 0)) + max(0, 0.58 - default(legs.RF.duty_factor, 0))
      weight: 50
      runs: [nominal]
    - {expr: "0 if fell else max(0, abs(heading_drift) - 0.1)", weight: 10, runs: [nominal]}
    - expr: >-
        0 if fell else default(max(0, abs(speed_mean / runs.nominal.speed_mean - 1) - 0.04) +
        max(0, abs(legs.LH.cycle_period / runs.nominal.legs.LH.cycle_period - 1) - 0.04) + max(0, abs(legs.RH.cycle_period / runs.nominal.legs.RH.cycle_period - 1) - 0.04) + max(0, abs(legs.LF.cycle_period / runs.nominal.legs.LF.cycle_period - 1) - 0.04) + max(0, abs(legs.RF.cycle_period / runs.nominal.legs.RF.cycle_period - 1) - 0.04) +
        max(0, abs(legs.LH.duty_factor / runs.nominal.legs.LH.duty_factor - 1) - 0.04) + max(0, abs(legs.RH.duty_factor / runs.nominal.legs.RH.duty_factor - 1) - 0.04) + max(0, abs(legs.LF.duty_factor / runs.nominal.legs.LF.duty_factor - 1) - 0.04) + max(0, abs(legs.RF.duty_factor / runs.nominal.legs.RF.duty_factor - 1) - 0.04), 1)
      weight: 300
      runs: [dt_half]
  aggregate: mean
  failed: 100
battery:
  - {name: nominal}
  - {name: dt_half, dt: 0.25 ms}
  - {name: left0, duration: 12 s, events: [{event: impulse, body: trunk, t: 6.366 s, J: "0, 0.303, 0 N*s"}]}
  - {name: left1, duration: 12 s, events: [{event: impulse, body: trunk, t: 6.5632 s, J: "0, 0.303, 0 N*s"}]}
  - {name: left2, duration: 12 s, events: [{event: impulse, body: trunk, t: 6.7604 s, J: "0, 0.303, 0 N*s"}]}
  - {name: left3, duration: 12 s, events: [{event: impulse, body: trunk, t: 6.9575 s, J: "0, 0.303, 0 N*s"}]}
  - {name: right0, duration: 12 s, events: [{event: impulse, body: trunk, t: 6.366 s, J: "0, -0.303, 0 N*s"}]}
  - {name: right1, duration: 12 s, events: [{event: impulse, body: trunk, t: 6.5632 s, J: "0, -0.303, 0 N*s"}]}
  - {name: right2, duration: 12 s, events: [{event: impulse, body: trunk, t: 6.7604 s, J: "0, -0.303, 0 N*s"}]}
  - {name: right3, duration: 12 s, events: [{event: impulse, body: trunk, t: 6.9575 s, J: "0, -0.303, 0 N*s"}]}
  - {name: fwd0, duration: 12 s, events: [{event: impulse, body: trunk, t: 6.366 s, J: "0.4545, 0, 0 N*s"}]}
  - {name: fwd1, duration: 12 s, events: [{event: impulse, body: trunk, t: 6.5632 s, J: "0.4545, 0, 0 N*s"}]}
  - {name: fwd2, duration: 12 s, events: [{event: impulse, body: trunk, t: 6.7604 s, J: "0.4545, 0, 0 N*s"}]}
  - {name: fwd3, duration: 12 s, events: [{event: impulse, body: trunk, t: 6.9575 s, J: "0.4545, 0, 0 N*s"}]}
  - {name: back0, duration: 12 s, events: [{event: impulse, body: trunk, t: 6.366 s, J: "-0.4545, 0, 0 N*s"}]}
  - {name: back1, duration: 12 s, events: [{event: impulse, body: trunk, t: 6.5632 s, J: "-0.4545, 0, 0 N*s"}]}
  - {name: back2, duration: 12 s, events: [{event: impulse, body: trunk, t: 6.7604 s, J: "-0.4545, 0, 0 N*s"}]}
  - {name: back3, duration: 12 s, events: [{event: impulse, body: trunk, t: 6.9575 s, J: "-0.4545, 0, 0 N*s"}]}
population: 12
generations: 10
seed: 81
sigma: 0.03
