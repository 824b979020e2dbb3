"""The drill registry (gait/drills): the motion layer's drills, and the drills here that play a
short match with a scripted start (matches/drills/soccer.py)."""

from gait.drills import DRILL_MODULES, DrillSpec, drill, parse_params, register, registry, run_drill

if "matches.drills.soccer" not in DRILL_MODULES:
    DRILL_MODULES.append("matches.drills.soccer")

__all__ = ["DRILL_MODULES", "DrillSpec", "drill", "parse_params", "register", "registry", "run_drill"]
