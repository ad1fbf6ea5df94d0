"""Headless Chromium driven through the DevTools protocol over --remote-debugging-pipe (file
descriptors 3 and 4, messages of JSON ended by a NUL byte): no library beyond Python's own, and
the browser a player would use. Used by browser_join.sh."""
import base64, json, os, subprocess, sys, time


class Browser:
    def __init__(self, binary, width=1100, height=640):
        to_chrome_r, self._to_chrome = os.pipe()
        self._from_chrome, from_chrome_w = os.pipe()
        # Inheritable, for a pipe that already is descriptor 3 or 4 keeps its close-on-exec
        # through a dup2 onto itself.
        os.set_inheritable(to_chrome_r, True)
        os.set_inheritable(from_chrome_w, True)

        def fds():
            os.dup2(to_chrome_r, 3)
            os.dup2(from_chrome_w, 4)

        self.proc = subprocess.Popen(
            [binary, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
             "--remote-debugging-pipe", f"--window-size={width},{height}", "about:blank"],
            # The pipes go in as descriptors 3 and 4 (dup2 in the child); nothing else is closed,
            # or those two would be.
            preexec_fn=fds, close_fds=False,
            stdout=open("chromium.log", "w"), stderr=subprocess.STDOUT)
        os.close(to_chrome_r)
        os.close(from_chrome_w)
        self._buf = b""
        self._id = 0
        target = self.call("Target.createTarget", {"url": "about:blank"})["targetId"]
        self.session = self.call("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]

    def call(self, method, params=None, session=None, timeout=20.0):
        self._id += 1
        msg = {"id": self._id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self._to_chrome, json.dumps(msg).encode() + b"\0")
        end = time.time() + timeout
        while time.time() < end:
            while b"\0" in self._buf:
                raw, self._buf = self._buf.split(b"\0", 1)
                reply = json.loads(raw)
                if reply.get("id") == self._id:
                    if "error" in reply:
                        raise RuntimeError(f"{method}: {reply['error']}")
                    return reply.get("result", {})
            chunk = os.read(self._from_chrome, 1 << 16)
            if not chunk:
                raise RuntimeError("Chromium closed the pipe")
            self._buf += chunk
        raise RuntimeError(f"{method}: no answer in {timeout} s")

    def page(self, method, params=None):
        return self.call(method, params, session=self.session)

    def open(self, url):
        self.page("Page.enable")
        self.page("Page.navigate", {"url": url})

    def eval(self, expression):
        r = self.page("Runtime.evaluate", {"expression": expression, "returnByValue": True})
        return r.get("result", {}).get("value")

    def wait_for(self, expression, seconds, what):
        end = time.time() + seconds
        while time.time() < end:
            if self.eval(expression):
                return
            time.sleep(0.25)
        raise SystemExit(f"FAIL: {what} (waited {seconds} s; {expression})")

    def key(self, key, code, vk):
        for kind in ("keyDown", "keyUp"):
            self.page("Input.dispatchKeyEvent", {"type": kind, "key": key, "code": code,
                                                 "windowsVirtualKeyCode": vk})

    def screenshot(self, path):
        data = self.page("Page.captureScreenshot", {"format": "png"})["data"]
        with open(path, "wb") as f:
            f.write(base64.b64decode(data))

    def close(self):
        try:
            self.call("Browser.close", timeout=5)
        except Exception:
            pass
        self.proc.kill()


# Timing from inside the page (bench/view_bench.sh): a key's press to the first picture after the
# state that shows the hand moved (the view publishes a frame's state, then the frame), by the
# page's own clock; and the pictures a second.
TIMER_JS = r"""
(() => {
  window.__lat = []; window.__frames = 0; window.__pending = null; window.__moved = false;
  let last = null;
  document.addEventListener("keydown", () => { window.__pending = performance.now(); window.__moved = false; }, true);
  const orig = ws.onmessage;
  ws.onmessage = e => {
    if (typeof e.data === "string") {
      try {
        const w = JSON.parse(e.data).me.workspace_m[0];
        if (window.__pending !== null && last !== null && w !== last) window.__moved = true;
        last = w;
      } catch (x) {}
    } else {
      ++window.__frames;
      if (window.__pending !== null && window.__moved) {
        window.__lat.push(performance.now() - window.__pending); window.__pending = null; window.__moved = false;
      }
    }
    orig(e);
  };
  return true;
})()
"""


def latency(binary, url, seconds):
    b = Browser(binary)
    try:
        b.open(url)
        b.wait_for("document.getElementById('pic') && document.getElementById('pic').src.startsWith('blob:')", 60,
                   "the page never showed the live picture")
        time.sleep(2.0)
        b.eval(TIMER_JS)
        t0, f0 = time.time(), b.eval("window.__frames")
        right = True
        while time.time() - t0 < seconds:
            b.key("ArrowRight" if right else "ArrowLeft", "ArrowRight" if right else "ArrowLeft", 39 if right else 37)
            right = not right
            time.sleep(0.35)
        frames = b.eval("window.__frames") - f0
        lat = b.eval("window.__lat")
        print(json.dumps({"latency_ms": lat, "fps": frames / (time.time() - t0)}))
    finally:
        b.close()


def main():
    if sys.argv[1] == "latency":  # cdp.py latency CHROMIUM URL SECONDS
        latency(sys.argv[2], sys.argv[3], float(sys.argv[4]))
        return
    # cdp.py CHROMIUM URL BOT_CMD...: the waiting screen, then (once BOT_CMD has joined) the
    # live picture; keys pressed; the result screen at the end; screenshots of each.
    binary, url, bot = sys.argv[1], sys.argv[2], sys.argv[3:]
    b = Browser(binary)
    out = {}
    try:
        b.open(url)
        b.wait_for("document.getElementById('waiting') && document.getElementById('waiting').style.display === 'flex'",
                   30, "the page never showed the waiting screen")
        out["waiting_text"] = b.eval("document.getElementById('waittext').textContent")
        out["roster"] = b.eval("[...document.querySelectorAll('#roster li')].map(l => l.textContent)")
        b.screenshot("waiting.png")
        bot_proc = subprocess.Popen(bot, stdout=open("bot.json", "w"), stderr=open("bot.json.err", "w"))
        b.wait_for("document.getElementById('waiting').style.display === 'none' && "
                   "document.getElementById('pic').src.startsWith('blob:')", 40,
                   "the page never showed the live picture")
        time.sleep(1.0)
        # Six presses right (6 x 5 mm across) and four of w (4 x 5 mm up), then o (let out).
        for _ in range(6):
            b.key("ArrowRight", "ArrowRight", 39)
            time.sleep(0.05)
        for _ in range(4):
            b.key("w", "KeyW", 87)
            time.sleep(0.05)
        b.key("o", "KeyO", 79)
        out["keys_at"] = time.time()
        time.sleep(1.5)
        b.screenshot("playing.png")
        out["help"] = b.eval("document.getElementById('devhelp').textContent")
        b.wait_for("document.getElementById('over').style.display === 'flex'", 60, "the page never showed the result")
        time.sleep(1.0)
        out["places"] = b.eval("[...document.querySelectorAll('#places li')].map(l => l.textContent)")
        out["result"] = b.eval("document.getElementById('result').textContent")
        b.screenshot("over.png")
        bot_proc.wait(timeout=30)
    finally:
        b.close()
    print(json.dumps(out))


if __name__ == "__main__":
    main()
