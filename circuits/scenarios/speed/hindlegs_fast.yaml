# The PFCM drive of scenario hindlegs_fast (docs/speed.md): not in the paper.
set:
  hind_drive: 6.0     # measured 0.997 m/s (12 s, seconds 2-12; docs/speed.md)
