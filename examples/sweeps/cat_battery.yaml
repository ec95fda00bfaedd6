# The whole cat's battery (issue 10, docs/quadruped.md): the `cat` scenario as its files say, then
# one condition at a time: dt/2 and a start speed of 0.55 and 0.65 m/s (the four conditions the
# searches of #16-#51 scored on). 30 s runs; a fall by the analysis's rule (docs/analysis.md).
#   npgc sweep examples/sweeps/cat_battery.yaml -j 2            (4 runs, about 30 s on 2 cores)
# Another cat's values: a copy of this file with `set_files: [its best.yaml]` (or `set:`).
sweep: cat-battery
target: cat
design: one-at-a-time
duration: 30 s
settle: 2 s
parameters:
  dt: [0.25 ms]
  start_speed: [0.55 m/s, 0.65 m/s]
metrics: [fell, fall_time, fall_reason, speed_mean, legs.LH.duty_factor, legs.RH.duty_factor,
          legs.LF.duty_factor, legs.RF.duty_factor, phases.LF.mean, gait, walk_fraction]
