# Speed from one descending drive (issue 11, docs/speed.md): the front half-body (npgc sim forelegs)
# over the PFCM drive `fore_drive` and the push. The paper's rule sets the push at each speed to the
# hind legs' steady reaction force at that speed: the hind support is a viscous damper, so that force
# is support_damping x speed = 1.8 N*s/m x v (1.0816 N at 0.601 m/s, docs/walking.md);
# tools/speed_maps.py finds, for each drive, the push on this grid where push = 1.8 N*s/m x speed, and
# runs again there by the rule (drives above 2.5 reached by a ramp from 2.5: direct starts sit down).
#   npgc sweep examples/sweeps/speed_forelegs.yaml -j 1 --out runs/speed-forelegs
sweep: speed-forelegs
target: forelegs
duration: 12 s
settle: 2 s
parameters:
  fore_drive: {grid: [0.1, 0.2, 0.3, 0.45, 0.6, 0.8, 1.0, 1.25, 1.5, 1.75, 2.0, 2.25, 2.5, 2.75, 3.0, 3.25, 3.5, 3.75, 4.0]}
  push: {grid: [0.5 N, 0.75 N, 1.0 N, 1.25 N, 1.5 N, 1.75 N, 2.0 N]}
metrics: [speed_mean, fell, diverged, cycles, cycle_period, cycle_period_cv, stance_duration, swing_duration,
          duty_factor, phase_left_right]
