"""Screenshots of the view of a recording at given times (for the README and docs/):

    python -m view_node.screenshots REC.mcap 45:docs/view-takeoff.png 1200:docs/view-cruise.png

Serves the replay on 127.0.0.1, opens it in headless Chromium (``AVIONICS_CHROMIUM`` or
Debian's ``chromium``) with playwright, seeks to each time and saves the page.
"""
from __future__ import annotations

import os
import shutil
import sys
import threading
import time


def shoot(path: str, shots: list[tuple[float, str]], unit: str = "fcc_l", width: int = 1800) -> None:
    from playwright.sync_api import sync_playwright

    from avionics_bus.config import load_wiring

    from .replay import run_replay

    chromium = os.environ.get("AVIONICS_CHROMIUM") or shutil.which("chromium")
    if not chromium:
        raise RuntimeError("no Chromium (apt-get install chromium, or set AVIONICS_CHROMIUM)")
    urls, done = [], threading.Event()
    th = threading.Thread(target=run_replay, args=(path, load_wiring()),
                          kwargs={"speed": 0.0, "on_url": urls.append, "stop": done.is_set}, daemon=True)
    th.start()
    while not urls:
        time.sleep(0.1)
    try:
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=chromium, args=["--no-sandbox"])
            page = browser.new_page(viewport={"width": width, "height": 1150})
            page.goto(urls[0])
            page.wait_for_function("document.body.dataset.simTime !== undefined")
            page.click(f"#box-{unit}")
            for t_s, out in shots:
                page.evaluate(f"send({{seek: {t_s}}})")
                page.wait_for_function(f"Math.abs(Number(document.body.dataset.simTime) - {t_s}) < 0.5")
                page.wait_for_timeout(600)
                page.screenshot(path=out, full_page=True)
                print(f"wrote {out} (t = {t_s:g} s)")
            browser.close()
    finally:
        done.set()
        th.join(timeout=5)


def main(argv=None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    if len(args) < 2:
        print(__doc__, file=sys.stderr)
        return 2
    shots = []
    for a in args[1:]:
        t, _, out = a.partition(":")
        shots.append((float(t), out))
    shoot(args[0], shots)
    return 0


if __name__ == "__main__":
    sys.exit(main())
