# What moves the whole cat's duty factors (docs/quadruped.md #59): one value at a time around the
# committed cat (circuits/scenarios/cat.yaml with circuits/tuning/cat_best.yaml), the others left
# at the scenario's own: each value x0.8 and x1.2 of its own, the drives +-0.1, trunk_com +-0.5 cm,
# the shoulder girdle +-1.5 deg.
#   npgc sweep examples/sweeps/cat_sensitivity.yaml          (25 runs of 20 s, about 40 s on 2 cores)
sweep: cat-sensitivity
target: cat
design: one-at-a-time
duration: 20 s
settle: 2 s
parameters:
  hind_drive: {add: [-0.1, 0.1]}
  fore_drive: {add: [-0.1, 0.1]}
  trunk_com: {add: [-0.5 cm, 0.5 cm]}
  body.girdles.shoulder.pitch: {add: [-1.5 deg, 1.5 deg]}
  roll_kv: {scale: [0.8, 1.2]}
  roll_k_swing: {scale: [0.8, 1.2]}
  coord_unload: {scale: [0.8, 1.2]}
  coord_unload_force: {scale: [0.8, 1.2]}
  coord_land_force: {scale: [0.8, 1.2]}
  pitch_k_fore: {scale: [0.8, 1.2]}
  pitch_k_hind: {scale: [0.8, 1.2]}
  land_soft_hind: {scale: [0.8, 1.2]}
metrics: [fell, fall_time, speed_mean, legs.LH.duty_factor, legs.RH.duty_factor, legs.LF.duty_factor,
          legs.RF.duty_factor, phases.LF.mean, footfall_order]
