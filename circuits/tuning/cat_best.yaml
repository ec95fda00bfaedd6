# The whole cat's coordination, roll and pitch values (and girdle pitch, trunk COM); every value
# not in the paper (cat_walk.circuit params, docs/deviations.md). History (docs/quadruped.md):
# tools/cat_search.py stage 14's generation-12 best (#20), then a dt/2-scored search around the
# soft hind landing (#44, its generation-10 best), with the placement held until touchdown (#45).
# Then a search scored on an eight-run battery (#48, runs/cat-s24 generation 3).
set:
  "roll_tone": 0.4644560487594432
  "roll_k_stance": 0.05970834704343489
  "roll_k_swing": 0.5447067217231936
  "roll_kp": 18.66516569033078
  "roll_kv": "0.7153053877102539 s"
  "roll_k_len": 30.04310516656448
  "roll_kv_len": "0.447313837791133 s"
  "coord_contra": 0.7244793637253507
  "coord_contra_fore": 0.3197199656374807
  "coord_touch": 1.0245282271133078
  "coord_ipsi": 2.119702354613451
  "coord_fore_hold": 0.5777562456861518
  "coord_fore_gate": 0.09779860205113354
  "coord_swing_delay": "78.18783274116419 ms"
  "coord_land_delay": "204.87514620765626 ms"
  "coord_land_force": "3.142353812640073 N"
  "coord_unload": 1.2316858490155447
  "coord_unload_force": "6.107288864753448 N"
  "pitch_k_fore": 1.0423811432950385
  "pitch_k_hind": 1.497278788232701
  "pitch_kp": 1.0606149570190873
  "pitch_kv": "0.8168752193006056 s"
  "trunk_com": "2.206340641060549 cm"
  "body.girdles.hip.pitch": "7.801465443367805 deg"
  "body.girdles.shoulder.pitch": "-4.01471396500928 deg"
  "land_soft_hind": 0.0822867316894801
  "land_soft_fore": 0.026822156565991136
  "roll_place": 0.2149248607041101
  "roll_place_hold": 1.0
  "roll_place_gain": "5.365503338691765 s/m"
