"""covsim replay's page in a real browser: headless chromium opens it from file:// at three
times (#t=SECONDS), the page says in the DOM that it drew without an error, and each robot is
on the screenshot in its colour where timeseries.csv puts it.

Usage: replay_chromium.py COVSIM SCENE WORKDIR. Exits 77 (skipped) when chromium or PIL is absent.
"""

import csv
import json
import os
import re
import shutil
import subprocess
import sys

try:
    from PIL import Image
except ImportError:
    Image = None

WINDOW = (1140, 720)
TIMES = (0.5, 2.0, 3.5)


def chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        path = shutil.which(name)
        if path:
            return path
    return None


def browse(browser, url, *args):
    cmd = [browser, "--headless", "--disable-gpu", "--no-sandbox", "--hide-scrollbars",
           "--window-size=%d,%d" % WINDOW, *args, url]
    # A sanitizer build's preloaded library is for covsim, not for the browser.
    env = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}
    return subprocess.run(cmd, capture_output=True, text=True, timeout=30, env=env)


# Drives the page's controls from a script added to a copy of it: a step forward, a speed up,
# a click on robot 1, play; the page's state afterwards is read back from the DOM.
PROBE = """<script>
setTimeout(() => {
  const out = {t0: t};
  document.dispatchEvent(new KeyboardEvent("keydown", {key: "ArrowRight"}));
  out.stepped = t;
  document.dispatchEvent(new KeyboardEvent("keydown", {key: "ArrowUp"}));
  out.speed = speed;
  const i = at(T, t), b = map.getBoundingClientRect();
  map.dispatchEvent(new MouseEvent("click", {clientX: b.left + 1 + px(D.robots[1].x[i]),
                                             clientY: b.top + 1 + py(D.robots[1].y[i])}));
  out.pinned = pinned;
  out.info = document.getElementById("info").textContent;
  document.dispatchEvent(new KeyboardEvent("keydown", {key: " "}));
  out.playing = playing;
  out.button = document.getElementById("play").textContent;
  document.body.dataset.probe = JSON.stringify(out);
}, 100);
</script></body>"""


def controls(browser, run, work):
    probe = os.path.join(work, "probe.html")
    html = open(os.path.join(run, "replay.html")).read()
    open(probe, "w").write(html.replace("</body>", PROBE))
    dom = browse(browser, "file://%s#t=1" % probe, "--dump-dom",
                 "--virtual-time-budget=2000").stdout
    m = re.search(r'data-probe="([^"]*)"', dom)
    if not m:
        return ["controls: the probe wrote nothing"]
    got = json.loads(m.group(1).replace("&quot;", '"').replace("&amp;", "&"))
    print("controls:", {k: v for k, v in got.items() if k != "info"})
    wrong = []
    if not (got["stepped"] > got["t0"] and got["speed"] == 2 and got["pinned"] == 1):
        wrong.append("controls: step, speed or click did nothing: %s" % got)
    if "robot 1" not in got["info"] or "mode" not in got["info"]:
        wrong.append("controls: the clicked robot's state is not shown: %r" % got["info"])
    # Only that play started: headless chromium's animation frames come too irregularly to
    # time the playback by.
    if not (got["playing"] and got["button"] == "pause"):
        wrong.append("controls: space did not start playing: %s" % got)
    return wrong


def main():
    covsim, scene, work = sys.argv[1:4]
    browser = chromium()
    if Image is None:
        print("SKIP: this python has no PIL (/usr/bin/python3 with python3-pil has)")
        return 77
    if browser is None:
        print("SKIP: no chromium on PATH (scripts/setup.sh installs it)")
        return 77
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    run = os.path.join(work, "run")
    subprocess.run([covsim, "run", scene, "--out", run, "--duration", "4", "--quiet",
                    "--no-render"], check=True)
    # The run writes its page (outputs.replay); covsim replay writes the same one again.
    subprocess.run([covsim, "replay", run, "--overwrite"], check=True)
    rows = list(csv.DictReader(open(os.path.join(run, "timeseries.csv"))))
    page = "file://" + os.path.join(run, "replay.html")
    html = open(os.path.join(run, "replay.html")).read()
    palette = [tuple(c) for c in json.loads(re.search(r'"colours":(\[\[.*?\]\])', html).group(1))]
    failures = []
    for t in TIMES:
        done = browse(browser, "%s#t=%g" % (page, t), "--dump-dom", "--enable-logging=stderr",
                      "--v=0")
        dom = done.stdout
        errors = [l for l in done.stderr.splitlines() if "CONSOLE" in l or "Uncaught" in l]
        if errors:
            failures.append("t = %g: the page logged: %s" % (t, " | ".join(errors)))
        body = re.search(r"<body([^>]*)>", dom)
        attrs = dict(re.findall(r'data-([a-z]+)="([^"]*)"', body.group(1) if body else ""))
        if attrs.get("ok") != "1":
            failures.append("t = %g: the page did not draw: data-ok=%r" % (t, attrs.get("ok")))
            continue
        ox, oy, s = (float(v) for v in attrs["map"].split(","))
        shown = float(attrs["t"])
        shot = os.path.join(work, "replay_t%g.png" % t)
        browse(browser, "%s#t=%g" % (page, t), "--screenshot=" + shot)
        image = Image.open(shot).convert("RGB")
        at_t = [r for r in rows if abs(float(r["t"]) - shown) < 1e-6]
        if not at_t:
            failures.append("t = %g: no row of timeseries.csv at the shown %g" % (t, shown))
        for r in at_t:
            i = int(r["robot"])
            x, y = ox + s * float(r["x"]), oy - s * float(r["y"])
            want = palette[i]
            best = min(sum((a - b) ** 2 for a, b in zip(image.getpixel((u, v)), want))
                       for u in range(int(x) - 3, int(x) + 4)
                       for v in range(int(y) - 3, int(y) + 4))
            if best > 3 * 12 ** 2:
                failures.append("t = %g: robot %d not drawn in %s at pixel (%.0f, %.0f)"
                                % (t, i, want, x, y))
        print("t = %g: shown %g, %d robots checked, %s" % (t, shown, len(at_t), shot))
    failures += controls(browser, run, work)
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
