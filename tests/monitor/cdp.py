# SPDX-License-Identifier: GPL-3.0-or-later
# cdp.py - a minimal Chrome DevTools Protocol client for the browser tests,
# on the Python standard library only.
#
# Chromium started with --remote-debugging-pipe reads protocol messages on
# its fd 3 and writes them on fd 4, each a JSON object ended by a NUL byte;
# no port is opened, so parallel tests cannot collide and nothing outside
# can attach.  The client opens one page, loads a URL, evaluates
# expressions in it, takes screenshots and records, for the test to check,
# every console error, uncaught exception and failed load the page causes.
import base64
import json
import os
import select
import subprocess
import time


class Browser:
    def __init__(self, chromium, profile, log, width=1400, height=1100):
        chrome_in, to_chrome = os.pipe()  # we write, Chromium reads on fd 3
        from_chrome, chrome_out = os.pipe()  # Chromium writes on fd 4, we read
        # fds 3 and 4 in the child, whatever numbers the pipes got here
        # (dup first: a pipe end may itself be 3 or 4)
        def child_fds():
            a, b = os.dup(chrome_in), os.dup(chrome_out)
            os.dup2(a, 3)
            os.dup2(b, 4)

        self.proc = subprocess.Popen(
            [chromium, "--headless", "--no-sandbox", "--disable-gpu", "--remote-debugging-pipe",
             "--user-data-dir=" + profile, "--no-first-run", "--no-default-browser-check",
             "--disable-extensions", "--disable-background-networking", "--mute-audio",
             "--hide-scrollbars", "--window-size=%d,%d" % (width, height), "about:blank"],
            preexec_fn=child_fds, close_fds=False, stdin=subprocess.DEVNULL,
            stdout=subprocess.DEVNULL, stderr=open(log, "ab"))
        os.close(chrome_in)
        os.close(chrome_out)
        self.wfd, self.rfd = to_chrome, from_chrome
        self.buf = b""
        self.next_id = 0
        self.session = self.target = None
        self.errors = []  # what the page reported as going wrong, one line each
        self.width, self.height = width, height

    # ---- the wire
    def _send(self, method, params, session):
        self.next_id += 1
        msg = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self.wfd, json.dumps(msg).encode() + b"\0")
        return self.next_id

    def _recv(self, timeout):
        end = time.monotonic() + timeout
        while b"\0" not in self.buf:
            left = end - time.monotonic()
            if left <= 0 or not select.select([self.rfd], [], [], left)[0]:
                return None
            data = os.read(self.rfd, 1 << 20)
            if not data:
                raise RuntimeError("Chromium closed the DevTools pipe (it exited)")
            self.buf += data
        raw, self.buf = self.buf.split(b"\0", 1)
        return json.loads(raw)

    def _event(self, m):
        """Keeps what the page says went wrong: console.error, exceptions,
        failed requests, error entries of the browser's log."""
        meth, p = m.get("method"), m.get("params", {})
        if meth == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
            args = " ".join(str(a.get("value", a.get("description", ""))) for a in p.get("args", []))
            self.errors.append("console.%s: %s" % (p["type"], args))
        elif meth == "Runtime.exceptionThrown":
            d = p.get("exceptionDetails", {})
            ex = d.get("exception", {}).get("description") or d.get("text", "")
            self.errors.append("exception: %s (line %s)" % (ex.splitlines()[0] if ex else "?", d.get("lineNumber")))
        elif meth == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
            e = p["entry"]
            self.errors.append("log: %s %s" % (e.get("text", ""), e.get("url", "")))
        elif meth == "Network.loadingFailed" and not p.get("canceled"):
            self.errors.append("load failed: %s" % p.get("errorText"))

    def call(self, method, params=None, timeout=30, session=True):
        i = self._send(method, params, self.session if session else None)
        end = time.monotonic() + timeout
        while True:
            m = self._recv(max(0.0, end - time.monotonic()))
            if m is None:
                raise RuntimeError("no answer from Chromium to %s in %g s" % (method, timeout))
            if m.get("id") == i:
                if "error" in m:
                    raise RuntimeError("%s: %s" % (method, m["error"].get("message")))
                return m.get("result", {})
            self._event(m)

    def pump(self, seconds):
        """Lets the page run for a while, recording its events."""
        end = time.monotonic() + seconds
        while True:
            left = end - time.monotonic()
            if left <= 0:
                return
            m = self._recv(left)
            if m is not None:
                self._event(m)

    # ---- what the tests use
    def open(self, url):
        """Loads url in a new page, which the calls below then talk to (a
        page opened before is closed)."""
        if self.session:
            self.call("Target.closeTarget", {"targetId": self.target}, session=False)
            self.session = None
        self.target = target = self.call("Target.createTarget", {"url": "about:blank"}, session=False)["targetId"]
        self.session = self.call("Target.attachToTarget", {"targetId": target, "flatten": True},
                                 session=False)["sessionId"]
        for domain in ("Runtime", "Log", "Network", "Page"):
            self.call(domain + ".enable")
        self.call("Emulation.setDeviceMetricsOverride",
                  {"width": self.width, "height": self.height, "deviceScaleFactor": 1, "mobile": False})
        self.call("Page.navigate", {"url": url})

    def eval(self, expr):
        r = self.call("Runtime.evaluate", {"expression": expr, "returnByValue": True, "awaitPromise": True})
        if "exceptionDetails" in r:
            raise RuntimeError("evaluating %r: %s" % (expr, r["exceptionDetails"].get("text")))
        return r["result"].get("value")

    def wait_for(self, expr, timeout):
        """Polls a JavaScript condition every 0.2 s; its last value.  An
        expression that throws (the page not loaded yet) counts as false."""
        end = time.monotonic() + timeout
        while True:
            try:
                v = self.eval(expr)
            except RuntimeError:
                v = None
            if v or time.monotonic() > end:
                return v
            self.pump(0.2)

    def screenshot(self, path, full_page=True):
        params = {"format": "png"}
        if full_page:
            m = self.call("Page.getLayoutMetrics")
            size = m.get("cssContentSize") or m["contentSize"]
            params["clip"] = {"x": 0, "y": 0, "width": size["width"], "height": size["height"], "scale": 1}
            params["captureBeyondViewport"] = True
        data = self.call("Page.captureScreenshot", params)["data"]
        with open(path, "wb") as f:
            f.write(base64.b64decode(data))

    def close(self):
        try:
            self.call("Browser.close", session=False, timeout=10)
        except (RuntimeError, OSError):
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        os.close(self.wfd)
        os.close(self.rfd)
