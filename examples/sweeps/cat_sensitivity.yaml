# What moves the whole cat's duty factors (docs/quadruped.md #59): one value at a time around the
# committed cat (circuits/scenarios/cat.yaml with circuits/tuning/cat_best.yaml), the others left
# at the scenario's own. Each pair of values is the 2026-12-18 cat_best.yaml value x0.8 and x1.2
# (the drives +-0.1, trunk_com +-0.5 cm, the shoulder girdle +-1.5 deg).
#   npgc sweep examples/sweeps/cat_sensitivity.yaml          (25 runs of 20 s, about 2 min on 2 cores)
sweep: cat-sensitivity
target: cat
design: one-at-a-time
duration: 20 s
settle: 2 s
parameters:
  hind_drive: [0.9, 1.1]
  fore_drive: [0.9, 1.1]
  trunk_com: [1.706 cm, 2.706 cm]
  body.girdles.shoulder.pitch: [-5.515 deg, -2.515 deg]
  roll_kv: [0.6105 s, 0.9157 s]
  roll_k_swing: [0.6553, 0.9829]
  coord_unload: [1.2763, 1.9145]
  coord_unload_force: [4.537 N, 6.806 N]
  coord_land_force: [2.460 N, 3.689 N]
  pitch_k_fore: [0.7534, 1.1301]
  pitch_k_hind: [0.9097, 1.3646]
  land_soft_hind: [0.0711, 0.1067]
metrics: [fell, fall_time, speed_mean, legs.LH.duty_factor, legs.RH.duty_factor, legs.LF.duty_factor,
          legs.RF.duty_factor, phases.LF.mean, footfall_order]
