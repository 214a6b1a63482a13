"""ttest_acc_preset: `[acc] preset` equals the committed OpenACC fit, and the fit reproduces
(issue 20; src/acc_preset.h, data/openacc-zalazone/openacc-fit.json).

Checks (about 10-20 s: the per-setting fits on the eleven files):
  - `cavplatoon acc-replay FILES --fit-settings-only` gives exactly the "settings" of the
    committed openacc-fit.json (same values, same test RMSEs), the per-car test RMSE aside
    (it needs the per-car fits);
  - `cavplatoon config --set acc.preset=openacc-short` (and openacc-long) resolves k_p, k_d,
    T_h, tau and t_d to settings.S (settings.L) of that JSON, exactly; preset paper to
    Table II; an explicit key wins over the preset, before or after it;
  - `cavplatoon stability --set acc.preset=...` reports the ACC peak gain the fit reported;
  - the resolved configuration marks the values a preset filled in "(preset)";
  - a bad preset name is refused with exit 2 and one line.
"""

import glob
import json
import os
import sys

import cp_ttest
from cp_ttest import CLI, SRC, check

DATA = os.path.join(SRC, "data", "openacc-zalazone")
FIT = os.path.join(DATA, "openacc-fit.json")
KEYS = (("acc", "kp_per_s2"), ("acc", "kd_per_s"), ("acc", "th_s"),
        ("powertrain", "tau_s"), ("powertrain", "td_s"))


def run(args):
    return cp_ttest.run([CLI] + args)


def resolved(sets):
    """{(section, key): text} of `cavplatoon config --set ...`."""
    r = run(["config"] + [x for s in sets for x in ("--set", s)])
    out, sec = {}, None
    for line in r.stdout.splitlines():
        line = line.split(";")[0].strip()
        if line.startswith("[") and line.endswith("]"):
            sec = line[1:-1]
        elif "=" in line:
            k, v = line.split("=", 1)
            out[(sec, k.strip())] = v.strip()
    return r.returncode, out


def main():
    committed = json.load(open(FIT))
    files = sorted(glob.glob(os.path.join(DATA, "dynamic_part*.csv.gz")))
    check(len(files) == 11, "eleven OpenACC files")
    r = run(["acc-replay"] + files + ["--fit-settings-only"])
    fresh = json.loads(r.stdout)["fit"]["settings"] if r.returncode == 0 else {}
    for s, o in committed["settings"].items():
        a = dict(fresh.get(s, {}))
        b = dict(o)
        a.pop("test_spacing_rmse_car_fit_m", None)
        b.pop("test_spacing_rmse_car_fit_m", None)
        check(a == b, "a fresh fit of setting %s equals the committed one" % s)
    for preset, s in (("openacc-short", "S"), ("openacc-long", "L")):
        rc, cfg = resolved(["acc.preset=" + preset])
        want = committed["settings"][s]
        got = [float(cfg.get(k, "nan")) for k in KEYS]
        check(rc == 0 and got == [want[k[1]] for k in KEYS],
              "preset %s = settings.%s of the fit: %s" % (preset, s, got))
        r = run(["stability", "--set", "acc.preset=" + preset])
        peak = json.loads(r.stdout)["acc"]["peak_gain"] if r.returncode == 0 else None
        check(peak is not None and abs(peak - want["peak_gain"]) < 1e-6 * want["peak_gain"],
              "stability tool's ACC peak %s = the fit's %s" % (peak, want["peak_gain"]))
    rc, cfg = resolved(["acc.preset=paper"])
    check([float(cfg[k]) for k in KEYS] == [0.3, 0.7, 1.2, 0.5, 0.3], "preset paper = Table II")
    rc, cfg = resolved(["acc.th_s=2.5", "acc.preset=openacc-long"])
    rc2, cfg2 = resolved(["acc.preset=openacc-long", "acc.th_s=2.5"])
    check(cfg[("acc", "th_s")] == "2.5" and cfg2[("acc", "th_s")] == "2.5"
          and float(cfg[("acc", "kp_per_s2")]) == committed["settings"]["L"]["kp_per_s2"],
          "an explicit key wins over the preset, before or after it")
    r = run(["config", "--set", "acc.preset=openacc-short", "--set", "acc.kd_per_s=1"])
    lines = {l.split("=")[0].strip(): l for l in r.stdout.splitlines() if "=" in l}
    check(lines.get("kp_per_s2", "").endswith("(preset)")
          and not lines.get("kd_per_s", "").endswith(")")
          and lines.get("r_m", "").endswith("(default)"),
          "the resolved config marks preset values (preset), explicit ones nothing")
    r = run(["config", "--set", "acc.preset=fast"])
    check(r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1
          and "preset" in r.stderr, "a bad preset: exit 2, one line")
    return cp_ttest.summary()


if __name__ == "__main__":
    sys.exit(main())
