"""cavplatoon: a Python binding (ctypes, standard library only) over libcavplatoon's C API.

The controller is everything `cavplatoon run` does except talking to SUMO (see
src/cavplatoon.h and docs/API.md): a client owns the simulation (its own libsumo or TraCI
loop) and, every step, hands the controller the state of every vehicle present and applies
the commands it gets back. tools/examples/python_loop.py is a complete client.

    import cavplatoon
    with cavplatoon.Controller("configs/default.ini", set=["run.duration_s=60"]) as c:
        fleet = c.fleet()                # what to insert (lane leaders and the fleet)
        cmds = c.step(t_s, world)        # world: VehicleState objects (or tuples)
        handle, cmds = c.depart(t_s, vid, vtype)
        ...
        c.finish(t_s, steps, refused)
        summary = c.summary()            # summary.json's content as a dict

Finding the library: $CAVPLATOON_LIB (a path to libcavplatoon.so), else the path recorded
at build or install time (_libpath.py, written by CMake beside the package copy it
installs), else libcavplatoon.so next to this package, else the dynamic loader's own
search (ldconfig, LD_LIBRARY_PATH), else the source tree's build/ folder.

Errors: every failing call raises Error (or a subclass by status) carrying the library's
own message and status; a closed controller raises ClosedError. No numpy needed.
Threading: as the C API, a Controller must be used by one thread at a time.
"""

import ctypes
import ctypes.util
import json
import os
import struct

__all__ = [
    "API_VERSION", "ID_MAX", "Role", "Mode", "Verdict", "Cmd", "Error",
    "InvalidArgumentError", "ConfigError",
    "NotFoundError", "StateError", "RangeError", "ClosedError", "VehicleInit",
    "VehicleState", "Command", "Collision", "Controller", "library_path", "status_name",
    "mode_name", "svis_param_name",
]

API_VERSION = 1
ID_MAX = 64


class Role:
    """cp_role: who drives a vehicle. DEFAULT: the controller decides as `run` does (with
    traffic.source = routes: the [vtypes] mapping, our own vTypes' rules, or drawn with the
    shares); DRAW: drawn with the traffic shares at entry."""
    DEFAULT = -1
    THV, CHV, AV, CAV, CAVU, CAVU_LC, DRAW, LEAD = range(8)


class Mode:
    """cp_mode: control modes (FCD parameter ctrl)."""
    ACC, CACC, CACCU, HUMAN, LEAD = range(5)


class Verdict:
    """cp_svis_verdict."""
    UNKNOWN, CONNECTED, UNCONNECTED = range(3)


class Cmd:
    """cp_command_flags, applied in this order (a vType switch replaces a vehicle's own
    length or headway)."""
    TYPE = 1 << 0
    TYPE_IF_DEFINED = 1 << 1
    LENGTH = 1 << 2
    TAKE_CONTROL = 1 << 3
    FREEZE_LANES = 1 << 4
    TAU = 1 << 5
    MODE = 1 << 6
    SVIS = 1 << 7
    LANE = 1 << 8
    SPEED = 1 << 9
    OWN_LANE_CHANGES = 1 << 10  # lane-change mode 1621, right after TAKE_CONTROL


# Status codes (cavplatoon.h CP_STATUS_LIST).
OK, ERR, EINVAL, ENOMEM, ENOTFOUND, ESTATE, ESUMO, ESUMO_FATAL, EIO, ERANGE, EINTR = (
    0, -1, -2, -3, -4, -5, -6, -7, -8, -9, -10)


class Error(Exception):
    """A failed call: .status (negative CP_E* code), .status_name and the library's message
    (str(e))."""

    def __init__(self, status, message):
        self.status = status
        self.status_name = status_name(status) if _lib is not None else str(status)
        self.message = message or self.status_name
        super().__init__(self.message)


class InvalidArgumentError(Error, ValueError):
    """CP_EINVAL: a bad argument (a NaN in the world state, a network that cannot hold the
    fleet, a [vtypes] id the scenario lacks)."""


class ConfigError(InvalidArgumentError):
    """Controller() refused the configuration (file, override, an input file it names):
    the message has file:line where a file is at fault."""


class NotFoundError(Error, KeyError):
    """CP_ENOTFOUND, e.g. an unknown configuration key."""

    def __str__(self):  # KeyError would quote the message
        return self.message


class StateError(Error):
    """CP_ESTATE: a call out of order (a step after finish, a summary before it)."""


class RangeError(Error):
    """CP_ERANGE: more vehicles than the configuration allows, an id too long."""


class ClosedError(Error):
    """A call on a Controller after close()."""


_BY_STATUS = {EINVAL: InvalidArgumentError, ENOTFOUND: NotFoundError,
              ESTATE: StateError, ERANGE: RangeError}


# ---- the C structures (field by field as in cavplatoon.h; tests/ttest_python_binding.py
# compares sizes and offsets with the C compiler's) ----

_Id = ctypes.c_char * ID_MAX


class _VehicleInit(ctypes.Structure):
    _fields_ = [("handle", ctypes.c_int), ("id", _Id), ("type", _Id), ("route", _Id),
                ("role", ctypes.c_int), ("lane_index", ctypes.c_int),
                ("pos_m", ctypes.c_double), ("v_mps", ctypes.c_double)]


class _VehicleState(ctypes.Structure):
    _fields_ = [("id", _Id), ("lane", _Id), ("lane_index", ctypes.c_int),
                ("lane_pos_m", ctypes.c_double), ("x_m", ctypes.c_double),
                ("y_m", ctypes.c_double), ("v_mps", ctypes.c_double),
                ("a_mps2", ctypes.c_double), ("length_m", ctypes.c_double),
                ("has_leader", ctypes.c_int), ("leader", _Id), ("gap_m", ctypes.c_double)]


class _Departure(ctypes.Structure):
    _fields_ = [("id", ctypes.c_char_p), ("type", ctypes.c_char_p),
                ("length_m", ctypes.c_double), ("role", ctypes.c_int),
                ("type_tau_s", ctypes.c_double), ("type_min_gap_m", ctypes.c_double)]


class _Collision(ctypes.Structure):
    _fields_ = [("collider", _Id), ("victim", _Id), ("lane", _Id), ("pos_m", ctypes.c_double),
                ("collider_v_mps", ctypes.c_double), ("victim_v_mps", ctypes.c_double)]


class _Command(ctypes.Structure):
    _fields_ = [("id", _Id), ("handle", ctypes.c_int), ("flags", ctypes.c_uint),
                ("type", _Id), ("length_m", ctypes.c_double), ("tau_s", ctypes.c_double),
                ("mode", ctypes.c_int), ("mode_name", ctypes.c_char * 16),
                ("rgba", ctypes.c_int * 4), ("svis_changed", ctypes.c_uint),
                ("svis", ctypes.c_int * 4), ("svis_name", (ctypes.c_char * 16) * 4),
                ("lane_index", ctypes.c_int), ("lane_hold_s", ctypes.c_double),
                ("v_mps", ctypes.c_double)]


def _struct_format(cls):
    """A struct module format with the ctypes layout of cls (fields by offset, the padding
    as pad bytes): one pack_into/unpack_from per vehicle instead of a ctypes attribute
    access per field, the hot path of step()."""
    codes = {ctypes.c_int: "i", ctypes.c_uint: "I", ctypes.c_double: "d"}
    fmt, at = "=", 0
    for name, ctype in cls._fields_:
        off = getattr(cls, name).offset
        if off > at:
            fmt += "%dx" % (off - at)
        if ctype in codes:
            fmt += codes[ctype]
        elif issubclass(ctype, ctypes.Array) and ctype._type_ is ctypes.c_char:
            fmt += "%ds" % ctypes.sizeof(ctype)
        elif issubclass(ctype, ctypes.Array) and ctype._type_ is ctypes.c_int:
            fmt += "%di" % ctype._length_
        elif issubclass(ctype, ctypes.Array) and issubclass(ctype._type_, ctypes.Array):
            fmt += "".join("%ds" % ctypes.sizeof(ctype._type_) for _ in range(ctype._length_))
        else:
            raise TypeError(name)
        at = off + ctypes.sizeof(ctype)
    if ctypes.sizeof(cls) > at:
        fmt += "%dx" % (ctypes.sizeof(cls) - at)
    st = struct.Struct(fmt)
    assert st.size == ctypes.sizeof(cls), cls
    return st


_STATE_FMT = _struct_format(_VehicleState)
_COMMAND_FMT = _struct_format(_Command)

STRUCTS = {"cp_vehicle_init": _VehicleInit, "cp_vehicle_state": _VehicleState,
           "cp_departure": _Departure, "cp_collision_info": _Collision,
           "cp_command": _Command}


# ---- the Python side's values ----

class VehicleInit:
    """A vehicle the configuration inserts: handle, id, type, route, role, lane_index,
    pos_m, v_mps."""
    __slots__ = ("handle", "id", "type", "route", "role", "lane_index", "pos_m", "v_mps")

    def __init__(self, s):
        self.handle = s.handle
        self.id = s.id.decode()
        self.type = s.type.decode()
        self.route = s.route.decode()
        self.role = s.role
        self.lane_index = s.lane_index
        self.pos_m = s.pos_m
        self.v_mps = s.v_mps

    def __repr__(self):
        return "VehicleInit(%s)" % ", ".join("%s=%r" % (k, getattr(self, k))
                                               for k in self.__slots__)


class VehicleState:
    """One vehicle at the current step (conventions of cavplatoon.h: front bumper, gap_m
    bumper to bumper, has_leader false and gap_m ignored without a leader)."""
    __slots__ = ("id", "lane", "lane_index", "lane_pos_m", "x_m", "y_m", "v_mps", "a_mps2",
                 "length_m", "has_leader", "leader", "gap_m")

    def __init__(self, id, lane, lane_index, lane_pos_m, x_m, y_m, v_mps, a_mps2, length_m,
                 has_leader=False, leader="", gap_m=0.0):
        self.id, self.lane, self.lane_index = id, lane, lane_index
        self.lane_pos_m, self.x_m, self.y_m = lane_pos_m, x_m, y_m
        self.v_mps, self.a_mps2, self.length_m = v_mps, a_mps2, length_m
        self.has_leader, self.leader, self.gap_m = has_leader, leader, gap_m

    def __iter__(self):
        return (getattr(self, k) for k in self.__slots__)


class Command:
    """What the controller asks of the simulation for one vehicle this step. flags holds
    Cmd bits; the fields a flag names are meaningful only with that flag:
      TYPE type (TYPE_IF_DEFINED: only if the scenario defines it), LENGTH length_m,
      TAKE_CONTROL (speed mode 0, lane-change mode 512), OWN_LANE_CHANGES (then lane-change
      mode 1621, SUMO's default), FREEZE_LANES (lane-change mode 0),
      TAU tau_s, MODE mode, mode_name, rgba, SVIS svis_params (FCD parameter -> verdict
      name), LANE lane_index, lane_hold_s, SPEED v_mps."""
    __slots__ = ("id", "handle", "flags", "type", "length_m", "tau_s", "mode", "mode_name",
                 "rgba", "svis", "svis_params", "lane_index", "lane_hold_s", "v_mps")

    def __init__(self, raw):
        """raw: cp_command's fields as _COMMAND_FMT unpacks them."""
        (vid, self.handle, f, vtype, self.length_m, self.tau_s, self.mode, mname,
         r, g, b, a, changed, s0, s1, s2, s3, n0, n1, n2, n3, self.lane_index,
         self.lane_hold_s, self.v_mps) = raw
        self.id = _cstr(vid)
        self.flags = f
        self.type = _cstr(vtype) if f & Cmd.TYPE else ""
        self.mode_name = _cstr(mname) if f & Cmd.MODE else ""
        self.rgba = (r, g, b, a) if f & Cmd.MODE else None
        self.svis = (s0, s1, s2, s3)
        self.svis_params = {}
        if f & Cmd.SVIS:
            for t, name in enumerate((n0, n1, n2, n3)):
                if changed & (1 << t):
                    self.svis_params[_SVIS_PARAMS[t]] = _cstr(name)

    def __repr__(self):
        names = [n for n in ("TYPE", "TYPE_IF_DEFINED", "LENGTH", "TAKE_CONTROL",
                             "OWN_LANE_CHANGES", "FREEZE_LANES", "TAU", "MODE", "SVIS", "LANE",
                             "SPEED")
                 if self.flags & getattr(Cmd, n)]
        return "Command(id=%r, flags=%s, v_mps=%r)" % (self.id, "|".join(names), self.v_mps)


def _cstr(b):
    """A NUL-terminated char array's text."""
    i = b.find(b"\0")
    return (b if i < 0 else b[:i]).decode()


class Collision:
    """A collision the simulation detected (libsumo's Simulation.getCollisions entries have
    the same fields: collider, victim, lane, pos, colliderSpeed, victimSpeed)."""
    __slots__ = ("collider", "victim", "lane", "pos_m", "collider_v_mps", "victim_v_mps")

    def __init__(self, collider, victim, lane, pos_m, collider_v_mps, victim_v_mps):
        self.collider, self.victim, self.lane = collider, victim, lane
        self.pos_m, self.collider_v_mps, self.victim_v_mps = pos_m, collider_v_mps, victim_v_mps


# ---- the library ----

_HERE = os.path.dirname(os.path.abspath(__file__))
_lib = None
_lib_path = None
_SVIS_PARAMS = ()


def _candidates():
    env = os.environ.get("CAVPLATOON_LIB")
    if env:
        yield env
        return  # an explicit choice: no fallback that would hide a wrong path
    try:
        from . import _libpath  # written by CMake (build copy, install)
        yield _libpath.LIBRARY
    except ImportError:
        pass
    yield os.path.join(_HERE, "libcavplatoon.so")
    found = ctypes.util.find_library("cavplatoon")
    if found:
        yield found
    yield os.path.join(os.path.dirname(os.path.dirname(_HERE)), "build", "libcavplatoon.so")


def _load():
    global _lib, _lib_path
    tried = []
    for path in _candidates():
        if os.sep in path and not os.path.exists(path):
            tried.append(path)
            continue
        try:
            lib = ctypes.CDLL(path)
        except OSError as e:
            tried.append("%s (%s)" % (path, e))
            continue
        _lib, _lib_path = lib, path
        break
    else:
        raise ImportError("cavplatoon: libcavplatoon.so not found (tried %s); set "
                          "CAVPLATOON_LIB to its path" % ", ".join(tried))
    _declare(_lib)
    global _SVIS_PARAMS
    _SVIS_PARAMS = tuple(svis_param_name(t) for t in range(4))
    v = _lib.cp_api_version()
    if v != API_VERSION:
        raise ImportError("cavplatoon: %s has API version %d, this binding is for %d"
                          % (_lib_path, v, API_VERSION))


def _declare(lib):
    P = ctypes.POINTER
    c_int, c_size, c_char_p, c_double = ctypes.c_int, ctypes.c_size_t, ctypes.c_char_p, \
        ctypes.c_double
    vp = ctypes.c_void_p
    sig = {
        "cp_controller_create": (c_int, [P(vp), c_char_p, P(c_char_p), c_size, c_char_p,
                                         c_char_p, c_size]),
        "cp_controller_destroy": (None, [vp]),
        "cp_controller_errmsg": (c_char_p, [vp]),
        "cp_status_name": (c_char_p, [c_int]),
        "cp_api_version": (c_int, []),
        "cp_controller_config_get": (c_int, [vp, c_char_p, c_char_p, c_size, P(c_size)]),
        "cp_controller_sumo_seed": (c_int, [vp, P(ctypes.c_ulonglong)]),
        "cp_controller_fleet": (c_int, [vp, P(_VehicleInit), c_size, P(c_size)]),
        "cp_controller_check_network": (c_int, [vp, c_char_p, c_int, P(c_double)]),
        "cp_controller_check_vtypes": (c_int, [vp, P(_Id), c_size]),
        "cp_controller_step": (c_int, [vp, c_double, P(_VehicleState), c_size, P(_Command),
                                       c_size, P(c_size)]),
        "cp_controller_depart": (c_int, [vp, c_double, P(_Departure), P(_Command), c_size,
                                         P(c_size), P(c_int)]),
        "cp_controller_arrive": (c_int, [vp, c_char_p]),
        "cp_controller_collisions": (c_int, [vp, c_double, P(_Collision), c_size]),
        "cp_controller_teleported": (c_int, [vp, c_double, c_char_p]),
        "cp_controller_fault": (c_int, [vp, c_double, P(c_int), c_char_p, c_size]),
        "cp_controller_finish": (c_int, [vp, c_double, ctypes.c_long, c_int, c_int]),
        "cp_controller_set_simulator": (c_int, [vp, c_char_p]),
        "cp_controller_summary_json": (c_int, [vp, c_char_p, c_size, P(c_size)]),
        "cp_mode_name": (c_char_p, [c_int]),
        "cp_svis_param_name": (c_char_p, [c_int]),
    }
    for name, (res, args) in sig.items():
        f = getattr(lib, name)
        f.restype, f.argtypes = res, args


def library_path():
    """The path of the libcavplatoon.so this binding loaded."""
    return _lib_path


def status_name(status):
    """The library's name of a status code ("ok", "buffer too small", ...)."""
    return _lib.cp_status_name(status).decode()


def mode_name(mode):
    """"ACC", "CACC", "CACCu", "HUMAN", "LEAD"; None for another value."""
    n = _lib.cp_mode_name(mode)
    return n.decode() if n is not None else None


def svis_param_name(t):
    """FCD parameter of SVIS target t ("svis_front", ...); None for another value."""
    n = _lib.cp_svis_param_name(t)
    return n.decode() if n is not None else None


def _b(s):
    if isinstance(s, bytes):
        return s
    return str(s).encode()


def _commands(arr, n):
    mem = memoryview(arr).cast("B")
    unpack, size = _COMMAND_FMT.unpack_from, _COMMAND_FMT.size
    return [Command(unpack(mem, i * size)) for i in range(n)]


# ---- the controller ----

class Controller:
    """One controller (cp_controller): create it from a configuration file (None: the
    built-in defaults) and "section.key=value" overrides, exactly as `cavplatoon run CONFIG
    --set ...`; out_dir (an existing folder) receives svis_events.csv, lc_blocked.csv and
    vehicles.csv, None writes no file. Close it with close() or a with block."""

    def __init__(self, config=None, set=(), out_dir=None):
        self._c = None
        sets = [_b(s) for s in set]
        arr = (ctypes.c_char_p * max(len(sets), 1))(*sets)
        msg = ctypes.create_string_buffer(1024)
        h = ctypes.c_void_p()
        rc = _lib.cp_controller_create(
            ctypes.byref(h), _b(config) if config is not None else None, arr, len(sets),
            _b(out_dir) if out_dir is not None else None, msg, len(msg))
        if rc != OK:
            # a bad file, key or value, or an input file it names that is missing or bad
            cls = ConfigError if rc in (EINVAL, ENOTFOUND, EIO, ERR) else Error
            raise cls(rc, msg.value.decode(errors="replace"))
        self._c = h
        self._world = None  # reusable buffers, grown on demand
        self._world_cap = 0
        self._cmds = None
        self._cmds_cap = 0
        self._dep_cmds = (_Command * 4)()
        self._n = ctypes.c_size_t()
        self._bytes = {}
        self._remove = ctypes.c_int()
        self._remove_id = ctypes.create_string_buffer(ID_MAX)

    # -- lifecycle --

    def close(self):
        """Frees the controller (and closes its files); later calls raise ClosedError."""
        if self._c is not None:
            _lib.cp_controller_destroy(self._c)
            self._c = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass

    @property
    def closed(self):
        return self._c is None

    def _h(self):
        if self._c is None:
            raise ClosedError(ESTATE, "controller is closed")
        return self._c

    def _check(self, rc):
        if rc != OK:
            msg = _lib.cp_controller_errmsg(self._c)
            raise _BY_STATUS.get(rc, Error)(rc, msg.decode(errors="replace") if msg else "")

    # -- configuration --

    def config(self, key):
        """The value of a configuration key as text ("run.step_s" -> "0.1"), as `cavplatoon
        config` prints it. NotFoundError for an unknown key."""
        h = self._h()
        need = ctypes.c_size_t()
        buf = ctypes.create_string_buffer(256)
        rc = _lib.cp_controller_config_get(h, _b(key), buf, len(buf), ctypes.byref(need))
        if rc == ERANGE:
            buf = ctypes.create_string_buffer(need.value)
            rc = _lib.cp_controller_config_get(h, _b(key), buf, len(buf), ctypes.byref(need))
        self._check(rc)
        return buf.value.decode()

    def config_float(self, key):
        return float(self.config(key))

    def sumo_seed(self):
        """The seed to give SUMO (--seed), derived from traffic.seed as `run` does."""
        s = ctypes.c_ulonglong()
        self._check(_lib.cp_controller_sumo_seed(self._h(), ctypes.byref(s)))
        return s.value

    # -- the fleet --

    def fleet(self):
        """The vehicles to insert before the first step, in `run`'s order (a list of
        VehicleInit; empty with traffic.source = routes)."""
        h = self._h()
        n = ctypes.c_size_t()
        rc = _lib.cp_controller_fleet(h, None, 0, ctypes.byref(n))
        if rc not in (OK, ERANGE):
            self._check(rc)
        buf = (_VehicleInit * max(n.value, 1))()
        self._check(_lib.cp_controller_fleet(h, buf, n.value, ctypes.byref(n)))
        return [VehicleInit(buf[i]) for i in range(n.value)]

    def check_network(self, edge, lane_lengths_m):
        """Checks that the route's first edge (its lanes' lengths) holds the fleet; raises
        InvalidArgumentError with the reason otherwise."""
        arr = (ctypes.c_double * max(len(lane_lengths_m), 1))(*lane_lengths_m)
        self._check(_lib.cp_controller_check_network(self._h(), _b(edge), len(lane_lengths_m),
                                                     arr))

    # -- one step --

    def _world_buffer(self, n):
        if n > self._world_cap:
            self._world_cap = max(n, 2 * self._world_cap, 64)
            self._world = (_VehicleState * self._world_cap)()
            self._world_mem = memoryview(self._world).cast("B")
        return self._world

    def step(self, t_s, world):
        """One tick at time t_s (the simulation time after the last step) with the state of
        every vehicle present: VehicleState objects or sequences in VehicleState's field
        order. Returns the commands of this tick (a list of Command) to apply before
        stepping."""
        h = self._h()
        n = len(world)
        buf = self._world_buffer(n)
        pack, size = _STATE_FMT.pack_into, _STATE_FMT.size
        mem = self._world_mem
        get, enc = self._bytes.get, self._encode  # ids, lanes: encoded and checked once
        i = 0
        try:
            for i, v in enumerate(world):
                (vid, lane, li, pos, x, y, sp, a, ln, hl, ld, gap) = v
                bid = get(vid) or enc(vid)
                blane = get(lane) or enc(lane)
                if hl:
                    pack(mem, i * size, bid, blane, li, pos, x, y, sp, a, ln, 1,
                         get(ld) or enc(ld), gap)
                else:
                    pack(mem, i * size, bid, blane, li, pos, x, y, sp, a, ln, 0, b"", 0.0)
        except (struct.error, ValueError, TypeError, AttributeError) as e:
            raise InvalidArgumentError(EINVAL, "world state %d: %s" % (i, e))
        return self._step_buffer(h, t_s, buf, n)

    def _encode(self, text):
        """text as the NUL-terminated bytes of a CP_ID_MAX field, remembered (the cache is
        dropped when it grows past 100,000 strings: a long run of route-file vehicles)."""
        b = text.encode()
        if len(b) >= ID_MAX:
            raise RangeError(ERANGE, "an id of %d bytes or more: %r" % (ID_MAX, text))
        if len(self._bytes) >= 100000:
            self._bytes.clear()
        self._bytes[text] = b
        return b

    def _step_buffer(self, h, t_s, buf, n):
        if self._cmds is None:
            self._cmds_cap = max(n, 64)
            self._cmds = (_Command * self._cmds_cap)()
        nc = self._n
        rc = _lib.cp_controller_step(h, t_s, buf, n, self._cmds, self._cmds_cap,
                                     ctypes.byref(nc))
        if rc == ERANGE and nc.value > self._cmds_cap:
            self._cmds_cap = nc.value * 2
            self._cmds = (_Command * self._cmds_cap)()
            rc = _lib.cp_controller_step(h, t_s, buf, n, self._cmds, self._cmds_cap,
                                         ctypes.byref(nc))
        self._check(rc)
        return _commands(self._cmds, nc.value)

    def check_vtypes(self, types):
        """traffic.source = routes, before the first step: the vType ids the scenario
        defines (VehicleType.getIDList()); InvalidArgumentError naming one that [vtypes]
        does not cover (or a [vtypes] id the scenario lacks)."""
        arr = (_Id * max(len(types), 1))()
        for i, t in enumerate(types):
            b = _b(t)
            if len(b) >= ID_MAX:
                raise RangeError(ERANGE, "vType id of %d bytes or more: %r" % (ID_MAX, t))
            arr[i].value = b
        self._check(_lib.cp_controller_check_vtypes(self._h(), arr, len(types)))

    def depart(self, t_s, vid, vtype="", length_m=0.0, role=Role.DEFAULT, type_tau_s=0.0,
               type_min_gap_m=0.0):
        """A vehicle entered the simulation in the last step (t_s: the time after it).
        For a vehicle of the client's route files (traffic.source = routes): vtype (its
        vType as the simulation reports it), length_m (a measured length to give it, 0 =
        its vType's), type_tau_s and type_min_gap_m (its vType's tau and minGap, the
        spacing policy of a user's vType's humans); role a Role when the client decides.
        Returns (handle, commands that configure it); handle -1 and no command for a vehicle
        the controller does not drive."""
        d = _Departure(_b(vid), _b(vtype), float(length_m), int(role), float(type_tau_s),
                       float(type_min_gap_m))
        nc = ctypes.c_size_t()
        handle = ctypes.c_int(-1)
        self._check(_lib.cp_controller_depart(self._h(), t_s, ctypes.byref(d), self._dep_cmds,
                                              len(self._dep_cmds), ctypes.byref(nc),
                                              ctypes.byref(handle)))
        return handle.value, _commands(self._dep_cmds, nc.value)

    def arrive(self, vid):
        """A vehicle left the simulation (arrived or removed)."""
        self._check(_lib.cp_controller_arrive(self._h(), _b(vid)))

    def collisions(self, t_s, collisions):
        """The collisions the simulation detected in the last step: Collision objects, or
        libsumo/TraCI collision objects (collider, victim, lane, pos, colliderSpeed,
        victimSpeed)."""
        n = len(collisions)
        arr = (_Collision * max(n, 1))()
        for i, c in enumerate(collisions):
            if isinstance(c, Collision):
                vals = (c.collider, c.victim, c.lane, c.pos_m, c.collider_v_mps, c.victim_v_mps)
            else:
                vals = (c.collider, c.victim, c.lane, c.pos, c.colliderSpeed, c.victimSpeed)
            arr[i].collider, arr[i].victim, arr[i].lane = (_b(x)[:ID_MAX - 1] for x in vals[:3])
            arr[i].pos_m, arr[i].collider_v_mps, arr[i].victim_v_mps = vals[3:]
        self._check(_lib.cp_controller_collisions(self._h(), t_s, arr, n))

    def teleported(self, t_s, vid):
        """A vehicle started to teleport in the last step."""
        self._check(_lib.cp_controller_teleported(self._h(), t_s, _b(vid)))

    def fault(self, t_s):
        """The vehicle [faults] asks to remove now (once), or None."""
        remove, buf = self._remove, self._remove_id
        self._check(_lib.cp_controller_fault(self._h(), t_s, ctypes.byref(remove), buf,
                                             ID_MAX))
        return buf.value.decode() if remove.value else None

    # -- the end --

    def set_simulator(self, version):
        """Tells the summary which simulator ran ("SUMO 1.15.0")."""
        self._check(_lib.cp_controller_set_simulator(self._h(), _b(version)))

    def finish(self, sim_time_s, steps, insertion_refused=0, interrupted=False):
        """Ends the run (writes vehicles.csv into out_dir); later steps raise StateError."""
        self._check(_lib.cp_controller_finish(self._h(), float(sim_time_s), int(steps),
                                              int(insertion_refused), 1 if interrupted else 0))

    def summary_json(self):
        """summary.json's content as text (after finish)."""
        h = self._h()
        need = ctypes.c_size_t()
        rc = _lib.cp_controller_summary_json(h, None, 0, ctypes.byref(need))
        if rc not in (OK, ERANGE):
            self._check(rc)
        buf = ctypes.create_string_buffer(max(need.value, 1))
        self._check(_lib.cp_controller_summary_json(h, buf, len(buf), ctypes.byref(need)))
        return buf.value.decode()

    def summary(self):
        """summary.json's content as a dict (after finish)."""
        return json.loads(self.summary_json())


_load()
