"""Which head-camera images a match's rerun recording keeps: `hsm-soccer match --rerun-cameras`.

Why a policy: a full match (2 x 10 min) must stay a file a user can keep (<= 150 MB, issue 19).
Every frame of six head cameras (15 Hz, 320x240 JPEG, ~4.9 kB each) makes the recording ~0.48 MB
per simulated second, ~580 MB a full match; the default keeps 2 images per robot per second,
enough to see what a robot was looking at around any moment (~93 kB/s, ~112 MB a full match),
and `full` keeps every frame for perception work on short matches.

The resolution is kept (320x240) on purpose: the detection overlays (ball circle, post points) are
in the camera's pixel coordinates, and a distant ball is only a few pixels wide already. The rate
and the JPEG quality are what the default lowers. Measured figures are in docs/matches.md
("Video and recording").

This module imports nothing heavy (no rerun, no OpenCV), so the CLI and MatchSetup can validate a
policy name without loading the recorder.
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class CameraPolicy:
    """How many head-camera images per robot the recording keeps, and how they are encoded.

    rate_hz: at most this many images per robot per simulated second (frames are sampled on
    simulated time, so a slow machine records the same frames as a fast one); None: every frame
    the camera takes; 0: none (nor their detection overlays).
    jpeg_quality: OpenCV's JPEG quality (1-100) of the kept images.
    """

    name: str
    rate_hz: float | None
    jpeg_quality: int = 75

    def __post_init__(self) -> None:
        if self.rate_hz is not None and not (math.isfinite(self.rate_hz) and self.rate_hz >= 0):
            raise ValueError(f"camera policy {self.name!r}: rate_hz must be >= 0 or None, got {self.rate_hz}")
        if not 1 <= self.jpeg_quality <= 100:
            raise ValueError(f"camera policy {self.name!r}: jpeg_quality must be in 1..100, got {self.jpeg_quality}")


#: The named policies of `--rerun-cameras`. `low` is 2 Hz at JPEG quality 60 (~4.4 kB an image
#: with its overlays, ~53 kB per simulated second for six robots): with the rest of the recording
#: (~41 kB/s) ~112 MB for a full match, measured (docs/matches.md); 3 Hz at quality 75 (~4.9 kB)
#: would be ~155 MB. `full` is every frame at the quality used before (75).
CAMERA_POLICIES: dict[str, CameraPolicy] = {
    p.name: p
    for p in (
        CameraPolicy("none", rate_hz=0.0),
        CameraPolicy("low", rate_hz=2.0, jpeg_quality=60),
        CameraPolicy("full", rate_hz=None, jpeg_quality=75),
    )
}
DEFAULT_CAMERA_POLICY = "low"


def camera_policy(name: str) -> CameraPolicy:
    """The named policy; a ValueError naming the choices for any other name."""
    try:
        return CAMERA_POLICIES[name]
    except KeyError:
        raise ValueError(f"unknown rerun camera policy {name!r}; choose one of {', '.join(CAMERA_POLICIES)}") from None


class CameraSampler:
    """Decides, frame by frame and per robot, whether a head-camera frame goes into the recording.

    A robot's next image is due one period (1 / rate_hz) after the previous one was due, so a
    15 Hz camera gives exactly rate_hz images per second on average whatever its jitter; after a
    gap (a penalized robot renders nothing) the schedule restarts from the next frame instead of
    catching up in a burst.
    """

    #: Frame times are sums of physics steps: a frame due at 1.0 s may come at 0.9999999999 s.
    _SLACK_S = 1e-6

    def __init__(self, policy: CameraPolicy):
        self.policy = policy
        self._due: dict[str, float] = {}

    def take(self, robot: str, t: float) -> bool:
        rate = self.policy.rate_hz
        if rate is None:
            return True
        if rate <= 0:
            return False
        due = self._due.get(robot)
        if due is not None and t < due - self._SLACK_S:
            return False
        period = 1.0 / rate
        self._due[robot] = t + period if due is None or t >= due + period else due + period
        return True
