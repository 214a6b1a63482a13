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
# One colour per mode, the same in sumo-gui (src/mode_colours.h cp_mode_rgb, same order:
# the modes, then a human driving a CHV) and both viewers; tests/ttest_mode_colours.py
# checks the two tables agree. Keys: mode names, THV / CHV for the HUMAN mode by type.
MODE_RGB = {"ACC": (232, 113, 10), "CACC": (26, 115, 232), "CACCu": (24, 128, 56),
            "THV": (176, 176, 176), "LEAD": (0, 0, 0), "CHV": (123, 94, 167)}
MODE_LABEL = {"ACC": "ACC", "CACC": "CACC", "CACCu": "CACCu", "THV": "HUMAN (THV)",
              "LEAD": "LEAD", "CHV": "HUMAN (CHV)"}
UNKNOWN_RGB = (217, 48, 37)  # a row without a known mode (not a mode: viewers only)


def mode_hex(key):
    """'#rrggbb' of a MODE_RGB key, the unknown colour for any other key."""
    return "#%02x%02x%02x" % MODE_RGB.get(key, UNKNOWN_RGB)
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
        # What the run made of each vehicle (vehicles.csv kind: thv, chv, automated, ...;
        # "" unknown): with [vtypes] a CHV keeps the user's vType, so its type does not say.
        self.kind = [""] * nveh
        self.is_chv = np.array([t == "CHV" for t in self.types], dtype=bool)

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
        # Until place() is called: lane positions and indices as in the file.
        self.lane_pos_m = self.pos_m
        self.lane_on_edge = self.lane
        edges = [_lane_edge(n)[0] for n in self.lane_ids]
        self.edge_ids = sorted(set(edges))
        ecode = np.array([self.edge_ids.index(e) for e in edges], dtype=np.int64)
        self.edge = ecode[self.lane_code] if len(ecode) else np.zeros(0, np.int64)
        self.multi_edge = len(self.edge_ids) > 1
        self.net = None

    def __len__(self):
        return len(self.vid)

    def set_kinds(self, kinds):
        """Sets each vehicle's kind from a {vehicle id: kind} map (vehicles.csv)."""
        self.kind = [kinds.get(i, "") for i in self.ids]
        self.is_chv = np.array([t == "CHV" or k == "chv" for t, k in zip(self.types, self.kind)],
                               dtype=bool)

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
            human = np.array([k in ("thv", "chv") for k in self.kind], dtype=bool)
            if len(human):
                c[still & human[v]] = CTRL_BY_NAME["HUMAN"]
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

    def place(self, net=None, what="fcd.xml"):
        """Puts every row on the road (see Network): pos_m becomes the distance along the
        road, lane the track; the FCD's own values stay in lane_pos_m and lane_on_edge, the
        edge (internal lanes merged into the edge they leave) in edge (index into
        edge_ids). Without a network the FCD must use one edge and no internal lane (the
        corridor): positions are then the lane positions, tracks the lane indices."""
        self.lane_pos_m = self.pos_m
        nl = len(self.lane_ids)
        edge = [""] * nl
        idx = np.full(nl, -1, dtype=np.int64)
        track = np.full(nl, -1, dtype=np.int64)
        off = np.zeros(nl)
        scale = np.ones(nl)
        if net is None:
            used = sorted({_lane_edge(n)[0] for n in self.lane_ids if n})
            internal = [e for e in used if e.startswith(":")]
            used = [e for e in used if not e.startswith(":")]
            if len(used) > 1 or internal:
                raise FcdError("%s: the vehicles use %d edge%s (%s%s)%s: placing them along "
                               "the road needs the network (.net.xml), which the run folder's "
                               "config.ini does not lead to (give --net FILE.net.xml)"
                               % (what, len(used), "s" if len(used) > 1 else "",
                                  ", ".join(used[:4]), ", ..." if len(used) > 4 else "",
                                  " and internal lanes" if internal else ""))
            for j, n in enumerate(self.lane_ids):
                edge[j] = _lane_edge(n)[0] if n else ""
                idx[j] = track[j] = lane_index(n)
        else:
            for j, n in enumerate(self.lane_ids):
                if not n:
                    continue
                try:
                    edge[j], idx[j], track[j], off[j], scale[j] = net.place(n)
                except KeyError:
                    raise FcdError("%s: lane %s is not in the network %s (another network "
                                   "than the run's?)" % (what, n, net.path))
        names = sorted(set(e for e in edge if e),
                       key=lambda e: (net.offset.get(e, 0.0) if net else 0.0, e))
        code = {e: i for i, e in enumerate(names)}
        ecode = np.array([code.get(e, -1) for e in edge], dtype=np.int64)
        self.edge_ids = names
        self.net = net
        if len(self):
            c = self.lane_code
            self.edge = ecode[c]
            self.lane_on_edge = idx[c]
            self.lane = track[c]
            self.pos_m = off[c] + scale[c] * self.lane_pos_m
        else:
            self.edge = self.lane_on_edge = np.zeros(0, np.int64)
        self.multi_edge = len(names) > 1
        self._leader = None

    def lane_change_rows(self):
        """Boolean per row: the vehicle is in another lane than at its previous row while on
        the same edge (a lane change, as decided in the Network comment; an edge change
        never is one)."""
        order = np.lexsort((self.step, self.vid))
        out = np.zeros(len(order), dtype=bool)
        if len(order) > 1:
            a, b = order[:-1], order[1:]
            out[b] = ((self.vid[a] == self.vid[b]) & (self.edge[a] == self.edge[b])
                      & (self.lane_on_edge[a] != self.lane_on_edge[b]))
        return out

    def edge_change_rows(self):
        """Boolean per row: the vehicle is on another edge than at its previous row."""
        order = np.lexsort((self.step, self.vid))
        out = np.zeros(len(order), dtype=bool)
        if len(order) > 1:
            a, b = order[:-1], order[1:]
            out[b] = (self.vid[a] == self.vid[b]) & (self.edge[a] != self.edge[b])
        return out


# ---------------------------------------------------------------------------------------
# Road geometry (issue 18 item 3). FCD gives each vehicle's lane id and its position along
# that lane, which starts again from 0 on every edge and internal lane. The viewers need one
# coordinate along the road and one lateral "track" that do not jump at edge boundaries, so
# they are taken from the network (.net.xml), not from x/y: x/y arc length would need a
# common origin per road anyway, bends would shear it, and a sampled FCD (run.fcd_period)
# would cut corners. The net gives exact lengths and the lane-to-lane connections.
#
# - Distance along the road: every normal edge gets an offset [m]; a vehicle on lane L of
#   edge e at lane position p is at offset(e) + p. Offsets are the longest path from the
#   network's sources (edge lengths plus the internal lanes between them), then a backward
#   pass moves a branch that joins later (an on-ramp) forward so that it ends where it
#   joins. On one route this is exactly the distance driven along the route; where routes
#   share edges it is the same coordinate for all of them. An internal lane (":node_i_j")
#   belongs to the edge it leaves (its id never names a figure): its position is mapped
#   linearly onto the stretch between the end of that edge and the start of the next one,
#   so the distance is continuous and never runs backwards across a junction.
# - Track: the lateral slot of a lane, constant along straight-on connections: up_0 ->
#   aux_1 gives up's lanes the track of aux's lane above. track = lane index + shift(edge),
#   the shift taken from the most common toLane - fromLane between two edges, 0 for the
#   rightmost lane of the network. On a one-edge corridor the track is the lane index.
# - Lane change (decided here): a change of lane index while on the same edge (an internal
#   lane counting as the edge it leaves). Following a connection into the next edge is an
#   edge change, never a lane change, even where the lane index (or the track, at a lane
#   drop) differs on the other side: SUMO did not change lanes there, the road did.
# Edges in a cycle (a ring road) keep the offset of the first path that reached them; the
# distance then jumps once per lap.

def _lane_edge(lane_id):
    """(edge id, lane index) of a lane id "<edge>_<index>"."""
    e, _, i = lane_id.rpartition("_")
    try:
        return e, int(i)
    except ValueError:
        return lane_id, -1


class Network:
    """Offsets, tracks and internal-lane spans of a SUMO .net.xml; see the comment above."""

    def __init__(self, path):
        self.path = path
        self.lane_len = {}      # lane id -> length [m]
        self.edge_lanes = {}    # normal edge id -> number of lanes
        self.edge_len = {}      # normal edge id -> length [m] (its longest lane)
        internal = set()
        conns = []              # (from edge, to edge, from lane, to lane, via)
        order = []
        try:
            for _, el in ET.iterparse(path, events=("end",)):
                if el.tag == "lane":
                    self.lane_len[el.get("id")] = float(el.get("length"))
                elif el.tag == "edge":
                    eid = el.get("id")
                    if el.get("function") == "internal" or eid.startswith(":"):
                        internal.add(eid)
                    elif el.get("function") in (None, "normal"):
                        lanes = [ln for ln in el if ln.tag == "lane"]
                        self.edge_lanes[eid] = len(lanes)
                        self.edge_len[eid] = max((float(ln.get("length")) for ln in lanes),
                                                 default=0.0)
                        order.append(eid)
                    el.clear()
                elif el.tag == "connection":
                    conns.append((el.get("from"), el.get("to"), int(el.get("fromLane")),
                                  int(el.get("toLane")), el.get("via")))
        except (ET.ParseError, TypeError, ValueError) as e:
            raise FcdError("%s: not a SUMO network: %s" % (path, e))
        if not self.edge_lanes:
            raise FcdError("%s: not a SUMO network (no <edge> with lanes)" % path)
        # Internal lanes: predecessor and successor lane of each (chains of internal lanes
        # at junctions with internal stops are followed to the normal lanes at both ends).
        pred, nxt_via, nxt_to = {}, {}, {}
        for fe, te, fl, tl, via in conns:
            a, b = "%s_%d" % (fe, fl), "%s_%d" % (te, tl)
            if via:
                pred[via] = a
                nxt_to.setdefault(via, b)
                if a.startswith(":"):
                    nxt_via[a] = via
            elif a.startswith(":"):
                nxt_to.setdefault(a, b)
        self.internal = {}      # internal lane id -> (from lane, to lane, before, total)
        for lane in self.lane_len:
            if not lane.startswith(":"):
                continue
            back, before, seen = lane, 0.0, 0
            while back.startswith(":") and back in pred and seen < 32:
                back = pred[back]
                if back.startswith(":"):
                    before += self.lane_len.get(back, 0.0)
                seen += 1
            fwd, total, seen = lane, before + self.lane_len[lane], 0
            while fwd.startswith(":") and seen < 32 and (fwd in nxt_via or fwd in nxt_to):
                fwd = nxt_via.get(fwd) or nxt_to[fwd]
                if fwd.startswith(":"):
                    total += self.lane_len.get(fwd, 0.0)
                seen += 1
            self.internal[lane] = (back, fwd, before, total)
        # Edge graph between normal edges: length of the internal lanes between them, and
        # the lane index differences of their connections.
        link = {}               # (from edge, to edge) -> [internal length, {diff: count}]
        for fe, te, fl, tl, via in conns:
            if fe.startswith(":") or te not in self.edge_lanes or fe not in self.edge_lanes:
                continue
            ilen = self.internal[via][3] if via in self.internal else 0.0
            lk = link.setdefault((fe, te), [0.0, {}])
            lk[0] = max(lk[0], ilen)
            lk[1][tl - fl] = lk[1].get(tl - fl, 0) + 1
        self.link = link
        succs = {e: [] for e in order}
        preds = {e: [] for e in order}
        for (a, b) in link:
            succs[a].append(b)
            preds[b].append(a)
        topo = self._topo(order, preds, succs)
        off = {}
        for e in topo:
            off[e] = max((off[p] + self.edge_len[p] + link[(p, e)][0]
                          for p in preds[e] if p in off), default=0.0)
        for e in reversed(topo):
            if succs[e]:
                back = min(off[s] - link[(e, s)][0] - self.edge_len[e] for s in succs[e])
                if back > off[e]:
                    off[e] = back
        lo = min(off.values())
        self.offset = {e: v - lo for e, v in off.items()}
        # Tracks: from the edge with the most lanes, across links in both directions.
        shift = {}
        for start in sorted(order, key=lambda e: -self.edge_lanes[e]):
            if start in shift:
                continue
            shift[start] = 0
            todo = [start]
            while todo:
                e = todo.pop()
                for s in succs[e]:
                    if s not in shift:
                        shift[s] = shift[e] - self._mode(link[(e, s)][1])
                        todo.append(s)
                for p in preds[e]:
                    if p not in shift:
                        shift[p] = shift[e] + self._mode(link[(p, e)][1])
                        todo.append(p)
        lo = min(shift.values())
        self.shift = {e: v - lo for e, v in shift.items()}

    @staticmethod
    def _mode(counts):
        return max(sorted(counts), key=lambda d: counts[d])

    @staticmethod
    def _topo(order, preds, succs):
        """Edges in topological order (Kahn); edges left in cycles follow in file order."""
        deg = {e: len(preds[e]) for e in order}
        ready = [e for e in order if deg[e] == 0]
        out, done = [], set()
        while True:
            while ready:
                e = ready.pop(0)
                if e in done:
                    continue
                out.append(e)
                done.add(e)
                for s in succs[e]:
                    deg[s] -= 1
                    if deg[s] == 0:
                        ready.append(s)
            rest = [e for e in order if e not in done]
            if not rest:
                return out
            ready = [rest[0]]

    def place(self, lane_id):
        """Returns (edge, lane index, track, offset [m], scale) of a lane: a vehicle at lane
        position p is at offset + scale p along the road. KeyError when unknown."""
        if lane_id in self.internal:
            back, fwd, before, total = self.internal[lane_id]
            fe, fl = _lane_edge(back)
            te, _ = _lane_edge(fwd)
            if fe not in self.edge_lanes:
                raise KeyError(lane_id)
            start = self.offset[fe] + self.lane_len.get(back, self.edge_len[fe])
            end = self.offset[te] if te in self.offset else start + total
            scale = (end - start) / total if total > 0 and end > start else 1.0
            return fe, fl, self.shift[fe] + fl, start + before * scale, scale
        e, i = _lane_edge(lane_id)
        if e not in self.edge_lanes or lane_id not in self.lane_len:
            raise KeyError(lane_id)
        return e, i, self.shift[e] + i, self.offset[e], 1.0


def net_file(config_path):
    """The .net.xml of a run: [scenario] sumo_cfg's net-file (or a -n / --net-file in
    scenario.sumo_args); None when the config does not name one."""
    if not config_path:
        return None
    cp = configparser.ConfigParser(inline_comment_prefixes=(";",))
    try:
        cp.read(config_path, encoding="utf-8-sig")
        sumo_cfg = cp.get("scenario", "sumo_cfg")
        args = cp.get("scenario", "sumo_args", fallback="none").split()
    except (OSError, configparser.Error, UnicodeDecodeError):
        return None
    for i, a in enumerate(args[:-1]):
        if a in ("-n", "--net-file"):
            return args[i + 1]
    try:
        root = ET.parse(sumo_cfg).getroot()
    except (OSError, ET.ParseError):
        return None
    for el in root.iter("net-file"):
        v = el.get("value", "").strip()
        if v:
            return v if os.path.isabs(v) else os.path.join(os.path.dirname(sumo_cfg), v)
    return None


def run_files(run_dir):
    """Returns (fcd path, config path or None) of a run folder; raises if it has neither
    fcd.xml nor fcd.xml.gz."""
    fcd = run_fcd(run_dir)
    if fcd is None:
        raise FileNotFoundError("%s: no fcd.xml or fcd.xml.gz (was the run made with run.fcd "
                                "= false?)" % run_dir)
    cfg = os.path.join(run_dir, "config.ini")
    return fcd, (cfg if os.path.isfile(cfg) else None)


def vehicle_kinds(run_dir):
    """{vehicle id: kind} from the run's vehicles.csv ({} when absent or unreadable)."""
    import csv
    try:
        with open(os.path.join(run_dir, "vehicles.csv"), newline="", encoding="utf-8") as f:
            return {r["id"]: r["kind"] for r in csv.DictReader(f) if "id" in r and "kind" in r}
    except (OSError, csv.Error, KeyError, UnicodeDecodeError):
        return {}


def type_lengths(config_path):
    """Reads {vType id: length_m} from the SUMO additional and route files named by the
    run's config.ini ([scenario] sumo_cfg: a user's vTypes are often in the route file);
    returns {} when anything is missing."""
    if not config_path:
        return {}
    try:
        cp = configparser.ConfigParser(inline_comment_prefixes=(";",))
        cp.read(config_path, encoding="utf-8-sig")
        sumo_cfg = cp.get("scenario", "sumo_cfg")
        base = os.path.dirname(sumo_cfg)
        root = ET.parse(sumo_cfg).getroot()
        lengths = {}
        for el in list(root.iter("additional-files")) + list(root.iter("route-files")):
            for f in el.get("value", "").split(","):
                f = f.strip()
                if not f:
                    continue
                path = f if os.path.isabs(f) else os.path.join(base, f)
                for _, vt in ET.iterparse(path, events=("end",)):
                    if vt.tag == "vType" and vt.get("length"):
                        lengths[vt.get("id")] = float(vt.get("length"))
                    if vt.tag in ("vehicle", "flow", "trip"):
                        vt.clear()
        return lengths
    except (OSError, configparser.Error, ET.ParseError, ValueError):
        return {}


def load_run(run_dir, force_general=False, net_path=None):
    """Reads a run folder's FCD (fcd.xml or fcd.xml.gz) with lengths from its scenario, puts
    the rows on the road (the network from net_path, else the one the run's config.ini
    names; none needed for a one-edge FCD) and fills missing modes."""
    fcd_path, cfg = run_files(run_dir)
    f = Fcd(fcd_path, force_general)
    f.set_lengths(type_lengths(cfg))
    f.set_kinds(vehicle_kinds(run_dir))
    path = net_path or net_file(cfg)
    if net_path is None and path is not None and not os.path.isfile(path) \
            and not f.multi_edge and not any(n.startswith(":") for n in f.lane_ids):
        path = None  # a one-edge FCD does not need the network (e.g. a copied run folder)
    if path is not None and not os.path.isfile(path):
        raise FcdError("%s: no network %s (named by %s)" % (fcd_path, path,
                                                            "--net" if net_path else cfg))
    f.place(Network(path) if path else None, fcd_path)
    f.fill_ctrl()
    return f
