"""The HTML around the charts: one self-contained page (inline CSS, a few lines of inline JS).

Nothing is loaded from elsewhere except a match's own video, by a relative path, so a report
folder can be copied, zipped or opened offline.
"""

from __future__ import annotations

from collections.abc import Sequence

from matches.report.svg import esc, fmt

_CSS = """
body { font-family: sans-serif; margin: 1.5em auto; max-width: 1000px; color: #222; padding: 0 1em; }
h1 { font-size: 1.5em; margin-bottom: .2em; } h2 { font-size: 1.2em; margin-top: 1.6em; border-bottom: 1px solid #ddd; }
h3 { font-size: 1em; margin: 1em 0 .3em; }
.sub { color: #555; margin-top: 0; } .warn { background: #fff3cd; padding: .5em .8em; border-radius: 4px; }
.none { color: #777; font-style: italic; }
table { border-collapse: collapse; margin: .5em 0; font-size: .9em; }
th, td { border: 1px solid #ddd; padding: 3px 8px; text-align: right; }
th { background: #f3f3f3; } td:first-child, th:first-child, td.t { text-align: left; }
.legend { display: flex; flex-wrap: wrap; gap: 4px 14px; font-size: .85em; margin: .3em 0 .6em; }
.legend span.sw { display: inline-block; width: 12px; height: 12px; margin-right: 4px; vertical-align: -1px; }
.charts { display: flex; flex-wrap: wrap; gap: 10px; }
svg.chart { background: #fff; max-width: 100%; height: auto; } .seek { cursor: pointer; }
video { max-width: 100%; background: #000; }
figure.clip { display: inline-block; margin: 0 12px 12px 0; } figure.clip video { width: 320px; }
"""

#: Clicking a timeline marker or a row with data-t seeks the match video to that moment.
_SEEK_JS = """
(function () {
  var video = document.getElementById('match-video');
  document.querySelectorAll('[data-t]').forEach(function (el) {
    el.addEventListener('click', function () {
      if (!video) { return; }
      video.currentTime = parseFloat(el.getAttribute('data-t'));
      video.scrollIntoView({block: 'nearest'});
    });
  });
})();
"""


def page(title: str, subtitle: str, sections: Sequence[str]) -> str:
    return (
        '<!DOCTYPE html>\n<html lang="en"><head><meta charset="utf-8">'
        f'<meta name="viewport" content="width=device-width, initial-scale=1"><title>{esc(title)}</title>'
        f'<style>{_CSS}</style></head><body><h1>{esc(title)}</h1><p class="sub">{subtitle}</p>'
        f"{''.join(sections)}<script>{_SEEK_JS}</script></body></html>\n"
    )


def section(title: str, *parts: str) -> str:
    return f"<section><h2>{esc(title)}</h2>{''.join(parts)}</section>"


def table(headers: Sequence[str], rows: Sequence[Sequence[object]], row_attrs: Sequence[str] | None = None) -> str:
    """Cells are escaped unless they are `Raw` (links, markup)."""
    head = "".join(f"<th>{esc(h)}</th>" for h in headers)
    body = []
    for k, row in enumerate(rows):
        attrs = f" {row_attrs[k]}" if row_attrs and row_attrs[k] else ""
        body.append(f"<tr{attrs}>" + "".join(_cell(cell) for cell in row) + "</tr>")
    return f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"


class Raw(str):
    """Markup that a table puts in as it is."""


def _cell(cell: object) -> str:
    """Numbers (and figures with their intervals) align right, words left."""
    text = cell if isinstance(cell, Raw) else esc(cell)
    numeric = isinstance(cell, (int, float)) or str(cell)[:1].isdigit() or str(cell)[:1] in "-[" or cell == "n/a"
    return f"<td>{text}</td>" if numeric and not isinstance(cell, Raw) else f'<td class="t">{text}</td>'


def legend(colors: dict[str, str], title: str = "") -> str:
    items = "".join(f'<span><span class="sw" style="background:{c}"></span>{esc(v)}</span>' for v, c in colors.items())
    head = f"<strong>{esc(title)}</strong>" if title else ""
    return f'<div class="legend">{head}{items}</div>'


def interval(stat: dict | None, digits: int = 3) -> str:
    """{"mean"|"p": m, "ci95": [lo, hi]} -> "m [lo, hi]"."""
    if not stat:
        return "n/a"
    value = stat.get("mean", stat.get("p"))
    ci = stat.get("ci95")
    if ci and None not in ci:
        return f"{fmt(value, digits)} [{fmt(ci[0], digits)}, {fmt(ci[1], digits)}]"
    return fmt(value, digits)


def charts(*svgs: str) -> str:
    return f'<div class="charts">{"".join(svgs)}</div>'
