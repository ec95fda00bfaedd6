# The hind legs walking, then the PFCM drive steps from 1 (0.60 m/s) to 2 (0.74 m/s) at 2 s
# (issue 11, docs/speed.md; the golden trace tests/golden/hindlegs_drive_step.npz).
#   npgc sim examples/scenarios/hindlegs_drive_step.yaml
scenario: hindlegs_drive_step
extends: hindlegs
doc: the hind-leg experiment with a step of the descending drive
parameters:
  duration: 8 s
events:
  - {event: step, param: hind_drive, t: 2 s, value: 2}
