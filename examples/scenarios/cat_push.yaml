# The whole cat walking, pushed sideways: a scenario file that extends `cat` (docs/scenarios.md,
# docs/quadruped.md) and adds one lateral impulse on the trunk. Run:
#   npgc sim examples/scenarios/cat_push.yaml
# The cat's mass is about 3.1 kg (trunk 2.33 kg + four legs), so 0.31 N*s gives it about
# 0.1 m/s sideways, the size of issue 10's push battery (whose J is the body's mass, 3.03 kg, times
# the velocity change). Measured (2026-12-18, the committed cat): no fall in the 12 s, 0.569 m/s;
# its phases and speed are within tolerance from the first stride after the push on
# (npgdsl.analysis.recovery: 0 strides; the target is 3). Before the analysis's stride fix the
# same run read 6 strides: a stride in which RF had landed just before LH counted as a phase off by a cycle.
# docs/quadruped.md has the 16-push battery.
scenario: cat_push
extends: cat
doc: the whole cat with a sideways push on the trunk at 6 s
parameters:
  duration: 12 s
events:
  - {event: impulse, body: trunk, t: 6 s, J: "0, 0.31, 0 N*s"}     # to the left: +0.1 m/s sideways
