"""``./avionics graph``: the boxes, their buses and who reads which label.

Text (default), Graphviz DOT, Mermaid, or a picture (SVG as the browser view draws it,
PNG/PDF with matplotlib; the layout is view_node.layout's) from the wiring table.
"""
from __future__ import annotations

from collections import defaultdict

from avionics_bus.wiring import Wiring

from . import registry


def readers_by_label(wiring: Wiring, unit: str) -> dict[str, list[str]]:
    out: dict[str, list[str]] = defaultdict(list)
    for reader, port, labels in wiring.readers_of(unit):
        for name in labels:
            out[name].append(f"{reader}.{port}")
    return out


def text(wiring: Wiring) -> str:
    lines = [f"base frame {wiring.base_frame_ms} ms; a label is stale after its maximum interval "
             f"x {wiring.freshness_margin:g}", ""]
    for u in wiring.units.values():
        eq = u.equipment
        where = f"hosted by {eq.hosted_by}" if eq.hosted_by else (
            "process" + ("" if registry.is_built(u) else ", not built yet"))
        rate = f"{1000 / (eq.period_frames * wiring.base_frame_ms):g} Hz" if eq.period_frames else "event-driven"
        lines.append(f"{u.name}  [{eq.name}, SDI {u.sdi}, {rate}, {where}]  {eq.description}")
        for port, c in u.connections.items():
            kind = "channel" if c.port.channel else f"{c.port.equipment} ({c.port.select})"
            lines.append(f"    <- {port}: {kind} from {', '.join(c.sources)}")
        if u.transmits_a429:
            readers = readers_by_label(wiring, u.name)
            lines.append(f"    -> {u.topic}")
            for t in eq.transmits:
                who = ", ".join(readers.get(t.spec.name, [])) or "(recorder only)"
                lines.append(f"       {t.spec.octal} {t.spec.name:<34} every {t.interval_frames * wiring.base_frame_ms:>4} ms"
                             f"  -> {who}")
        if eq.produces_channels:
            lines.append(f"    -> channels {', '.join('/sensors/' + c for c in eq.produces_channels)}")
    return "\n".join(lines) + "\n"


def edges(wiring: Wiring) -> list[tuple[str, str, str]]:
    """(from unit, to unit, label) with the topic as label; one edge per connection."""
    out = []
    for u in wiring.units.values():
        for c in u.connections.values():
            for s in c.sources:
                if c.port.channel:
                    out.append((wiring.channels[s].producer, u.name, f"/sensors/{s}"))
                else:
                    out.append((s, u.name, c.port.name))
    return out


def dot(wiring: Wiring) -> str:
    lines = ["digraph avionics {", "  rankdir=LR; node [shape=box, fontname=Helvetica];"]
    for u in wiring.units.values():
        style = ", style=dashed" if u.role == "unit" and not u.equipment.hosted_by and not registry.is_built(u) else ""
        lines.append(f'  {u.name} [label="{u.name}\\n{u.equipment.name}"{style}];')
    for a, b, label in edges(wiring):
        lines.append(f'  {a} -> {b} [label="{label}", fontsize=8];')
    lines.append("}")
    return "\n".join(lines) + "\n"


def mermaid(wiring: Wiring) -> str:
    lines = ["graph LR"]
    seen = set()
    for a, b, label in edges(wiring):
        key = (a, b)
        if key in seen:
            continue
        seen.add(key)
        lines.append(f"  {a} -->|{label}| {b}")
    missing = [u.name for u in wiring.processes() if not registry.is_built(u)]
    if missing:
        lines.append("  classDef notbuilt fill:#eee,stroke:#999,stroke-dasharray:4 3,color:#888")
        lines.append(f"  class {','.join(missing)} notbuilt")
        lines.append(f"  %% not built yet: {', '.join(missing)}")
    return "\n".join(lines) + "\n"


PICTURE_FORMATS = (".png", ".svg", ".pdf", ".jpg", ".jpeg")
TEXT_FORMATS = {".txt": "text", ".dot": "dot", ".gv": "dot", ".mmd": "mermaid", ".mermaid": "mermaid"}


def output_kind(path: str, fmt: str | None) -> str:
    """'picture', or the text format to write, for an output file name; refuses a name
    whose extension says neither (a .jpg once received text)."""
    ext = ("." + path.rsplit(".", 1)[-1].lower()) if "." in path.rsplit("/", 1)[-1] else ""
    if ext in PICTURE_FORMATS:
        return "picture"
    if ext in TEXT_FORMATS:
        return fmt if fmt and fmt != "text" else TEXT_FORMATS[ext]
    raise ValueError(f"{path}: unknown output type {ext or '(no extension)'}; pictures: "
                     f"{', '.join(PICTURE_FORMATS)}; text: {', '.join(TEXT_FORMATS)}")


def picture(wiring: Wiring, path: str) -> None:
    """The architecture picture (view_node.layout: systems, one arrow per bus, redundancy);
    SVG as the browser view draws it, other formats drawn with matplotlib."""
    from view_node.layout import KIND_FILL, SYSTEM_COLOUR, layout, svg

    lay = layout(wiring)
    title = ("Avionics architecture: one arrow per ARINC 429 bus, from its transmitter to its readers; "
             "dashed: analog sensor lines; boxes: plant (orange), sensor boxes the plant models (yellow), "
             "units (green)")
    if path.lower().endswith(".svg"):
        with open(path, "w") as fh:
            fh.write(svg(lay, title))
        return
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import FancyArrowPatch, FancyBboxPatch
    from matplotlib.path import Path as MPath

    codes = {"M": MPath.MOVETO, "L": MPath.LINETO, "C": MPath.CURVE4}

    def mpath(p):
        verts, kinds = [], []
        for op, *vals in p:
            pts = list(zip(vals[::2], vals[1::2]))
            verts += pts
            kinds += [codes[op]] * len(pts)
        return MPath(verts, kinds)

    scale = 0.012
    fig, ax = plt.subplots(figsize=(lay.width * scale, (lay.height + 30) * scale))
    ax.set_xlim(0, lay.width)
    ax.set_ylim(lay.height, -30)
    ax.axis("off")
    ax.set_title(title, fontsize=8, loc="left", wrap=True)
    for g in lay.groups:
        ax.add_patch(FancyBboxPatch((g.x, g.y), g.w, g.h, boxstyle="round,pad=0,rounding_size=6",
                                    facecolor=g.colour, alpha=0.08, edgecolor="none"))
        ax.add_patch(FancyBboxPatch((g.x, g.y), g.w, g.h, boxstyle="round,pad=0,rounding_size=6",
                                    facecolor="none", edgecolor=g.colour, linewidth=1))
        ax.text(g.x + 5, g.y + 12, g.title, fontsize=6.5, color=g.colour, fontweight="bold")
    for line in lay.lines:
        ax.add_patch(FancyArrowPatch(path=mpath(line.path), arrowstyle="-", color="#999", linewidth=0.6,
                                     linestyle=(0, (2, 2)), alpha=0.6))
    for bus in lay.buses:
        colour = SYSTEM_COLOUR.get(bus.system, "#777")
        ax.add_patch(FancyArrowPatch(path=mpath(bus.trunk), arrowstyle="-", color=colour, linewidth=1.4))
        for br in bus.branches:
            ax.add_patch(FancyArrowPatch(path=mpath(br.path), arrowstyle="-|>", mutation_scale=6, color=colour,
                                         linewidth=1.6 if br.cross_channel else 0.6,
                                         alpha=0.9 if br.cross_channel else 0.4))
    for b in lay.boxes.values():
        ax.add_patch(FancyBboxPatch((b.x, b.y), b.w, b.h, boxstyle="round,pad=0,rounding_size=3",
                                    facecolor=KIND_FILL.get(b.kind, "#eee"), edgecolor="#333", linewidth=0.8,
                                    zorder=3))
        ax.text(b.cx, b.cy, b.caption, fontsize=6.5, ha="center", va="center", zorder=4)
    if "fdr" in lay.boxes:
        f = lay.boxes["fdr"]
        ax.text(f.cx, f.y + f.h + 9, "records every bus", fontsize=5.5, ha="center", color="#555")
    fig.savefig(path, dpi=150, bbox_inches="tight")
    plt.close(fig)
