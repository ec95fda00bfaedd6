# tools/cat_search.py best: score 19.0459, fall None, speed 0.561 m/s (generation 12)
set:
  "roll_tone": 0.42985741236518893
  "roll_k_stance": 0.009458432173537912
  "roll_k_swing": 0.4139380113879208
  "roll_kp": 17.419137946957754
  "roll_kv": "0.638491476730256 s"
  "roll_k_len": 14.695758512208426
  "roll_kv_len": "0.3842513742559853 s"
  "coord_contra": 0.5679670051991438
  "coord_contra_fore": 0.31849831934222134
  "coord_touch": 1.0245282271133078
  "coord_ipsi": 2.119702354613451
  "coord_fore_hold": 0.7178511197361377
  "coord_fore_gate": 0.09779860205113354
  "coord_swing_delay": "78.18783274116419 ms"
  "coord_land_delay": "204.87514620765626 ms"
  "coord_land_force": "3.142353812640073 N"
  "coord_unload": 1.1799930455470333
  "coord_unload_force": "5.840879317504777 N"
  "pitch_k_fore": 0.9726738182584566
  "pitch_k_hind": 1.2322323229848928
  "pitch_kp": 1.0606149570190873
  "pitch_kv": "0.8168752193006056 s"
  "trunk_com": "2.206340641060549 cm"
  "body.girdles.hip.pitch": "7.801465443367805 deg"
  "body.girdles.shoulder.pitch": "-4.01471396500928 deg"
