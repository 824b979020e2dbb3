"""The static hierarchy as an indented text tree (dot/mermaid come from the engine).

Each behavior is expanded once, in depth-first order from the root; a behavior reached again
(reuse, paper §5.1) is shown as ``-> Name (see above)``.
"""
from __future__ import annotations


from behaviors.engine.hsm import HSM
from behaviors.engine.introspection import export_dot, export_mermaid


def hierarchy_text(hsm: HSM) -> str:
    lines: list[str] = ["virtual actuators: " + ", ".join(
        f"{n} ({hsm.actuators[n].fusion.kind})" for n in hsm.actuators.names)]
    seen: set[str] = set()

    def walk(name: str, depth: int) -> None:
        pad = "  " * depth
        if name in seen:
            lines.append(f"{pad}{name} (see above)")
            return
        seen.add(name)
        b = hsm.behaviors[name]
        lines.append(f"{pad}{name}" + (f"  -- {b.doc}" if b.doc else ""))
        for st in b.states:
            tags = [t for t, on in (("initial", st.name == b.initial), ("final", st.final)) if on]
            vas = f" [{', '.join(st.policies)}]" if st.policies else ""
            lines.append(f"{pad}  state {st.name}{vas}" + (f" ({', '.join(tags)})" if tags else ""))
            for tr in st.transitions:
                label = tr.name or getattr(tr.condition, "name", "?")
                extra = "".join(f", {k} {v:g}s" for k, v in (("hold", tr.hold), ("min_dwell", tr.min_dwell)) if v)
                lines.append(f"{pad}    -> {tr.target} on {label}{extra}")
            for sub in st.activates:
                walk(sub, depth + 2)

    walk(hsm.root, 0)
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
