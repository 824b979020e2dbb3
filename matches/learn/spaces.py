"""The environments' Gymnasium spaces: a Box observation, a Dict of Box/Discrete actions.

Observation: `Box(len(OBSERVATION),)` float32, entry i named `OBSERVATION_NAMES[i]`
(behaviors/soccer/observation.py; docs/researcher-guide.md lists the layout).
Action: `Dict(gait=Box(3), kick=Discrete(1 + kicks), head=Box(2))`: the gait vector within the
gait's limits, 0 (no kick) or the i-th kick of the robot's kick set, the head's yaw and pitch.
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces

from behaviors.soccer.observation import OBSERVATION

from .controlled import ActionLimits


def observation_space() -> spaces.Box:
    low = np.array([e.low for e in OBSERVATION], dtype=np.float32)
    high = np.array([e.high for e in OBSERVATION], dtype=np.float32)
    return spaces.Box(low, high, dtype=np.float32)


def action_space(limits: ActionLimits) -> spaces.Dict:
    return spaces.Dict(
        {
            "gait": spaces.Box(
                np.array(limits.gait_low, np.float32), np.array(limits.gait_high, np.float32), dtype=np.float32
            ),
            "kick": spaces.Discrete(1 + len(limits.kicks)),
            "head": spaces.Box(
                np.array(limits.head_low, np.float32), np.array(limits.head_high, np.float32), dtype=np.float32
            ),
        }
    )
