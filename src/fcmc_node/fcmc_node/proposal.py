"""The proposed label rows and wiring changes (``proposed/``) applied to today's tables in
a scratch directory, and loaded with the project's own checks: the tests run the FCMC on
the wiring it asks for, and the integrator sees that the proposal loads."""
from __future__ import annotations

import csv
import io
from pathlib import Path

import yaml

PROPOSED_DIR = Path(__file__).parent / "proposed"


def merge(base, patch):
    """Mappings merge key by key; anything else in ``patch`` replaces."""
    if isinstance(base, dict) and isinstance(patch, dict):
        out = dict(base)
        for k, v in patch.items():
            out[k] = merge(base[k], v) if k in base else v
        return out
    return patch


def proposed_label_rows() -> list[str]:
    return [ln for ln in (PROPOSED_DIR / "labels.csv").read_text().splitlines() if ln and not ln.startswith("#")]


def write_proposed_config(out_dir: Path) -> tuple[Path, Path]:
    """Today's labels.csv and wiring.yaml with the proposal applied, written to ``out_dir``."""
    from avionics_bus.config import config_path

    out_dir = Path(out_dir)
    rows = proposed_label_rows()
    keys = {(r.split(",")[0], r.split(",")[2]) for r in rows}
    kept = []
    for line in config_path("labels.csv").read_text().splitlines():
        if line and not line.startswith("#"):
            cells = next(csv.reader(io.StringIO(line)))
            if len(cells) > 2 and (cells[0], cells[2]) in keys:
                continue                      # replaced by the proposal
        kept.append(line)
    labels = out_dir / "labels.csv"
    labels.write_text("\n".join(kept + rows) + "\n")
    wiring = yaml.safe_load(config_path("wiring.yaml").read_text())
    patch = yaml.safe_load((PROPOSED_DIR / "wiring_patch.yaml").read_text())
    merged = merge(wiring, patch)
    wpath = out_dir / "wiring.yaml"
    wpath.write_text(yaml.safe_dump(merged, sort_keys=False))
    return labels, wpath


def proposed_wiring(out_dir: Path):
    """The :class:`avionics_bus.wiring.Wiring` of the proposal (raises if it does not load)."""
    from avionics_bus.config import load_wiring

    labels, wiring = write_proposed_config(out_dir)
    return load_wiring(labels, wiring)
