"""cp_fcd: streaming reader for the SUMO FCD files that `cavplatoon run` writes (issue 9).

Used by tools/plot-fcd and tools/replay. A run folder holds fcd.xml (SUMO 1.15 FCD at the
run's step, with acceleration and the per-vehicle parameters ctrl / ctrl_id, and possibly
more parameters such as SVIS states or gaps), config.ini and summary.json.

The file is never loaded as a DOM. It is read in large line-aligned chunks; each chunk is
scanned with one regular expression that matches the fixed attribute order SUMO 1.15 writes
(id x y angle type speed pos lane slope [acceleration] then the parameters). If a chunk
holds a <vehicle> element that the fast expression does not match (attributes in another
order, missing columns), that chunk is parsed again with a general attribute scanner, so
correctness never depends on the order. tests/ttest_plot_fcd.py checks both paths against
xml.etree.ElementTree.iterparse.

Columns come back as numpy arrays with one row per (time step, vehicle):
t_s, vid (index into ids), pos_m, x_m, lane (index into lanes), v_mps, a_mps2,
ctrl_id (-1 when absent, e.g. in the first step: SUMO writes parameters from the next step),
and params: {name: numpy bytes array, b"" where absent} for every parameter other than
ctrl / ctrl_id.

A file that is not a whole FCD is refused (FcdError, a ValueError) rather than read in
part: it must end with </fcd-export> (a run cut off, or a copy cut short, does not) and hold no NUL
byte (binary data).

The FCD may be compressed (run.fcd_format = gz: SUMO writes fcd.xml.gz) and sampled
(run.fcd_period_s: a timestep every period, not every step); see docs/FCD.md. open_fcd()
opens both layouts by their first bytes (gzip's magic 1f 8b), so a renamed file reads too; a
.gz cut short or corrupt is refused like a cut fcd.xml. run_fcd() finds a run folder's FCD
under either name; every tool that reads a run's FCD goes through these two.
"""

import configparser
import gzip
import io
import os
import re
import zlib
import xml.etree.ElementTree as ET

import numpy as np

CTRL_NAMES = ["ACC", "CACC", "CACCu", "HUMAN", "LEAD"]  # src/modes.h cp_ctrl order
CTRL_BY_NAME = {n: i for i, n in enumerate(CTRL_NAMES)}
DEFAULT_LENGTH_M = 5.0  # MODELS.md section 0: 5 m default vehicle length
LANE_WIDTH_M = 3.66     # US-101 corridor lane width (corridor.net.xml)
AUTOMATED_TYPES = ("AV", "CAV", "CAVu", "CAVu-LC")

CHUNK_BYTES = 1 << 20

_ATTR = re.compile(rb'([\w:.\-]+)="([^"]*)"')
_ELEM = re.compile(rb'<(timestep|vehicle)\b([^>]*)>')
_KNOWN = (b"id", b"x", b"y", b"angle", b"type", b"speed", b"pos", b"lane", b"slope",
          b"acceleration")
_SKIP = (b"y", b"angle", b"slope")  # checked by name but not kept
_VEH_OPEN = b"<vehicle id="
_TS_OPEN = b"<timestep time="


class FcdError(ValueError):
    """The file is not a complete FCD (truncated, binary)."""


_END = b"</fcd-export>"
_GZIP_MAGIC = b"\x1f\x8b"
FCD_NAMES = ("fcd.xml", "fcd.xml.gz")  # run.fcd_format = xml, gz


def is_gzip(path):
    """True when the file starts with gzip's magic bytes."""
    with open(path, "rb") as f:
        return f.read(2) == _GZIP_MAGIC


class _GzipErrors(io.RawIOBase):
    """Wraps a GzipFile so that a cut or corrupt stream raises FcdError naming the file."""

    def __init__(self, path):
        super().__init__()
        self._path = path
        self._g = gzip.open(path, "rb")

    def readable(self):
        return True

    def readinto(self, b):
        try:
            return self._g.readinto(b)
        except (EOFError, gzip.BadGzipFile, zlib.error) as e:
            raise FcdError("%s: truncated or corrupt gzip FCD (%s: the run or the copy was "
                           "cut off)" % (self._path, e)) from None

    def close(self):
        self._g.close()
        super().close()


def open_fcd(path, text=False):
    """Opens an FCD file, plain or gzip (by its magic bytes), for reading: a binary stream,
    or with text=True a UTF-8 text stream. Reading a cut or corrupt .gz raises FcdError."""
    if is_gzip(path):
        f = io.BufferedReader(_GzipErrors(path), CHUNK_BYTES)
    else:
        f = open(path, "rb")
    return io.TextIOWrapper(f, encoding="utf-8", errors="replace") if text else f


def run_fcd(run_dir):
    """The FCD of a run folder: RUN_DIR/fcd.xml or RUN_DIR/fcd.xml.gz, or None."""
    for name in FCD_NAMES:
        p = os.path.join(run_dir, name)
        if os.path.isfile(p):
            return p
    return None


def check_complete(path):
    """Raises FcdError unless the file ends with </fcd-export> (trailing space allowed).
    A plain file is checked from its end at once; a .gz (not seekable to its end) as it is
    read, by _chunks."""
    if is_gzip(path):
        return
    with open(path, "rb") as f:
        f.seek(0, os.SEEK_END)
        size = f.tell()
        f.seek(max(0, size - 4096))
        tail = f.read().rstrip()
    if not tail.endswith(_END):
        raise FcdError("%s: truncated FCD (it does not end with </fcd-export>: the run or the "
                       "copy was cut off)" % path)


def _chunks(path):
    """Yields line-aligned byte chunks of the file (each ends with a newline); raises
    FcdError at the end when the last of them does not end with </fcd-export>."""
    with open_fcd(path) as f:
        tail = b""
        last = b""
        while True:
            block = f.read(CHUNK_BYTES)
            if not block:
                if tail.strip():
                    last = tail
                if not last.rstrip().endswith(_END):
                    raise FcdError("%s: truncated FCD (it does not end with </fcd-export>: "
                                   "the run or the copy was cut off)" % path)
                if tail:
                    yield tail + b"\n"
                return
            block = tail + block
            cut = block.rfind(b"\n")
            if cut < 0:
                tail = block
                continue
            piece = block[:cut + 1]
            if piece.strip():
                last = piece[-4096:]
            yield piece
            tail = block[cut + 1:]


class _Cols:
    """Per-chunk column lists in file order: one entry per <vehicle> element."""

    def __init__(self):
        self.times = []      # time [s] of each <timestep>, as bytes
        self.step = []       # index into times of each vehicle row (chunk-local)
        self.attrs = {}      # attribute name -> list of bytes arrays (one per piece)
        self.pieces = 0

    def add_piece(self, steps, attrs):
        """Adds a block of rows; attrs maps name -> S array of len(steps)."""
        n = len(steps)
        for k in attrs:
            if k not in self.attrs:
                self.attrs[k] = [np.zeros(m, dtype="S1") for m in self._lens()]
        for k, lst in self.attrs.items():
            lst.append(attrs[k] if k in attrs else np.zeros(n, dtype="S1"))
        self.step.append(np.asarray(steps, dtype=np.int64))
        self.pieces += 1

    def _lens(self):
        return [len(s) for s in self.step]


def _general(chunk, cols, t0):
    """Parses a chunk element by element (any attribute order, any line layout)."""
    steps, rows = [], []
    for m in _ELEM.finditer(chunk):
        attrs = dict(_ATTR.findall(m.group(2)))
        if m.group(1) == b"timestep":
            cols.times.append(attrs.get(b"time", b"nan"))
        else:
            steps.append(t0 + len(cols.times) - 1)
            rows.append(attrs)
    names = []
    for r in rows:
        for k in r:
            if k not in names:
                names.append(k)
    attrs = {k: np.array([r.get(k, b"") for r in rows], dtype="S") for k in names}
    if rows:
        cols.add_piece(steps, attrs)


def _gather(buf, starts, ends):
    """Returns the byte strings buf[starts[i]:ends[i]] as one numpy S array."""
    lens = ends - starts
    width = int(lens.max()) if len(lens) else 1
    width = max(width, 1)
    offs = np.arange(width)
    idx = np.minimum(starts[:, None] + offs, len(buf) - 1)
    out = np.where(offs < lens[:, None], buf[idx], 0).astype(np.uint8)
    return np.ascontiguousarray(out).view("S%d" % width).ravel()


def _fast(chunk, cols, t0):
    """Vectorised scan of a chunk laid out one element per line, as SUMO writes FCD.

    Lines are grouped by their number of quotes; within a group the attribute names of
    the first line are checked on every line (the bytes before each opening quote), and
    values are cut out between quotes with numpy. Returns False (nothing added) when the
    chunk does not fit that layout, so the caller can use _general instead."""
    buf = np.frombuffer(chunk, dtype=np.uint8)
    nl = np.flatnonzero(buf == 10)
    q = np.flatnonzero(buf == 34)
    if len(q) % 2:
        return False
    qline = np.searchsorted(nl, q)
    nq = np.bincount(qline, minlength=len(nl))
    first_q = np.concatenate(([0], np.cumsum(nq)[:-1]))
    has = nq > 0
    lines = np.flatnonzero(has)
    fq = q[first_q[lines]]

    def opens_with(tag):
        n = len(tag)
        ok = fq >= n
        pat = np.frombuffer(tag, dtype=np.uint8)
        sel = np.flatnonzero(ok)
        win = buf[fq[sel, None] - n + np.arange(n)]
        ok[sel] = np.all(win == pat, axis=1)
        return ok

    is_veh = opens_with(_VEH_OPEN)
    is_ts = opens_with(_TS_OPEN)
    if np.any(nq[lines[is_ts]] != 2):
        return False
    nveh = int(is_veh.sum())
    if nveh != chunk.count(b"<vehicle ") or int(is_ts.sum()) != chunk.count(b"<timestep "):
        return False
    ts_lines = lines[is_ts]
    cols.times.extend(_gather(buf, q[first_q[ts_lines]] + 1, q[first_q[ts_lines] + 1]))
    veh_lines = lines[is_veh]
    # Step of each vehicle: the number of <timestep> lines before it, minus one.
    vstep = np.searchsorted(ts_lines, veh_lines) - 1 + t0 + len(cols.times) - len(ts_lines)
    counts = nq[veh_lines]
    for c in np.unique(counts):
        g = np.flatnonzero(counts == c)
        gl = veh_lines[g]
        qs = first_q[gl]
        # Attribute names from the group's first line, checked on every line.
        line0 = int(gl[0])
        ls = 0 if line0 == 0 else int(nl[line0 - 1]) + 1
        text = chunk[ls:int(nl[line0])]
        names = [k for k, _ in _ATTR.findall(text)]
        if len(names) * 2 != c:
            return False
        attrs = {}
        for j, name in enumerate(names):
            tag = (b" " if j else b"<vehicle ") + name + b"="
            n = len(tag)
            open_q = q[qs + 2 * j]
            win = buf[open_q[:, None] - n + np.arange(n)]
            if not np.all(win == np.frombuffer(tag, dtype=np.uint8)):
                return False
            if name not in _SKIP:
                attrs[name] = _gather(buf, open_q + 1, q[qs + 2 * j + 1])
        cols.add_piece(vstep[g], attrs)
    return True


def _scan(path, force_general=False):
    """Scans the file; returns (times bytes list, step array, {attr: S array}, fallbacks)."""
    times, steps, attrs = [], [], {}
    fallbacks = 0
    order_keys = []
    check_complete(path)
    for chunk in _chunks(path):
        if chunk.find(b"\0") >= 0:
            raise FcdError("%s: binary data (a NUL byte) in the FCD" % path)
        cols = _Cols()
        t0 = len(times)
        ok = (not force_general) and _fast(chunk, cols, t0)
        if not ok:
            if not force_general:
                fallbacks += 1
            cols = _Cols()
            _general(chunk, cols, t0)
        times.extend(cols.times)
        steps.extend(cols.step)
        for k in list(attrs):
            if k not in cols.attrs:
                attrs[k].extend(np.zeros(len(s), dtype="S1") for s in cols.step)
        for k, lst in cols.attrs.items():
            if k not in attrs:
                attrs[k] = [np.zeros(len(s), dtype="S1") for s in order_keys]
            attrs[k].extend(lst)
        order_keys.extend(cols.step)
    step = np.concatenate(steps) if steps else np.zeros(0, np.int64)
    out = {k: np.concatenate(v) for k, v in attrs.items()}
    # Rows are put in time order; inside one step, lines of one layout keep file order.
    if len(step) < 2 or np.all(step[1:] >= step[:-1]):
        return times, step, out, fallbacks
    order = np.argsort(step, kind="stable")
    return times, step[order], {k: v[order] for k, v in out.items()}, fallbacks


def lane_index(name):
    """Lane index from a SUMO lane id "<edge>_<index>", or -1."""
    try:
        return int(name.rsplit("_", 1)[1])
    except (IndexError, ValueError):
        return -1


class Fcd:
    """Column arrays of one FCD file; see the module comment."""

    def __init__(self, path, force_general=False):
        times, step, attrs, self.fallback_chunks = _scan(path, force_general)
        if not times:
            raise ValueError("%s: no <timestep> elements" % path)
        n = len(step)
        empty = np.zeros(n, dtype="S1")

        def num(name):
            a = attrs.get(name, empty).copy()
            a[a == b""] = b"nan"
            return a.astype(float)

        self.times_s = np.array(times, dtype="S").astype(float)
        self.step = step
        self.t_s = self.times_s[step]
        ids, self.vid = np.unique(attrs.get(b"id", empty), return_inverse=True)
        self.ids = [s.decode() for s in ids]
        self.x_m = num(b"x")
        self.pos_m = num(b"pos")
        self.v_mps = num(b"speed")
        self.a_mps2 = num(b"acceleration")
        types, tinv = np.unique(attrs.get(b"type", empty), return_inverse=True)
        lanes, self.lane_code = np.unique(attrs.get(b"lane", empty), return_inverse=True)
        self.lane_ids = [s.decode() for s in lanes]
        extra = [k for k in attrs if k not in _KNOWN]

        # The type of a vehicle is its first seen type with SUMO's "@<id>" copy suffix
        # removed (cavplatoon gives humans per-driver copies such as THV@v093).
        nveh = len(self.ids)
        first = np.full(nveh, -1, dtype=np.int64)
        order = np.arange(len(self.vid))[::-1]
        first[self.vid[order]] = order
        tnames = [s.decode().split("@", 1)[0] for s in types]
        self.types = [tnames[tinv[first[k]]] for k in range(nveh)]
        self.row_type = np.array(tnames, dtype=object)[tinv]

        # Lane index: the number after the last '_' of the lane id (main_3 -> 3).
        lane_idx = np.array([lane_index(s) for s in self.lane_ids], dtype=np.int64)
        self.lane = lane_idx[self.lane_code] if len(lane_idx) else np.zeros(0, np.int64)

        # Parameters: ctrl_id (else ctrl by name) gives the mode; the rest are kept as
        # strings (values of an absent parameter are "").
        self.ctrl_id = np.full(n, -1, dtype=np.int64)
        if b"ctrl" in attrs:
            cu, cinv = np.unique(attrs[b"ctrl"], return_inverse=True)
            m = np.array([CTRL_BY_NAME.get(c.decode(), -1) for c in cu], dtype=np.int64)
            self.ctrl_id = m[cinv]
        if b"ctrl_id" in attrs:
            iu, iinv = np.unique(attrs[b"ctrl_id"], return_inverse=True)
            m = np.array([int(c) if c.isdigit() else -1 for c in iu], dtype=np.int64)
            cid = m[iinv]
            self.ctrl_id = np.where(cid >= 0, cid, self.ctrl_id)
        self.params = {}
        for k in extra:
            if k in (b"ctrl", b"ctrl_id"):
                continue
            self.params[k.decode()] = attrs[k]

        self.length_m = np.full(nveh, DEFAULT_LENGTH_M)
        self._leader = None

    def __len__(self):
        return len(self.vid)

    def set_lengths(self, lengths_by_type):
        """Sets per-vehicle lengths [m] from a {type: length_m} map (default 5 m)."""
        self.length_m = np.array([lengths_by_type.get(t, DEFAULT_LENGTH_M)
                                  for t in self.types])
        self._leader = None

    def fill_ctrl(self):
        """Fills ctrl_id where absent (SUMO writes params one step late): the vehicle's
        next known mode, else HUMAN for THV/CHV and LEAD for LEAD."""
        order = np.lexsort((self.step, self.vid))
        c = self.ctrl_id[order].copy()
        v = self.vid[order]
        missing = np.flatnonzero(c < 0)
        if len(missing):
            # Next known index per row via a reverse running minimum of known positions.
            known = np.where(c >= 0, np.arange(len(c)), len(c))
            nxt = np.minimum.accumulate(known[::-1])[::-1]
            ok = (nxt < len(c))
            ok[ok] &= v[nxt[ok]] == v[ok]
            fill = missing[ok[missing]]
            c[fill] = c[nxt[fill]]
        still = c < 0
        if np.any(still):
            typ = self.row_type[order]
            c[still & (typ == "LEAD")] = CTRL_BY_NAME["LEAD"]
            c[still & ((typ == "THV") | (typ == "CHV"))] = CTRL_BY_NAME["HUMAN"]
        out = np.empty_like(c)
        out[order] = c
        self.ctrl_id = out

    def leader_rows(self):
        """Returns, for each row, the row of the vehicle directly ahead in the same lane at
        the same time step (the smallest pos above the ego's), or -1."""
        if self._leader is None:
            order = np.lexsort((self.pos_m, self.lane, self.step))
            lead = np.full(len(order), -1, dtype=np.int64)
            same = ((self.step[order[1:]] == self.step[order[:-1]])
                    & (self.lane[order[1:]] == self.lane[order[:-1]]))
            lead[order[:-1][same]] = order[1:][same]
            self._leader = lead
        return self._leader

    def gap_m(self):
        """Bumper-to-bumper gap [m] to the leader (MODELS.md section 0: x_{i-1} - L_{i-1}
        - x_i, pos being the front bumper), NaN without a leader."""
        lead = self.leader_rows()
        gap = np.full(len(lead), np.nan)
        has = lead >= 0
        gap[has] = (self.pos_m[lead[has]] - self.length_m[self.vid[lead[has]]]
                    - self.pos_m[has])
        return gap

    def by_vehicle(self, k):
        """Row indices of vehicle k in time order."""
        rows = np.flatnonzero(self.vid == k)
        return rows[np.argsort(self.step[rows], kind="stable")]


def run_files(run_dir):
    """Returns (fcd path, config path or None) of a run folder; raises if it has neither
    fcd.xml nor fcd.xml.gz."""
    fcd = run_fcd(run_dir)
    if fcd is None:
        raise FileNotFoundError("%s: no fcd.xml or fcd.xml.gz (was the run made with run.fcd "
                                "= false?)" % run_dir)
    cfg = os.path.join(run_dir, "config.ini")
    return fcd, (cfg if os.path.isfile(cfg) else None)


def type_lengths(config_path):
    """Reads {vType id: length_m} from the SUMO additional files named by the run's
    config.ini ([scenario] sumo_cfg); returns {} when anything is missing."""
    if not config_path:
        return {}
    try:
        cp = configparser.ConfigParser(inline_comment_prefixes=(";",))
        cp.read(config_path, encoding="utf-8-sig")
        sumo_cfg = cp.get("scenario", "sumo_cfg")
        base = os.path.dirname(sumo_cfg)
        root = ET.parse(sumo_cfg).getroot()
        lengths = {}
        for el in root.iter("additional-files"):
            for f in el.get("value", "").split(","):
                f = f.strip()
                if not f:
                    continue
                path = f if os.path.isabs(f) else os.path.join(base, f)
                for vt in ET.parse(path).getroot().iter("vType"):
                    if vt.get("length"):
                        lengths[vt.get("id")] = float(vt.get("length"))
        return lengths
    except (OSError, configparser.Error, ET.ParseError, ValueError):
        return {}


def load_run(run_dir, force_general=False):
    """Reads a run folder's FCD (fcd.xml or fcd.xml.gz) with lengths from its scenario; fills missing modes."""
    fcd_path, cfg = run_files(run_dir)
    f = Fcd(fcd_path, force_general)
    f.set_lengths(type_lengths(cfg))
    f.fill_ctrl()
    return f
