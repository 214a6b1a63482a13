"""cp_ttest.py: the plumbing the tool tests (tests/ttest_*.py) share.

ctest runs every tests/ttest_<name>.py as `/usr/bin/python3 <script>` in build/tests, with
the environment of tests/CMakeLists.txt: CP_SOURCE_DIR, CP_BUILD_DIR, CAVPLATOON (the built
CLI), SUMO_HOME and PYTHON. Run by hand, the defaults below find the source tree this file
is in and its build/ folder. Python puts a script's own folder (tests/) first on sys.path,
so a test imports this module by name; importing it also puts tools/ on sys.path, for the
tools' shared modules (cp_fcd).

Only plumbing lives here: where things are, the environment a tool runs in, running a
command, a fresh work folder, the check()/summary() pair of the scripts that count their
failures, loading a tool script as a module, a sweep's database and an FCD file's body.
Every assertion stays in its test.
"""
import gzip
import importlib.machinery
import importlib.util
import os
import shutil
import sqlite3
import subprocess
import sys

SRC = os.environ.get("CP_SOURCE_DIR",
                     os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BUILD = os.environ.get("CP_BUILD_DIR", os.path.join(SRC, "build"))
CLI = os.environ.get("CAVPLATOON", os.path.join(BUILD, "cavplatoon"))
PY = "/usr/bin/python3"
TOOLS = os.path.join(SRC, "tools")
LIB = os.path.join(BUILD, "libcavplatoon.so")  # the C API's library (the Python binding)

if TOOLS not in sys.path:
    sys.path.insert(0, TOOLS)

# The failed checks of this process, in order (check() appends; summary() counts).
failures = []


def check(cond, what):
    """Prints `ok   what` or `FAIL what` and remembers a failure."""
    print(("ok   " if cond else "FAIL ") + what, flush=True)
    if not cond:
        failures.append(what)


def summary(ok="all checks passed"):
    """The exit status of a check() script: 1 after any failure (counted), else 0."""
    if failures:
        print("%d check(s) failed" % len(failures))
        return 1
    print(ok)
    return 0


def env(**extra):
    """os.environ for a tool: CAVPLATOON is the built CLI, SUMO_HOME Debian's unless set,
    then the extra variables."""
    e = dict(os.environ, CAVPLATOON=CLI)
    e.setdefault("SUMO_HOME", "/usr/share/sumo")
    e.update(extra)
    return e


def lib_env():
    """env() with CAVPLATOON_LIB, the build's library for the Python binding."""
    return env(CAVPLATOON_LIB=LIB)


def run(cmd, **kw):
    """Prints `+ cmd` and runs it, text in and out captured, never raising on an exit
    status; env is env() unless given. Other keywords (cwd, timeout, input) pass on."""
    print("+ " + " ".join(cmd), flush=True)
    kw.setdefault("env", env())
    return subprocess.run(cmd, check=False, text=True, capture_output=True, **kw)


def fresh_dir(name):
    """BUILD/name, emptied (a test's work folder, left for inspection afterwards)."""
    path = os.path.join(BUILD, name)
    shutil.rmtree(path, ignore_errors=True)
    os.makedirs(path)
    return path


def load_tool(name, module=None):
    """Imports the script tools/<name> (no .py suffix needed) as a module."""
    loader = importlib.machinery.SourceFileLoader(module or name.replace("-", "_"),
                                                  os.path.join(TOOLS, name))
    spec = importlib.util.spec_from_loader(loader.name, loader)
    mod = importlib.util.module_from_spec(spec)
    loader.exec_module(mod)
    return mod


def runs(out_dir):
    """The rows of table `runs` of a sweep's out_dir/results.sqlite, as dicts by run_id."""
    con = sqlite3.connect(os.path.join(out_dir, "results.sqlite"))
    con.row_factory = sqlite3.Row
    r = [dict(x) for x in con.execute("SELECT * FROM runs ORDER BY run_id")]
    con.close()
    return r


def table(out_dir):
    """runs(out_dir) as {run_id: row}."""
    return {r["run_id"]: r for r in runs(out_dir)}


def write_runs(folder, cols, rows):
    """Creates folder with a results.sqlite whose table `runs` has cols and rows (a
    hand-made sweep for the tools that read one)."""
    os.makedirs(folder)
    c = sqlite3.connect(os.path.join(folder, "results.sqlite"))
    c.execute("create table runs (%s)" % ", ".join(cols))
    c.executemany("insert into runs values (%s)" % ",".join("?" * len(cols)), rows)
    c.commit()
    c.close()


def fcd_body(path):
    """The bytes of an FCD file (.xml or .xml.gz) from <fcd-export on: SUMO's header
    comment before it holds the date."""
    op = gzip.open if path.endswith(".gz") else open
    with op(path, "rb") as f:
        data = f.read()
    return data[data.index(b"<fcd-export"):]


def browser_deps(name):
    """npm ci of tests/browser (playwright-core, no browser download) into BUILD/name, once
    per lockfile; returns the node_modules folder to put in NODE_PATH. Each test has its
    own folder: ctest runs tests in parallel."""
    dst = os.path.join(BUILD, name)
    os.makedirs(dst, exist_ok=True)
    here = os.path.join(SRC, "tests", "browser")
    with open(os.path.join(here, "package-lock.json")) as f:
        lock = f.read()
    lock_dst = os.path.join(dst, "package-lock.json")
    fresh = False
    if os.path.isfile(lock_dst):
        with open(lock_dst) as f:
            fresh = f.read() == lock and os.path.isdir(
                os.path.join(dst, "node_modules", "playwright-core"))
    if not fresh:
        for n in ("package.json", "package-lock.json"):
            shutil.copy(os.path.join(here, n), dst)
        r = run(["npm", "ci", "--ignore-scripts", "--no-audit", "--no-fund"], cwd=dst,
                timeout=300, env=dict(os.environ, PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD="1"))
        print(r.stdout[-2000:], r.stderr[-2000:])
        check(r.returncode == 0, "npm ci installs playwright-core")
    return os.path.join(dst, "node_modules")


def browser(driver, args, node_modules, timeout=120):
    """Runs the driver tests/browser/<driver> (node) with args and NODE_PATH=node_modules;
    its stderr's tail goes to ours."""
    r = run(["node", os.path.join(SRC, "tests", "browser", driver)] + list(args),
            env=dict(os.environ, NODE_PATH=node_modules), timeout=timeout)
    sys.stderr.write(r.stderr[-4000:])
    return r
