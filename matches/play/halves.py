"""result.json's `halves`: one entry per half with its ends, kick-off, score, goals and shots.

Positions in result.json (goals' restarts, the timeline's ball_xy and robots.<name>.xy) are in the
fixed field frame of the simulator; which team attacks +x changes at half time, so each half's
entry says which way each team attacked (`attacks`) and when the half began and ended, in
simulated seconds. A half begins when its ends are taken: at t = 0, or when the half-time break
starts (the break, READY and SET belong to the half they prepare).
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class HalfStart:
    """What held when a half's ends were taken."""

    half: int
    t: float
    attack_signs: dict[str, float]  # team -> +1 (attacks the goal at +x) or -1
    kick_off: str | None  # the team taking the half's kick-off
    shots_before: dict[str, int]  # the match's shots per team so far


def direction(sign: float) -> str:
    return "+x" if sign > 0 else "-x"


@dataclass
class HalfLog:
    """Fed by the runner at the start of each half; `as_list` is result.json's `halves`."""

    teams: tuple[str, ...]
    starts: list[HalfStart] = field(default_factory=list)

    def begin(self, start: HalfStart) -> None:
        self.starts.append(start)

    def as_list(self, goals: list[dict], shots: dict[str, int], t_end: float) -> list[dict]:
        """`goals`: result.json's goals (each with its `half`); `shots`: the match's shots so far."""
        out = []
        for k, start in enumerate(self.starts):
            following = self.starts[k + 1] if k + 1 < len(self.starts) else None
            end_shots = following.shots_before if following else shots
            mine = [g for g in goals if g.get("half", 1) == start.half]
            out.append(
                {
                    "half": start.half,
                    "start_t": round(start.t, 3),
                    "end_t": round(following.t if following else t_end, 3),
                    "attacks": {team: direction(start.attack_signs[team]) for team in self.teams},
                    "kick_off": start.kick_off,
                    "score": {team: sum(1 for g in mine if g["team"] == team) for team in self.teams},
                    "goals": mine,
                    "shots": {team: end_shots.get(team, 0) - start.shots_before.get(team, 0) for team in self.teams},
                }
            )
        return out
