"""Team messages: robots broadcast to teammates at a few Hz, with latency and loss.

Like the real league's Wi-Fi: a message is a small, immutable payload from one robot, delivered to
each teammate after `latency_s` unless it is lost (independently per receiver, probability
`loss`). Deterministic for a given seed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np


@dataclass(frozen=True)
class MessageConfig:
    rate_hz: float = 4.0
    latency_s: float = 0.1
    loss: float = 0.05

    def __post_init__(self) -> None:
        if not (math.isfinite(self.rate_hz) and 0 < self.rate_hz <= 50):
            raise ValueError(f"MessageConfig.rate_hz must be in (0, 50], got {self.rate_hz}")
        if not (math.isfinite(self.latency_s) and self.latency_s >= 0):
            raise ValueError(f"MessageConfig.latency_s must be >= 0, got {self.latency_s}")
        if not 0 <= self.loss < 1:
            raise ValueError(f"MessageConfig.loss must be in [0, 1), got {self.loss}")


@dataclass(frozen=True)
class TeamMessage:
    sender: str
    sent_at: float
    payload: Any


@dataclass
class MessageBus:
    """One bus per team. `send` queues; `deliver(t)` hands each robot what has arrived by then."""

    members: tuple[str, ...]
    config: MessageConfig = field(default_factory=MessageConfig)
    seed: int = 0

    def __post_init__(self) -> None:
        self._rng = np.random.default_rng(self.seed)
        self._in_flight: list[tuple[float, str, TeamMessage]] = []
        self._inbox: dict[str, dict[str, TeamMessage]] = {m: {} for m in self.members}
        self._last_sent: dict[str, float] = {}
        self.sent = 0
        self.lost = 0

    def due(self, robot: str, t: float) -> bool:
        """Whether `robot` may send now (at most `rate_hz`)."""
        last = self._last_sent.get(robot)
        return last is None or t - last >= 1.0 / self.config.rate_hz - 1e-9

    def send(self, robot: str, t: float, payload: Any) -> None:
        self._last_sent[robot] = t
        msg = TeamMessage(robot, t, payload)
        self.sent += 1
        for other in self.members:
            if other == robot:
                continue
            if self._rng.random() < self.config.loss:
                self.lost += 1
                continue
            self._in_flight.append((t + self.config.latency_s, other, msg))

    def deliver(self, t: float) -> None:
        keep = []
        for arrive, receiver, msg in self._in_flight:
            if arrive <= t + 1e-9:
                self._inbox[receiver][msg.sender] = msg
            else:
                keep.append((arrive, receiver, msg))
        self._in_flight = keep

    def clear(self) -> None:
        """Half time: messages in flight and received speak of the old ends' field frame; drop them."""
        self._in_flight = []
        self._inbox = {m: {} for m in self.members}

    def latest(self, robot: str) -> dict[str, TeamMessage]:
        """The newest message from each teammate that `robot` has received."""
        return dict(self._inbox[robot])
