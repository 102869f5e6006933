"""The fuel system in a whole fast-time flight (the demo, seed 1, the FQIS errors on): the
FCMCs' fuel on board, CG and tank quantities against the plant's truth, the burn order, no
false fuel alert; and fuel exhaustion (issue 9): engines flame out when their feed runs
dry, EICAS says so, the summary says how the flight ended.

``FUEL_FLIGHT_PNG=docs/fuel-tanks-demo.png`` also plots the demo's tank levels.
"""
import math
import os

import pytest

from avionics_bus.a429 import label_of

pytestmark = [pytest.mark.slow, pytest.mark.timeout(3600)]   # a whole flight: minutes on a loaded machine


class FuelTap:
    """Decodes fcmc_1's words as the FMC would; samples the plant's truth every 10 s."""

    def __init__(self, wiring, n_tanks):
        self.wiring = wiring
        labels = wiring.labels
        names = ["fuel_on_board", "center_of_gravity", "fuel_alerts"] + [f"tank_quantity_{i + 1}" for i in range(n_tanks)]
        self.specs = {labels.get("fcmc", n).label: (n, labels.get("fcmc", n)) for n in names}
        self.now: dict = {}
        self.alerts_seen: set = set()
        self.rows: list = []

    def __call__(self, msg):
        if msg.is_channel or msg.source != "fcmc_1":
            return
        for w in msg.payload:
            hit = self.specs.get(label_of(w))
            if hit is None:
                continue
            value, status = hit[1].decode(w)
            if status == 0:
                self.now[hit[0]] = value
                if hit[0] == "fuel_alerts":
                    self.alerts_seen |= {k for k, v in value.items() if v}

    def sample(self, t, plant):
        fs = plant.fuel
        zfw = plant.loading["zfw_kg"]
        self.rows.append({"t": t, "phase": plant.phase, "true_tanks": list(fs.tank_kg), "true_fob": fs.fuel_kg,
                          "true_cg": fs.cg_mac(zfw, plant.perf.zfw_cg_mac), "fcmc": dict(self.now)})


def fly(opts, every_s=10.0):
    from avionics_cli.fasttime import build_engine
    from avionics_cli.flight import prepare

    wiring, faults, _ = prepare(opts)
    from avionics_common.aircraft import load_aircraft

    tap = FuelTap(wiring, len(load_aircraft(opts.aircraft).fuel_layout.tanks))
    engine, plant = build_engine(opts, wiring, faults, taps=[tap])
    per = round(every_s * 1e9 / wiring.base_frame_ns)
    end = round(opts.duration_s * 1e9 / wiring.base_frame_ns) if opts.duration_s else None
    while not plant.finished and (end is None or engine.frame < end) and engine.frame < 3 * 3600 * 50:
        engine.step_frame()
        if engine.frame % per == 0:
            tap.sample(engine.frame * wiring.base_frame_ns / 1e9, plant)
    return plant, tap


@pytest.fixture(scope="module")
def demo():
    from avionics_cli.flight import FlyOptions

    plant, tap = fly(FlyOptions(engine="fasttime", quiet=True, seed=1))
    png = os.environ.get("FUEL_FLIGHT_PNG")
    if png:
        plot(plant, tap, png)
    return plant, tap


def plot(plant, tap, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    lay = plant.fuel.layout
    t = [r["t"] / 60 for r in tap.rows]
    fig, ax = plt.subplots(figsize=(9, 5))
    for i, tank in enumerate(lay.tanks):
        true = [r["true_tanks"][i] for r in tap.rows]
        if max(true) <= 0:
            continue
        line, = ax.plot(t, true, label=f"{tank.name} (truth)")
        shown = [r["fcmc"].get(f"tank_quantity_{i + 1}", math.nan) for r in tap.rows]
        ax.plot(t, shown, ls=":", color=line.get_color())
    ax.set_xlabel("time from the line-up, min")
    ax.set_ylabel("fuel, kg")
    ax.set_title(f"{lay.type} {plant.params.route}: tank quantities (solid: plant truth, dotted: FCMC 1)")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=100)


def test_fcmc_fob_cg_and_tanks_follow_the_truth_with_the_probe_errors_on(demo):
    plant, tap = demo
    caps = plant.fuel.capacity
    rows = [r for r in tap.rows if r["t"] > 60 and "fuel_on_board" in r["fcmc"]]
    assert len(rows) > 100
    worst_fob = max(abs(r["fcmc"]["fuel_on_board"] - r["true_fob"]) / r["true_fob"] for r in rows)
    worst_cg = max(abs(r["fcmc"]["center_of_gravity"] - r["true_cg"]) for r in rows)
    worst_tank = max(abs(r["fcmc"][f"tank_quantity_{i + 1}"] - r["true_tanks"][i]) / caps[i]
                     for r in rows for i in range(len(caps)))
    print(f"worst FOB {worst_fob:.4%}, CG {worst_cg * 100:.3f} %MAC, tank {worst_tank:.3%} of capacity")
    assert worst_fob < 0.005
    assert worst_cg < 0.003
    assert worst_tank < 0.01


def test_the_demo_burns_in_order_and_raises_no_fuel_alert(demo):
    plant, tap = demo
    lay = plant.fuel.layout
    first, last = tap.rows[0]["true_tanks"], tap.rows[-1]["true_tanks"]
    used = {t.name: first[i] - last[i] for i, t in enumerate(lay.tanks)}
    # the plan's fuel fits the main tanks (centre, reserves, stabiliser empty): with the
    # centre empty the override/jettison pumps of mains 2 and 3 feed every engine through
    # the crossfeeds until they uncover (about 3,200 kg left); then tank-to-engine, and
    # mains 1 and 4 begin to burn
    assert all(first[lay.tank_index[n]] == 0 for n in ("center", "stabilizer", "reserve_2", "reserve_3"))
    assert used["main_2"] > 2000 and used["main_3"] > 2000
    assert used["main_1"] < 0.25 * used["main_2"] and used["main_4"] < 0.25 * used["main_3"]
    assert abs(used["main_1"] - used["main_4"]) < 100 and abs(used["main_2"] - used["main_3"]) < 100
    i1, i2 = lay.tank_index["main_1"], lay.tank_index["main_2"]
    t2e = next(r for r in tap.rows if r["true_tanks"][i1] < first[i1] - 20.0)
    assert t2e["true_tanks"][i2] < 3400.0
    assert plant.summary()["completed"] is True
    assert plant.summary()["ended"] == "landed and stopped"
    assert not plant.flamed_out
    assert not (tap.alerts_seen & {"leak", "qty_low", "imbalance_a", "imbalance_b", "imbalance_c", "press_eng",
                                   "xfeed_config", "pump_disagree", "valve_disagree"}), tap.alerts_seen


def test_fuel_exhaustion_flames_the_engines_out_and_eicas_says_so():
    """Issue 9: `fly --fuel 2500 --allow-fuel-shortage` on the demo (trip 5.4 t)."""
    from avionics_bus.config import workspace_dir
    from avionics_cli.scenarios import run_scenario

    r = run_scenario(str(workspace_dir() / "scenarios" / "fuel_exhaustion.yaml"))
    assert r.passed, r.checks
    s = r.summary
    assert s["completed"] is False and s["ended"].startswith("fuel exhaustion")
    assert [f["engine"] for f in s["fuel"]["flameouts"]] == [1, 2, 3, 4]
    assert s["fuel"]["remaining_kg"] < 5.0
