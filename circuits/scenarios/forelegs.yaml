# The paper's foreleg experiment (section 4): the front half of the cat, the rear of the
# trunk on a support (a pivot on a slider), a constant forward push on the body (the hind
# legs' propulsion). Values: [FF] = ../shared/reference/forelegs-feasibility.md, "final2".
scenario: forelegs
doc: front half-body, rear of the trunk on a support, constant forward push
body: bodies/cat.yaml
legs: [LF, RF]
root: support
support: rear
start:
  LF: {solve: elbow, foot_still: true}   # stance leg at the AEP, paw on the ground, paw at rest [FF]
  RF: {solve: elbow}                      # swing leg at the PEP [FF]; elbow solved for the paw 1 cm up
parameters:
  dt: 0.5 ms
  duration: 12 s
  record_dt: 1 ms
  support_height: 0.2295 m  # [FF] rear pivot height
  support_damping: 0 N*s/m  # [FF] the slider is undamped
  push: 0.93 N
  # push: the paper's rule is "the steady reaction force of the hind-leg run". Until issue 4
  # measures ours (npgdsl.body.sim.steady_support_force on a walking hindlegs trace, seconds
  # 2-12), the default is the one walking-feasibility.md measured (mean 0.93 N); [FF] walked
  # with 0.2-1.3 N and 0.93 N gave 0.609 m/s.
  start_speed: 0.6 m/s      # [FF]
  start_pitch: 0 deg
  trunk_mass: 2.0 kg        # [FF] the front half's share
  trunk_com: 4.05 cm        # [FF] COM 0.1805 m in front of the rear pivot (pivot at -14 cm)
  friction: 1.0
  fmax_scale: 1.0
  max_joint_speed: 200 rad/s
  activation_init: 0.0
  LF.shoulder: 0 deg        # [FF] AEP
  LF.elbow: -35 deg         # [FF] (initial guess, solved for contact)
  LF.wrist: -25 deg         # [FF]
  LF.foot_height: 0 cm
  RF.shoulder: 60 deg       # [FF] PEP
  RF.elbow: -70 deg         # [FF]
  RF.wrist: 10 deg          # [FF]
  RF.foot_height: 1 cm      # [est] as the hind swing leg ([WR] rec. 7: the lift-off leg must start unloaded)
