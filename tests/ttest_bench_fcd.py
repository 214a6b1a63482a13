"""ttest_bench_fcd: tools/bench-fcd (issue 17 item 3) end to end on a 10 s corridor run, one
repetition: it exits 0, prints the five-case table and a last line of JSON whose sizes are
the files' (no timing is asserted: times are measured, not checked). Checked: every case
has ours and alone's size, CPU and wall time; no FCD is 0 bytes; gz is smaller than xml and
the 1 s samples smaller than every step, ours and alone alike; ours is larger than SUMO
alone's (our rows carry the ctrl / ctrl_id parameters). Bad arguments exit 2."""

import json
import os
import subprocess
import sys

SRC = os.environ.get("CP_SOURCE_DIR", os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
tool = os.path.join(SRC, "tools", "bench-fcd")
p = subprocess.run(["/usr/bin/python3", tool, "--reps", "1", "--set", "run.duration_s=10"],
                   capture_output=True, text=True)
assert p.returncode == 0, p.stderr
lines = p.stdout.strip().split("\n")
j = json.loads(lines[-1])
for case in ("none", "xml", "gz", "xml_1s", "gz_1s"):
    assert any(ln.startswith(case.replace("_", "-") + " ") for ln in lines), (case, p.stdout)
    for who in ("ours", "alone"):
        for k in ("fcd_bytes", "fcd_cpu_s", "fcd_wall_s", "fcd_extra_cpu_s"):
            assert "%s_%s_%s" % (k, case, who) in j, (k, case, who)
for who in ("ours", "alone"):
    b = {c: j["fcd_bytes_%s_%s" % (c, who)] for c in ("none", "xml", "gz", "xml_1s", "gz_1s")}
    assert b["none"] == 0 and 0 < b["gz_1s"] < b["gz"] < b["xml"], b
    assert b["gz_1s"] < b["xml_1s"] < b["xml"], b
for c in ("xml", "gz", "xml_1s", "gz_1s"):
    assert j["fcd_bytes_%s_ours" % c] > j["fcd_bytes_%s_alone" % c], c
    assert j["ratio_cpu_ours_vs_alone_%s" % c] > 0
p = subprocess.run(["/usr/bin/python3", tool, "--reps", "0"], capture_output=True, text=True)
assert p.returncode == 2 and len(p.stderr.strip().split("\n")) == 1, (p.returncode, p.stderr)
print("bench-fcd:", lines[-8:-1])
