# Search space of tools/tune_gait.py for the forelegs experiment (issue 4).
# Base values: the current circuits/bodies/cat.yaml and circuits/scenarios/forelegs.yaml.
# The push is not tuned: it is the hindlegs run's steady reaction force (the paper's rule).
experiment: forelegs
duration: 10
generations: 18
popsize: 10
sigma: 0.8
seed: 2
start: {}
battery: [nominal, dt/2, support+1cm, support-1cm, fmax*0.9, fmax*1.1, v0=0.3, v0=0.8, push*0.5, push*1.5]
params:
  - {key: "body:leg_types.fore.muscles.BC.fmax", unit: N, rel: 0.12}
  - {key: "body:leg_types.fore.muscles.BC.l0", unit: cm, rel: 0.08}
  - {key: "body:leg_types.fore.muscles.BC.x_ref", abs: 0.02, lo: 0.4, hi: 1.3}
  - {key: "body:leg_types.fore.muscles.BC.arms.shoulder", unit: cm, rel: 0.08}
  - {key: "body:leg_types.fore.muscles.LD.fmax", unit: N, rel: 0.12}
  - {key: "body:leg_types.fore.muscles.LD.l0", unit: cm, rel: 0.08}
  - {key: "body:leg_types.fore.muscles.LD.x_ref", abs: 0.02, lo: 0.4, hi: 1.3}
  - {key: "body:leg_types.fore.muscles.LD.arms.shoulder", unit: cm, rel: 0.08}
  - {key: "body:leg_types.fore.muscles.B.fmax", unit: N, rel: 0.12}
  - {key: "body:leg_types.fore.muscles.B.l0", unit: cm, rel: 0.08}
  - {key: "body:leg_types.fore.muscles.B.x_ref", abs: 0.02, lo: 0.4, hi: 1.3}
  - {key: "body:leg_types.fore.muscles.B.arms.shoulder", unit: cm, rel: 0.08}
  - {key: "body:leg_types.fore.muscles.B.arms.elbow", unit: cm, rel: 0.08}
  - {key: "body:leg_types.fore.muscles.T.fmax", unit: N, rel: 0.12}
  - {key: "body:leg_types.fore.muscles.T.l0", unit: cm, rel: 0.08}
  - {key: "body:leg_types.fore.muscles.T.x_ref", abs: 0.02, lo: 0.4, hi: 1.3}
  - {key: "body:leg_types.fore.muscles.T.arms.shoulder", unit: cm, rel: 0.08}
  - {key: "body:leg_types.fore.muscles.T.arms.elbow", unit: cm, rel: 0.08}
  - {key: "body:leg_types.fore.muscles.WE.fmax", unit: N, rel: 0.12}
  - {key: "body:leg_types.fore.muscles.WE.l0", unit: cm, rel: 0.08}
  - {key: "body:leg_types.fore.muscles.WE.x_ref", abs: 0.02, lo: 0.4, hi: 1.3}
  - {key: "body:leg_types.fore.muscles.WE.arms.wrist", unit: cm, rel: 0.08}
  - {key: "body:leg_types.fore.joints.wrist.soft.lower", unit: deg, abs: 3, lo: -45, hi: -20}
  - {key: "body:leg_types.fore.joints.wrist.soft.width", unit: rad, rel: 0.2}
  - {key: "body:leg_types.fore.joints.elbow.soft.upper", unit: deg, abs: 3, lo: -35, hi: -12}
  - {key: "body:leg_types.fore.joints.wrist.stiffness", unit: N*m/rad, rel: 0.2}
  - {key: "scn:support_height", unit: cm, abs: 0.5}
  - {key: "scn:LF.shoulder", unit: deg, abs: 4}
  - {key: "scn:RF.shoulder", unit: deg, abs: 5}
  - {key: "scn:LF.wrist", unit: deg, abs: 4}
  - {key: "scn:RF.elbow", unit: deg, abs: 5}
  - {key: "scn:start_pitch", unit: deg, abs: 1}
