# The hind legs walking, pushed: a scenario file that extends `hindlegs` (docs/scenarios.md) and
# adds events. Run: npgc sim examples/scenarios/hindlegs_push.yaml
scenario: hindlegs_push
extends: hindlegs
doc: the hind-leg experiment with fore-aft pushes on the trunk and a drive step
parameters:
  duration: 10 s
events:
  - {event: impulse, body: trunk, t: 4 s, J: "0.15, 0, 0 N*s"}     # forward push (trunk 1.83 kg: +0.08 m/s)
  - {event: impulse, body: trunk, t: 6.5 s, J: "-0.15, 0, 0 N*s"}  # backward push
  - {event: force, body: LH.foot, from: 8 s, to: 8.1 s, F: "0, 0, 3 N"}   # a lift under the left foot
