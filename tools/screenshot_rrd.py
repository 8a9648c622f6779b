"""Screenshot a rerun recording as a user sees it: web viewer in headless Chromium (WebGL).

Starts ``rerun FILE --web-viewer --renderer webgl`` on localhost, opens the page in
headless Chromium (SwiftShader WebGL) with a remote-debugging port, waits for the
wasm viewer to load, and saves a PNG over the Chrome DevTools Protocol. Both
processes are started here and stopped here (by their own process ids).

Usage (from the repository root, with the project's venv and Chromium installed)::

    pip install -c constraints.txt -e ".[screenshots]"   # websocket-client
    python tools/screenshot_rrd.py results/rerun/hmmwv_front_n33.rrd docs/rerun_hmmwv_front_n33.png

Options: ``--wait`` seconds before the shot (default 35: the page needs ~25 s
for its wasm), ``--size 1600x1000``, ``--chromium`` path.
"""

from __future__ import annotations

import argparse
import base64
import json
import os
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path
from urllib.parse import quote

HOST = "127.0.0.1"


def _free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind((HOST, 0))
        return s.getsockname()[1]


def _wait_http(url: str, timeout: float) -> str:
    end = time.monotonic() + timeout
    while True:
        try:
            with urllib.request.urlopen(url, timeout=2) as r:
                return r.read().decode()
        except OSError:
            if time.monotonic() > end:
                raise
            time.sleep(0.5)


def _cdp(ws_url: str, method: str, params: dict | None = None, timeout: float = 300.0) -> dict:
    import websocket

    ws = websocket.create_connection(ws_url, timeout=timeout)
    try:
        ws.send(json.dumps({"id": 1, "method": method, "params": params or {}}))
        while True:
            msg = json.loads(ws.recv())
            if msg.get("id") == 1:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                return msg["result"]
    finally:
        ws.close()


def _stop(proc: subprocess.Popen) -> None:
    """Stop ``proc`` and its children: it leads its own process group (``start_new_session``).

    ``python -m rerun`` runs the viewer binary as a child, which outlives a
    terminated wrapper; the group id is the wrapper's own pid.
    """
    for sig in (signal.SIGTERM, signal.SIGKILL):
        try:
            os.killpg(proc.pid, sig)
        except ProcessLookupError:
            return
        try:
            proc.wait(10)
            return
        except subprocess.TimeoutExpired:
            continue


def screenshot(rrd, png, wait=35.0, size=(1600, 1000), chromium=None):
    """Save a PNG of ``rrd`` in the rerun web viewer; returns the page URL used."""
    chromium = chromium or shutil.which("chromium") or shutil.which("chromium-browser")
    if not chromium:
        raise SystemExit("chromium not found: apt-get install -y chromium")
    rrd = Path(rrd).resolve()
    if not rrd.is_file():
        raise SystemExit(f"{rrd}: no such recording")
    web_port, grpc_port, cdp_port = _free_port(), _free_port(), _free_port()
    profile = tempfile.TemporaryDirectory(prefix="rrd-shot-")
    viewer_log = open(Path(profile.name) / "viewer.log", "w+")  # noqa: SIM115 (closed below)
    viewer = subprocess.Popen(
        [
            sys.executable, "-m", "rerun", str(rrd), "--web-viewer", "--renderer", "webgl",
            "--bind", HOST, "--web-viewer-port", str(web_port), "--port", str(grpc_port),
        ],
        stdout=viewer_log,
        stderr=subprocess.STDOUT,
        env={**os.environ, "BROWSER": "true"},
        start_new_session=True,
    )  # fmt: skip
    browser = None
    try:
        _wait_http(f"http://{HOST}:{web_port}/", 60)
        grpc = f"rerun+http://{HOST}:{grpc_port}/proxy"
        url = f"http://{HOST}:{web_port}/?url={quote(grpc, safe='')}&renderer=webgl"
        w, h = size
        browser = subprocess.Popen(
            [
                chromium, "--headless=new", "--no-sandbox", "--disable-gpu-sandbox",
                f"--remote-debugging-port={cdp_port}", f"--remote-debugging-address={HOST}",
                "--use-gl=swiftshader", "--enable-unsafe-swiftshader", "--ignore-gpu-blocklist",
                f"--window-size={w},{h}", f"--user-data-dir={Path(profile.name) / 'chromium'}", url,
            ],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
            start_new_session=True,
        )  # fmt: skip
        pages = json.loads(_wait_http(f"http://{HOST}:{cdp_port}/json/list", 30))
        page = next(p for p in pages if p.get("type") == "page")
        _cdp(
            page["webSocketDebuggerUrl"],
            "Emulation.setDeviceMetricsOverride",
            {"width": w, "height": h, "deviceScaleFactor": 1, "mobile": False},
        )
        time.sleep(wait)
        shot = _cdp(page["webSocketDebuggerUrl"], "Page.captureScreenshot", {"format": "png"})
        Path(png).parent.mkdir(parents=True, exist_ok=True)
        Path(png).write_bytes(base64.b64decode(shot["data"]))
        return url
    except BaseException:
        viewer_log.seek(0)
        print("rerun viewer log (tail):", *viewer_log.readlines()[-20:], sep="\n", file=sys.stderr)
        raise
    finally:
        if browser is not None:
            _stop(browser)
        _stop(viewer)
        viewer_log.close()
        profile.cleanup()


def main(argv=None):
    """Command line: ``screenshot_rrd.py RRD PNG [--wait S] [--size WxH] [--chromium PATH]``."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("rrd")
    ap.add_argument("png")
    ap.add_argument("--wait", type=float, default=35.0)
    ap.add_argument("--size", default="1600x1000")
    ap.add_argument("--chromium", default=None)
    a = ap.parse_args(argv)
    w, h = (int(v) for v in a.size.lower().split("x"))
    url = screenshot(a.rrd, a.png, a.wait, (w, h), a.chromium)
    print(f"{a.png}  ({url})")


if __name__ == "__main__":
    main()
