#!/usr/bin/env python3
"""Every example through `tvl report`, opened in a real headless Chromium.

Chromium is driven over the DevTools protocol (a WebSocket) with the Python
standard library only. Per example the test checks that

- the page loads with no console message of level error, no uncaught
  exception and no log entry of level error;
- it asks for nothing but itself (no network, no file beside it);
- its text holds the numbers of `tvl solve --format json`: every band level,
  every insertion loss, the room totals and per-band room levels, the sweep
  tables, at the precision the page prints them; tvl's version and a date;
- every figure is inline SVG and is drawn (has a size on the page);
- a screenshot has the size asked for and is not blank (its pixels are not
  all one colour, and enough of them are ink);
- printing to PDF gives a PDF.

Usage: report_browser.py [--screenshot-dir DIR] [MODEL.tvl ...]
(default: every examples/*.tvl). TVL_BIN names the tvl binary, CHROMIUM the
browser (default: chromium on PATH).
"""

import argparse
import base64
import glob
import json
import os
import shutil
import socket
import struct
import subprocess
import sys
import tempfile
import time
import urllib.request
import zlib

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
VIEW = (1200, 900)


class WebSocket:
    """The client half of RFC 6455, enough for the DevTools protocol: text
    frames, masked out, unmasked in, any length, continuation frames."""

    def __init__(self, url):
        assert url.startswith("ws://"), url
        hostport, _, path = url[5:].partition("/")
        host, _, port = hostport.partition(":")
        self.sock = socket.create_connection((host, int(port)), timeout=60)
        key = base64.b64encode(os.urandom(16)).decode()
        request = (
            f"GET /{path} HTTP/1.1\r\nHost: {hostport}\r\nUpgrade: websocket\r\n"
            f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n"
        )
        self.sock.sendall(request.encode())
        head = b""
        while b"\r\n\r\n" not in head:
            chunk = self.sock.recv(4096)
            if not chunk:
                raise RuntimeError("the browser closed the WebSocket handshake")
            head += chunk
        status = head.split(b"\r\n", 1)[0]
        if b" 101 " not in status:
            raise RuntimeError(f"WebSocket handshake refused: {status!r}")
        self.buf = head.split(b"\r\n\r\n", 1)[1]

    def send(self, text):
        data = text.encode()
        header = bytearray([0x81])
        n = len(data)
        if n < 126:
            header.append(0x80 | n)
        elif n < 1 << 16:
            header.append(0x80 | 126)
            header += struct.pack(">H", n)
        else:
            header.append(0x80 | 127)
            header += struct.pack(">Q", n)
        mask = os.urandom(4)
        masked = bytes(b ^ mask[i % 4] for i, b in enumerate(data))
        self.sock.sendall(bytes(header) + mask + masked)

    def _read(self, n):
        while len(self.buf) < n:
            chunk = self.sock.recv(1 << 20)
            if not chunk:
                raise RuntimeError("the browser closed the WebSocket")
            self.buf += chunk
        out, self.buf = self.buf[:n], self.buf[n:]
        return out

    def recv(self):
        message = b""
        while True:
            b0, b1 = self._read(2)
            n = b1 & 0x7F
            if n == 126:
                n = struct.unpack(">H", self._read(2))[0]
            elif n == 127:
                n = struct.unpack(">Q", self._read(8))[0]
            payload = self._read(n)
            opcode = b0 & 0x0F
            if opcode == 0x8:
                raise RuntimeError("the browser closed the WebSocket")
            if opcode in (0x9, 0xA):  # ping, pong: not for us
                continue
            message += payload
            if b0 & 0x80:
                return message.decode()


class Browser:
    """One headless Chromium and one page of it."""

    def __init__(self, binary):
        self.profile = tempfile.mkdtemp(prefix="tvl-chromium-")
        args = [
            binary,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--hide-scrollbars",
            "--no-first-run",
            "--no-default-browser-check",
            "--disable-extensions",
            "--disable-background-networking",
            "--disable-component-update",
            "--remote-debugging-port=0",
            f"--user-data-dir={self.profile}",
            f"--window-size={VIEW[0]},{VIEW[1]}",
            "about:blank",
        ]
        self.proc = subprocess.Popen(args, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        port_file = os.path.join(self.profile, "DevToolsActivePort")
        deadline = time.time() + 60
        while not (os.path.exists(port_file) and open(port_file).read().count("\n") >= 1):
            if self.proc.poll() is not None or time.time() > deadline:
                self.close()
                raise RuntimeError("chromium did not start its DevTools server")
            time.sleep(0.1)
        port = int(open(port_file).read().split("\n")[0])
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=30) as r:
            pages = [t for t in json.load(r) if t["type"] == "page"]
        self.ws = WebSocket(pages[0]["webSocketDebuggerUrl"])
        self.next_id = 0
        self.events = []
        for domain in ("Page", "Runtime", "Log", "Network"):
            self.call(f"{domain}.enable")

    def call(self, method, **params):
        self.next_id += 1
        mine = self.next_id
        self.ws.send(json.dumps({"id": mine, "method": method, "params": params}))
        while True:
            msg = json.loads(self.ws.recv())
            if msg.get("id") == mine:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                return msg.get("result", {})
            if "method" in msg:
                self.events.append(msg)

    def wait_for(self, method, timeout=60):
        deadline = time.time() + timeout
        while time.time() < deadline:
            for i, e in enumerate(self.events):
                if e["method"] == method:
                    return self.events.pop(i)
            self.events.append(json.loads(self.ws.recv()))
        raise RuntimeError(f"no {method} within {timeout} s")

    def evaluate(self, expression):
        r = self.call("Runtime.evaluate", expression=expression, returnByValue=True)
        if "exceptionDetails" in r:
            raise RuntimeError(f"script failed: {r['exceptionDetails']}")
        return r["result"].get("value")

    def close(self):
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.proc.kill()
        shutil.rmtree(self.profile, ignore_errors=True)


def png_size_and_pixels(data):
    """Width, height and RGB(A) rows of a non-interlaced 8-bit PNG."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, width, height, ctype = 8, b"", 0, 0, 0
    while pos < len(data):
        n = struct.unpack(">I", data[pos : pos + 4])[0]
        kind, body = data[pos + 4 : pos + 8], data[pos + 8 : pos + 8 + n]
        if kind == b"IHDR":
            width, height, depth, ctype, _, _, interlace = struct.unpack(">IIBBBBB", body)
            assert depth == 8 and interlace == 0, "8-bit, non-interlaced"
        elif kind == b"IDAT":
            idat += body
        pos += 12 + n
    bpp = {2: 3, 6: 4}[ctype]
    raw = zlib.decompress(idat)
    stride = width * bpp
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1 : (y + 1) * (stride + 1)])
        for x in range(stride):
            a = line[x - bpp] if x >= bpp else 0
            b = prev[x]
            c = prev[x - bpp] if x >= bpp else 0
            if f == 1:
                line[x] = (line[x] + a) & 0xFF
            elif f == 2:
                line[x] = (line[x] + b) & 0xFF
            elif f == 3:
                line[x] = (line[x] + (a + b) // 2) & 0xFF
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 0xFF
        rows.append(bytes(line))
        prev = line
    return width, height, bpp, rows


def check_screenshot(data, want):
    width, height, bpp, rows = png_size_and_pixels(data)
    problems = []
    if (width, height) != want:
        problems.append(f"screenshot is {width}x{height}, not {want[0]}x{want[1]}")
    colours, ink, total = set(), 0, 0
    for row in rows[::3]:
        for x in range(0, len(row), bpp * 3):
            r, g, b = row[x], row[x + 1], row[x + 2]
            colours.add((r >> 4, g >> 4, b >> 4))
            total += 1
            if r + g + b < 3 * 160:
                ink += 1
    if len(colours) < 8:
        problems.append(f"screenshot is blank: {len(colours)} colours")
    if ink < total // 200:
        problems.append(f"screenshot has almost no ink: {ink} of {total} sampled pixels")
    return problems


def db(v):
    """A level as the page prints it (the text table's two decimals)."""
    if v is None:
        return None
    return f"{v:.2f}"


def level(v):
    return f"{v:.1f}"


def money(cost):
    """A cost as tvl prints it: cents below 100 or when it has cents, else whole."""
    cents = round(cost * 100)
    return f"{cost:.2f}" if abs(cost) < 100 or cents % 100 else f"{cost:.0f}"


TABLES_JS = """JSON.stringify([...document.querySelectorAll('table')].map(t => ({
  id: t.id,
  rows: [...(t.tBodies[0] ? t.tBodies[0].rows : [])].map(r => [...r.cells].map(c => c.textContent.trim()))
})))"""

FIGURES_JS = """JSON.stringify([...document.querySelectorAll('figure svg')].map(s => {
  const b = s.getBoundingClientRect(); return [b.width, b.height, s.querySelectorAll('text').length];
}))"""


def slug(name):
    return "".join(c if c.isascii() and (c.isalnum() or c in "-_") else "-" for c in name)


def expected_tables(sol):
    """Per table id of the page, the rows (as cell text) it must hold."""
    want = {}
    for t in sol["tracks"]:
        b = t["bands"]
        rows = []
        for i, f in enumerate(b["nominal_hz"]):
            rows.append([db(b["floor_velocity_db"][i]), db(b["floor_velocity_db_re_5e8"][i]), db(b["floor_force_db"][i])])
        want[f"levels-{slug(t['name'])}"] = rows
    for c in sol["comparisons"]:
        b = c["bands"]
        rows = [[db(b["il_force_db"][i]), db(b["il_acceleration_db"][i])] for i in range(len(b["nominal_hz"]))]
        want[f"il-{slug(c['track'])}-{slug(c['reference'])}"] = rows
    if sol.get("limit"):
        for a in sol["limit"]["tracks"]:
            keys = ["floor_velocity_db", "transfer_db", "room_db", "a_weighting_db", "room_dba"]
            want[f"room-{slug(a['track'])}"] = [[db(a[k][i]) for k in keys] for i in range(len(a["nominal_hz"]))]
    return want


def check_page(browser, html_path, sol, shot_path, designs=None):
    problems = []
    url = "file://" + html_path
    browser.events.clear()
    browser.call("Emulation.setDeviceMetricsOverride", width=VIEW[0], height=VIEW[1], deviceScaleFactor=1, mobile=False)
    browser.call("Page.navigate", url=url)
    browser.wait_for("Page.loadEventFired")
    # Let any late console message or request arrive.
    browser.evaluate("new Promise(r => setTimeout(r, 200))")
    text = browser.evaluate("document.body.innerText")
    tables = {t["id"]: t["rows"] for t in json.loads(browser.evaluate(TABLES_JS))}
    figures = json.loads(browser.evaluate(FIGURES_JS))
    has_designs = browser.evaluate("!!document.getElementById('designs')")
    shot = base64.b64decode(browser.call("Page.captureScreenshot", format="png")["data"])
    pdf = base64.b64decode(browser.call("Page.printToPDF", printBackground=True)["data"])
    for e in browser.events:
        m, p = e["method"], e.get("params", {})
        if m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
            problems.append(f"console error: {p.get('args')}")
        elif m == "Runtime.exceptionThrown":
            problems.append(f"uncaught exception: {p.get('exceptionDetails', {}).get('text')}")
        elif m == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
            problems.append(f"log error: {p['entry'].get('text')} {p['entry'].get('url', '')}")
        elif m == "Network.requestWillBeSent" and p.get("request", {}).get("url") != url:
            problems.append(f"the page asks for {p['request']['url']}: not self-contained")

    version = subprocess.run([os.environ["TVL_BIN"], "--version"], capture_output=True, text=True).stdout.split()[-1]
    if f"tvl {version}" not in text:
        problems.append(f"no `tvl {version}` in the page")
    if " UTC" not in text:
        problems.append("no date in the page")
    for tid, rows in expected_tables(sol).items():
        got = tables.get(tid)
        if got is None:
            problems.append(f"no table #{tid}")
            continue
        values = [r[1:] for r in got]
        if len(values) != len(rows):
            problems.append(f"#{tid}: {len(values)} rows, the JSON has {len(rows)}")
            continue
        for i, (g, w) in enumerate(zip(values, rows)):
            for gv, wv in zip(g, w):
                if wv is None:
                    if gv not in ("−∞", "NaN"):
                        problems.append(f"#{tid} row {i}: {gv} where the JSON has null")
                elif gv != wv:
                    problems.append(f"#{tid} row {i}: page {gv}, JSON {wv}")
    if sol.get("limit"):
        lim = sol["limit"]
        got = {r[0]: r for r in tables.get("room-totals", [])}
        for a in lim["tracks"]:
            row = got.get(a["track"])
            if row is None or row[1] != level(a["total_dba"]):
                problems.append(f"room total of {a['track']}: page {row}, JSON {level(a['total_dba'])}")
        if lim["limit_dba"] is not None and f"{level(lim['limit_dba'])} dB(A)" not in text:
            problems.append("the limit is not in the page")
    for si, sw in enumerate(sol.get("sweeps", [])):
        floor = tables.get(f"sweep-{si}-floor")
        points = sw["bands"]["floor_velocity_db"]
        if floor is None or len(floor) != len(points):
            problems.append(f"sweep {si}: no floor table of {len(points)} rows")
            continue
        n = len(sw["parameters"])
        for r, p in zip(floor, points):
            want = [db(v) if v is not None else "−∞" for v in p]
            if r[n:] != want:
                problems.append(f"sweep {si}: row {r} against {want}")
                break
    if (designs is not None) != has_designs:
        problems.append(f"a designs section {'without' if has_designs else 'missing with'} `tvl optimize` designs")
    if designs is not None and designs.get("cheapest"):
        c = designs["cheapest"]
        want = f"cost {money(c['cost_per_m'])} per m, {level(c['total_dba'])} dB(A)"
        if want not in text:
            problems.append(f"the cheapest design ({want}) is not in the page")
    n_fig = 1 + len(sol["tracks"]) + (1 if sol["comparisons"] else 0) + len(sol.get("sweeps", [])) + has_designs
    if len(figures) != n_fig:
        problems.append(f"{len(figures)} inline figures, expected {n_fig}")
    for i, (w, h, texts) in enumerate(figures):
        if w < 300 or h < 150 or texts < 5:
            problems.append(f"figure {i} not drawn: {w}x{h}, {texts} texts")
    problems += check_screenshot(shot, VIEW)
    if not pdf.startswith(b"%PDF-"):
        problems.append("printing to PDF gave no PDF")
    if shot_path:
        with open(shot_path, "wb") as f:
            f.write(shot)
    return problems


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--screenshot-dir")
    ap.add_argument("models", nargs="*")
    args = ap.parse_args()
    models = args.models or sorted(glob.glob(os.path.join(ROOT, "examples", "*.tvl")))
    tvl = os.environ["TVL_BIN"]
    browser = Browser(os.environ.get("CHROMIUM", "chromium"))
    out = tempfile.mkdtemp(prefix="tvl-report-")
    failed = passed = 0
    try:
        for model in models:
            name = os.path.splitext(os.path.basename(model))[0]
            html_path = os.path.join(out, f"{name}.html")
            r = subprocess.run([tvl, "report", model, "--output", html_path], capture_output=True, text=True)
            j = subprocess.run([tvl, "solve", model, "--format", "json"], capture_output=True, text=True)
            if r.returncode != 0 or j.returncode != 0:
                print(f"FAIL {name}: tvl report exit {r.returncode}, solve exit {j.returncode}\n{r.stderr}{j.stderr}")
                failed += 1
                continue
            shot = os.path.join(args.screenshot_dir, f"report-{name}.png") if args.screenshot_dir else None
            # A file with `choose` and a `limit`: its designs, as `tvl optimize` finds them.
            designs = None
            if "choose " in open(model, encoding="utf-8").read():
                o = subprocess.run([tvl, "optimize", model, "--format", "json"], capture_output=True, text=True)
                if o.returncode == 0:
                    designs = json.loads(o.stdout)
            problems = check_page(browser, html_path, json.loads(j.stdout), shot, designs)
            if problems:
                failed += 1
                print(f"FAIL {name}:")
                for p in problems[:20]:
                    print(f"  {p}")
            else:
                passed += 1
                print(f"ok   {name}")
    finally:
        browser.close()
        shutil.rmtree(out, ignore_errors=True)
    print(f"browser: {passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
