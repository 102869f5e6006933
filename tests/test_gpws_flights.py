"""The GPWS in a whole nominal flight: only the mode 6 callouts sound, each at its height
against the radio altitude in the recording.

The flight is the shortest with an approach the library flies (B744 EGVA 09 to EGLL 09L
at FL060, about 15 minutes of simulated time, an autoland), recorded in fast time. The
callouts are read from the GPWS's 300 word (``gpws_alerts.callout``) and the heights from
radio altimeter 1's bus (the GPWS's first RA source), as a recording's user would.
"""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
ROUTE = "EGVA/09 EGLL/09L"
CALLOUT_FT = {1: 2500, 2: 1000, 3: 500, 4: 100, 5: "minimums", 6: 50, 7: 40, 8: 30, 9: 20, 10: 10}
DECISION_HEIGHT_FT = 200.0
FT = 0.3048


def gpws_timeline(path: Path):
    """(callouts [(t_s, callout, RA ft at the word)], warnings [(t_s, discrete)], RA series [(t_s, ft)])."""
    from avionics_bus.a429 import label_of
    from avionics_bus.config import load_wiring
    from avionics_ros.messages import from_cdr
    from fdr_node.bag import BagReader

    w = load_wiring()
    frame_s = w.base_frame_ns / 1e9
    ra_spec = w.labels.get("ra", "radio_height")
    alerts_spec, disc_spec = w.labels.get("gpws", "gpws_alerts"), w.labels.get("gpws", "gpws_discrete")
    ra_series, callouts, warnings = [], [], []
    ra_ft, last_code, on = None, 0, set()
    for m in BagReader(str(path)):
        if m.topic == "/a429/ra_1":
            msg = from_cdr(m.data, False)
            for word in msg.payload:
                if label_of(word) == ra_spec.label:
                    v, s = ra_spec.decode(word)
                    ra_ft = v / FT if s == 0 else None
                    if ra_ft is not None:
                        ra_series.append((msg.frame * frame_s, ra_ft))
        elif m.topic == "/a429/gpws":
            msg = from_cdr(m.data, False)
            t = msg.frame * frame_s
            for word in msg.payload:
                if label_of(word) == alerts_spec.label:
                    v, s = alerts_spec.decode(word)
                    code = v.get("callout", 0) if s == 0 else 0
                    if code and code != last_code:
                        callouts.append((t, CALLOUT_FT[code], ra_ft))
                    last_code = code
                    now = {k for k in ("caution_terrain", "bank_angle", "windshear") if s == 0 and v.get(k)}
                    warnings += [(t, k) for k in sorted(now - on)]
                    on = (on - {"caution_terrain", "bank_angle", "windshear"}) | now
                elif label_of(word) == disc_spec.label:
                    v, s = disc_spec.decode(word)
                    now = {k for k, x in (v or {}).items() if s == 0 and x and k != "minimums"}
                    keys = set((v or {}).keys()) - {"minimums"}
                    warnings += [(t, k) for k in sorted(now - on)]
                    on = (on - keys) | now
    return callouts, warnings, ra_series


@pytest.fixture(scope="module")
def nominal(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("gpws") / "egll.mcap"
    argv = [sys.executable, "-m", "avionics_cli", "fly", "--engine", "fasttime", "--route", ROUTE, "--fl", "60",
            "--decision-height", f"{DECISION_HEIGHT_FT:g}", "--quiet", "--record", str(path)]
    done = subprocess.run(argv, capture_output=True, text=True, timeout=1800, cwd=ROOT)
    assert done.returncode == 0 and path.is_file(), done.stderr[-3000:]
    return path


@pytest.mark.slow
def test_a_nominal_flight_sounds_only_the_callouts_each_at_its_height(nominal):
    callouts, warnings, ra = gpws_timeline(nominal)
    assert warnings == [], warnings
    assert [c for _, c, _ in callouts] == [2500, 1000, 500, "minimums", 100, 50, 40, 30, 20, 10]
    for t, callout, ra_ft in callouts:
        height = DECISION_HEIGHT_FT if callout == "minimums" else float(callout)
        if ra_ft is None:   # 2500: the RA comes out of no computed data at about that height
            ra_ft = next(h for tt, h in ra if tt >= t)
        # at or just under its height: the GPWS steps every 100 ms, the RA word every 40 ms, the
        # descent is at most 20 ft/s on the approach; 3 ft of RA noise
        assert height - 8.0 <= ra_ft <= height + 3.0, (callout, t, ra_ft)
