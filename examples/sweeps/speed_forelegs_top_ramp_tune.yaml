# The forelegs past fore_drive_top, reached by a ramp (issue 11, docs/speed.md "The fore top terms
# searched from a ramp"; its best are circuits/forelegs.circuit's top values): the same top terms as
# speed_forelegs_top_tune.yaml, but every run starts at drive 2.5
# (a walk) and ramps the drive over 3-8 s (a scenario event) to 3.0, 3.25 or 3.5, with a push near
# the paper's rule for 0.9-0.95 m/s, and is measured over 10-20 s. Direct starts at drive 2.75 or
# more sit down within 2 s whatever these values (a start transient, docs/speed.md).
#   npgc tune examples/sweeps/speed_forelegs_top_ramp_tune.yaml -j 2 --out runs/tune-fore-top-ramp
tune: fore-top-ramp
target: forelegs
duration: 20 s
settle: 10 s
set: {fore_drive: 2.5}
parameters:
  fore_retract_top:   {low: 0, high: 0.15, start: 0.05}
  fore_push_top:      {low: 0, high: 0.1, start: 0.01}
  fore_support_top:   {low: 0, high: 0.1, start: 0.024}
  fore_swing_top:     {low: 0, high: 0.2, start: 0}
  fore_top_offset:    {low: 0, high: 0.5, start: 0.07}
  fore_land:          {low: 0, high: 1.5, start: 1.3}
  fore_land_delay:    {low: 50 ms, high: 200 ms, start: 135 ms}
objective:
  terms:
    - {expr: "-speed_mean", weight: 10}
    - {expr: "fell", weight: 10}
    - {expr: "max(0, cycle_period_cv - 0.05)", weight: 100}
    - {expr: "max(0, abs(phase_left_right - 0.5) - 0.1)", weight: 100}
  aggregate: mean
  failed: 10
battery:
  - name: d300
    set: {push: 1.62 N}
    events: [{event: ramp, param: fore_drive, from: 3 s, to: 8 s, value: 3.0}]
  - name: d325
    set: {push: 1.67 N}
    events: [{event: ramp, param: fore_drive, from: 3 s, to: 8 s, value: 3.25}]
  - name: d350
    set: {push: 1.71 N}
    events: [{event: ramp, param: fore_drive, from: 3 s, to: 8 s, value: 3.5}]
population: 10
generations: 16
seed: 96
sigma: 0.15
