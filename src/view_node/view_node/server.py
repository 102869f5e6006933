"""The web server of the view (aiohttp): the static page, the architecture picture, and
one websocket per page that pushes the bus state at 10 Hz and takes the page's requests.

Loopback only (127.0.0.1). The server knows nothing of ROS: it reads a *source* (the
live bridge of :mod:`view_node.node` or the replay of :mod:`view_node.replay`), which
has ``lock``, ``monitor`` (a :class:`~view_node.model.BusMonitor`), ``info()``,
``inject(text) -> dict`` and ``tick()`` (called before each update; a replay advances
there) and, for a replay, ``seek(t_s)`` and ``play(speed)``.

Websocket protocol (JSON text frames):
page -> server  ``{"select": UNIT}``, ``{"fault": SPEC}``, ``{"seek": T_S}``, ``{"play": SPEED}``
server -> page  ``hello`` (source info), ``update`` (health, cockpit, the selected unit),
                ``fault_result`` (``ok``, ``message``: the CLI's own error text when refused)
"""
from __future__ import annotations

import asyncio
import json
import time
from pathlib import Path

from aiohttp import WSMsgType, web

STATIC = Path(__file__).resolve().parent / "static"
HOST = "127.0.0.1"
UPDATE_PERIOD_S = 0.1


def build_update(source, selected: str | None) -> dict:
    """One update message (under the source's lock): the bus health, the cockpit, the
    selected unit's detail, and when the newest frame reached the bridge (for the lag)."""
    m = source.monitor
    out = {"type": "update", "health": m.snapshot(), "cockpit": m.cockpit(), "sent_wall": time.time(),
           "newest_frame_wall": getattr(source, "newest_frame_wall", None), "info": source.info()}
    if selected:
        try:
            out["unit"] = m.unit_detail(selected)
        except KeyError as exc:
            out["unit"] = {"type": "unit", "unit": selected, "error": str(exc)}
    return out


def handle_request(source, req: dict, state: dict) -> dict | None:
    """A page request; returns the reply to send (or None)."""
    if "select" in req:
        state["selected"] = req["select"] or None
        return None
    if "fault" in req:
        return {"type": "fault_result", **source.inject(str(req["fault"]))}
    if "cdu_key" in req:
        if not hasattr(source, "cdu_key"):
            return {"type": "cdu_result", "ok": False, "message": "a replay has no CDU to press"}
        return {"type": "cdu_result", **source.cdu_key(str(req.get("fmc", "")), str(req["cdu_key"]))}
    if "seek" in req and hasattr(source, "seek"):
        source.seek(float(req["seek"]))
        return None
    if "play" in req and hasattr(source, "play"):
        source.play(float(req["play"]))
        return None
    return {"type": "error", "message": f"unknown request {sorted(req)}"}


def make_app(source, layout_svg: str, layout_json: dict, period_s: float = UPDATE_PERIOD_S) -> web.Application:
    app = web.Application()
    stats = app["stats"] = {"updates": 0, "build_s": 0.0, "clients": 0}

    async def index(_request):
        return web.FileResponse(STATIC / "index.html")

    async def layout_svg_h(_request):
        return web.Response(text=layout_svg, content_type="image/svg+xml")

    async def layout_json_h(_request):
        return web.json_response(layout_json)

    async def fault_h(request):
        body = await request.json()
        return web.json_response(source.inject(str(body.get("spec", ""))))

    async def ws_h(request):
        ws = web.WebSocketResponse(heartbeat=20)
        await ws.prepare(request)
        stats["clients"] += 1
        state = {"selected": None}
        with source.lock:
            await ws.send_str(json.dumps({"type": "hello", "info": source.info()}))

        async def pump():
            while not ws.closed:
                t0 = time.perf_counter()
                with source.lock:
                    source.tick()
                    text = json.dumps(build_update(source, state["selected"]))
                stats["build_s"] += time.perf_counter() - t0
                stats["updates"] += 1
                try:
                    await ws.send_str(text)
                except ConnectionError:
                    return
                await asyncio.sleep(max(0.0, period_s - (time.perf_counter() - t0)))

        task = asyncio.ensure_future(pump())
        try:
            async for msg in ws:
                if msg.type != WSMsgType.TEXT:
                    continue
                try:
                    req = json.loads(msg.data)
                except ValueError:
                    continue
                if "fault" in req:       # checked outside the lock: the check may import every core
                    reply = handle_request(source, req, state)
                else:
                    with source.lock:
                        reply = handle_request(source, req, state)
                if reply is not None:
                    await ws.send_str(json.dumps(reply))
        finally:
            task.cancel()
            stats["clients"] -= 1
        return ws

    async def favicon(_request):
        return web.Response(status=204)

    app.router.add_get("/", index)
    app.router.add_get("/favicon.ico", favicon)
    app.router.add_get("/api/layout.svg", layout_svg_h)
    app.router.add_get("/api/layout.json", layout_json_h)
    app.router.add_post("/api/fault", fault_h)
    app.router.add_get("/ws", ws_h)
    app.router.add_static("/static/", STATIC)
    return app


async def start(app: web.Application, port: int = 0) -> tuple[web.AppRunner, str]:
    """Starts the server on 127.0.0.1 (``port`` 0: a free one); returns the runner and URL."""
    runner = web.AppRunner(app, access_log=None)
    await runner.setup()
    site = web.TCPSite(runner, HOST, port)
    await site.start()
    port = site._server.sockets[0].getsockname()[1]   # noqa: SLF001 (aiohttp keeps the socket private)
    return runner, f"http://{HOST}:{port}/"


def serve(source, layout_svg: str, layout_json: dict, port: int = 0, on_url=print, stop=None) -> None:
    """Runs the server until Ctrl-C (or until ``stop()`` returns True)."""
    async def main():
        runner, url = await start(make_app(source, layout_svg, layout_json), port)
        on_url(url)
        try:
            while stop is None or not stop():
                await asyncio.sleep(0.2)
        finally:
            await runner.cleanup()

    try:
        asyncio.run(main())
    except KeyboardInterrupt:
        pass
