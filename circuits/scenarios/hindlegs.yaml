# The paper's hind-leg experiment (section 4): the hind half of the cat, the front of the
# trunk on a support that holds it at a set height and moves forward freely, with viscous
# damping on its forward progression (the forelegs' braking role); pitch free, roll and yaw
# locked (prismatic x -> 1 g slider -> revolute pitch, as walking-feasibility.md built it).
# Values: [WR] = ../shared/reference/walking-robustness.md, "Best set's parameters".
scenario: hindlegs
doc: hind half-body, front of the trunk on a damped forward-moving support
body: bodies/cat.yaml
legs: [LH, RH]
root: support
support: front
start:
  LH: {solve: knee, foot_still: true}   # stance leg: knee solved for toe contact [WR]; toe starts at rest
  RH: {solve: knee}                     # swing leg: knee solved for the toe 1 cm up [WR]
parameters:
  dt: 0.5 ms                # chosen by the dt test (docs/body.md, tests/test_body_sim.py)
  duration: 12 s            # issue 4: 2 s of settling + at least 10 s
  record_dt: 1 ms
  support_height: 0.2372 m      # started from [WR]'s 0.234 m; tuned: tune_gait.py hind1-3 (2026-12-14), battery 13/14 (docs/walking.md); the hip rides at 0.222 m
  support_damping: 1.8 N*s/m    # started from [WR]'s 1.25; tuned: tune_gait.py hind1-3 (2026-12-14), battery 13/14; speed follows it (walking.md ranges)
  push: 0 N
  start_speed: 0.5 m/s      # [WR] nominal start speed
  start_pitch: -2.27 deg        # - = hips lower; [WR] -4 deg did not fit our rig's stance posture; tuned: tune_gait.py hind1-3 (2026-12-14), battery 13/14; then npgc tune circuits/tuning/hindlegs_startup.yaml (2026-12-14)
  trunk_mass: 1.83 kg       # [WR]/[WF] the hind half's share of the trunk
  trunk_com: -2 cm          # [WR] COM 0.12 m in front of the hips (hips at -14 cm)
  friction: 1.0
  fmax_scale: 1.0
  max_joint_speed: 200 rad/s   # divergence bound [est]: walking joints stay below ~20 rad/s
  activation_init: 0.0
  LH.hip: -32.78 deg            # stance leg in early stance ([WR] -52 deg sat down here); tuned: tune_gait.py hind1-3 (2026-12-14), battery 13/14
  LH.knee: 60 deg           # initial guess, solved
  LH.ankle: -66.75 deg          # [WR]; tuned: tune_gait.py hind1-3 (2026-12-14), battery 13/14; then npgc tune circuits/tuning/hindlegs_startup.yaml (2026-12-14)
  LH.hip.speed: -0.27 rad/s # [WR]
  LH.foot_height: 1 mm          # [est] the stance toe starts 1 mm above the ground: exactly at 0 the first contact
                                # flips with the last bit of the start state (a discontinuity for golden tests)
  RH.hip: -3.137 deg            # swing leg just after lift-off ([WR] +20 deg); tuned: tune_gait.py hind1-3 (2026-12-14), battery 13/14; then npgc tune circuits/tuning/hindlegs_startup.yaml (2026-12-14)
  RH.knee: 60 deg           # initial guess, solved
  RH.ankle: -42.06 deg          # [WR]; tuned: tune_gait.py hind1-3 (2026-12-14), battery 13/14; then npgc tune circuits/tuning/hindlegs_startup.yaml (2026-12-14)
  RH.foot_height: 1 cm      # [WR] the lift-off leg must start unloaded
