"""Analysis of traces (issues 4 and 10): one place for every measure of a run.

* :mod:`.summary` -- :func:`analyze`, the gait summary (``npgc analyze``, ``npgc sim --json``,
  sweep metrics): stepping per leg, speed, falls and collapses, joint ranges, NPG rhythms, and
  the measures below;
* :mod:`.gait` -- phases relative to LH, footfall order, Danner et al.'s stride classes, the
  switches between settled gaits and their hysteresis;
* :mod:`.walks` -- the walking verdict of the half-body experiments (``walks``, formerly
  tools/gaitlib.py's ``judge``), the joint timing of biomech.md 5d, and the battery.
"""
from .summary import (CHAINS, COLLAPSE_DROP, COLLAPSE_LEG, FALL_BAND, GIRDLE_LEGS, JOINTS, LEGS, META_KEYS,
                      MIN_CONTACT, MIN_GAP, PAIRS, SUMMARY_VERSION, GaitSummary, Girdle, JointRange, LegGait,
                      GaitSwitch, LegPhase, Rhythm, Stride, analyze, contact_on, cycles, debounce, leg_cycles, leg_lengths,
                      read_meta)

__all__ = ["analyze", "GaitSummary", "LegGait", "JointRange", "Rhythm", "LegPhase", "Stride", "GaitSwitch", "Girdle",
           "debounce", "cycles", "leg_cycles", "contact_on", "leg_lengths", "read_meta", "LEGS", "PAIRS", "JOINTS",
           "META_KEYS", "SUMMARY_VERSION", "MIN_GAP", "MIN_CONTACT", "FALL_BAND", "COLLAPSE_DROP", "COLLAPSE_LEG",
           "GIRDLE_LEGS", "CHAINS"]
