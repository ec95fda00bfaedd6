# The whole cat on a FreeJoint with four legs (for later work: no controller walks it yet).
scenario: free
doc: the whole cat on a FreeJoint, four legs, standing start
body: bodies/cat.yaml
circuit: cat.circuit      # the four-leg controller (circuits/cat.circuit); no circuit walks it yet
legs: [LH, RH, LF, RF]
root: free
start:
  LH: {solve: knee}
  RH: {solve: knee}
  LF: {solve: elbow}
  RF: {solve: elbow}
parameters:
  dt: 0.5 ms
  duration: 5 s
  record_dt: 1 ms
  start_height: 0.235 m     # [est] trunk centre (= hip height); hip height 0.20-0.24 m when walking [BM §5a]
  start_speed: 0 m/s
  start_pitch: 0 deg
  trunk_mass: 3.5 kg
  trunk_com: 2.8 cm
  friction: 1.0
  fmax_scale: 1.0
  max_joint_speed: 200 rad/s
  activation_init: 0.0
  LH.hip: -30 deg           # the reference posture of cat.yaml
  LH.knee: 60 deg
  LH.ankle: -60 deg
  LH.foot_height: 0 cm
  RH.hip: -30 deg
  RH.knee: 60 deg
  RH.ankle: -60 deg
  RH.foot_height: 0 cm
  LF.shoulder: 35 deg
  LF.elbow: -40 deg
  LF.wrist: -25 deg
  LF.foot_height: 0 cm
  RF.shoulder: 35 deg
  RF.elbow: -40 deg
  RF.wrist: -25 deg
  RF.foot_height: 0 cm
