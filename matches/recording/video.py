"""H.264 MP4 that a browser plays, written as the match runs.

The file is a *fragmented* MP4 (an empty moov up front, a fragment per keyframe interval), so a
match stopped by Ctrl-C or killed outright still leaves a playable video of everything up to the
last fragment. opencv-python-headless only writes mp4v, which browsers do not play; PyAV bundles
libx264.
"""

from __future__ import annotations

import os
from fractions import Fraction

import av
import numpy as np


class VideoWriter:
    def __init__(self, path: str, width: int, height: int, fps: int = 25, crf: int = 30):
        if width % 2 or height % 2:
            raise ValueError(f"H.264 needs even frame sizes, got {width}x{height}")
        if fps <= 0:
            raise ValueError(f"fps must be positive, got {fps}")
        os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
        self.path = path
        self.width, self.height, self.fps = width, height, fps
        self._container = av.open(
            path,
            mode="w",
            format="mp4",
            options={"movflags": "frag_keyframe+empty_moov+default_base_moof", "flush_packets": "1"},
        )
        stream = self._container.add_stream("libx264", rate=fps)
        stream.width, stream.height = width, height
        stream.pix_fmt = "yuv420p"  # what browsers decode
        stream.time_base = Fraction(1, fps)
        # A keyframe every second bounds what a kill can lose to one second of video. crf 30: a
        # full 2 x 10 min match at 25 fps is ~45 MB (crf 26: ~66 MB), labels and lines still sharp.
        stream.options = {"crf": str(crf), "preset": "veryfast", "g": str(fps), "tune": "animation"}
        self._stream = stream
        self.frames = 0
        self._closed = False

    def write(self, rgb: np.ndarray) -> None:
        if rgb.shape != (self.height, self.width, 3):
            raise ValueError(f"frame must be {self.height}x{self.width}x3, got {rgb.shape}")
        frame = av.VideoFrame.from_ndarray(np.ascontiguousarray(rgb), format="rgb24")
        frame.pts = self.frames
        for packet in self._stream.encode(frame):
            self._container.mux(packet)
        self.frames += 1

    def close(self) -> None:
        if self._closed:
            return
        self._closed = True
        for packet in self._stream.encode(None):
            self._container.mux(packet)
        self._container.close()


def probe_video(path: str) -> dict:
    """Codec, size and the number of frames that decode: what a test or a user checks.

    A file cut short by a kill may end in a partial fragment; decoding stops there, as a browser's
    does, and `truncated` says so.
    """
    with av.open(path) as container:
        stream = container.streams.video[0]
        frames, truncated = 0, False
        try:
            for _ in container.decode(stream):
                frames += 1
        except av.error.FFmpegError:
            truncated = True
        return {
            "codec": stream.codec_context.name,
            "width": stream.width,
            "height": stream.height,
            "frames": frames,
            "truncated": truncated,
        }
