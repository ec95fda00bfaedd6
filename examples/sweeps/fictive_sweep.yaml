# How the fictive NPG's rhythm depends on the extensor half's T1 time constant and on the
# H -> T1 weight (examples/fictive.circuit). Run:  npgc sweep examples/sweeps/fictive_sweep.yaml
sweep: fictive-t1
target: fictive                 # a bodyless scenario; or a .circuit file, or a body scenario
duration: 5 s
settle: 1 s                     # the rhythm is measured after this
parameters:
  npg.extensor.T1.tau:
    range: {start: 80 ms, stop: 240 ms, num: 5}
  h_to_t1:
    grid: [1.3, 1.5, 1.7, 2.0]
metrics: [period, duty, period_cv, cycles, oscillating]
