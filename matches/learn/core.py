"""Episodes of 3v3 matches for learning: reset, step, render; both environments wrap this.

Per step: each controlled robot's action goes to its `ControlledBrain`, the match plays to the
next decision (or a goal, or its end), and every robot gets its observation (its own beliefs,
`behaviors.soccer.observation.observe`), a reward (`rewards.py`), its done flags and an info dict
(plain numbers, new objects every call).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from behaviors.soccer.observation import observe
from matches.robot.agent import RobotAgent

from .controlled import ActionLimits, ControlledBrain
from .options import LearnOptions
from .rewards import StepOutcome, make_reward
from .session import MatchSession


class MatchEpisodes:
    """The match behind an environment, one `MatchSession` per episode."""

    def __init__(self, options: LearnOptions):
        self.options = options
        self.robots = options.controlled_robots
        self.limits = ActionLimits.default()
        self.reward = make_reward(options.reward, options.ball_progress)
        self.decision_hz = options.decision_hz or options.match_setup(0).behavior_hz
        self.session: MatchSession | None = None
        self.live: tuple[str, ...] = ()
        self._view: Any = None
        self._before: dict[str, Any] = {}

    # ---- episodes ----------------------------------------------------------------------------------

    def reset(self, seed: int) -> tuple[dict[str, np.ndarray], dict[str, dict]]:
        self.close()
        self.session = MatchSession(
            self.options.match_setup(seed),
            self.robots,
            self.decision_hz,
            self._brain,
            pause_on_goal=self.options.end_on_goal,
        )
        pause = self.session.start()
        self.live = self.robots if pause.kind == "decision" else ()
        self._remember()
        return self._observations(), {name: self._info(name) for name in self.robots}

    def step(self, actions: dict[str, Any]) -> tuple[dict, dict, dict, dict, dict]:
        if self.session is None or not self.live:
            raise RuntimeError("the episode is over (or never started): call reset() first")
        for name in actions:
            if name not in self.live:
                raise ValueError(
                    f"action for {name!r}, which this environment does not control now; "
                    f"live agents: {', '.join(self.live)}"
                )
        brains = self.session.brains
        checked = {name: brains[name].check(action) for name, action in actions.items()}  # all, then play
        for name, action in checked.items():
            brains[name].action = action
        pause = self.session.resume()
        live = self.live
        rewards = {name: float(self.reward(self._outcome(name))) for name in live}
        goal, over = pause.kind == "goal", pause.kind == "over"
        self._remember()
        obs = self._observations()
        infos = {name: self._info(name) for name in live}
        if goal or over:
            self.live = ()
            self.session.close()
        return obs, rewards, dict.fromkeys(live, goal), dict.fromkeys(live, over), infos

    def render(self) -> np.ndarray:
        """The broadcast frame (RGB, `render_size`) of the match as it stands."""
        runner = self._runner()
        if self._view is None:
            from matches.recording.broadcast import BroadcastView

            self._view = BroadcastView(runner.model, *self.options.render_size)
        t = float(runner.data.time)
        return self._view.frame(runner.data, runner.scoreboard(t), runner.labels())

    def close(self) -> None:
        if self._view is not None:
            self._view.close()
            self._view = None
        if self.session is not None:
            self.session.close()
            self.session = None
        self.live = ()

    # ---- one robot's view --------------------------------------------------------------------------

    def _brain(self, agent: RobotAgent) -> ControlledBrain:
        team = self.options.home if agent.team == "home" else self.options.away
        return ControlledBrain(agent.brain, team.behavior, self.limits, self.options.hsm_outside_play)  # type: ignore[union-attr]

    def _runner(self) -> Any:
        if self.session is None or self.session.runner is None:
            raise RuntimeError("no match yet: call reset() first")
        return self.session.runner

    def _observations(self) -> dict[str, np.ndarray]:
        brains = self.session.brains  # type: ignore[union-attr]
        return {name: np.asarray(observe(brains[name].snapshot), dtype=np.float32) for name in self.robots}

    def _remember(self) -> None:
        runner = self._runner()
        ball = runner.data.xpos[runner.ball_body]
        self._before = {
            "t": float(runner.data.time),
            "ball": (float(ball[0]), float(ball[1])),
            "goals": len(runner.goals),
            "events": len(runner.events),
            "touches": {n: runner.slots[n].stats.ball_touches for n in self.robots},
        }

    def _outcome(self, name: str) -> StepOutcome:
        runner, before = self._runner(), self._before
        team = runner.slots[name].team
        new_goals = runner.goals[before["goals"] :]
        new_events = runner.events[before["events"] :]
        ball = runner.data.xpos[runner.ball_body]
        return StepOutcome(
            agent=name,
            team=team,
            attack_sign=runner.referee.attacking_sign(team),
            goals_for=sum(g["team"] == team for g in new_goals),
            goals_against=sum(g["team"] != team for g in new_goals),
            ball_before=before["ball"],
            ball_after=(float(ball[0]), float(ball[1])),
            ball_placed=any(e["kind"] in ("restart", "phase") for e in new_events),
            touches=runner.slots[name].stats.ball_touches - before["touches"][name],
            dt=float(runner.data.time) - before["t"],
        )

    def _info(self, name: str) -> dict:
        runner = self._runner()
        brain = self.session.brains[name]  # type: ignore[union-attr]
        return {
            "sim_time": round(float(runner.data.time), 6),
            "phase": runner.referee.phase.value,
            "score": dict(runner.referee.score),
            "ball_touches": runner.slots[name].stats.ball_touches,
            "in_control": brain.in_control,
            "team": runner.slots[name].team,
        }
