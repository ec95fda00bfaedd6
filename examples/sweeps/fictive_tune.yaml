# Tune the fictive NPG (examples/fictive.circuit) to a 0.6 s cycle with a 60 % extensor phase,
# robust to dt (a run at half the step) and to +-10 % on the H -> T1 weight (tuned too).
#   npgc tune examples/sweeps/fictive_tune.yaml
tune: fictive-period
target: fictive
duration: 5 s
settle: 1 s
parameters:
  npg.extensor.T1.tau: {low: 50 ms, high: 400 ms, log: true}
  npg.flexor.T1.tau:   {low: 50 ms, high: 400 ms, log: true}
  h_to_t1:             {low: 1.2, high: 3.0}   # the battery scales it by 0.9: it must stay oscillating
objective:
  terms:
    - {expr: "abs(period - 0.6) / 0.6", weight: 1}
    - {expr: "abs(duty - 0.6)", weight: 0.5}
    - {expr: "0 if oscillating else 1", weight: 5}
  aggregate: mean          # over the battery: mean, max or sum
  failed: 10               # a run that fails, diverges or lacks a metric scores this
battery:
  - {name: nominal}
  - {name: dt_half, dt: 0.25 ms}
  - {name: h_t1_low,  scale: {h_to_t1: 0.9}}
  - {name: h_t1_high, scale: {h_to_t1: 1.1}}
population: 8
generations: 12
seed: 3
