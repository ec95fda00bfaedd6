"""Body-level signals of the trunk: ``trunk(roll)``, ``trunk(pitch)``, ``trunk(roll_rate)``,
``trunk(pitch_rate)``.

A leg signal (``length(IP)``, ``grf(foot)``) belongs to the leg module that declares the
muscle or foot; a trunk signal belongs to no leg: it is the same signal wherever a circuit
reads it (model name ``trunk.<subject>``, ``Signal.leg == ""``). Like a leg signal it is
bound to the body when the run starts (npgdsl/body/bind.py) and its rate comes with it
(``d(s)/dt`` in a kind, ``K_v`` of ``Sensory``).

| subject | value | dimension | rate supplied |
|---|---|---|---|
| ``roll`` | trunk roll, rad, + = left side up (rotation about the forward axis) | 1 | its time derivative |
| ``pitch`` | trunk pitch, rad, + = front lower (as the trace's ``trunk.pitch``) | 1 | its time derivative |
| ``roll_rate`` | d(roll)/dt | 1/s | 0 |
| ``pitch_rate`` | d(pitch)/dt | 1/s | 0 |

This module is part of the language (it imports neither body nor cli); the front end calls
:func:`trunk_signal` from its signal resolution.
"""
from __future__ import annotations

from . import model as M
from .units import DIMENSIONLESS, FREQUENCY

TRUNK_SUBJECTS: dict[str, M.Dim] = {
    "roll": DIMENSIONLESS,
    "pitch": DIMENSIONLESS,
    "roll_rate": FREQUENCY,
    "pitch_rate": FREQUENCY,
}
# subject -> code read by the body's sensing kernel (npgdsl/body/muscles.py, Q_TRUNK)
TRUNK_CODES = {"roll": 0, "pitch": 1, "roll_rate": 2, "pitch_rate": 3}


def trunk_signal(el, e):
    """Resolve ``trunk(NAME)`` for the elaborator ``el`` (frontend); returns a ``SigV`` or None
    after a located diagnostic (E030 for a malformed call, E016 for an unknown subject)."""
    from .diagnostics import did_you_mean
    from .frontend import SigV

    from . import syntax as S

    if len(e.args) != 1 or e.args[0].name is not None or not isinstance(e.args[0].value, S.EPath) \
            or len(e.args[0].value.parts) != 1:
        el.err("E030", "trunk(...) takes one name, a trunk signal", e.span,
               f"write one of: {', '.join(f'trunk({s})' for s in TRUNK_SUBJECTS)}")
        return None
    subj = e.args[0].value.parts[0]
    if subj not in TRUNK_SUBJECTS:
        el.err("E016", f"unknown trunk signal '{subj}' (the trunk gives {', '.join(TRUNK_SUBJECTS)})",
               e.args[0].value.span, did_you_mean(subj, list(TRUNK_SUBJECTS)))
        return None
    name = f"trunk.{subj}"
    if name not in el.signals:
        el.signals[name] = M.Signal(name=name, leg="", subject=subj, quantity="trunk",
                                    dim=TRUNK_SUBJECTS[subj], span=e.span)
    return SigV(name, "", subj, "trunk", e.span)
