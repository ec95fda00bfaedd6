# Search space of tools/tune_gait.py for the hindlegs experiment (issue 4).
# Stage 3: from the stage-2 result written into the files; the stage-2 battery plus the start speeds
# it dropped (0.6, 0.8 m/s) and a later stance-leg start (hip +4 deg).
experiment: hindlegs
duration: 10
generations: 6
popsize: 8
sigma: 0.3
seed: 4
cat_terms: true
start: {}
battery: [nominal, dt/2, support+1cm, support-1cm, fmax*0.9, fmax*1.1, v0=0.3, v0=0.6, v0=0.8, damping*0.75, damping*1.33, pitch-1.5deg, stance hip-4deg, stance hip+4deg]
params:
  - {key: "body:leg_types.hind.muscles.IP.fmax", unit: N, rel: 0.12}
  - {key: "body:leg_types.hind.muscles.IP.l0", unit: cm, rel: 0.08}
  - {key: "body:leg_types.hind.muscles.IP.x_ref", abs: 0.02, lo: 0.5, hi: 1.3}
  - {key: "body:leg_types.hind.muscles.IP.arms.hip", unit: cm, rel: 0.08}
  - {key: "body:leg_types.hind.muscles.AB.fmax", unit: N, rel: 0.12}
  - {key: "body:leg_types.hind.muscles.AB.l0", unit: cm, rel: 0.08}
  - {key: "body:leg_types.hind.muscles.AB.x_ref", abs: 0.02, lo: 0.5, hi: 1.3}
  - {key: "body:leg_types.hind.muscles.AB.arms.hip", unit: cm, rel: 0.08}
  - {key: "body:leg_types.hind.muscles.PB.fmax", unit: N, rel: 0.12}
  - {key: "body:leg_types.hind.muscles.PB.length_ref", unit: cm, rel: 0.05}   # L0 follows from the 85 % rule
  - {key: "body:leg_types.hind.muscles.PB.arms.hip", unit: cm, rel: 0.08}
  - {key: "body:leg_types.hind.muscles.PB.arms.knee", unit: cm, rel: 0.08}
  - {key: "body:leg_types.hind.muscles.VL.fmax", unit: N, rel: 0.12}
  - {key: "body:leg_types.hind.muscles.VL.l0", unit: cm, rel: 0.08}
  - {key: "body:leg_types.hind.muscles.VL.x_ref", abs: 0.02, lo: 0.5, hi: 1.3}
  - {key: "body:leg_types.hind.muscles.VL.arms.knee", unit: cm, rel: 0.08}
  - {key: "body:leg_types.hind.muscles.Gas.fmax", unit: N, rel: 0.12}
  - {key: "body:leg_types.hind.muscles.Gas.l0", unit: cm, rel: 0.08}
  - {key: "body:leg_types.hind.muscles.Gas.x_ref", abs: 0.02, lo: 0.5, hi: 1.3}
  - {key: "body:leg_types.hind.muscles.Gas.arms.knee", unit: cm, rel: 0.08}
  - {key: "body:leg_types.hind.muscles.Gas.arms.ankle", unit: cm, rel: 0.08}
  - {key: "body:leg_types.hind.muscles.Sol.fmax", unit: N, rel: 0.12}
  - {key: "body:leg_types.hind.muscles.Sol.l0", unit: cm, rel: 0.08}
  - {key: "body:leg_types.hind.muscles.Sol.x_ref", abs: 0.02, lo: 0.5, hi: 1.3}
  - {key: "body:leg_types.hind.muscles.Sol.arms.ankle", unit: cm, rel: 0.08}
  - {key: "body:leg_types.hind.muscles.TA.fmax", unit: N, rel: 0.12}
  - {key: "body:leg_types.hind.muscles.TA.l0", unit: cm, rel: 0.08}
  - {key: "body:leg_types.hind.muscles.TA.x_ref", abs: 0.02, lo: 0.5, hi: 1.3}
  - {key: "body:leg_types.hind.muscles.TA.arms.ankle", unit: cm, rel: 0.08}
  - {key: "scn:support_height", unit: cm, abs: 0.5}
  - {key: "scn:support_damping", unit: N*s/m, rel: 0.15}
  - {key: "scn:LH.hip", unit: deg, abs: 3}
  - {key: "scn:RH.hip", unit: deg, abs: 5}
  - {key: "scn:LH.ankle", unit: deg, abs: 4}
  - {key: "scn:RH.ankle", unit: deg, abs: 4}
  - {key: "scn:start_pitch", unit: deg, abs: 1}
