# hindlegs.yaml with another descending drive (issue 11, docs/speed.md): the same body, circuit,
# start and parameters; only the PFCM drive hind_drive differs (speed/hindlegs_slow.yaml).
scenario: hindlegs_slow
extends: hindlegs
doc: "the hind-leg experiment, slow walk: only the PFCM drive differs (docs/speed.md)"
set_files: [speed/hindlegs_slow.yaml]
