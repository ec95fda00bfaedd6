# The whole cat's coordination, roll and pitch values (and girdle pitch, trunk COM); every value
# not in the paper (cat_walk.circuit params, docs/deviations.md). History (docs/quadruped.md):
# tools/cat_search.py (retired for `npgc tune`; docs/quadruped.md) stage 14's generation-12 best (#20), then a dt/2-scored search around the
# soft hind landing (#44, its generation-10 best), with the placement held until touchdown (#45).
# Then a search scored on an eight-run battery (#48, runs/cat-s24 generation 3).
# Then its generation-5 candidate that walked every one of 20 fresh 30 s runs at dt, dt/2 and dt/4 (#51).
# Then a search from the walk start scored on nine runs with five pushes of its own (#56: runs/cat-s31, seed 31), its generation-0 second candidate.
set:
  "roll_tone": 0.47003151941364363
  "roll_k_stance": 0.00018814172902516973
  "roll_k_swing": 0.8191170007626702
  "roll_kp": 10.92557012997701
  "roll_kv": "0.7630687003239288 s"
  "roll_k_len": 22.98141948840691
  "roll_kv_len": "0.45987442418508023 s"
  "coord_contra": 0.5395282753019752
  "coord_contra_fore": 0.3122033578881628
  "coord_touch": 1.0279233944099124
  "coord_ipsi": 2.119702354613451
  "coord_fore_hold": 0.7206797926350113
  "coord_fore_gate": 0.09779860205113354
  "coord_swing_delay": "78.18783274116419 ms"
  "coord_land_delay": "172.19570185578493 ms"
  "coord_land_force": "3.0745736233086443 N"
  "coord_unload": 1.595410114046541
  "coord_unload_force": "5.671743138048482 N"
  "pitch_k_fore": 0.9417335558541748
  "pitch_k_hind": 1.1371623223780114
  "pitch_kp": 1.0606149570190873
  "pitch_kv": "0.8168752193006056 s"
  "trunk_com": "2.206340641060549 cm"
  "body.girdles.hip.pitch": "7.801465443367805 deg"
  "body.girdles.shoulder.pitch": "-4.01471396500928 deg"
  "land_soft_hind": 0.0888836075089134
  "land_soft_fore": 0.05000623754517795
  "roll_place": 0.08151896961379997
  "roll_place_hold": 1.0
  "roll_place_gain": "5.079397708738103 s/m"
