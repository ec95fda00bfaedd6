# The whole cat's coordination, roll and pitch values (and girdle pitch, trunk COM); every value
# not in the paper (cat_walk.circuit params, docs/deviations.md). History (docs/quadruped.md):
# tools/cat_search.py stage 14's generation-12 best (#20), then a dt/2-scored search around the
# soft hind landing (#44, its generation-10 best), with the placement held until touchdown (#45).
set:
  "roll_tone": 0.4076801348846706
  "roll_k_stance": 0.009458432173537912
  "roll_k_swing": 0.36049969234250995
  "roll_kp": 13.993497374471051
  "roll_kv": "0.6977305395201335 s"
  "roll_k_len": 10.533327602487855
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
  "coord_unload": 1.2572522729606435
  "coord_unload_force": "5.160698171923218 N"
  "pitch_k_fore": 1.030651250049102
  "pitch_k_hind": 1.5111743252294219
  "pitch_kp": 1.0606149570190873
  "pitch_kv": "0.8168752193006056 s"
  "trunk_com": "2.206340641060549 cm"
  "body.girdles.hip.pitch": "7.801465443367805 deg"
  "body.girdles.shoulder.pitch": "-4.01471396500928 deg"
  "land_soft_hind": 0.08475441347532281
  "land_soft_fore": 0.0067831733057196995
  "roll_place": 0.5644094636995232
  "roll_place_hold": 1.0
