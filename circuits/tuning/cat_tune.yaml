# issue 10: the whole cat's coordination and roll parameters, with `npgc tune` on the `cat`
# scenario (its start state: tools/cat_start.py). Stage 1: no fall over 6 s.
#   nice -n 10 npgc tune circuits/tuning/cat_tune.yaml --workers 1 --out runs/cat-tune1
tune: cat-tune1
target: ../scenarios/cat.yaml
duration: 6 s
settle: 0.5 s
parameters:
  roll_tone:        {low: 0, high: 0.5}
  roll_k_stance:    {low: 0, high: 1}
  roll_k_swing:     {low: 0, high: 3}
  roll_kp:          {low: 1, high: 30}
  roll_kv:          {low: 0 s, high: 1 s}
  roll_k_len:       {low: 2, high: 60}
  roll_kv_len:      {low: 0 s, high: 0.5 s}
  coord_contra:     {low: 0, high: 1}
  coord_touch:      {low: 0, high: 2}
  coord_ipsi:       {low: 0, high: 2}
  coord_fore_hold:  {low: 0, high: 1}
  coord_fore_gate:  {low: 0, high: 1}
  coord_swing_delay: {low: 40 ms, high: 200 ms}
  trunk_com:        {low: 0 cm, high: 3 cm}
  body.girdles.hip.pitch:      {low: 0 deg, high: 8 deg}
  body.girdles.shoulder.pitch: {low: -4 deg, high: 4 deg}
objective:
  terms:
    - {expr: "(7 - fall_time) if fell else 0", weight: 2}      # early falls cost most
    - {expr: "fell", weight: 5}
    - {expr: "abs(speed_mean - 0.6) / 0.1", weight: 1}
  aggregate: mean
  failed: 30
population: 10
generations: 12
seed: 1
sigma: 0.3
