"""Inline SVG charts for the HTML reports: categorical lanes over time, bars with 95 % whiskers, lines.

Each chart is a plain string (`<svg class="chart">`), drawn here without a plotting library, a
CDN or JavaScript, so a report opens offline in any browser. The data marks carry the class
`mark` (the browser test checks that they are drawn) and a `<title>` (the browser's tooltip).
"""

from __future__ import annotations

import html
import math
from dataclasses import dataclass, field
from collections.abc import Iterable, Sequence

#: Okabe-Ito (colour-blind safe) first, then further distinct hues for long category lists.
PALETTE = (
    "#0072B2",
    "#E69F00",
    "#009E73",
    "#CC79A7",
    "#56B4E9",
    "#D55E00",
    "#F0E442",
    "#000000",
    "#8C564B",
    "#7F7F7F",
    "#17BECF",
    "#BCBD22",
    "#9467BD",
    "#AEC7E8",
    "#FF9896",
    "#98DF8A",
)
TEAM_COLORS = {"home": "#0072B2", "away": "#D55E00", "none": "#CCCCCC"}
FONT = 'font-family="sans-serif" font-size="11"'


def esc(value: object) -> str:
    return html.escape(str(value), quote=True)


def fmt(value: float | None, digits: int = 3) -> str:
    """A number with `digits` significant digits, "n/a" for a missing one."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return "n/a"
    if value == 0:
        return "0"
    return f"{value:.{digits}g}" if abs(value) >= 10 ** -(digits - 1) else f"{value:.2e}"


def color_map(values: Iterable[str], fixed: dict[str, str] | None = None) -> dict[str, str]:
    """One colour per distinct value, in sorted order (the same value gets the same colour in every chart)."""
    fixed = fixed or {}
    out = {}
    k = 0
    for v in sorted(set(values)):
        if v in fixed:
            out[v] = fixed[v]
        else:
            out[v] = PALETTE[k % len(PALETTE)]
            k += 1
    return out


def nice_ticks(lo: float, hi: float, count: int = 5) -> list[float]:
    """Round tick values (1, 2, 5 x 10^k steps) covering [lo, hi]."""
    if not (math.isfinite(lo) and math.isfinite(hi)) or hi <= lo:
        return [lo] if math.isfinite(lo) else [0.0]
    raw = (hi - lo) / max(1, count)
    mag = 10 ** math.floor(math.log10(raw))
    step = next(m * mag for m in (1, 2, 5, 10) if m * mag >= raw)
    first = math.ceil(lo / step - 1e-9) * step
    ticks = []
    v = first
    while v <= hi + step * 1e-9:
        ticks.append(round(v, 10))
        v += step
    return ticks


def _svg(width: float, height: float, title: str, body: list[str]) -> str:
    return (
        f'<svg class="chart" role="img" width="{width:.0f}" '
        f'height="{height:.0f}" viewBox="0 0 {width:.0f} {height:.0f}" {FONT}>'
        f"<title>{esc(title)}</title>{''.join(body)}</svg>"
    )


def _x_axis(x0: float, x1: float, y: float, lo: float, hi: float, label: str) -> list[str]:
    scale = (x1 - x0) / (hi - lo) if hi > lo else 0.0
    out = [f'<line x1="{x0:.1f}" y1="{y:.1f}" x2="{x1:.1f}" y2="{y:.1f}" stroke="#444"/>']
    for v in nice_ticks(lo, hi, 8):
        x = x0 + (v - lo) * scale
        out.append(
            f'<line x1="{x:.1f}" y1="{y:.1f}" x2="{x:.1f}" y2="{y + 4:.1f}" stroke="#444"/>'
            f'<text x="{x:.1f}" y="{y + 15:.1f}" text-anchor="middle">{fmt(v)}</text>'
        )
    if label:
        out.append(f'<text x="{(x0 + x1) / 2:.1f}" y="{y + 29:.1f}" text-anchor="middle">{esc(label)}</text>')
    return out


def _y_axis(x: float, y0: float, y1: float, lo: float, hi: float, label: str, grid_to: float) -> list[str]:
    """y0 is the bottom pixel (value lo), y1 the top (value hi)."""
    scale = (y0 - y1) / (hi - lo) if hi > lo else 0.0
    out = [f'<line x1="{x:.1f}" y1="{y0:.1f}" x2="{x:.1f}" y2="{y1:.1f}" stroke="#444"/>']
    for v in nice_ticks(lo, hi, 5):
        y = y0 - (v - lo) * scale
        out.append(
            f'<line x1="{x:.1f}" y1="{y:.1f}" x2="{grid_to:.1f}" y2="{y:.1f}" stroke="#e4e4e4"/>'
            f'<text x="{x - 5:.1f}" y="{y + 4:.1f}" text-anchor="end">{fmt(v)}</text>'
        )
    if label:
        cy = (y0 + y1) / 2
        out.append(
            f'<text x="12" y="{cy:.1f}" text-anchor="middle" transform="rotate(-90 12 {cy:.1f})">{esc(label)}</text>'
        )
    return out


# ---- categorical lanes over time ------------------------------------------------------------------


@dataclass(frozen=True)
class Lane:
    """One row of a lanes chart: `runs` are `[t, value]` pairs, each value holding until the next."""

    label: str
    runs: Sequence[Sequence]
    colors: dict[str, str]


@dataclass(frozen=True)
class Marker:
    """A moment on a lanes chart (a goal, a fall); `lane` None spans every lane."""

    t: float
    label: str
    color: str = "#000000"
    lane: int | None = None


def run_spans(runs: Sequence[Sequence], t_end: float) -> list[tuple[float, float, str]]:
    """`[t, value]` runs -> (start, end, value) spans, the last one ending at `t_end`."""
    spans = []
    for k, (t, value) in enumerate(runs):
        end = runs[k + 1][0] if k + 1 < len(runs) else max(t_end, t)
        spans.append((float(t), float(end), str(value)))
    return spans


def lanes_chart(
    lanes: Sequence[Lane],
    t_end: float,
    title: str,
    markers: Sequence[Marker] = (),
    width: int = 940,
    lane_height: int = 20,
    label_width: int = 170,
) -> str:
    """Horizontal bars of categorical state over simulated time, one lane per signal."""
    top, gap, bottom = 8, 4, 40
    x0, x1 = label_width, width - 12
    height = top + len(lanes) * (lane_height + gap) + bottom
    span = t_end if t_end > 0 else 1.0
    sx = (x1 - x0) / span
    body = []
    for i, lane in enumerate(lanes):
        y = top + i * (lane_height + gap)
        body.append(f'<text x="{x0 - 6}" y="{y + lane_height * 0.7:.1f}" text-anchor="end">{esc(lane.label)}</text>')
        for start, end, value in run_spans(lane.runs, t_end):
            w = max(0.5, (end - start) * sx)
            body.append(
                f'<rect class="mark" x="{x0 + start * sx:.2f}" y="{y}" width="{w:.2f}" '
                f'height="{lane_height}" fill="{lane.colors.get(value, "#999")}">'
                f"<title>{esc(lane.label)}: {esc(value)} ({start:.1f}-{end:.1f} s)</title></rect>"
            )
    axis_y = top + len(lanes) * (lane_height + gap)
    body += _x_axis(x0, x1, axis_y, 0.0, span, "simulated time (s)")
    for m in markers:
        x = x0 + m.t * sx
        if m.lane is None:
            ya, yb = top - 2, axis_y
        else:
            ya = top + m.lane * (lane_height + gap) - 2
            yb = ya + lane_height + 4
        body.append(
            f'<g class="mark seek" data-t="{m.t:.2f}"><line x1="{x:.2f}" y1="{ya:.1f}" x2="{x:.2f}" '
            f'y2="{yb:.1f}" stroke="{m.color}" stroke-width="2"/><path d="M{x - 4:.2f},{ya - 4:.1f} '
            f'L{x + 4:.2f},{ya - 4:.1f} L{x:.2f},{ya + 2:.1f} Z" fill="{m.color}"/>'
            f"<title>{esc(m.label)} (t={m.t:.1f} s)</title></g>"
        )
    return _svg(width, height, title, body)


# ---- bars with confidence whiskers ----------------------------------------------------------------


@dataclass(frozen=True)
class Bar:
    label: str
    value: float | None
    ci95: Sequence[float] | None = None
    color: str = PALETTE[0]


def bar_chart(
    bars: Sequence[Bar],
    title: str,
    y_label: str = "",
    width: int = 460,
    height: int = 240,
    y_range: tuple[float, float] | None = None,
) -> str:
    """Vertical bars from zero with 95 % interval whiskers; a bar without a value is labelled n/a."""
    left, right, top, bottom = 56, 12, 22, 46
    values = [v for b in bars for v in (b.value, *(b.ci95 or ())) if v is not None and math.isfinite(v)]
    lo, hi = y_range if y_range else (min([0.0, *values]), max([0.0, *values]))
    if hi <= lo:
        hi = lo + 1.0
    if not y_range:
        pad = 0.06 * (hi - lo)
        hi += pad
        lo -= pad if lo < 0 else 0.0
    y0, y1 = height - bottom, top
    sy = (y0 - y1) / (hi - lo)

    def y_of(v: float) -> float:
        return y0 - (min(max(v, lo), hi) - lo) * sy

    body = [f'<text x="{width / 2:.1f}" y="14" text-anchor="middle" font-weight="bold">{esc(title)}</text>']
    body += _y_axis(left, y0, y1, lo, hi, y_label, width - right)
    n = max(1, len(bars))
    slot = (width - left - right) / n
    bw = min(60.0, slot * 0.6)
    zero = y_of(0.0)
    body.append(f'<line x1="{left}" y1="{zero:.1f}" x2="{width - right}" y2="{zero:.1f}" stroke="#444"/>')
    for i, b in enumerate(bars):
        cx = left + slot * (i + 0.5)
        label = b.label if len(b.label) <= 18 else b.label[:17] + "\u2026"
        body.append(f'<text x="{cx:.1f}" y="{y0 + 14:.1f}" text-anchor="middle">{esc(label)}</text>')
        if b.value is None or not math.isfinite(b.value):
            body.append(f'<text x="{cx:.1f}" y="{zero - 4:.1f}" text-anchor="middle" fill="#888">n/a</text>')
            continue
        yv = y_of(b.value)
        ci = ""
        if b.ci95 is not None and all(v is not None for v in b.ci95):
            ci = f", 95 % CI [{fmt(b.ci95[0])}, {fmt(b.ci95[1])}]"
        body.append(
            f'<rect class="mark" x="{cx - bw / 2:.1f}" y="{min(yv, zero):.1f}" width="{bw:.1f}" '
            f'height="{max(0.8, abs(zero - yv)):.1f}" fill="{b.color}"><title>{esc(b.label)}: '
            f"{fmt(b.value)}{ci}</title></rect>"
        )
        body.append(f'<text x="{cx:.1f}" y="{y0 + 28:.1f}" text-anchor="middle" fill="#333">{fmt(b.value)}</text>')
        if ci:
            assert b.ci95 is not None  # ci is set only from one
            ya, yb = y_of(b.ci95[0]), y_of(b.ci95[1])
            body.append(
                f'<g class="mark whisker" stroke="#222" stroke-width="1.4"><line x1="{cx:.1f}" '
                f'y1="{ya:.1f}" x2="{cx:.1f}" y2="{yb:.1f}"/><line x1="{cx - 7:.1f}" y1="{ya:.1f}" '
                f'x2="{cx + 7:.1f}" y2="{ya:.1f}"/><line x1="{cx - 7:.1f}" y1="{yb:.1f}" x2="{cx + 7:.1f}" '
                f'y2="{yb:.1f}"/><title>95 % CI [{fmt(b.ci95[0])}, {fmt(b.ci95[1])}]</title></g>'
            )
    return _svg(width, height, title, body)


# ---- lines ----------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Series:
    label: str
    xs: Sequence[float]
    ys: Sequence[float]
    color: str = PALETTE[0]
    dashed: bool = False


@dataclass(frozen=True)
class LineChart:
    title: str
    x_label: str
    y_label: str
    series: Sequence[Series] = field(default_factory=tuple)
    width: int = 620
    height: int = 280


def line_chart(chart: LineChart) -> str:
    """Polylines over a shared x axis, with a legend on the right."""
    left, legend_w, top, bottom = 56, 110, 22, 44
    xs = [x for s in chart.series for x in s.xs]
    ys = [y for s in chart.series for y in s.ys]
    x_lo, x_hi = (min(xs), max(xs)) if xs else (0.0, 1.0)
    y_lo, y_hi = min([0.0, *ys]), max([0.0, *ys])
    x_hi = x_hi if x_hi > x_lo else x_lo + 1.0
    y_hi = (y_hi if y_hi > y_lo else y_lo + 1.0) * 1.05
    x0, x1 = left, chart.width - legend_w
    y0, y1 = chart.height - bottom, top
    sx, sy = (x1 - x0) / (x_hi - x_lo), (y0 - y1) / (y_hi - y_lo)
    body = [f'<text x="{(x0 + x1) / 2:.1f}" y="14" text-anchor="middle" font-weight="bold">{esc(chart.title)}</text>']
    body += _y_axis(x0, y0, y1, y_lo, y_hi, chart.y_label, x1)
    body += _x_axis(x0, x1, y0, x_lo, x_hi, chart.x_label)
    for i, s in enumerate(chart.series):
        points = " ".join(f"{x0 + (x - x_lo) * sx:.1f},{y0 - (y - y_lo) * sy:.1f}" for x, y in zip(s.xs, s.ys))
        dash = ' stroke-dasharray="5,3"' if s.dashed else ""
        last = f"{fmt(s.ys[-1])}" if s.ys else "n/a"
        body.append(
            f'<polyline class="mark" points="{points}" fill="none" stroke="{s.color}" stroke-width="2"{dash}>'
            f"<title>{esc(s.label)}: {last} at the end</title></polyline>"
        )
        ly = top + 6 + i * 16
        body.append(
            f'<line x1="{x1 + 10}" y1="{ly}" x2="{x1 + 28}" y2="{ly}" stroke="{s.color}" stroke-width="2"{dash}/>'
            f'<text x="{x1 + 32}" y="{ly + 4}">{esc(s.label)}</text>'
        )
    return _svg(chart.width, chart.height, chart.title, body)
