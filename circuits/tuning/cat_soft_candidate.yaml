# Not used by any scenario: the best of a CMA-ES search scored at dt/2 (docs/quadruped.md #44),
# around the soft hind landing of #43. At dt/2 and dt/4 it walks longer than cat_best.yaml; at the
# scenario's dt (0.5 ms) it falls earlier. Try it over cat_best.yaml:
#   tools/cat_battery.py --set-file circuits/tuning/cat_best.yaml --set-file circuits/tuning/cat_soft_candidate.yaml
#   npgc sim cat --set-file circuits/tuning/cat_soft_candidate.yaml --dt 0.00025
set:   # every value not in the paper (cat_walk.circuit params; docs/deviations.md)
  "land_soft_hind": 0.08475441347532281
  "land_soft_fore": 0.0067831733057196995
  "roll_place": 0.5644094636995232
  "roll_k_swing": 0.36049969234250995
  "roll_kp": 13.993497374471051
  "roll_kv": "0.6977305395201335 s"
  "roll_tone": 0.4076801348846706
  "roll_k_len": 10.533327602487855
  "coord_unload": 1.2572522729606435
  "coord_unload_force": "5.160698171923218 N"
  "pitch_k_fore": 1.030651250049102
  "pitch_k_hind": 1.5111743252294219
