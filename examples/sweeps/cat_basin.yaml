# The whole cat's basin (issue 10, docs/quadruped.md #33): starts whose speed differs from the
# scenario's by 0, +-1, ..., +-5 micrometres per second (a change no measure could see), at the
# scenario's step and at dt/2. The walk is chaotic (two starts 1 um/s apart part within seconds),
# so its fall time is a distribution over such starts: the table's fall times and how many of the
# 22 runs walk the 30 s are the figures that compare two sets of values; one run is one sample.
# tools/acceptance.py cat runs the first ten offsets at dt (its "basin" rows).
#   npgc sweep examples/sweeps/cat_basin.yaml -j 2              (22 runs, about 3 min on 2 cores)
sweep: cat-basin
target: cat
duration: 30 s
settle: 2 s
parameters:
  start_speed: {add: [0 m/s, 1e-6 m/s, -1e-6 m/s, 2e-6 m/s, -2e-6 m/s, 3e-6 m/s, -3e-6 m/s,
                      4e-6 m/s, -4e-6 m/s, 5e-6 m/s, -5e-6 m/s]}
  dt: [0.5 ms, 0.25 ms]
metrics: [fell, fall_time, fall_reason, speed_mean, phases.LF.mean, gait]
