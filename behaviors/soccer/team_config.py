"""A team's behavior parameters and VA fusion overrides, loadable from a TOML file.

One frozen dataclass per TOML section; every key has a default, so an empty file is the default
team.  Unknown sections or keys are errors that name the known ones (a typo must not silently
fall back to a default).  Example (see docs/examples/)::

    [team]
    name = "long-shot"
    plugin = "shoot_from_distance.py"     # Python file next to the TOML: customize(roles, config)

    [attacker]
    close_enter = 0.5

    [actuators.gait]
    fusion = { type = "priority" }        # replaces the default superposition for "gait"

    [engine]                              # ablation switches (docs/ablation.md)
    hierarchy = "flat"                    # "hsm" (default) or "flat": every behavior every tick
    hysteresis = "off"                    # "on" (default) or "off": threshold pairs at their midpoint
"""

from __future__ import annotations

import dataclasses
import math
import os
import tomllib
from dataclasses import dataclass, field
from typing import Any
from collections.abc import Mapping

from .team_policies import check_policies


@dataclass(frozen=True)
class TeamSection:
    name: str = "default"
    plugin: str | None = None  # a .py file (relative to the TOML) or a module: customize(roles, config)


@dataclass(frozen=True)
class GaitSection:
    """How fast this team's robots walk (robot frame): the skills plan with these speeds and the
    gait VA's fusion keeps the fused vector within them. They are a choice within what the robot
    can walk (the motion layer's limits, gait.GaitLimits, which clips once more); loading a team
    refuses a speed beyond those."""

    max_forward: float = 0.20  # m/s
    max_backward: float = 0.08  # m/s
    max_side: float = 0.08  # m/s
    max_turn: float = 0.8  # rad/s
    walk_gain: float = 0.8  # m/s of speed per m of distance to a walk target
    turn_gain: float = 1.5  # rad/s per rad of heading error


@dataclass(frozen=True)
class HeadSection:
    camera_height: float = 0.42  # m above the ground
    scan_period: float = 6.0  # s for one left-right-left sweep
    scan_yaw: float = 1.4  # rad, sweep amplitude (pan limit is pi/2)
    scan_pitch_near: float = 0.60  # rad (down)
    scan_pitch_far: float = 0.15  # rad
    track_memory_s: float = 2.0  # keep looking where the ball was for this long after losing it
    min_pitch: float = -0.436  # -25 deg
    max_pitch: float = 0.96  # 55 deg
    max_yaw: float = 1.5708


@dataclass(frozen=True)
class BallSection:
    found_confidence: float = 0.5  # own confidence needed for "Ball Found"
    lost_confidence: float = 0.2  # below this (or not seen recently) the ball is lost
    lost_hold: float = 1.0  # s the ball must stay lost before searching
    team_min_confidence: float = 0.4
    team_max_age: float = 2.0  # s; older teammate messages do not inform the team ball


@dataclass(frozen=True)
class AttackerSection:
    close_enter: float = 0.45  # m: Ball Close (LineUp) below this ...
    close_leave: float = 0.70  # ... and back to ApproachBall above this (hysteresis)
    approach_offset: float = 0.30  # m behind the ball on the ball->goal line
    lineup_gain: float = 1.5  # m/s per metre of position error in the kick region
    lineup_turn_gain: float = 1.2
    align_enter_deg: float = 8.0  # aimed within this -> Aligned ...
    align_leave_deg: float = 16.0  # ... until beyond this
    kick_margin: float = 0.01  # m inside a kick region's edges to enter Kick ...
    kick_stay_margin: float = -0.02  # ... and up to 2 cm outside them while the robot stops and kicks
    kick_vote_margin: float = 0.0  # m inside a region's edges for a kick vote (nearer tips the robot)
    shot_corridor: float = 0.25  # m: robots closer than this to the shot line block it
    shot_check_range: float = 2.5  # m: only robots this close along the shot can block it
    own_line_m: float = 0.5  # m: a ball this near our own goal line, in front of the goal ...
    own_line_side_m: float = 0.3  # ... (or this far past a post), is played out along the line ...
    own_line_out_deg: float = 15.0  # ... away from the goal's middle, this much up-field
    blocked_kick_after: float = 4.0  # s lined up with a blocked shot: kick anyway
    dribble_enter_deg: float = 25.0  # ball and goal this near straight ahead: Dribble ...
    dribble_leave_deg: float = 50.0  # ... until the ball is beyond this ...
    dribble_leave_goal_deg: float = (
        90.0  # ... or the goal: near it the open side is far off the line, and the dribble turns to it
    )
    dribble_enter_m: float = 0.45  # m: the ball this close to start dribbling ...
    dribble_leave_m: float = 0.8  # ... and lost from the feet beyond this
    dribble_clear_enter: float = 1.0  # m: no opponent's footprint this near the ball to start ...
    dribble_clear_leave: float = 0.6  # ... and one this near makes the Attacker line up a kick
    dribble_speed: float = 0.15  # m/s
    dribble_lateral_gain: float = 1.5  # m/s of side-step per m the ball is off the centre line
    shot_range_m: float = 1.4  # m: dribbling, an open aim point in the goal this near the ball: line up the shot
    contest_radius: float = 0.45  # m: an opponent's footprint this close to the ball contests it ...
    contest_kick_after: float = 0.3  # s: ... and the ball in a kick region is kicked at once, aimed or not
    kick_timeout: float = 4.0  # s
    mark_enter_m: float = 0.3  # m: an opponent's centre this near the ball, and nearer it than this robot by ...
    mark_margin_m: float = 0.15  # ... this much, has the ball: mark it (MarkBall) ...
    mark_leave_m: float = 0.45  # ... until no opponent is this near it (or this robot is nearer)
    mark_distance: float = 0.6  # m from the ball, on its line to the own goal
    mark_max_s: float = 5.0  # s: marked this long, go for the ball anyway ...
    mark_again_after: float = 2.0  # ... and approach at least this long before marking again
    mark_lineup_hold: float = 1.0  # s: lining up, an opponent nearer the ball this long: mark it
    challenge_still_s: float = 12.0  # s: marking, the ball at rest this long: take it on (ChallengeBall) ...
    challenge_max_s: float = 12.0  # ... for at most this long
    touch_gap: float = 0.03  # m between footprints: lining up, never step toward a robot this near
    face_enter_x: float = 0.0  # m, robot frame: a ball further back is behind: LineUp turns to it on the spot ...
    face_leave_x: float = 0.1  # ... until it is this far in front ...
    face_leave_deg: float = 60.0  # ... and within this of straight ahead
    face_turn_share: float = 0.6  # of max_turn: turning there at the full rate, with robots about, more fell
    search_look_s: float = 3.0  # stand and sweep the head first ...
    search_turn_s: float = 4.0  # ... then turn in place while sweeping
    search_turn_speed: float = 0.5  # rad/s
    search_wander_after_s: float = 7.0  # s of looking and turning from one spot before moving ...
    search_wander_s: float = 6.0  # ... for this long to a new vantage point
    search_wander_speed: float = 0.15  # m/s


@dataclass(frozen=True)
class AvoidSection:
    radius: float = 0.8  # m: obstacles beyond this are ignored
    gain: float = 0.15  # repulsion strength (m/s scale)
    tangential: float = 0.10  # m/s sideways push to go around
    behind_ball_margin: float = 0.3  # opponents farther than ball + this are ignored when approaching
    brake_distance: float = 0.35  # m between footprints: a robot in the lane this close stops the walk ...
    lane_half_width: float = 0.15  # ... the lane: the robot's own half width beside the other's footprint
    contest_brake_distance: float = 0.12  # m: an opponent at the ball: walk up to it, stop before pushing
    teammate_behind_m: float = 0.4  # m: a teammate this near pushes from behind too (others: only ahead)


@dataclass(frozen=True)
class SupporterSection:
    offset_back: float = 1.5  # m behind the ball (toward own goal)
    offset_side: float = 1.3  # m to the side, toward the middle of the field
    max_x_support: float = 3.0  # never beyond this field x (the goalie's box is the Attacker's)


@dataclass(frozen=True)
class DefenderSection:
    """Where the Defender stands on the line from our goal to the ball.

    Out to ``distance_from_goal`` and as far as field x ``max_x`` (just past the centre line), so
    with the ball in midfield it stands ``ball_clearance`` goal-side of it and stops the
    opponents' kicks and rebounds there. At 2.2 m and x <= -0.5 it stood 4-7 m from a midfield
    ball; the pushed-up line halved opponent contacts (98 -> 48 per 10 min) and lowered falls
    (2.21 -> 1.87 per robot) over 10 oracle 600 s matches (docs/matches.md, session 26)."""

    distance_from_goal: float = 3.8  # m from own goal centre along the ball line
    min_distance_from_goal: float = 1.4  # m: stays out of the goal area, clear of the goalie
    max_x: float = 1.0  # never beyond this field x


@dataclass(frozen=True)
class SpacingSection:
    """Where the robots that are not the Attacker may stand: apart, and out of its way."""

    teammate_spacing: float = 1.1  # m from every teammate
    ball_clearance: float = 1.0  # m from the ball (the ball is the Attacker's)
    set_play_distance: float = 1.0  # m from the ball at the opponents' set plays (the rules: 0.75)
    lane_clearance: float = 0.7  # m from the line between the Attacker and the ball


@dataclass(frozen=True)
class GoalieSection:
    guard_offset: float = 0.35  # m in front of the goal line
    # Its area, not its box: at 0.9 / 1.4 m the goalie walked out to every ball dribbled at it, up
    # to 2 m from its goal, met the attacker there and left the goal open (the finish drill,
    # docs/matches.md: with 0.5 / 0.8 m a lone attacker scored from the centre far more often).
    clear_enter: float = 0.5  # m: ball this close (in its goal area, the goalie 0.35 m out) -> clear it
    clear_leave: float = 0.8
    first_enter_s: float = 1.0  # s: clears only when this much sooner at the ball than every field teammate ...
    first_leave_s: float = -0.5  # ... and leaves it to a teammate that gets there this much sooner
    block_speed: float = 0.3  # m/s toward the goal: block (side-step to the crossing) ...
    #: ... if the ball, slowing as it rolls, still gets to within this much of the guard line. A ball
    #: 5 m away "moving" at 0.4 m/s is the camera's range noise (the goalie's estimate jitters by
    #: 0.15-0.25 m/s there with the robots' own sensors), not a shot: it would stop 4.8 m short.
    block_reach_margin: float = 0.25
    #: m/s^2: a rolling ball's deceleration on this turf (../shared/FACTS.md: 2 m/s stops in 3.99 m).
    ball_deceleration: float = 0.5


@dataclass(frozen=True)
class RolesSection:
    attacker_bonus_s: float = 2.5  # switching cost: a newcomer must be this much faster to the ball
    defender_bonus_m: float = 0.6  # the current defender keeps the role unless 0.6 m worse
    stale_s: float = 2.5  # a teammate silent for longer is missing
    goalie_number: int = 1
    no_view_cost: float = 1.0  # s of cost per s the ball has been unseen (capped)
    no_view_cap: float = 6.0
    walk_speed: float = 0.18  # m/s for the time-to-ball estimate
    turn_speed: float = 0.7  # rad/s for the time-to-ball estimate
    fallen_cost_s: float = 10.0  # a robot getting up counts as this much slower
    fixed_role: str = ""  # drills: always play this role ("" = assign from the game)


@dataclass(frozen=True)
class FormationSection:
    """Kick-off positions (field frame, own half), one [x, y] per player number 1..4."""

    ours: tuple[tuple[float, float], ...] = ((-4.1, 0.0), (-0.5, 0.0), (-1.8, 1.2), (-2.5, -1.2))
    theirs: tuple[tuple[float, float], ...] = ((-4.1, 0.0), (-1.3, 0.0), (-2.2, 1.2), (-2.8, -1.2))
    tolerance: float = 0.15  # m: close enough to stop


@dataclass(frozen=True)
class EngineSection:
    """How the engine runs the hierarchy: the paper's design by default, or an ablation."""

    hierarchy: str = field(default="hsm", metadata={"choices": ("hsm", "flat")})
    hysteresis: str = field(default="on", metadata={"choices": ("on", "off")})


#: [engine] hysteresis = "off": these (enter, leave) pairs meet at their midpoint ...
HYSTERESIS_PAIRS: tuple[tuple[str, str, str], ...] = (
    ("ball", "found_confidence", "lost_confidence"),
    ("attacker", "close_enter", "close_leave"),
    ("attacker", "align_enter_deg", "align_leave_deg"),
    ("attacker", "kick_margin", "kick_stay_margin"),
    ("goalie", "clear_enter", "clear_leave"),
    ("goalie", "first_enter_s", "first_leave_s"),
    ("attacker", "mark_enter_m", "mark_leave_m"),
    ("attacker", "face_enter_x", "face_leave_x"),
)
#: ... and these dwell times and switching costs become 0.
HYSTERESIS_DWELLS: tuple[tuple[str, str], ...] = (
    ("ball", "lost_hold"),
    ("roles", "attacker_bonus_s"),
    ("roles", "defender_bonus_m"),
    ("attacker", "mark_again_after"),
    ("attacker", "mark_lineup_hold"),
)


_SECTIONS: dict[str, type] = {
    "team": TeamSection,
    "gait": GaitSection,
    "head": HeadSection,
    "ball": BallSection,
    "attacker": AttackerSection,
    "avoid": AvoidSection,
    "supporter": SupporterSection,
    "defender": DefenderSection,
    "spacing": SpacingSection,
    "goalie": GoalieSection,
    "roles": RolesSection,
    "formation": FormationSection,
    "engine": EngineSection,
}


#: section name -> its keys (behaviors receive only the sections they read, for readable logs)
SECTION_KEYS: dict[str, tuple[str, ...]] = {
    name: tuple(f.name for f in dataclasses.fields(kind)) for name, kind in _SECTIONS.items()
}


@dataclass(frozen=True)
class TeamConfig:
    """Everything that distinguishes one team's behaviors from another's."""

    team: TeamSection = field(default_factory=TeamSection)
    gait: GaitSection = field(default_factory=GaitSection)
    head: HeadSection = field(default_factory=HeadSection)
    ball: BallSection = field(default_factory=BallSection)
    attacker: AttackerSection = field(default_factory=AttackerSection)
    avoid: AvoidSection = field(default_factory=AvoidSection)
    supporter: SupporterSection = field(default_factory=SupporterSection)
    defender: DefenderSection = field(default_factory=DefenderSection)
    spacing: SpacingSection = field(default_factory=SpacingSection)
    goalie: GoalieSection = field(default_factory=GoalieSection)
    roles: RolesSection = field(default_factory=RolesSection)
    formation: FormationSection = field(default_factory=FormationSection)
    engine: EngineSection = field(default_factory=EngineSection)
    #: per-VA overrides, merged over the default ActuatorSet: {"gait": {"fusion": {...}}}
    actuators: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)
    #: the free-form [plugin] table, handed to the plugin's customize() as config.plugin
    plugin: Mapping[str, Any] = field(default_factory=dict)
    #: [policies]: {"Behavior.State.Sub": "module:callable"}, PolicyBehaviors put in place of
    #: sub-behaviors (behaviors/soccer/team_policies.py)
    policies: Mapping[str, str] = field(default_factory=dict)
    #: folder the plugin path is relative to (the TOML file's folder)
    base_dir: str = "."

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], *, base_dir: str = ".", source: str = "config") -> TeamConfig:
        known = sorted([*_SECTIONS, "actuators", "plugin", "policies"])
        kwargs: dict[str, Any] = {"base_dir": base_dir}
        for section, values in data.items():
            if section == "actuators":
                kwargs["actuators"] = _check_actuators(values, source)
                continue
            if section == "policies":
                kwargs["policies"] = check_policies(values, source)
                continue
            if section == "plugin":  # the plugin's own parameters: it checks them
                if not isinstance(values, Mapping):
                    raise ValueError(f"{source}: [plugin] must be a table")
                kwargs["plugin"] = dict(values)
                continue
            if section not in _SECTIONS:
                raise ValueError(f"{source}: unknown section [{section}]; known sections: {', '.join(known)}")
            if not isinstance(values, Mapping):
                raise ValueError(f"{source}: [{section}] must be a table")
            kwargs[section] = _section(_SECTIONS[section], section, values, source)
        return cls(**kwargs)

    @classmethod
    def load(cls, path: str) -> TeamConfig:
        """Read a team TOML file (errors name the file, section and key)."""
        with open(path, "rb") as f:
            try:
                data = tomllib.load(f)
            except tomllib.TOMLDecodeError as exc:
                raise ValueError(f"{path}: not valid TOML: {exc}") from None
        return cls.from_dict(data, base_dir=os.path.dirname(os.path.abspath(path)), source=path)

    def replace(self, section: str, **values: Any) -> TeamConfig:
        """A copy with some keys of one section changed (checked like a TOML file)."""
        current = getattr(self, section)
        return dataclasses.replace(self, **{section: _section(type(current), section, values, "replace", base=current)})

    def without_hysteresis(self) -> TeamConfig:
        """The behavior parameters of ``[engine] hysteresis = "off"``: every pair in
        HYSTERESIS_PAIRS set to its midpoint, every HYSTERESIS_DWELLS entry to 0."""
        out = self
        for section, enter, leave in HYSTERESIS_PAIRS:
            cur = getattr(out, section)
            mid = 0.5 * (getattr(cur, enter) + getattr(cur, leave))
            out = out.replace(section, **{enter: mid, leave: mid})
        for section, key in HYSTERESIS_DWELLS:
            out = out.replace(section, **{key: 0.0})
        return out


def _section(kind: type, name: str, values: Mapping[str, Any], source: str, base: Any = None) -> Any:
    fields = {f.name: f for f in dataclasses.fields(kind)}
    out: dict[str, Any] = {}
    for key, value in values.items():
        if key not in fields:
            raise ValueError(f"{source}: unknown key {key!r} in [{name}]; known keys: {', '.join(fields)}")
        default = getattr(base if base is not None else kind(), key)
        out[key] = _coerce(value, default, f"{source}: [{name}] {key}")
        choices = fields[key].metadata.get("choices")
        if choices and out[key] not in choices:
            raise ValueError(
                f"{source}: [{name}] {key} must be one of {', '.join(map(repr, choices))}, got {out[key]!r}"
            )
    return dataclasses.replace(base, **out) if base is not None else kind(**out)


def _coerce(value: Any, default: Any, where: str) -> Any:
    """Check a TOML value against the default's type (int accepted for float; lists to tuples)."""
    if isinstance(default, bool):
        if not isinstance(value, bool):
            raise ValueError(f"{where} must be true or false, got {value!r}")
        return value
    if isinstance(default, float):
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            raise ValueError(f"{where} must be a number, got {value!r}")
        return float(value)
    if isinstance(default, int):
        if isinstance(value, bool) or not isinstance(value, int):
            raise ValueError(f"{where} must be an integer, got {value!r}")
        return value
    if isinstance(default, tuple):
        if not isinstance(value, (list, tuple)) or not all(
            isinstance(p, (list, tuple)) and len(p) == 2 and all(isinstance(c, (int, float)) for c in p) for p in value
        ):
            raise ValueError(f"{where} must be a list of [x, y] pairs, got {value!r}")
        return tuple((float(p[0]), float(p[1])) for p in value)
    if default is None or isinstance(default, str):
        if value is not None and not isinstance(value, str):
            raise ValueError(f"{where} must be a string, got {value!r}")
        return value
    return value


def _check_actuators(values: Any, source: str) -> dict[str, dict[str, Any]]:
    if not isinstance(values, Mapping):
        raise ValueError(f"{source}: [actuators] must be a table of [actuators.<va>] tables")
    out = {}
    for va, spec in values.items():
        if not isinstance(spec, Mapping):
            raise ValueError(f"{source}: [actuators.{va}] must be a table")
        unknown = sorted(set(spec) - {"fusion", "default"})
        if unknown:
            raise ValueError(f"{source}: unknown key {unknown[0]!r} in [actuators.{va}]; known keys: fusion, default")
        out[va] = dict(spec)
    return out


def pick(params: Mapping[str, Any], *sections: str) -> dict[str, Any]:
    """The keys of some sections out of a flat parameter dict (missing keys are an error)."""
    out: dict[str, Any] = {}
    for s in sections:
        for k in SECTION_KEYS[s]:
            out[k] = params[k]
    return out
