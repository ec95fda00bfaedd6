# The whole cat walking in free 3D (issue 10), started from the half bodies' walks: four leg
# controllers with the inter-leg rules and the roll control of circuits/cat_walk.circuit, on
# circuits/bodies/cat_roll.yaml (abduction joints and muscles, 4 cm paws), a FreeJoint root,
# flat ground. The `cat` scenario extends it and starts from this scenario's own walk
# (tools/cat_start.py --walk). docs/quadruped.md.
scenario: cat_rigs
doc: the whole cat, free 3D, started from the walking half bodies (hindlegs and forelegs stopped at a phase)
body: bodies/cat_roll.yaml
circuit: ../cat_walk.circuit
set_files:
  - ../tuning/cat_rig_start.yaml   # the start state: tools/cat_start.py (the walking half bodies stopped at a chosen phase)
  - ../tuning/cat_best.yaml    # the coordination, roll and pitch values (and girdle pitch, trunk COM) found by the searches of docs/quadruped.md
legs: [LH, RH, LF, RF]
root: free
# the toes held still at the start (#49 in docs/quadruped.md: LH's and RF's, though LH and RF are
# the legs in the air at this start; the values were searched from it as it is)
start:
  LH: {solve: knee, foot_still: true}    # stance, as hindlegs' LH
  RH: {solve: knee}                      # swing, as hindlegs' RH
  LF: {solve: elbow}                     # swing, as forelegs' RF
  RF: {solve: elbow, foot_still: true}   # stance, as forelegs' LF
parameters:
  dt: 0.5 ms
  duration: 30 s
  record_dt: 1 ms
  start_height: 0.222 m     # the hind rig's hip height (docs/walking.md); the trunk axis at the hips
  start_speed: 0.6 m/s
  start_pitch: 0 deg
  # not in the paper: the trunk's mass and COM from the two rigs' loads (each girdle carries what
  # its rig's legs carried: hind 10.25 N, fore 12.65 N): 2.33 kg, 55 % on the forelegs, close
  # to the cat's 57-60 % [BM 5a]
  trunk_mass: 2.33 kg
  trunk_com: 1.46 cm
  friction: 1.0
  fmax_scale: 1.0
  max_joint_speed: 200 rad/s
  activation_init: 0.0
  LH.hip: -32.78 deg        # hindlegs' stance leg
  LH.knee: 60 deg
  LH.ankle: -66.75 deg
  LH.foot_height: 1 mm
  RH.hip: -3.137 deg        # hindlegs' swing leg
  RH.knee: 60 deg
  RH.ankle: -42.06 deg
  RH.foot_height: 1 cm
  RF.shoulder: -3.688 deg   # forelegs' stance leg
  RF.elbow: -35 deg
  RF.wrist: -25.91 deg
  RF.foot_height: 1 mm
  LF.shoulder: 56.27 deg    # forelegs' swing leg
  LF.elbow: -81.73 deg
  LF.wrist: 10 deg
  LF.foot_height: 1 cm
