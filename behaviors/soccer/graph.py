"""The static hierarchy as an indented text tree (dot/mermaid come from the engine).

Each behavior is expanded once, in the engine's pre-order from the root (`preorder`), below
the state that runs it; a behavior reached again (reuse, paper §5.1) is shown as
``Name (see above)``.
"""

from __future__ import annotations


from behaviors.engine.behavior import preorder
from behaviors.engine.hsm import HSM
from behaviors.engine.introspection import export_dot, export_mermaid


def hierarchy_text(hsm: HSM) -> str:
    lines: list[str] = [
        "virtual actuators: " + ", ".join(f"{n} ({hsm.actuators[n].fusion.kind})" for n in hsm.actuators.names)
    ]
    for visit in preorder(hsm.behaviors, hsm.root):
        pad = "  " * (2 * visit.depth)
        under = f"  [{visit.parent}.{visit.state}]" if visit.parent else ""
        if not visit.first:
            lines.append(f"{pad}{visit.behavior} (see above){under}")
            continue
        b = hsm.behaviors[visit.behavior]
        lines.append(f"{pad}{visit.behavior}{under}" + (f"  -- {b.doc}" if b.doc else ""))
        for st in b.states:
            tags = [t for t, on in (("initial", st.name == b.initial), ("final", st.final)) if on]
            vas = f" [{', '.join(st.policies)}]" if st.policies else ""
            runs = f" runs {', '.join(st.activates)}" if st.activates else ""
            lines.append(f"{pad}  state {st.name}{vas}" + (f" ({', '.join(tags)})" if tags else "") + runs)
            for tr in st.transitions:
                label = tr.name or getattr(tr.condition, "name", "?")
                extra = "".join(f", {k} {v:g}s" for k, v in (("hold", tr.hold), ("min_dwell", tr.min_dwell)) if v)
                lines.append(f"{pad}    -> {tr.target} on {label}{extra}")
    return "\n".join(lines) + "\n"


def render_hierarchy(hsm: HSM, fmt: str = "text") -> str:
    """The hierarchy in one of the formats ``text``, ``dot``, ``mermaid``."""
    if fmt == "text":
        return hierarchy_text(hsm)
    if fmt == "dot":
        return export_dot(hsm)
    if fmt == "mermaid":
        return export_mermaid(hsm)
    raise ValueError(f"unknown format {fmt!r}; use text, dot or mermaid")
