# Speed from one descending drive (issue 11, docs/speed.md): the hind half-body (npgc sim hindlegs,
# support damping unchanged) over the PFCM drive `hind_drive` (1 = the paper's fixed-speed walk).
#   npgc sweep examples/sweeps/speed_hindlegs.yaml -j 1 --out runs/speed-hindlegs
#   python tools/speed_maps.py            # tables and figures of docs/speed.md
sweep: speed-hindlegs
target: hindlegs
duration: 12 s                   # as tools/acceptance.py: analysed over seconds 2-12
settle: 2 s
parameters:
  hind_drive: {grid: [0.0, 0.05, 0.1, 0.15, 0.2, 0.3, 0.5, 0.7, 1.0, 1.25, 1.5, 1.75, 2.0, 2.05, 2.25, 2.5, 2.75, 3.0, 3.25, 3.5,
                      3.75, 4.0, 4.25, 4.5, 4.75, 5.0, 5.25, 5.5, 5.75, 6.0, 6.25, 6.5, 6.75, 7.0]}
metrics: [speed_mean, fell, diverged, cycles, cycle_period, cycle_period_cv, stance_duration, swing_duration,
          duty_factor, phase_left_right]
