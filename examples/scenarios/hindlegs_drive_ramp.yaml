# The hind legs walking while the PFCM drive ramps linearly from 1 (0.60 m/s) to 2 between 1.5 s
# and 3.5 s (issue 11, docs/speed.md; the golden trace tests/golden/hindlegs_drive_ramp.npz).
#   npgc sim examples/scenarios/hindlegs_drive_ramp.yaml
scenario: hindlegs_drive_ramp
extends: hindlegs
doc: the hind-leg experiment with a linear ramp of the descending drive
parameters:
  duration: 8 s
events:
  - {event: ramp, param: hind_drive, from: 1.5 s, to: 3.5 s, value: 2}
