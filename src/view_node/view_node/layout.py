"""The architecture picture: boxes grouped by system, one arrow per bus.

Pure geometry from the wiring table (no ROS, no drawing library): :func:`layout` places
every unit in its system's group (redundant units side by side: the three IRSs, ADCs,
FCCs, one above the other in their group), groups in columns from the sensors on the left to alerting and recording on the
right, and routes each bus as one arrow from its transmitter that forks once per reader
group and then to each reader
(the recorder, which reads every bus, is drawn once as "every bus"). The FCCs'
cross-channel links are drawn as arcs on the left of the three channels. :func:`svg` renders it (the
browser page colours the same element ids live); ``avionics_cli.graph`` renders it to
PNG/PDF with matplotlib.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass, field
from html import escape

# system -> (title, column, equipment in it, in order)
SYSTEMS = [
    ("plant", "plant & cockpit", 0, ["flight_model", "mcp", "bcu"]),
    ("engines", "engines (EEC)", 0, ["eec"]),
    ("configuration", "flaps & gear", 0, ["sfcc", "lgciu"]),
    ("radio_navigation", "navigation: radios", 1, ["ra", "ils", "dme", "vor"]),
    ("navigation", "navigation: inertial", 2, ["irs"]),
    ("air_data", "air data", 2, ["adc"]),
    ("flight_management", "flight management", 3, ["fmc"]),
    ("fuel", "fuel", 3, ["fcmc"]),
    ("flight_control", "flight control", 4, ["fcc"]),
    ("surveillance", "surveillance", 4, ["xpdr", "gpws"]),
    ("alerting", "alerting", 5, ["eicas"]),
    ("recording", "recording", 5, ["fdr"]),
]
OTHER = ("other", "other", 5)
SYSTEM_COLOUR = {"plant": "#c8733a", "engines": "#b5563f", "configuration": "#9a7b3c",
                 "radio_navigation": "#3f7fb5", "navigation": "#2f6fa8", "air_data": "#2f9a8f",
                 "flight_management": "#7a52a8", "fuel": "#8f8f2f", "flight_control": "#a83f6e",
                 "surveillance": "#4f8f3f", "alerting": "#c23b3b", "recording": "#666666", "other": "#777777"}

BOX_W, BOX_H, GAP = 76.0, 24.0, 5.0
PAD, TITLE_H = 10.0, 18.0
LANE_W = 150.0        # the space between columns where buses run
GROUP_GAP = 26.0
KIND_GAP = 8.0
MARGIN = 20.0


@dataclass
class Box:
    name: str
    x: float
    y: float
    w: float
    h: float
    system: str
    kind: str            # plant, hosted (a sensor box the plant models), process, recorder
    equipment: str
    caption: str

    @property
    def cx(self) -> float:
        return self.x + self.w / 2

    @property
    def cy(self) -> float:
        return self.y + self.h / 2


@dataclass
class Group:
    system: str
    title: str
    x: float
    y: float
    w: float
    h: float
    colour: str


@dataclass
class Branch:
    reader: str
    ports: list[str]
    path: list[tuple]          # ("M", x, y), ("L", x, y), ("C", x1, y1, x2, y2, x, y)
    cross_channel: bool = False


@dataclass
class Bus:
    bus: str                   # the transmitting unit (the bus is /a429/<bus>)
    system: str
    trunk: list[tuple]
    branches: list[Branch] = field(default_factory=list)
    recorded: bool = False     # the recorder reads it


@dataclass
class Line:
    channel: str               # an analog line /sensors/<channel>
    reader: str
    path: list[tuple]


@dataclass
class Layout:
    width: float
    height: float
    groups: list[Group]
    boxes: dict[str, Box]
    buses: list[Bus]
    lines: list[Line]

    def as_dict(self) -> dict:
        d = asdict(self)
        d["boxes"] = {k: asdict(b) for k, b in self.boxes.items()}
        return d


def system_of(equipment: str) -> tuple[str, str, int]:
    for key, title, col, eqs in SYSTEMS:
        if equipment in eqs:
            return key, title, col
    return OTHER


def _kind(u) -> str:
    if u.role in ("plant", "recorder"):
        return u.role
    return "hosted" if u.equipment.hosted_by else "process"


def _caption(u) -> str:
    return u.name.replace("_", " ").upper().replace("FLIGHT MODEL", "PLANT")


def layout(wiring) -> Layout:
    """Places every unit of ``wiring`` and routes every bus and analog line."""
    members: dict[str, list] = {}
    titles = {}
    cols = {}
    for u in wiring.units.values():
        key, title, col = system_of(u.equipment.name)
        members.setdefault(key, []).append(u)
        titles[key], cols[key] = title, col
    order = [s[0] for s in SYSTEMS] + [OTHER[0]]
    eq_order = {eq: i for s in SYSTEMS for i, eq in enumerate(s[3])}
    # group sizes: the units one above the other (redundant ones next to each other),
    # a small gap between kinds of equipment, so that every box's right side is free for its bus
    sizes = {}
    rows_of = {}
    for key in members:
        ms = sorted(members[key], key=lambda u: eq_order.get(u.equipment.name, 99))
        rows_of[key] = ms
        kinds = len({u.equipment.name for u in ms})
        sizes[key] = (2 * PAD + BOX_W, TITLE_H + PAD + len(ms) * (BOX_H + GAP) - GAP + (kinds - 1) * KIND_GAP + PAD)
    n_cols = max(cols.values()) + 1
    col_w = [max((sizes[k][0] for k in members if cols[k] == c), default=0.0) for c in range(n_cols)]
    col_x = []
    x = MARGIN
    for c in range(n_cols):
        col_x.append(x)
        x += col_w[c] + LANE_W
    width = x - LANE_W + MARGIN
    groups, boxes = [], {}
    col_h = [0.0] * n_cols
    for key in order:
        if key not in members:
            continue
        c = cols[key]
        gw, gh = sizes[key]
        gx = col_x[c] + (col_w[c] - gw) / 2
        gy = MARGIN + col_h[c]
        col_h[c] += gh + GROUP_GAP
        groups.append(Group(key, titles[key], gx, gy, gw, gh, SYSTEM_COLOUR.get(key, "#777")))
        y = gy + TITLE_H + PAD
        last = None
        for u in rows_of[key]:
            if last is not None and u.equipment.name != last:
                y += KIND_GAP
            last = u.equipment.name
            boxes[u.name] = Box(u.name, gx + PAD, y, BOX_W, BOX_H, key, _kind(u), u.equipment.name, _caption(u))
            y += BOX_H + GAP
    height = max(col_h) - GROUP_GAP + 2 * MARGIN
    # centre the columns vertically
    for c in range(n_cols):
        dy = (height - 2 * MARGIN - (col_h[c] - GROUP_GAP)) / 2
        for g in groups:
            if cols[g.system] == c:
                g.y += dy
        for b in boxes.values():
            if cols[b.system] == c:
                b.y += dy
    buses = _route_buses(wiring, boxes, groups, cols, col_x, col_w)
    lines = _route_lines(wiring, boxes)
    return Layout(width, height, groups, boxes, buses, lines)


def _route_buses(wiring, boxes, groups, cols, col_x, col_w) -> list[Bus]:
    recorder = wiring.recorder.name if wiring.recorder else None
    transmitters = [u for u in wiring.units.values() if u.transmits_a429 and u.name in boxes]
    # each bus gets its own lane in the gap right of its column
    lanes: dict[int, list[str]] = {}
    for u in transmitters:
        lanes.setdefault(cols[boxes[u.name].system], []).append(u.name)
    lane_x = {}
    for c, names in lanes.items():
        names.sort(key=lambda n: boxes[n].cy)
        for i, n in enumerate(names):
            lane_x[n] = col_x[c] + col_w[c] + 10 + (LANE_W - 20) * (i + 1) / (len(names) + 1)
    out = []
    group_of = {g.system: g for g in groups}
    for u in transmitters:
        t = boxes[u.name]
        readers: dict[str, list[str]] = {}
        recorded = False
        for reader, port, _labels in wiring.readers_of(u.name):
            if reader == recorder:
                recorded = True
            elif reader in boxes:
                readers.setdefault(reader, []).append(port)
        for r in wiring.units.values():       # recorder reads every bus without a port
            if r.role == "recorder":
                recorded = True
        lx = lane_x[u.name]
        start = (t.x + t.w, t.cy)
        bus = Bus(u.name, t.system, [("M", *start), ("L", lx, t.cy)], recorded=recorded)
        for reader, ports in readers.items():
            b = boxes[reader]
            xchan = b.equipment == t.equipment and "cross_channel" in ports
            if xchan:
                # an arc left of the channels, from the transmitter's left side to the reader's
                bulge = 14 + 10 * abs(b.cy - t.cy) / BOX_H
                up = 4 if b.cy > t.cy else -4
                path = [("M", t.x, t.cy + up), ("C", t.x - bulge, t.cy + up, b.x - bulge, b.cy - up, b.x, b.cy - up)]
            else:
                # the readers of one group share one curve to the group's side, then fork:
                # forward into the readers' left sides, backward round to their right sides
                g = group_of[b.system]
                mates = [boxes[r] for r in readers if boxes[r].system == b.system
                         and not (boxes[r].equipment == t.equipment and "cross_channel" in readers[r])]
                ey = sum(m.cy for m in mates) / len(mates)
                if b.x > lx:
                    ex = g.x - 6
                    d = max(30.0, (ex - lx) * 0.45)
                    path = [("M", lx, t.cy), ("C", lx + d, t.cy, ex - d, ey, ex, ey),
                            ("C", ex + 8, ey, b.x - 8, b.cy, b.x, b.cy)]
                else:
                    ex = g.x + g.w + 6
                    d = 40.0 + abs(ey - t.cy) * 0.15
                    path = [("M", lx, t.cy), ("C", lx + d, t.cy, ex + d + 20, ey, ex, ey),
                            ("C", ex - 4, ey, b.x + b.w + 8, b.cy, b.x + b.w, b.cy)]
            bus.branches.append(Branch(reader, ports, path, xchan))
        out.append(bus)
    return out


def _route_lines(wiring, boxes) -> list[Line]:
    out = []
    for u in wiring.units.values():
        for c in u.connections.values():
            if not c.port.channel or u.name not in boxes:
                continue
            for ch in c.sources:
                p = boxes.get(wiring.channels[ch].producer)
                b = boxes[u.name]
                if p is None:
                    continue
                d = max(30.0, (b.x - p.x - p.w) * 0.4)
                out.append(Line(ch, u.name, [("M", p.x + p.w, p.y + p.h - 4),
                                             ("C", p.x + p.w + d, p.y + p.h - 4, b.x - d, b.y + b.h - 6,
                                              b.x, b.y + b.h - 6)]))
    return out


def path_d(path) -> str:
    """SVG path data of a path of ("M"|"L"|"C", coordinates...)."""
    return " ".join(op + " " + " ".join(f"{v:.1f}" for v in vals) for op, *vals in path)


KIND_FILL = {"plant": "#f6d5b8", "hosted": "#f3e7b5", "process": "#d5ebc8", "recorder": "#dddddd"}


def svg(lay: Layout, title: str = "") -> str:
    """The picture as SVG. Element ids the page colours: ``bus-<unit>`` (a bus: its
    trunk and branches), ``box-<unit>``; classes ``bus``, ``xchan``, ``line``."""
    w, h = lay.width, lay.height + (24 if title else 0)
    dy = 24 if title else 0
    out = [f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 {w:.0f} {h:.0f}" width="{w:.0f}" '
           f'height="{h:.0f}" font-family="Helvetica, Arial, sans-serif" class="arch">',
           "<defs>"]
    for key, colour in list(SYSTEM_COLOUR.items()) + [("ok", "#2a9d3a"), ("warn", "#e0a000"), ("bad", "#d62828"),
                                                      ("none", "#aaaaaa")]:
        out.append(f'<marker id="arrow-{key}" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="6" '
                   f'markerHeight="6" orient="auto-start-reverse"><path d="M0,0 L10,5 L0,10 z" fill="{colour}"/></marker>')
    out.append("</defs>")
    if title:
        out.append(f'<text x="{MARGIN}" y="18" font-size="14" font-weight="bold">{escape(title)}</text>')
    out.append(f'<g transform="translate(0,{dy})">')
    for g in lay.groups:
        out.append(f'<g class="group" id="group-{g.system}"><rect x="{g.x:.1f}" y="{g.y:.1f}" width="{g.w:.1f}" '
                   f'height="{g.h:.1f}" rx="6" fill="{g.colour}" fill-opacity="0.08" stroke="{g.colour}" '
                   f'stroke-width="1.2"/><text x="{g.x + 6:.1f}" y="{g.y + 13:.1f}" font-size="11" '
                   f'fill="{g.colour}" font-weight="bold">{escape(g.title)}</text></g>')
    for line in lay.lines:
        out.append(f'<path class="line" id="line-{line.channel}-{line.reader}" d="{path_d(line.path)}" fill="none" '
                   f'stroke="#999" stroke-width="1" stroke-dasharray="3 3" opacity="0.6">'
                   f'<title>/sensors/{line.channel} -> {line.reader}</title></path>')
    for bus in lay.buses:
        colour = SYSTEM_COLOUR.get(bus.system, "#777")
        out.append(f'<g class="bus" id="bus-{bus.bus}" data-bus="{bus.bus}" stroke="{colour}" '
                   f'data-marker="arrow-{bus.system}"><title>/a429/{bus.bus}</title>')
        out.append(f'<path class="trunk" d="{path_d(bus.trunk)}" fill="none" stroke-width="2"/>')
        t = lay.boxes[bus.bus]
        out.append(f'<text class="rate" id="rate-{bus.bus}" x="{t.x + t.w + 3:.1f}" y="{t.cy - 3:.1f}" '
                   f'font-size="8" stroke="none" fill="#555"></text>')
        for br in bus.branches:
            cls = "branch xchan" if br.cross_channel else "branch"
            width = 2.2 if br.cross_channel else 1.1
            out.append(f'<path class="{cls}" data-reader="{br.reader}" d="{path_d(br.path)}" fill="none" '
                       f'stroke-width="{width}" opacity="0.55" marker-end="url(#arrow-{bus.system})">'
                       f'<title>/a429/{bus.bus} -> {br.reader}.{",".join(br.ports)}</title></path>')
        out.append("</g>")
    for b in lay.boxes.values():
        fill = KIND_FILL.get(b.kind, "#eee")
        out.append(f'<g class="box" id="box-{b.name}" data-unit="{b.name}"><rect x="{b.x:.1f}" y="{b.y:.1f}" '
                   f'width="{b.w:.1f}" height="{b.h:.1f}" rx="4" fill="{fill}" stroke="#333" stroke-width="1"/>'
                   f'<text x="{b.cx:.1f}" y="{b.cy + 4:.1f}" font-size="11" text-anchor="middle">'
                   f'{escape(b.caption)}</text><title>{escape(b.name)} ({escape(b.equipment)}, {b.kind})</title></g>')
    fdr = lay.boxes.get("fdr")
    if fdr is not None:
        out.append(f'<text x="{fdr.cx:.1f}" y="{fdr.y + fdr.h + 13:.1f}" font-size="9" text-anchor="middle" '
                   f'fill="#555">records every bus</text>')
    out.append("</g></svg>")
    return "\n".join(out) + "\n"
