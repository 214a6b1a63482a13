"""ttest_help.py: every command and every tool answers --help (issue 18 item 5).

Discovered, not listed: the commands are the lines "cavplatoon NAME ..." of `cavplatoon
--help`, the tools every executable file directly in tools/. Each `... --help` (for run
and stitch also `-h`, and --help after other options such as --out x) runs in an empty working folder, with HOME and TMPDIR empty folders too, and must exit 0,
print a usage ("usage:" and the synopsis) on stdout, nothing on stderr, describe every
option its synopsis names (a line where the option is followed by words of description, or
by an indented continuation line), and create no file: the three folders stay empty and the
source tree lists the same files (build folders aside). `cavplatoon --version` prints our
version and SUMO's. A new command or tool without a proper --help fails here.
"""
import os
import re
import subprocess
import tempfile
import unittest

from cp_ttest import CLI, SRC

TOOLS = os.path.join(SRC, "tools")
LONG_OPT = re.compile(r"(?<![\w-])--[a-z][a-z0-9-]*")


def source_listing():
    out = set()
    for base, dirs, files in os.walk(SRC):
        rel = os.path.relpath(base, SRC)
        if rel == ".":
            dirs[:] = [d for d in dirs if d != ".git" and not d.startswith("build")
                       and d != "out"]
        dirs[:] = [d for d in dirs if d != "__pycache__"]
        out.update(os.path.join(rel, n) for n in dirs + files)
    return out


def tools():
    names = []
    for n in sorted(os.listdir(TOOLS)):
        p = os.path.join(TOOLS, n)
        if os.path.isfile(p) and os.access(p, os.X_OK):
            names.append(n)
    return names


def commands():
    r = subprocess.run([CLI, "--help"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    names = re.findall(r"^\s+cavplatoon ([a-z][a-z0-9-]*)", r.stdout, re.M)
    assert len(names) >= 7, r.stdout  # run, svis-mc, stability, stitch, follow, ...
    return names


def synopsis(text):
    """The usage lines: from the first line starting with "usage:" to the next blank line."""
    lines = text.splitlines()
    for i, line in enumerate(lines):
        if line.strip().lower().startswith("usage:"):
            out = []
            for l in lines[i:]:
                if not l.strip():
                    break
                out.append(l)
            return out
    return None


def indent(line):
    return len(line) - len(line.lstrip())


def described(opt, lines):
    """True when some line names opt and says something about it."""
    for i, line in enumerate(lines):
        m = re.search(r"(?<![\w-])" + re.escape(opt) + r"(?![\w-])", line)
        if m is None:
            continue
        rest = line[m.end():]
        # words of description: lower-case words, not metavars (N, DIR, FILE.png), not other
        # options or bracketed synopsis
        words = [w for w in re.split(r"[\s,]+", rest)
                 if re.search(r"[a-z]{2}", w) and not w.startswith(("-", "[", "|"))
                 and "]" not in w]
        if len(words) >= 2:
            return True
        nxt = lines[i + 1] if i + 1 < len(lines) else ""
        if (nxt.strip() and indent(nxt) > indent(line) + 2
                and not nxt.strip().startswith("-")):
            return True
    return False


class Help(unittest.TestCase):
    def check(self, label, argv, options=None):
        with tempfile.TemporaryDirectory() as cwd, tempfile.TemporaryDirectory() as home, \
                tempfile.TemporaryDirectory() as tmp:
            env = dict(os.environ, HOME=home, TMPDIR=tmp, MPLBACKEND="Agg",
                       CAVPLATOON=CLI)
            env.setdefault("SUMO_HOME", "/usr/share/sumo")
            before = source_listing()
            r = subprocess.run(argv, cwd=cwd, env=env, capture_output=True, text=True,
                               timeout=120, stdin=subprocess.DEVNULL)
            self.assertEqual(r.returncode, 0, "%s: exit %d, stderr %r"
                             % (label, r.returncode, r.stderr))
            self.assertEqual(r.stderr, "", "%s wrote on stderr" % label)
            for d, what in ((cwd, "working folder"), (home, "HOME"), (tmp, "TMPDIR")):
                self.assertEqual(os.listdir(d), [], "%s created files in its %s" % (label, what))
            self.assertEqual(source_listing() ^ before, set(),
                             "%s changed the source tree" % label)
            syn = synopsis(r.stdout)
            self.assertIsNotNone(syn, "%s: no 'usage:' line on stdout: %r" % (label, r.stdout))
            lines = r.stdout.splitlines()
            opts = sorted(set(LONG_OPT.findall("\n".join(syn))) - {"--help"}
                          if options is None else options)
            missing = [o for o in opts if not described(o, lines)]
            self.assertEqual(missing, [], "%s: options named in the usage but not described"
                             % label)
            return r.stdout

    def test_commands(self):
        names = commands()
        for name in names:
            with self.subTest(command=name):
                out = self.check("cavplatoon %s --help" % name, [CLI, name, "--help"])
                self.assertIn("usage: cavplatoon %s" % name, out)
        # main.c answers for every command alike (the CLI takes a second to load libsumo,
        # so these go on the two commands that write folders): -h, and a help request
        # after options that would write runs nothing
        for name in ("run", "stitch"):
            self.assertIn(name, names)
            with self.subTest(command=name, flag="-h"):
                self.check("cavplatoon %s -h" % name, [CLI, name, "-h"])
            with self.subTest(command=name, flag="late"):
                self.check("cavplatoon %s --out x --help" % name,
                           [CLI, name, "configs/default.ini", "--seed", "1", "--out", "x",
                            "--help"])

    def test_top_level(self):
        # the synopsis lists every command's options, which their own --help describes
        out = self.check("cavplatoon --help", [CLI, "--help"], options=["--version"])
        self.assertIn("COMMAND --help", out)

    def test_tools(self):
        found = tools()
        self.assertIn("sweep", found)
        self.assertIn("make-config-doc", found)
        for name in found:  # --help only: a tool takes a second or two to start
            with self.subTest(tool=name):
                self.check("tools/%s --help" % name, [os.path.join(TOOLS, name), "--help"])

    def test_version(self):
        with tempfile.TemporaryDirectory() as cwd:
            r = subprocess.run([CLI, "--version"], cwd=cwd, capture_output=True, text=True,
                               timeout=60)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(os.path.join(SRC, "CMakeLists.txt")) as f:
                version = re.search(r"project\(cavplatoon VERSION ([0-9.]+)", f.read()).group(1)
            sumo = subprocess.run(["sumo", "--version"], capture_output=True, text=True)
            sumo_version = re.search(r"Version ([0-9.]+)", sumo.stdout).group(1)
            self.assertRegex(r.stdout, r"^cavplatoon %s \(SUMO %s\)\n$"
                             % (re.escape(version), re.escape(sumo_version)))
            self.assertEqual(os.listdir(cwd), [])


if __name__ == "__main__":
    unittest.main()
