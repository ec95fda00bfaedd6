# The whole cat (issue 10, docs/quadruped.md #61): a search for the duty factor with pushes in its
# battery, as `npgc tune`. Each candidate is scored on six runs of the `cat` scenario: nominal and
# dt/2 (20 s), a start speed of 0.55 m/s, and three 12 s pushes at moments of the committed cat's
# cycle that the acceptance (tools/acceptance.py cat) found hard: forward +0.15 m/s at 6.37 and
# 6.76 s, back -0.15 m/s at 6.37 s (J = 3.03 kg, the body's mass, times the velocity change).
#   nice -n 10 npgc tune examples/sweeps/cat_tune.yaml -j 2 --out runs/tune-cat
# The best values (runs/tune-cat/best.yaml) go to a run with `npgc sim cat --set-file FILE`.
# The score, per run: 3 per second of the run's duration lost to a fall and 5 for falling; 1 per 0.1 m/s off
# 0.6 m/s; after a push, half a point per stride the gait takes to come back (5 if it does not);
# on the runs without a push that walk to the end, 0.5 a leg per 0.01 of duty factor below 0.61.
tune: cat-duty
target: cat
duration: 20 s
settle: 2 s
set: {stop_height: 0.12 m, stop_tilt: 35 deg}   # a run ends once a girdle is below 12 cm or the trunk tilts past 35 deg (a fallen cat)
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
    - {expr: "abs(speed_mean - 0.6)", weight: 10}
    - {expr: "((0.5 * recovery_strides if recovered else 5) if events > 0 and not fell else 0)", weight: 1}
    - expr: >-
        (max(0, 0.61 - default(legs.LH.duty_factor, 0)) + max(0, 0.61 - default(legs.RH.duty_factor, 0)) +
        max(0, 0.61 - default(legs.LF.duty_factor, 0)) + max(0, 0.61 - default(legs.RF.duty_factor, 0)))
        if events == 0 and not fell else 0
      weight: 50
  aggregate: mean
  failed: 100
battery:
  - {name: nominal}
  - {name: dt_half, dt: 0.25 ms}
  - {name: v055, set: {start_speed: 0.55 m/s}}
  - name: fwd0
    duration: 12 s
    events: [{event: impulse, body: trunk, t: 6.37 s, J: "0.4545, 0, 0 N*s"}]
  - name: fwd1
    duration: 12 s
    events: [{event: impulse, body: trunk, t: 6.76 s, J: "0.4545, 0, 0 N*s"}]
  - name: back0
    duration: 12 s
    events: [{event: impulse, body: trunk, t: 6.37 s, J: "-0.4545, 0, 0 N*s"}]
population: 12
generations: 8
seed: 61
sigma: 0.03
