# EXPERIMENT, NOT A WORKING START (issue 10, docs/quadruped.md "What was tried and failed" #32):
# the whole cat from STANDING at rest on four loaded paws (each paw 1 mm above the ground, the
# knees / elbows solved), the descending drives hind_drive and fore_drive stepped to 0.2 at 0 s
# and ramped back to 1 between 0.5 s and 2 s. Everything else is the `cat_rigs` scenario's (the
# cat started from the half bodies): its body, circuit, cat_best.yaml values, and
# cat_rig_start.yaml's neuron states (the NPGs' phases); start height and pitch are that file's. Measured (30 s): falls (rolls over) at 0.95 s at dt 0.5 ms
# and 0.97 s at dt/2, against the committed start's 21.8 s and 4.26 s; #32 lists the variants.
#   (its battery: examples/sweeps/cat_battery.yaml with `target: ../scenarios/cat_from_standing.yaml`)
#   npgc sim examples/scenarios/cat_from_standing.yaml
scenario: cat_from_standing
extends: cat_rigs
doc: the whole cat from standing on four paws, drives ramped up
parameters:
  start_speed: 0 m/s
  solve_feet: 1              # the scenario's start block solves each knee / elbow for its paw height
  LH.hip: -32.78 deg         # both hind legs in the hind rig's stance posture (cat.yaml's LH)
  LH.knee: 60 deg
  LH.ankle: -66.75 deg
  LH.foot_height: 1 mm
  RH.hip: -32.78 deg
  RH.knee: 60 deg
  RH.ankle: -66.75 deg
  RH.foot_height: 1 mm
  LF.shoulder: -3.688 deg    # both fore legs in the fore rig's stance posture (cat.yaml's RF)
  LF.elbow: -35 deg
  LF.wrist: -25.91 deg
  LF.foot_height: 1 mm
  RF.shoulder: -3.688 deg
  RF.elbow: -35 deg
  RF.wrist: -25.91 deg
  RF.foot_height: 1 mm
  LH.hip.speed: 0 rad/s
  LH.knee.speed: 0 rad/s
  LH.ankle.speed: 0 rad/s
  RH.hip.speed: 0 rad/s
  RH.knee.speed: 0 rad/s
  RH.ankle.speed: 0 rad/s
  LF.shoulder.speed: 0 rad/s
  LF.elbow.speed: 0 rad/s
  LF.wrist.speed: 0 rad/s
  RF.shoulder.speed: 0 rad/s
  RF.elbow.speed: 0 rad/s
  RF.wrist.speed: 0 rad/s
events:   # a ramp holds its param's nominal value before `from`: the steps make the drive low from 0 s
  - {event: step, param: hind_drive, t: 0 s, value: 0.2}
  - {event: step, param: fore_drive, t: 0 s, value: 0.2}
  - {event: ramp, param: hind_drive, from: 0.5 s, to: 2 s, start: 0.2, value: 1}
  - {event: ramp, param: fore_drive, from: 0.5 s, to: 2 s, start: 0.2, value: 1}
