# tools/cat_search.py best: score 15.8901, fall None, speed 0.562 m/s (generation 4)
set:
  "roll_tone": 0.4773981472749212
  "roll_k_stance": 0.05541229463731204
  "roll_k_swing": 0.323125675290751
  "roll_kp": 7.408169081946434
  "roll_kv": "0.6810932515612276 s"
  "roll_k_len": 12.445797098034694
  "roll_kv_len": "0.4238045159599379 s"
  "coord_contra": 0.523093407917836
  "coord_contra_fore": 0.25381611146376226
  "coord_touch": 1.134075990516762
  "coord_ipsi": 1.999737820530659
  "coord_fore_hold": 0.6821808994977253
  "coord_fore_gate": 0.010441435319466884
  "coord_swing_delay": "97.95529574957541 ms"
  "coord_land_delay": "195.1092405100107 ms"
  "coord_land_force": "2.799543840273214 N"
  "coord_unload": 0.07997706657266195
  "coord_unload_force": "8.83311345006253 N"
  "pitch_k_fore": 1.0527714293158577
  "pitch_k_hind": 1.2404924550771474
  "pitch_kp": 1.8225219350569621
  "pitch_kv": "0.9838882002414959 s"
  "trunk_com": "2.273042749775994 cm"
  "body.girdles.hip.pitch": "7.952614134790609 deg"
  "body.girdles.shoulder.pitch": "-3.814798294504094 deg"
