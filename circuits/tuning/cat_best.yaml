# The whole cat's coordination, roll and pitch values (and girdle pitch, trunk COM); every value
# not in the paper (cat_walk.circuit params, docs/deviations.md). History (docs/quadruped.md):
# tools/cat_search.py stage 14's generation-12 best (#20), then a dt/2-scored search around the
# soft hind landing (#44, its generation-10 best), with the placement held until touchdown (#45).
# Then a search scored on an eight-run battery (#48, runs/cat-s24 generation 3).
# Then its generation-5 candidate that walked every one of 20 fresh 30 s runs at dt, dt/2 and dt/4 (#51).
set:
  "roll_tone": 0.48027284047409935
  "roll_k_stance": 0.06316130772584408
  "roll_k_swing": 0.8694130176680877
  "roll_kp": 10.733709297627055
  "roll_kv": "0.7141256473100076 s"
  "roll_k_len": 18.098193991212945
  "roll_kv_len": "0.43240551579673164 s"
  "coord_contra": 0.5728628275519764
  "coord_contra_fore": 0.32978937891738697
  "coord_touch": 1.0245282271133078
  "coord_ipsi": 2.119702354613451
  "coord_fore_hold": 0.7221002920857076
  "coord_fore_gate": 0.09779860205113354
  "coord_swing_delay": "78.18783274116419 ms"
  "coord_land_delay": "204.87514620765626 ms"
  "coord_land_force": "3.142353812640073 N"
  "coord_unload": 1.4193325652696005
  "coord_unload_force": "5.774911029467845 N"
  "pitch_k_fore": 1.1321971404462239
  "pitch_k_hind": 1.3108633379521109
  "pitch_kp": 1.0606149570190873
  "pitch_kv": "0.8168752193006056 s"
  "trunk_com": "2.206340641060549 cm"
  "body.girdles.hip.pitch": "7.801465443367805 deg"
  "body.girdles.shoulder.pitch": "-4.01471396500928 deg"
  "land_soft_hind": 0.07046977555151554
  "land_soft_fore": 0.005132034090482354
  "roll_place": 0.1755899945240506
  "roll_place_hold": 1.0
  "roll_place_gain": "5.176275765458931 s/m"
