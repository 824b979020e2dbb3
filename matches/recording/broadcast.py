"""The broadcast view for the match video: the field from a camera, a score bug with the clock,
and a label over each robot that no other label covers."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import cv2
import mujoco
import numpy as np


#: Label and score-bug text colours (RGB, as the frame is), near the teams' robot colours.
TEAM_TEXT_RGB = {"home": (90, 170, 255), "away": (240, 90, 225)}


def project(
    model: mujoco.MjModel, data: mujoco.MjData, camera: int, point: np.ndarray, width: int, height: int
) -> tuple[int, int] | None:
    """Pixel of a world point in a MuJoCo camera's image, or None if it is behind the camera."""
    rel = data.cam_xmat[camera].reshape(3, 3).T @ (np.asarray(point) - data.cam_xpos[camera])
    if rel[2] >= -1e-6:
        return None
    f = (height / 2) / math.tan(math.radians(model.cam_fovy[camera]) / 2)
    return int(width / 2 + f * rel[0] / -rel[2]), int(height / 2 - f * rel[1] / -rel[2])


@dataclass(frozen=True)
class Scoreboard:
    """What the score bug shows at one moment: teams and score, game state, half and clock."""

    teams: tuple[str, str]
    score: tuple[int, int]
    phase: str
    set_play: str  # "" when none
    half: int
    clock_s: float  # seconds left in the half (the referee's clock, stopped outside PLAYING)
    sim_t: float
    #: The first team's attacking direction, "+x" or "-x" (teams change ends at half time).
    first_attacks: str = "+x"

    def text(self) -> str:
        """One line, for the console and the older logs' style."""
        score = " : ".join(f"{team} {goals}" for team, goals in zip(self.teams, self.score))
        return (
            f"{score}   {self.phase} {self.set_play}  half {self.half} ({self.teams[0]} attacks "
            f"{self.first_attacks})  {self.clock()}   sim {self.sim_t:5.1f}s"
        )

    def clock(self) -> str:
        return f"{int(self.clock_s // 60):d}:{int(self.clock_s % 60):02d}"

    def to_json(self) -> dict:
        return {
            "teams": list(self.teams),
            "score": list(self.score),
            "phase": self.phase,
            "set_play": self.set_play,
            "half": self.half,
            "clock_s": round(self.clock_s, 2),
            "sim_t": round(self.sim_t, 3),
            "first_attacks": self.first_attacks,
        }

    @staticmethod
    def from_json(d: dict) -> Scoreboard:
        return Scoreboard(
            tuple(d["teams"]),
            tuple(d["score"]),
            d["phase"],
            d["set_play"],
            int(d["half"]),
            float(d["clock_s"]),
            float(d["sim_t"]),
            d.get("first_attacks", "+x"),
        )


#: A belief marker in pixels: (robot, "ball" or "pose", point, arrow tip: a pose's, None for a ball).
BeliefMark = tuple[str, str, tuple[int, int], tuple[int, int] | None]


class PendingFrame:
    """A broadcast frame whose image is being rendered; `BroadcastView.finish` completes it."""

    __slots__ = ("ticket", "board", "labels", "marks")

    def __init__(
        self,
        ticket,
        board: Scoreboard,
        labels: list[tuple[str, tuple[int, int], str]],
        marks: Sequence[BeliefMark] = (),
    ):
        self.ticket, self.board, self.labels = ticket, board, labels
        #: Belief markers in pixels: (robot, "ball" or "pose", point, arrow tip or None).
        self.marks: list[BeliefMark] = list(marks)


_FONT = cv2.FONT_HERSHEY_SIMPLEX
_LABEL_SCALE, _LABEL_LINE = 0.42, 15  # text scale and line height (px) of a robot's label
_HALF_NAMES = {1: "1st half", 2: "2nd half"}


def short_label(robot: str, text: str) -> list[str]:
    """A robot's label as two short lines: "H2 Attacker" and its state without the role's name
    ("Attacker.Dribble" -> "Dribble"), so labels stay narrow enough to be read side by side."""
    team, _, number = robot.partition("_")
    role, _, state = text.partition("\n")
    tag = f"{team[:1].upper()}{number}"
    if state.startswith(role + "."):
        state = state[len(role) + 1 :]
    lines = [f"{tag} {role}" if role and role != "-" else tag]
    if state:
        lines.append(state if len(state) <= 18 else state[:17] + ".")
    return lines


def place_labels(
    anchors: list[tuple[int, int, int, int]], width: int, height: int, top: int = 0
) -> list[tuple[int, int]]:
    """Top-left corners for label boxes (w, h) wanted centred above anchor pixels (u, v), so that
    no two boxes overlap: each box, nearest the camera first (lowest on the image), goes to the
    free place nearest its wish, trying above, then below. Deterministic; kept inside the image."""
    order = sorted(range(len(anchors)), key=lambda i: (-anchors[i][1], anchors[i][0]))
    placed: dict[int, tuple[int, int, int, int]] = {}

    def free(x, y, w, h):
        return all(x + w <= px or px + pw <= x or y + h <= py or py + ph <= y for px, py, pw, ph in placed.values())

    for i in order:
        u, v, w, h = anchors[i]
        x = min(max(u - w // 2, 0), max(width - w, 0))
        wish = v - h - 4
        spot = None
        for step in range(0, height, 4):
            for y in (wish - step, wish + step) if step else (wish,):
                y = min(max(y, top), max(height - h, top))
                if free(x, y, w, h):
                    spot = (x, y)
                    break
            if spot:
                break
        placed[i] = (*(spot or (x, wish)), w, h)
    return [placed[i][:2] for i in range(len(anchors))]


class BroadcastView:
    """The broadcast camera with the score bug and a label over each robot drawn over it.

    Renders through a perception.camera_rig.CameraRig: no multisampling and 16/10 tessellation
    (on llvmpipe a 960x540 frame costs ~12 ms instead of ~40 ms with the model's 4x MSAA and
    28/16), culled to the camera's view; `threaded` renders on the rig's own thread.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        width: int = 960,
        height: int = 540,
        camera: str = "broadcast",
        threaded: bool = False,
    ):
        from perception.camera import CameraConfig
        from perception.camera_rig import CameraRig

        self.model = model
        self.width, self.height = width, height
        self.camera = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_CAMERA, camera)
        if self.camera < 0:
            raise ValueError(f"the world has no camera named {camera!r}")
        self.rig = CameraRig(
            model,
            CameraConfig(width=width, height=height, msaa_samples=0, slices=16, stacks=10),
            threaded=threaded,
            max_in_flight=4,
        )
        self._trunks: dict[str, int] = {}
        ball = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "ball")
        self._ball_radius = float(model.geom_size[ball][0]) if ball >= 0 else 0.0

    def request(
        self, data: mujoco.MjData, board: Scoreboard, labels: dict[str, str], beliefs: dict[str, list] | None = None
    ) -> PendingFrame:
        """Starts a frame of `data` now (everything read from `data` is read here). `beliefs`:
        each robot's [ball x, y, confidence, pose x, y, yaw] (MatchRunner.beliefs), drawn if given."""
        placed = []
        for robot, text in labels.items():
            body = self._trunks.get(robot)
            if body is None:
                body = self._trunks[robot] = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, f"{robot}/trunk")
            if body < 0:
                continue
            pixel = project(self.model, data, self.camera, data.xpos[body] + [0, 0, 0.3], self.width, self.height)
            if pixel is not None and -50 <= pixel[0] <= self.width + 50 and -50 <= pixel[1] <= self.height + 50:
                placed.append((robot, pixel, text))
        marks = self._belief_marks(data, beliefs) if beliefs else []
        return PendingFrame(self.rig.request(data, self.camera), board, placed, marks)

    def _belief_marks(self, data: mujoco.MjData, beliefs: dict[str, list]) -> list[BeliefMark]:
        marks: list[BeliefMark] = []

        def to_pixel(x: float, y: float, z: float) -> tuple[int, int] | None:
            return project(self.model, data, self.camera, np.array([x, y, z]), self.width, self.height)

        for robot, (bx, by, _, px, py, yaw) in sorted(beliefs.items()):
            if bx is not None:
                at = to_pixel(bx, by, self._ball_radius)
                if at is not None:
                    marks.append((robot, "ball", at, None))
            if px is not None:
                at, tip = to_pixel(px, py, 0.01), to_pixel(px + 0.35 * math.cos(yaw), py + 0.35 * math.sin(yaw), 0.01)
                if at is not None and tip is not None:
                    marks.append((robot, "pose", at, tip))
        return marks

    def finish(self, pending: PendingFrame) -> np.ndarray:
        """The RGB frame with the score bug and the robots' labels."""
        image = pending.ticket.result()
        for robot, kind, (u, v), tip in pending.marks:
            color = TEAM_TEXT_RGB.get(robot.split("_")[0], (255, 255, 255))
            if kind == "ball":
                cv2.circle(image, (u, v), 7, color, 2, cv2.LINE_AA)
            else:
                assert tip is not None  # a pose mark has its arrow tip (_belief_marks)
                cv2.arrowedLine(image, (u, v), tip, color, 2, cv2.LINE_AA, tipLength=0.35)
        bug_bottom = self._draw_board(image, pending.board)
        self._draw_labels(image, pending.labels, top=bug_bottom + 2)
        return image

    def _draw_board(self, image: np.ndarray, board: Scoreboard) -> int:
        """The score bug, top left; returns its bottom edge."""
        x, y = 12, 10
        home, away = board.teams
        cells = [
            (home.upper(), TEAM_TEXT_RGB.get(home, (230, 230, 230))),
            (f"{board.score[0]} - {board.score[1]}", (255, 255, 255)),
            (away.upper(), TEAM_TEXT_RGB.get(away, (230, 230, 230))),
            (board.clock(), (255, 255, 255)),
        ]
        widths = [cv2.getTextSize(text, _FONT, 0.65, 2)[0][0] + 18 for text, _ in cells]
        total = sum(widths)
        cv2.rectangle(image, (x, y), (x + total, y + 30), (25, 25, 25), thickness=-1)
        at = x
        for (text, color), w in zip(cells, widths):
            cv2.putText(image, text, (at + 9, y + 22), _FONT, 0.65, color, 2, cv2.LINE_AA)
            at += w
        state = " ".join(
            p
            for p in (
                _HALF_NAMES.get(board.half, f"half {board.half}"),
                board.phase.replace("_", " "),
                board.set_play.replace("_", " "),
            )
            if p
        )
        cv2.rectangle(image, (x, y + 30), (x + total, y + 50), (55, 55, 55), thickness=-1)
        cv2.putText(image, state, (x + 9, y + 45), _FONT, 0.45, (235, 235, 235), 1, cv2.LINE_AA)
        sim = f"sim {board.sim_t:6.1f} s"
        (w, _), _ = cv2.getTextSize(sim, _FONT, 0.4, 1)
        cv2.putText(image, sim, (self.width - w - 10, 20), _FONT, 0.4, (235, 235, 235), 1, cv2.LINE_AA)
        return y + 50

    def _draw_labels(self, image: np.ndarray, labels: list[tuple[str, tuple[int, int], str]], top: int) -> None:
        lines = [short_label(robot, text) for robot, _, text in labels]
        sizes = [
            (max(cv2.getTextSize(line, _FONT, _LABEL_SCALE, 1)[0][0] for line in ls) + 8, _LABEL_LINE * len(ls) + 5)
            for ls in lines
        ]
        corners = place_labels(
            [(u, v, w, h) for (_, (u, v), _), (w, h) in zip(labels, sizes)], self.width, self.height, top=top
        )
        for (robot, (u, v), _), ls, (w, h), (x, y) in zip(labels, lines, sizes, corners):
            color = TEAM_TEXT_RGB.get(robot.split("_")[0], (255, 255, 255))
            if abs((y + h) - (v - 4)) > 6:  # moved from over its robot: a line says whose it is
                cv2.line(image, (x + w // 2, y + h if y + h < v else y), (u, v), color, 1, cv2.LINE_AA)
            box = image[max(y, 0) : y + h, max(x, 0) : x + w]
            box[:] = (box * 0.35 + 10).astype(np.uint8)  # a dark box behind the text
            for k, line in enumerate(ls):
                cv2.putText(image, line, (x + 4, y + _LABEL_LINE * (k + 1)), _FONT, _LABEL_SCALE, color, 1, cv2.LINE_AA)

    def frame(self, data: mujoco.MjData, board: Scoreboard, labels: dict[str, str]) -> np.ndarray:
        """An RGB frame with the score bug and a label over each robot."""
        return self.finish(self.request(data, board, labels))

    def close(self) -> None:
        self.rig.close()
