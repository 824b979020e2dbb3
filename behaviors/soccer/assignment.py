"""Role assignment from team-shared information: deterministic, exclusive, with switching costs.

Every robot runs ``assign_roles`` on the same inputs (its own numbers plus the teammates' last
messages), so with consistent messages every robot computes the same assignment.  Rules:

1. Candidates: this robot and every teammate whose message is fresh (``age_s <= stale_s``) and
   which is neither fallen nor penalized.  A missing robot simply is not a candidate.
2. Goalie: player ``goalie_number`` if it is a candidate.  If it is missing and at least three
   robots remain, the candidate nearest our goal keeps the goal.
3. Attacker (exclusive, handshake): if candidates already *claim* Attacker, the lowest-numbered
   claimant holds it.  The holder keeps it unless another candidate's time to ball is better by
   more than ``attacker_bonus_s`` (the switching cost); only the holder itself hands over, so a
   newcomer waits until the holder's message stops claiming.  With no claimant, the fastest to
   the ball (ties: lower number) takes it.
4. Defender: of the rest, the one nearest the defending spot, the current defender keeping it
   unless worse by ``defender_bonus_m``.  Everyone else: Supporter.

Two attackers can exist only while claims cross in flight (message latency), and rule 3
resolves that on the next message.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from collections.abc import Mapping, Sequence

Vec2 = tuple[float, float]


@dataclass(frozen=True)
class Candidate:
    """One robot as the team layer sees it."""

    number: int
    position_field: Vec2
    time_to_ball_s: float | None  # None: does not know where the ball is
    claim: str | None  # the role it currently claims
    is_me: bool = False

    @property
    def ttb(self) -> float:
        return math.inf if self.time_to_ball_s is None else self.time_to_ball_s


def assign_roles(
    cands: Sequence[Candidate], p: Mapping[str, float], defend_spot: Vec2, own_goal: Vec2
) -> dict[int, str]:
    """player number -> role for every candidate (see the module docstring for the rules)."""
    pool = sorted(cands, key=lambda c: c.number)
    roles: dict[int, str] = {}
    goalie = next((c for c in pool if c.number == p["goalie_number"]), None)
    if goalie is None and len(pool) >= 3:
        goalie = min(
            pool, key=lambda c: (_dist(c.position_field, own_goal) - (1.0 if c.claim == "Goalie" else 0.0), c.number)
        )
    if goalie is not None:
        roles[goalie.number] = "Goalie"
    field = [c for c in pool if c.number not in roles]
    if not field:
        return roles
    attacker = _attacker(field, p)
    roles[attacker.number] = "Attacker"
    rest = [c for c in field if c.number != attacker.number]
    if rest:
        bonus = p["defender_bonus_m"]
        defender = min(
            rest,
            key=lambda c: (_dist(c.position_field, defend_spot) - (bonus if c.claim == "Defender" else 0.0), c.number),
        )
        roles[defender.number] = "Defender"
        for c in rest:
            roles.setdefault(c.number, "Supporter")
    return roles


def _attacker(field: Sequence[Candidate], p: Mapping[str, float]) -> Candidate:
    fastest = min(field, key=lambda c: (c.ttb, c.number))
    claimants = [c for c in field if c.claim == "Attacker"]
    if not claimants:
        return fastest
    holder = claimants[0]  # lowest number (field is sorted)
    if fastest is holder or not holder.is_me:
        return holder  # only the holder hands over
    if fastest.ttb < holder.ttb - p["attacker_bonus_s"]:
        return fastest  # I hold it and someone is clearly faster: yield
    return holder


def _dist(a: Vec2, b: Vec2) -> float:
    return math.hypot(a[0] - b[0], a[1] - b[1])
