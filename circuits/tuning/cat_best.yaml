# tools/cat_search.py best: score 0.4973, fall None, speed 0.551 m/s (generation 37)
set:
  "roll_tone": 0.3830771573286304
  "roll_k_stance": 0.5520855995223534
  "roll_k_swing": 0.5753619625778994
  "roll_kp": 5.560031811105837
  "roll_kv": "0.694901245980266 s"
  "roll_k_len": 9.577323507535581
  "roll_kv_len": "0.48798028632714635 s"
  "coord_contra": 0.26372512679962334
  "coord_contra_fore": 0.47635953258483527
  "coord_touch": 0.17396426574366855
  "coord_ipsi": 1.571396021930629
  "coord_fore_hold": 0.05289470402818597
  "coord_fore_gate": 0.23711951484558472
  "coord_swing_delay": "47.089198388421465 ms"
  "coord_land_delay": "151.8302789489195 ms"
  "coord_land_force": "1.27861599816962 N"
  "pitch_k_fore": 1.439907790337597
  "pitch_k_hind": 1.1281786788980095
  "pitch_kp": 1.2820655022305607
  "pitch_kv": "0.3050540816636575 s"
  "trunk_com": "1.6366017324469548 cm"
  "body.girdles.hip.pitch": "7.3238888390738905 deg"
  "body.girdles.shoulder.pitch": "-3.960331103835056 deg"
