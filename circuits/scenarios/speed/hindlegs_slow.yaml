# The PFCM drive of scenario hindlegs_slow (docs/speed.md): not in the paper.
set:
  hind_drive: 0.05     # measured 0.308 m/s (12 s, seconds 2-12; docs/speed.md)
