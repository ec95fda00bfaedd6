# The whole cat walking in free 3D (issue 10): four leg controllers with the inter-leg rules and
# the roll control of circuits/cat_walk.circuit, on circuits/bodies/cat_roll.yaml (abduction
# joints and muscles, 4 cm paws), a FreeJoint root, flat ground. docs/quadruped.md.
#
# It is `cat_rigs` (the body, circuit, tuned values and run parameters are that file's) started
# from a moment of its own walk: circuits/tuning/cat_start.yaml holds the whole state of
# `cat_rigs` at 0.35 of LH's cycle after 10 s (every neuron, joint angle and speed, muscle
# activation; the trunk's height, roll, pitch and six velocities), written by
#   PYTHONPATH=. .venv/bin/python tools/cat_start.py --walk
scenario: cat
extends: cat_rigs
doc: the whole cat, free 3D, four coordinated leg controllers with roll control, started from its own walk
set_files:
  - ../tuning/cat_start.yaml   # the start state: tools/cat_start.py --walk (cat_rigs' walk at a moment)
