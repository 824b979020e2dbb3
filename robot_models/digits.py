"""Player numbers drawn as seven-segment digits from thin boxes (visual only, no meshes)."""

from __future__ import annotations

#: Which of the segments a-g (top, top-right, bottom-right, bottom, bottom-left, top-left, middle)
#: are lit for each digit.
SEGMENTS = {
    0: "abcdef",
    1: "bc",
    2: "abdeg",
    3: "abcdg",
    4: "bcfg",
    5: "acdfg",
    6: "acdefg",
    7: "abc",
    8: "abcdefg",
    9: "abcdfg",
}

WHITE = [0.95, 0.95, 0.95, 1.0]


def _segment_layout(width: float, height: float) -> dict[str, tuple[float, float, bool]]:
    """Segment centre (u right, v up) and whether it is horizontal, for a digit centred at 0."""
    w, h = width / 2, height / 2
    return {
        "a": (0.0, h, True),
        "g": (0.0, 0.0, True),
        "d": (0.0, -h, True),
        "f": (-w, h / 2, False),
        "b": (w, h / 2, False),
        "e": (-w, -h / 2, False),
        "c": (w, -h / 2, False),
    }


def add_number_geoms(
    body, number: int, *, prefix: str, centre: tuple[float, float, float], facing: float, height: float = 0.05
) -> None:
    """Adds the digits of `number` on a plane facing +x (facing=1) or -x (facing=-1) of `body`.

    Digits read left to right for a viewer standing in front of that face.
    """
    import mujoco

    digits = [int(c) for c in str(number)]
    width = height * 0.55
    thick = height * 0.12
    pitch = width + thick * 2.5
    cx, cy, cz = centre
    start = -(len(digits) - 1) * pitch / 2
    for i, digit in enumerate(digits):
        u0 = start + i * pitch
        for seg in SEGMENTS[digit]:
            u, v, horizontal = _segment_layout(width, height)[seg]
            half_u = width / 2 if horizontal else thick / 2
            half_v = thick / 2 if horizontal else height / 4
            # A viewer in front of the +x face looks along -x, so their right is +y; behind, -y.
            y = facing * (u0 + u)
            body.add_geom(
                name=f"{prefix}{i}{seg}",
                type=mujoco.mjtGeom.mjGEOM_BOX,
                size=[0.001, half_u, half_v],
                pos=[cx, cy + y, cz + v],
                rgba=WHITE,
                contype=0,
                conaffinity=0,
                group=1,
            )
