#!/usr/bin/env python3
"""Opens HTML reports in headless Chromium and fails on what a reader would hit.

Usage: scripts/browser-check.py CHROMIUM REPORT.html [REPORT.html ...]

Each page is loaded at 1280 x 900 CSS px through the DevTools protocol, spoken over the pipe
Chromium opens with --remote-debugging-pipe (file descriptors 3 and 4, messages ended by NUL:
no driver library, no network). A page fails on any console error, uncaught exception or
failed request, an image that did not load (a missing figure), or a document wider than the
window (horizontal scrolling at 1280 px). Prints one line per page; exits 1 if any failed.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

WIDTH, HEIGHT = 1280, 900
TIMEOUT_S = 60.0


class Browser:
    """One headless Chromium and its DevTools pipe."""

    def __init__(self, executable: str):
        commands_r, self._commands = os.pipe()  # we write, Chromium reads on fd 3
        self._events, events_w = os.pipe()  # Chromium writes on fd 4, we read
        self._profile = tempfile.TemporaryDirectory(prefix="slidemode-browser-")

        def child_fds():
            os.dup2(commands_r, 3)
            os.dup2(events_w, 4)

        self._process = subprocess.Popen(
            [
                executable,
                "--headless",
                "--remote-debugging-pipe",
                "--no-sandbox",
                "--disable-gpu",
                "--no-first-run",
                "--no-default-browser-check",
                "--allow-file-access-from-files",
                f"--user-data-dir={self._profile.name}",
                "about:blank",
            ],
            # 3 and 4 kept too: the child closes every other descriptor after child_fds.
            pass_fds=tuple({3, 4, commands_r, events_w}),
            preexec_fn=child_fds,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        os.close(commands_r)
        os.close(events_w)
        self._buffer = b""
        self._next_id = 0
        self.events: list[dict] = []

    def close(self) -> None:
        try:
            self.send("Browser.close")
        except (OSError, RuntimeError, TimeoutError):
            pass
        try:
            self._process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self._process.kill()
        self._profile.cleanup()

    def _read_message(self, deadline: float) -> dict:
        while b"\0" not in self._buffer:
            if time.monotonic() > deadline:
                raise TimeoutError("Chromium did not answer in time")
            chunk = os.read(self._events, 1 << 16)
            if not chunk:
                raise RuntimeError("Chromium closed its DevTools pipe")
            self._buffer += chunk
        message, self._buffer = self._buffer.split(b"\0", 1)
        return json.loads(message)

    def send(self, method: str, params: dict | None = None, session: str | None = None) -> dict:
        """Sends one command and returns its result; events read meanwhile are kept."""
        self._next_id += 1
        command = {"id": self._next_id, "method": method, "params": params or {}}
        if session:
            command["sessionId"] = session
        os.write(self._commands, json.dumps(command).encode() + b"\0")
        deadline = time.monotonic() + TIMEOUT_S
        while True:
            message = self._read_message(deadline)
            if message.get("id") == self._next_id:
                if "error" in message:
                    raise RuntimeError(f"{method}: {message['error']}")
                return message.get("result", {})
            self.events.append(message)

    def wait_for(self, method: str, session: str) -> None:
        deadline = time.monotonic() + TIMEOUT_S
        while not any(e.get("method") == method and e.get("sessionId") == session for e in self.events):
            self.events.append(self._read_message(deadline))


PROBE = """JSON.stringify({
  width: document.documentElement.scrollWidth,
  images: Array.from(document.images).map(i => ({src: i.getAttribute('src'), ok: i.complete && i.naturalWidth > 0})),
  title: document.title,
})"""


def problems_of(browser: Browser, page: Path) -> list[str]:
    target = browser.send("Target.createTarget", {"url": "about:blank"})["targetId"]
    session = browser.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
    for domain in ("Page", "Runtime", "Log", "Network"):
        browser.send(f"{domain}.enable", session=session)
    browser.send(
        "Emulation.setDeviceMetricsOverride",
        {"width": WIDTH, "height": HEIGHT, "deviceScaleFactor": 1, "mobile": False},
        session=session,
    )
    browser.events.clear()
    browser.send("Page.navigate", {"url": page.resolve().as_uri()}, session=session)
    browser.wait_for("Page.loadEventFired", session)
    probe = json.loads(
        browser.send("Runtime.evaluate", {"expression": PROBE, "returnByValue": True}, session=session)["result"][
            "value"
        ]
    )
    problems = []
    for e in browser.events:
        if e.get("sessionId") != session:
            continue
        method, params = e.get("method"), e.get("params", {})
        if method == "Runtime.exceptionThrown":
            problems.append(f"uncaught exception: {params['exceptionDetails'].get('text')}")
        elif method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert"):
            texts = [str(a.get("value", a.get("description", ""))) for a in params.get("args", [])]
            problems.append(f"console error: {' '.join(texts)}")
        elif method == "Log.entryAdded" and params["entry"].get("level") == "error":
            problems.append(f"console error: {params['entry'].get('text')} ({params['entry'].get('url', '')})")
        elif method == "Network.loadingFailed":
            problems.append(f"a request failed: {params.get('errorText')}")
    for image in probe["images"]:
        if not image["ok"]:
            problems.append(f"a figure did not load: {image['src']}")
    if probe["width"] > WIDTH:
        problems.append(f"wider than the window: {probe['width']} px at {WIDTH} px (horizontal scrolling)")
    browser.send("Target.closeTarget", {"targetId": target})
    return problems


def main(argv: list[str]) -> int:
    if len(argv) < 3:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    browser = Browser(argv[1])
    failed = 0
    try:
        for name in argv[2:]:
            page = Path(name)
            if not page.is_file():
                print(f"FAIL {page}: no such report")
                failed += 1
                continue
            problems = problems_of(browser, page)
            if problems:
                failed += 1
                print(f"FAIL {page}:")
                for p in dict.fromkeys(problems):
                    print(f"  - {p}")
            else:
                print(f"ok   {page}")
    finally:
        browser.close()
    print(f"browser-check: {len(argv) - 2 - failed} of {len(argv) - 2} reports clean at {WIDTH} px")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
