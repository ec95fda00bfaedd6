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
  support_height: 0.2326 m      # [FF] rear pivot height; tuned: tune_gait.py fore1 (2026-12-14), battery 10/10
  support_damping: 0 N*s/m  # [FF] the slider is undamped
  push: 1.081 N
  # push: the paper's rule, "the steady reaction force of the hind-leg run": the mean support
  # reaction force npgdsl.body.sim.steady_support_force(trace, t0=2) of our walking `hindlegs`
  # run (12 s, seconds 2-12, the repository's files at the hind tuning stage 3; tools/acceptance.py
  # prints it as "support reaction force"), measured 1.0805 N on 2026-12-14. (The fore tuning ran
  # with 0.973 N, the stage-1 hind value; the fore gait walks with 0.25-1.5 x the push.)
  start_speed: 0.6 m/s      # [FF]
  start_pitch: 2.054 deg        # tuned: tune_gait.py fore1 (2026-12-14), battery 10/10
  trunk_mass: 2.0 kg        # [FF] the front half's share
  trunk_com: 4.05 cm        # [FF] COM 0.1805 m in front of the rear pivot (pivot at -14 cm)
  friction: 1.0
  fmax_scale: 1.0
  max_joint_speed: 200 rad/s
  activation_init: 0.0
  LF.shoulder: -3.688 deg       # [FF] AEP; tuned: tune_gait.py fore1 (2026-12-14), battery 10/10
  LF.elbow: -35 deg         # [FF] (initial guess, solved for contact)
  LF.wrist: -25.91 deg          # [FF]; tuned: tune_gait.py fore1 (2026-12-14), battery 10/10
  LF.foot_height: 1 mm         # [est] the stance paw starts 1 mm above the ground: exactly at 0 the first contact
                                # flips with the last bit of the start state (a discontinuity for golden tests)
  RF.shoulder: 56.27 deg        # [FF] PEP; tuned: tune_gait.py fore1 (2026-12-14), battery 10/10
  RF.elbow: -81.73 deg          # [FF]; tuned: tune_gait.py fore1 (2026-12-14), battery 10/10
  RF.wrist: 10 deg          # [FF]
  RF.foot_height: 1 cm      # [est] as the hind swing leg ([WR] rec. 7: the lift-off leg must start unloaded)
