"""cp_io: input reading, atomic output and exit statuses shared by the Python tools (issue 14).

Every tool in tools/ reports a problem in one line on stderr, without a traceback, with the
exit status of docs/EXIT-STATUS.md:
  2  bad input: a missing file, a folder, an unreadable file, a binary file or one that is
     not UTF-8 text, a malformed row (InputError, raised by the tool with file:line);
  1  runtime failure: a system error while writing (disk full, ENOSPC; permission denied),
     a failed child process, or an unexpected internal error (named, still one line);
  3  interrupted by SIGINT or SIGTERM (the same status as cavplatoon and tools/sweep).
A UTF-8 byte order mark at the start of a text input is dropped (inih does the same for the
INI files the CLI reads), so a file saved by an editor that adds one reads as without it.

Outputs are written atomically: into a temporary file in the destination's own folder
(".<name>.<random><ext>", same file system), fsync'd, then renamed with os.replace at the
end; on any error, interruption included, the temporary files are removed, so a reader sees
either the old file or the whole new one, never part of one. AtomicGroup renames several
files only once all of them are written.
"""

import contextlib
import errno
import os
import signal
import sys
import tempfile

EXIT_OK, EXIT_RUNTIME, EXIT_INPUT, EXIT_INTERRUPTED = 0, 1, 2, 3


class InputError(Exception):
    """A bad input (exit 2); the message is the whole line after 'prog: '."""


class Interrupted(BaseException):
    """Raised by the SIGTERM handler so that cleanup code (temporary files) runs."""


def _umask():
    old = os.umask(0)
    os.umask(old)
    return old


def check_text(path, data):
    """Decodes bytes read from `path` as UTF-8 text (a leading BOM dropped); raises
    InputError for binary data or invalid UTF-8, naming the line."""
    nul = data.find(b"\0")
    if nul >= 0:
        raise InputError("%s:%d: binary data, not a text file"
                         % (path, data.count(b"\n", 0, nul) + 1))
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        raise InputError("%s:%d: not UTF-8 text" % (path, data.count(b"\n", 0, e.start) + 1))


def read_bytes(path):
    """The whole content of an input file; InputError (one line) when it cannot be read."""
    try:
        with open(path, "rb") as f:
            return f.read()
    except FileNotFoundError:
        raise InputError("%s: no such file" % path)
    except IsADirectoryError:
        raise InputError("%s: is a folder, not a file" % path)
    except OSError as e:
        raise InputError("%s: cannot read: %s" % (path, e.strerror or e))


def read_text(path):
    """The whole content of a text input (CSV, INI, JSON) as str; see check_text."""
    return check_text(path, read_bytes(path))


def _temp_for(path):
    d = os.path.dirname(os.path.abspath(path))
    base = os.path.basename(path)
    fd, tmp = tempfile.mkstemp(prefix="." + base + ".", suffix=os.path.splitext(base)[1],
                               dir=d)
    os.chmod(tmp, 0o666 & ~_umask())
    return fd, tmp


def _fsync(path):
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


class AtomicGroup:
    """Several outputs that appear together: path() hands out a temporary name for each
    destination, commit() renames them all; close without commit removes them."""

    def __init__(self):
        self.pending = []  # (tmp, final)

    def path(self, final):
        fd, tmp = _temp_for(final)
        os.close(fd)
        self.pending.append((tmp, final))
        return tmp

    @contextlib.contextmanager
    def open(self, final, mode="w", **kw):
        fd, tmp = _temp_for(final)
        self.pending.append((tmp, final))
        with os.fdopen(fd, mode, **kw) as f:
            yield f

    def commit(self):
        for tmp, _ in self.pending:
            _fsync(tmp)
        for tmp, final in self.pending:
            os.replace(tmp, final)
        self.pending = []

    def discard(self):
        for tmp, _ in self.pending:
            try:
                os.unlink(tmp)
            except OSError:
                pass
        self.pending = []

    def __enter__(self):
        return self

    def __exit__(self, kind, value, tb):
        if kind is None:
            try:
                self.commit()
            except BaseException:
                self.discard()
                raise
        else:
            self.discard()
        return False


@contextlib.contextmanager
def atomic_open(path, mode="w", **kw):
    """open() for writing `path` atomically (see the module comment)."""
    with AtomicGroup() as g:
        with g.open(path, mode, **kw) as f:
            yield f


@contextlib.contextmanager
def atomic_path(path):
    """A temporary name (same folder, same extension) to write `path` by name, e.g. with
    matplotlib's savefig; renamed to `path` when the block ends without an error."""
    with AtomicGroup() as g:
        yield g.path(path)


def write_text(path, text):
    with atomic_open(path, "w", encoding="utf-8", newline="") as f:
        f.write(text)


def pyplot():
    """matplotlib.pyplot with the Agg backend, imported on first use: the plotting tools
    import it only once their inputs are read, so a bad input fails fast."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def _on_sigterm(signum, frame):
    raise Interrupted()


def _early_exit(signum, frame):
    """Before run_main (imports): nothing is written yet, so leave at once, in one line."""
    try:
        os.write(2, ("%s: interrupted\n" % os.path.basename(sys.argv[0] or "tool")).encode())
    finally:
        os._exit(EXIT_INTERRUPTED)


# From the moment a tool imports this module (its first import), a signal ends it with
# status 3 and one line; run_main then turns SIGTERM and SIGINT into exceptions, so that the
# temporary files are removed on the way out.
signal.signal(signal.SIGTERM, _early_exit)
signal.signal(signal.SIGINT, _early_exit)


def run_main(prog, main, argv=None, doc=None):
    """Runs main(argv) and exits with its status, turning every failure into one line on
    stderr and the documented exit status (module comment). With doc (the tool's usage
    text), -h or --help anywhere in argv prints doc on stdout and exits 0, running nothing."""
    signal.signal(signal.SIGTERM, _on_sigterm)
    signal.signal(signal.SIGINT, signal.default_int_handler)
    args = sys.argv[1:] if argv is None else argv
    if doc is not None and ("-h" in args or "--help" in args):
        sys.stdout.write(doc.strip("\n") + "\n")
        sys.exit(EXIT_OK)
    try:
        rc = main(args)
    except InputError as e:
        rc = _fail(prog, str(e), EXIT_INPUT)
    except (KeyboardInterrupt, Interrupted):
        rc = _fail(prog, "interrupted", EXIT_INTERRUPTED)
    except OSError as e:
        name = e.filename if e.filename else ""
        why = "no space left on device" if e.errno == errno.ENOSPC else (e.strerror or str(e))
        rc = _fail(prog, "%s: %s" % (name, why) if name else why, EXIT_RUNTIME)
    except RuntimeError as e:  # a failed child process (tools raise it with the reason)
        rc = _fail(prog, str(e), EXIT_RUNTIME)
    except MemoryError:
        rc = _fail(prog, "out of memory", EXIT_RUNTIME)
    except Exception as e:  # a bug: still one line, named, never a traceback
        rc = _fail(prog, "internal error: %s: %s" % (type(e).__name__, e), EXIT_RUNTIME)
    try:
        sys.stdout.flush()
    except OSError:
        rc = rc or _fail(prog, "cannot write the standard output", EXIT_RUNTIME)
    sys.exit(rc if rc is not None else EXIT_OK)


def _fail(prog, msg, status):
    msg = " ".join(str(msg).split())  # one line
    try:
        sys.stderr.write("%s: %s\n" % (prog, msg))
        sys.stderr.flush()
    except OSError:
        pass
    return status
