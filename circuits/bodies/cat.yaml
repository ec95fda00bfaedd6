# The cat: trunk, two hind legs and two forelegs in parasagittal planes (a 3D body).
# Format: docs/body.md. Frame: x forward, y to the left, z up; every leg joint turns
# about +y, so a positive angle always moves the distal end backward.
#
# Sources, cited per value:
#   [BM §n]  ../shared/reference/biomech.md, section n ([V] verified, [R] recalled, [E] estimated there)
#   [WF]     ../shared/reference/walking-feasibility.md, "Final parameters" (hind half-body that walked)
#   [WR]     ../shared/reference/walking-robustness.md, "Best set's parameters ((e) soft limits, tuned; 11/14)"
#   [FF]     ../shared/reference/forelegs-feasibility.md, "Final parameters (the walking set, final2)"
#   [P]      the seed paper as read in ../shared/reference/seed-tables.md ("The experiment")
#   [est]    estimated here; the reason is given on the line
# The [WF]/[WR]/[FF] muscle values were found by random searches on a DART half-body
# like ours; they are a starting point for issue 4's tuning, not measurements of a cat.
body: cat

ground:
  friction: 1.0        # [WF] (0.8 also walked there); DART combines friction by min()
  restitution: 0.0     # [WF]
  # [est] a welded box (dartpy-notes §5), x within +-30 m: 30 s of the whole cat at 0.6-0.65 m/s is
  # 18-20 m of travel, and the 20 m box before it ended where the cat was at 17.6 s (docs/quadruped.md #21)
  size: [60 m, 20 m, 0.1 m]

trunk:
  size: [0.28 m, 0.10 m, 0.08 m]   # [WF]/[FF] box 0.28 x 0.10 x 0.08 m; hip-shoulder 0.25-0.30 m [BM §5a]
  mass: 3.5 kg          # issue 3 ("trunk about 3.5 kg"); model mass 3.5 kg [BM §5a, E]
  com: 2.8 cm           # [est] 57-60 % of the weight on the forelegs [BM §5a]: 0.6 of 0.28 m from the hips = 2.8 cm ahead of the centre

girdles:
  hip:      {x: -0.14 m, z: 0 m}       # [WF] hips on the trunk axis, 0.28 m behind the front pivot
  shoulder: {x: 0.14 m, z: -0.03 m}    # [FF] shoulders 0.28 m ahead of the rear pivot, 3 cm below the trunk axis

activation: {rise: 6 ms, fall: 6 ms}   # [WF] a first-order 6 ms filter walked; 20 ms broke the gait (also [WR] rec. 6)

leg_types:
  hind:
    girdle: hip                       # [P] the pelvis is fixed to the trunk
    segments:
      thigh: {length: 0.100 m, mass: 0.12 kg, radius: 12 mm}   # [WF]; femur 0.095-0.105 m, 0.10-0.13 kg [BM §5b]; uniform rod
      shank: {length: 0.105 m, mass: 0.05 kg, radius: 8 mm}    # [WF]; tibia 0.10-0.11 m, 0.04-0.06 kg [BM §5b]
      foot:  {length: 0.065 m, mass: 0.02 kg, radius: 7 mm, collide: true}  # [WF]; tarsus+metatarsus 0.06-0.07 m [BM §5b]; the only colliding segment
    joints:
      hip:
        parent: girdle
        child: thigh
        positive: extension            # [WF] angle convention: + = thigh swings back, 0 = thigh perpendicular to the trunk
        range: [-100 deg, 40 deg]      # [WF] hard stops (backstop)
        damping: 0.002 N*m*s/rad       # [WF] implicit joint damping
        soft: {lower: -90 deg, upper: 25 deg, stiffness: 0.15 N*m, width: 0.1 rad, max_torque: 3 N*m}
        # soft: onsets and w from [WR] (e); k raised from 0.1 to 0.15 N*m: [WR] rec. 2 asks for 0.3-1 N*m at 10 deg past the onset (0.15 gives 0.71)
      knee:
        parent: thigh
        child: shank
        positive: flexion              # [WF] + = flexion, 0 = straight (anatomical = 180 - q)
        range: [5 deg, 150 deg]        # [WF]
        damping: 0.002 N*m*s/rad       # [WF]
        soft: {lower: 15 deg, upper: 135 deg, stiffness: 0.15 N*m, width: 0.1 rad, max_torque: 3 N*m}   # [WR] (e) onsets; k as the hip
      ankle:
        parent: shank
        child: foot
        positive: extension            # [WF] + = plantarflexion, 0 = foot in line with the shank (anatomical = 180 + q)
        range: [-150 deg, 0 deg]       # [WF]
        damping: 0.002 N*m*s/rad       # [WF]
        soft: {lower: -135 deg, upper: -15 deg, stiffness: 0.15 N*m, width: 0.1 rad, max_torque: 3 N*m} # [WR] (e) onsets; k as the hip
    reference_posture: {hip: -30 deg, knee: 60 deg, ankle: -60 deg}   # [WF]/[WR] theta_ref, where x = x_ref
    feet:
      foot: {segment: foot, aliases: [paw]}
    # Muscles [P]: seven per leg, Brown-Scott-Loeb, no tendon by default. Values started from [WR] (e)
    # tuned set and were tuned again for our rig (issue 4): "tuned: tune_gait.py hind1-3" = three stages
    # of tools/tune_gait.py (CMA-ES; logs in tools/tune_runs/hind1..3), the last scoring 13 of 14
    # perturbed runs walking (docs/walking.md, "How it was tuned"; the changes: docs/deviations.md).
    # Arms are signed r = -dL/dtheta (+ = shortens as theta grows): + at the hip extends,
    # + at the knee flexes, + at the ankle extends. Fibre types: slow for Sol, fast for the rest [BM §2d].
    muscles:
      IP:  {fmax: 48.878 N,  l0: 3.9096 cm, x_ref: 0.8588, fibre: fast, arms: {hip: -1.5507 cm}}   # [WR]; hip flexor [BM §1a]; tuned: tune_gait.py hind1-3 (2026-12-14), battery 13/14
      AB:  {fmax: 366.98 N, l0: 4.6775 cm, x_ref: 0.8255, fibre: fast, arms: {hip: 2.2763 cm}}   # [WR]; hip extensor; tuned: tune_gait.py hind1-3 (2026-12-14), battery 13/14
      PB:                                                                                                # [WR]; hip extensor + knee flexor
        fmax: 24.03 N  # tuned: tune_gait.py hind1-3 (2026-12-14), battery 13/14
        natural_length: {fraction: 85 percent}
        # [P] "PB's natural length 85 % instead of 75 %" (of Ekeberg & Pearson 2005). Our reading [est]:
        # the natural (optimal) length L0 is 85 % of the longest fibre length PB reaches over the
        # soft-limit ranges of the hip and knee; the loader computes L0 from it ([WR] had a free L0 of
        # 5.39 cm). The fibre length at the reference posture started at [WR]'s 0.964 x 5.39 = 5.20 cm
        # (L0 6.45 cm, x_ref 0.81) and was tuned to 5.68 cm, which with the tuned arms gives L0 6.74 cm,
        # x_ref 0.84.
        length_ref: 5.6769 cm  # tuned: tune_gait.py hind1-3 (2026-12-14), battery 13/14
        fibre: fast
        arms: {hip: 1.2584 cm, knee: 1.1938 cm}   # tuned: tune_gait.py hind1-3 (2026-12-14), battery 13/14
      VL:  {fmax: 289.93 N, l0: 1.5078 cm, x_ref: 0.9011, fibre: fast, arms: {knee: -1.4688 cm}}   # [WR]; knee extensor; short L0 on purpose ([WF] "what mattered" 3); tuned: tune_gait.py hind1-3 (2026-12-14), battery 13/14
      Gas: {fmax: 261.91 N, l0: 6.3261 cm, x_ref: 1.1, fibre: fast, arms: {knee: 0.58953 cm, ankle: 2.16 cm}}   # [WR]; knee flexor + ankle extensor; tuned: tune_gait.py hind1-3 (2026-12-14), battery 13/14
      Sol: {fmax: 26.606 N,  l0: 4.6579 cm, x_ref: 0.9122, fibre: slow, arms: {ankle: 1.3183 cm}}   # [WR]; ankle extensor; slow twitch [BM §2d]; tuned: tune_gait.py hind1-3 (2026-12-14), battery 13/14
      TA:  {fmax: 92.137 N, l0: 3.5417 cm, x_ref: 0.9103, fibre: fast, arms: {ankle: -1.3537 cm}}   # [WR]; ankle flexor; tuned: tune_gait.py hind1-3 (2026-12-14), battery 13/14
      # A series-elastic tendon is available per muscle ([WR] (a) used Sol 0.63 L0, the cat ratio 27/43 mm [BM §2c]):
      #   Sol: {..., tendon: {ratio: 0.63}}

  fore:
    girdle: shoulder                  # [P] the scapula is fixed to the trunk
    activation: {rise: 11.6 ms, fall: 11.6 ms}   # [FF] search value (5-20 ms all walked)
    segments:
      humerus: {length: 0.100 m, mass: 0.080 kg, radius: 10 mm}   # [FF]; radius [est] between the hind thigh's 12 and shank's 8 mm
      radius:  {length: 0.100 m, mass: 0.045 kg, radius: 7 mm}    # [FF]; radius [est] like the hind shank
      hand:    {length: 0.045 m, mass: 0.015 kg, radius: 6 mm, collide: true}   # [FF] (+6 mm cap radius at the toe)
    joints:
      shoulder:
        parent: girdle
        child: humerus
        positive: retraction           # [FF] + = humerus swings back, 0 = perpendicular to the trunk
        range: [-70 deg, 100 deg]      # [FF]
        damping: 0.002 N*m*s/rad       # [FF]
        soft: {lower: -60 deg, upper: 90 deg, stiffness: 0.15 N*m, width: 0.1 rad, max_torque: 3 N*m}   # [est] 10 deg inside the hard stops, k as the hind legs ([FF] had none)
      elbow:
        parent: humerus
        child: radius
        positive: extension            # [FF] + = extension, 0 = straight (anatomical = 180 + q)
        range: [-140 deg, -5 deg]      # [FF] -140 deg; extension stop moved from [FF]'s -13.8 deg (anatomical 166) to -5 deg: a backstop only
        damping: 0.002 N*m*s/rad       # [FF]
        soft: {lower: -130 deg, upper: -12 deg, stiffness: 0.15 N*m, width: 0.1 rad, max_torque: 3 N*m}   # tuned: tune_gait.py fore1 (2026-12-14), battery 10/10
        # soft upper: [FF]'s late stance rested on the -13.8 deg hard stop; issue 4 wants the hard limits off in
        # steady walking, so an exponential soft limit from -20 deg (anatomical 160; the cat reaches about 145 [BM 5d]) holds it
      wrist:
        parent: radius
        child: hand
        positive: flexion              # [FF] + = flexion, negative = hyperextension (stance)
        range: [-60 deg, 100 deg]      # hard stops (backstop). [FF] had -41.3 deg, and its stance sat on that stop
        # soft: the palmar ligaments. [FF]'s hyperextension *stop* bore the stance load; issue 4 wants the
        # hard limits off in steady walking, so a stiff exponential soft limit (w 0.05 rad: 0.26 N*m at 3 deg
        # past the onset) carries it instead, onset chosen so the stance wrist sits near [FF]'s -41 deg
        soft: {lower: -32.912 deg, upper: 90 deg, stiffness: 0.15 N*m, width: 0.034136 rad, max_torque: 3 N*m}   # tuned: tune_gait.py fore1 (2026-12-14), battery 10/10
        stiffness: 0.019089 N*m/rad      # [FF] passive wrist spring ... tuned: tune_gait.py fore1 (2026-12-14), battery 10/10
        rest: -7.1 deg                 # [FF] ... towards -7.1 deg
        damping: 0.005 N*m*s/rad       # [FF]
    reference_posture: {shoulder: 35 deg, elbow: -40 deg, wrist: -25 deg}   # [FF] mid-stance
    feet:
      hand: {segment: hand, aliases: [paw, foot]}
    # Five muscles, no wrist flexor [P]; values started from [FF] final2, all fast twitch [FF], then
    # "tuned: tune_gait.py fore1" (tools/tune_runs/fore1, 10 of 10 perturbed runs walking).
    # + at the shoulder retracts, + at the elbow extends, - at the wrist extends.
    muscles:
      BC: {fmax: 39.032 N,  l0: 3.4341 cm, x_ref: 0.8395, fibre: fast, arms: {shoulder: -1.0912 cm}}   # [FF]; protractor; tuned: tune_gait.py fore1 (2026-12-14), battery 10/10
      LD: {fmax: 51.503 N,  l0: 4.7091 cm, x_ref: 0.5733, fibre: fast, arms: {shoulder: 2.6601 cm}}   # [FF]; retractor; tuned: tune_gait.py fore1 (2026-12-14), battery 10/10
      B:  {fmax: 65.448 N,  l0: 5.4271 cm, x_ref: 1.123, fibre: fast, arms: {shoulder: -0.50426 cm, elbow: -1.2863 cm}}   # [FF]; elbow flexor; tuned: tune_gait.py fore1 (2026-12-14), battery 10/10
      T:  {fmax: 327.81 N, l0: 3.3071 cm, x_ref: 0.7337, fibre: fast, arms: {shoulder: 0.56067 cm, elbow: 2.2921 cm}}   # [FF]; elbow extensor (long head spans the shoulder); tuned: tune_gait.py fore1 (2026-12-14), battery 10/10
      WE: {fmax: 17.682 N,  l0: 2.2736 cm, x_ref: 0.9883, fibre: fast, arms: {wrist: -0.37163 cm}}   # [FF]; wrist extensor; tuned: tune_gait.py fore1 (2026-12-14), battery 10/10

legs:
  LH: {type: hind, side: left,  offset: 3.5 cm}   # [WF] +-3.5 cm; pelvis width 6-7 cm [BM §5b]
  RH: {type: hind, side: right, offset: 3.5 cm}
  LF: {type: fore, side: left,  offset: 4 cm}     # [FF] +-4 cm
  RF: {type: fore, side: right, offset: 4 cm}

supports:
  front: {at: shoulder}   # the hind-legs rig: a pivot on the trunk axis above the shoulders [WF]
  rear:  {at: hip}        # the forelegs rig: a pivot above the hips [FF]
