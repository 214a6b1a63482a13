"""ttest_mode_colours: one colour per mode in sumo-gui, plot-fcd and replay (issue 18 item 3).

The C table src/mode_colours.h (cp_mode_rgb and cp_mode_label, indexed by cp_ctrl of
src/modes.h, then CP_COLOUR_CHV) is what the controller (src/ctl.c) gives each vehicle in
sumo-gui and what its legend shows; tools/cp_fcd.py MODE_RGB / MODE_LABEL is what plot-fcd and replay draw.
Read here from the sources (not from either program's output): the C rows, in the order of
cp_ctrl's names (cp_fcd.CTRL_NAMES, itself checked against src/modes.h), then CHV, must be
the Python values; plot-fcd's STYLE and replay's MODE_COLOURS must be made from them; and
the six colours must differ from each other.
"""

import os
import re
import sys

import cp_ttest
from cp_ttest import SRC, check, load_tool

import cp_fcd  # noqa: E402


def main():
    modes = open(os.path.join(SRC, "src", "modes.h")).read()
    enum = re.findall(r"CP_CTRL_(\w+)\s*=\s*(\d+)", modes)
    names = [n for n, _ in sorted(enum, key=lambda e: int(e[1]))]
    check([n.upper() for n in cp_fcd.CTRL_NAMES] == names,
          "cp_fcd.CTRL_NAMES follow cp_ctrl of modes.h: %s" % names)
    head = open(os.path.join(SRC, "src", "mode_colours.h")).read()
    body = re.search(r"cp_mode_rgb\[CP_COLOUR_COUNT\]\[3\]\s*=\s*\{(.*?)\};", head, re.S)
    rows = [tuple(int(x) for x in m) for m in
            re.findall(r"\{\s*(\d+),\s*(\d+),\s*(\d+)\s*\}", body.group(1) if body else "")]
    labels = re.search(r"cp_mode_label\[CP_COLOUR_COUNT\]\s*=\s*\{(.*?)\};", head, re.S)
    labels = re.findall(r'"([^"]*)"', labels.group(1) if labels else "")
    keys = [("THV" if n == "HUMAN" else n) for n in cp_fcd.CTRL_NAMES] + ["CHV"]
    check(len(rows) == len(keys) == len(labels),
          "mode_colours.h has %d colours and %d labels for %d keys"
          % (len(rows), len(labels), len(keys)))
    for k, rgb, lab in zip(keys, rows, labels):
        check(cp_fcd.MODE_RGB.get(k) == rgb, "%s: C %s, Python %s"
              % (k, rgb, cp_fcd.MODE_RGB.get(k)))
        check(cp_fcd.MODE_LABEL.get(k) == lab, "%s: label C %r, Python %r"
              % (k, lab, cp_fcd.MODE_LABEL.get(k)))
    check(set(cp_fcd.MODE_RGB) == set(keys), "no Python colour without a C one")
    check(len(set(rows)) == len(rows), "the %d colours differ" % len(rows))
    check(cp_fcd.UNKNOWN_RGB not in rows, "the unknown-mode colour is none of them")
    plot = load_tool("plot-fcd")
    replay = load_tool("replay")
    for k, rgb in zip(keys, rows):
        want = "#%02x%02x%02x" % rgb
        check(plot.STYLE[k][0] == want and replay.MODE_COLOURS[k] == want,
              "%s is %s in plot-fcd (%s) and replay (%s)"
              % (k, want, plot.STYLE[k][0], replay.MODE_COLOURS[k]))
    ctl = open(os.path.join(SRC, "src", "ctl.c")).read()
    check("cp_mode_rgb[" in ctl, "src/ctl.c (the controller) colours vehicles from cp_mode_rgb")
    return cp_ttest.summary()


if __name__ == "__main__":
    sys.exit(main())
