"""ttest_gui: the live view, `cavplatoon run CONFIG --gui` against sumo-gui (issue 9).

Two checks, with configs/default.ini shortened to 20 s of simulated time:
  1. Without a display (DISPLAY removed from the environment) the command prints exactly
     one non-empty line on stderr that names the display problem, exits 1, and leaves no
     run folder behind.
  2. Under a private Xvfb server (display number chosen by Xvfb itself, -displayfd) the
     command runs against sumo-gui (through the sibling cavplatoon-traci and libtraci) and
     exits 0; while it runs, screenshots of the root window are taken with ImageMagick's
     `import -window root`, and the last one showing something other than the empty black
     root window is kept as $CP_BUILD_DIR/ttest_gui/gui.png; afterwards the run folder holds
     summary.json (status complete, 200 steps of 0.1 s), config.ini and fcd.xml, and not the
     view settings file. In the kept screenshot (issue 18 item 3) the legend's top-left
     corner shows every mode colour of src/mode_colours.h, and vehicles in those colours are
     in view (the view follows the first automated vehicle).
Missing Xvfb, ImageMagick or sumo-gui is a failure, never a skip. Every process started here
is stopped by its own pid.
"""

import json
import os
import shutil
import signal
import subprocess
import sys
import time

import cp_ttest
from cp_ttest import BUILD, CLI, SRC, check, failures

WORK = os.path.join(BUILD, "ttest_gui")
CONFIG = os.path.join(SRC, "configs", "default.ini")
DURATION_S = 20
STEP_S = 0.1
RUN_TIMEOUT_S = 80


def gui_cmd(out_dir):
    return [CLI, "run", CONFIG, "--set", "run.duration_s=%d" % DURATION_S, "--gui",
            "--out", out_dir]


def no_display():
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    out_dir = os.path.join(WORK, "nodisplay")
    r = subprocess.run(gui_cmd(out_dir), env=env, text=True, capture_output=True,
                       timeout=60)
    lines = [ln for ln in r.stderr.splitlines() if ln.strip()]
    print("stderr: %r" % r.stderr)
    check(r.returncode == 1, "without DISPLAY, --gui exits 1 (got %d)" % r.returncode)
    check(len(lines) == 1, "without DISPLAY, exactly one error line (%d)" % len(lines))
    check(len(lines) == 1 and "display" in lines[0].lower(),
          "the error line names the display")
    check(not os.path.exists(out_dir), "without DISPLAY, no run folder is left")


def start_xvfb():
    """Starts Xvfb on a display it picks; returns (process, ":N")."""
    rfd, wfd = os.pipe()
    p = subprocess.Popen(["Xvfb", "-displayfd", str(wfd), "-screen", "0", "1280x800x24",
                          "-nolisten", "tcp", "-noreset"], pass_fds=(wfd,),
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(wfd)
    num = b""
    deadline = time.monotonic() + 20
    while not num.endswith(b"\n") and time.monotonic() < deadline:
        chunk = os.read(rfd, 16)
        if not chunk:
            break
        num += chunk
    os.close(rfd)
    return p, ":" + num.decode().strip()


def stop(p):
    if p is not None and p.poll() is None:
        p.send_signal(signal.SIGTERM)
        try:
            p.wait(timeout=10)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()


def screen_has_content(png):
    """True when a root-window screenshot is not uniformly one colour."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    try:
        im = plt.imread(png)
    except (OSError, ValueError, SyntaxError):
        return False
    return im.ndim == 3 and float(im[..., :3].std()) > 0.01


def view_checks(png):
    """The view (issue 18 item 3): the legend shows every mode colour of
    src/mode_colours.h (read from the header, not from our output) in the top-left corner,
    and vehicles in those colours are on screen to the right of it (the view follows one:
    the whole 35 km edge would show none)."""
    import re
    import numpy as np
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    im = np.round(plt.imread(png)[..., :3] * 255).astype(int)
    head = open(os.path.join(SRC, "src", "mode_colours.h")).read()
    body = re.search(r"cp_mode_rgb\[CP_COLOUR_COUNT\]\[3\]\s*=\s*\{(.*?)\};", head, re.S)
    rows = [tuple(int(x) for x in m)
            for m in re.findall(r"\{\s*(\d+),\s*(\d+),\s*(\d+)\s*\}", body.group(1))]
    labels = re.findall(r'"([^"]*)"', head.split("cp_mode_label")[1])
    h, w, _ = im.shape
    # The legend's dots: 2 % of the view's width from its left, 6-26 % of its height from its
    # top (sim_gui.c / the shim); the followed vehicle, and so the road, is at the view's
    # centre, below them. The window is at 10,10 and 1240x760 (src/sim.c).
    legend = im[int(0.10 * h): int(0.35 * h), 15:60]
    right = im[:, w // 5:]
    shown = 0
    for rgb, label in zip(rows, labels):
        if rgb == (0, 0, 0):
            continue  # black: the root window around sumo-gui's is black too
        n = int(np.all(legend == rgb, axis=2).sum())
        shown += n >= 20
        print("     legend %-12s %s: %d pixels" % (label, rgb, n))
    check(shown == len([r for r in rows if r != (0, 0, 0)]),
          "the legend shows every mode colour (%d of %d)" % (shown, len(rows) - 1))
    veh = sum(int(np.all(right == rgb, axis=2).sum()) for rgb in rows if rgb != (0, 0, 0))
    check(veh >= 200, "vehicles in mode colours are in view (%d pixels)" % veh)


def with_display():
    xvfb, disp = start_xvfb()
    check(disp != ":", "Xvfb started (display %s)" % disp)
    run = None
    try:
        if disp == ":":
            return
        env = dict(os.environ, DISPLAY=disp, SUMO_HOME="/usr/share/sumo")
        out_dir = os.path.join(WORK, "run")
        log = open(os.path.join(WORK, "gui-run.log"), "w")
        run = subprocess.Popen(gui_cmd(out_dir), env=env, stdout=log, stderr=subprocess.STDOUT)
        kept = os.path.join(WORK, "gui.png")
        tmp = os.path.join(WORK, "shot-tmp.png")
        shots = good = 0
        t0 = time.monotonic()
        while run.poll() is None and time.monotonic() - t0 < RUN_TIMEOUT_S:
            r = subprocess.run(["import", "-window", "root", tmp], env=env,
                               capture_output=True, timeout=20)
            if r.returncode == 0:
                shots += 1
                if screen_has_content(tmp):
                    good += 1
                    os.replace(tmp, kept)
            time.sleep(0.3)
        timed_out = run.poll() is None
        stop(run)
        log.close()
        rc = run.returncode
        print(open(os.path.join(WORK, "gui-run.log")).read()[-3000:])
        check(not timed_out, "the --gui run ends by itself within %d s" % RUN_TIMEOUT_S)
        check(rc == 0, "the --gui run exits 0 (got %s)" % rc)
        check(good > 0, "a screenshot while it ran shows the sumo-gui window "
              "(%d of %d shots): %s" % (good, shots, kept))
        summary = os.path.join(out_dir, "summary.json")
        check(os.path.isfile(summary), "the run wrote summary.json")
        check(os.path.isfile(os.path.join(out_dir, "config.ini")), "the run wrote config.ini")
        check(os.path.isfile(os.path.join(out_dir, "fcd.xml")), "the run wrote fcd.xml")
        check(not os.path.exists(os.path.join(out_dir, "gui-settings.xml")),
              "the view settings are not left in the run folder")
        if good:
            view_checks(kept)
        if os.path.isfile(summary):
            s = json.load(open(summary))
            check(s.get("status") == "complete", "summary status complete (%s)"
                  % s.get("status"))
            check(s.get("steps") == round(DURATION_S / STEP_S),
                  "summary has %d steps (%s)" % (round(DURATION_S / STEP_S), s.get("steps")))
    finally:
        stop(run)
        stop(xvfb)


def main():
    for tool in ("Xvfb", "import", "sumo-gui"):
        check(shutil.which(tool) is not None, "%s is installed" % tool)
    check(os.path.isfile(CLI), "the CLI is built: %s" % CLI)
    if failures:
        return 1
    cp_ttest.fresh_dir(os.path.basename(WORK))
    no_display()
    with_display()
    return cp_ttest.summary()


if __name__ == "__main__":
    sys.exit(main())
