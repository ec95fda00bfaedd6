# The whole cat for free 3D walking (issue 10): circuits/bodies/cat.yaml with what roll needs,
# merged over it (`base:`, docs/body.md): a hip and a shoulder abduction/adduction joint per leg
# driven by a pair of Hill muscles, and a paw 4 cm across. Every value here is not in the paper;
# docs/deviations.md ("The whole cat") lists them; docs/quadruped.md says why.
base: cat.yaml
body: cat_roll

girdles:
  hip:      {pitch: 0 deg}      # not in the paper: the hip joints' frame pitch (quadruped-feasibility.md: -3.1 deg was needed there); tuned per scenario
  shoulder: {pitch: 0 deg}      # not in the paper: as the hip

leg_types:
  hind:
    segments:
      # not in the paper [est]: the femoral head's link between the abduction and the flexion axes,
      # 5 mm, 10 g, a point-like inertia (it only carries the two axes apart)
      pelvis: {length: 5 mm, mass: 0.01 kg, radius: 5 mm, inertia: [1e-6 kg*m^2, 1e-6 kg*m^2, 1e-6 kg*m^2]}
      foot:  {length: 0.065 m, mass: 0.02 kg, radius: 7 mm, collide: true, paw_width: 4 cm}   # not in the paper: a paw 4 cm across, at most a cat's ([BM] paw 2.5-3 cm; issue 10's ceiling 4 cm)
    joints:
      abduction:
        parent: girdle
        child: pelvis
        axis: [1, 0, 0]
        mirror: true                   # + = abduction (foot away from the midline) on both sides
        positive: abduction
        range: [-30 deg, 30 deg]       # not in the paper [est]: cat hip ab/adduction in walking stays within about +-10 deg
        damping: 0.01 N*m*s/rad        # not in the paper [est]: joint damping, 5x the flexion axes' (the link is light)
        soft: {lower: -20 deg, upper: 20 deg, stiffness: 0.15 N*m, width: 0.1 rad, max_torque: 3 N*m}   # not in the paper: as the sagittal joints
      hip:
        parent: pelvis                 # the flexion axis now hangs below the abduction axis
    reference_posture: {abduction: 0 deg}
    muscles:
      # not in the paper [est]: hip abductor (gluteus medius/minimus) and adductor (adductor femoris,
      # gracilis) lumped; Fmax of the IP's order [BM 1b], arm 1 cm, L0 and x_ref as the hind flexors'
      ABD: {fmax: 60 N, l0: 3.0 cm, x_ref: 1.0, fibre: fast, arms: {abduction: 1.0 cm}}   # + shortens as the leg abducts
      ADD: {fmax: 60 N, l0: 3.0 cm, x_ref: 1.0, fibre: fast, arms: {abduction: -1.0 cm}}
  fore:
    segments:
      scapula: {length: 5 mm, mass: 0.01 kg, radius: 5 mm, inertia: [1e-6 kg*m^2, 1e-6 kg*m^2, 1e-6 kg*m^2]}   # not in the paper [est]: as the hind link
      hand:    {length: 0.045 m, mass: 0.015 kg, radius: 6 mm, collide: true, paw_width: 4 cm}   # not in the paper: as the hind paw
    joints:
      abduction:
        parent: girdle
        child: scapula
        axis: [1, 0, 0]
        mirror: true
        positive: abduction
        range: [-30 deg, 30 deg]       # not in the paper [est]
        damping: 0.01 N*m*s/rad        # not in the paper [est]
        soft: {lower: -20 deg, upper: 20 deg, stiffness: 0.15 N*m, width: 0.1 rad, max_torque: 3 N*m}
      shoulder:
        parent: scapula
    reference_posture: {abduction: 0 deg}
    muscles:
      # not in the paper [est]: shoulder abductor (deltoid, infraspinatus) and adductor (pectorals) lumped
      ABD: {fmax: 60 N, l0: 3.0 cm, x_ref: 1.0, fibre: fast, arms: {abduction: 1.0 cm}}
      ADD: {fmax: 60 N, l0: 3.0 cm, x_ref: 1.0, fibre: fast, arms: {abduction: -1.0 cm}}
