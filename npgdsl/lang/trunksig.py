"""Body-level signals of the trunk: ``trunk(roll)``, ``trunk(pitch)``, ``trunk(roll_rate)``,
``trunk(pitch_rate)``, ``trunk(forward_velocity)``, ``trunk(lateral_velocity)``, ``trunk(vertical_velocity)``.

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
| ``forward_velocity`` | the trunk's velocity along its heading (the horizontal forward axis of its yaw), m/s, + = forward; on the support rigs the support's forward velocity (the trace's ``support.vx``) | m/s | 0 |
| ``lateral_velocity`` | the trunk's sideways velocity across its heading (the horizontal left axis of its yaw), m/s, + = to the left; 0 on the support rigs | m/s | 0 |
| ``vertical_velocity`` | the trunk's vertical velocity, m/s, + = up; 0 on the support rigs | m/s | 0 |

This module holds the table of the language side (it imports neither body nor cli); the
elaborator resolves ``trunk(...)`` with it (lang/passes/scope.py).
"""
from __future__ import annotations

from .. import model as M
from ..units import DIMENSIONLESS, FREQUENCY, SPEED

TRUNK_SUBJECTS: dict[str, M.Dim] = {
    "roll": DIMENSIONLESS,
    "pitch": DIMENSIONLESS,
    "roll_rate": FREQUENCY,
    "pitch_rate": FREQUENCY,
    "lateral_velocity": SPEED,
    "vertical_velocity": SPEED,
    "forward_velocity": SPEED,
}
# subject -> code read by the body's sensing kernel (npgdsl/body/muscles.py, Q_TRUNK)
TRUNK_CODES = {"roll": 0, "pitch": 1, "roll_rate": 2, "pitch_rate": 3, "lateral_velocity": 4, "vertical_velocity": 5,
               "forward_velocity": 6}
# added to a code for a free root (the body's sensing kernel reads the FreeJoint's positions and velocities)
TRUNK_FREE = 8
