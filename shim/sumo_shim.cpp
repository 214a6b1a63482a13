/*
** sumo_shim.cpp: the one translation unit that includes SUMO (see sumo_shim.h).
**
** Built twice: against libsumo (in-process) and, with SV_USE_LIBTRACI, against libtraci
** (TraCI over a socket to a sumo or sumo-gui it starts). Both have the same API, so only the
** namespace differs. Every extern "C" body runs inside sv_guard(), which turns exceptions
** into status codes.
*/
#include "sumo_shim.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>
#include <unordered_map>
#include <vector>

#include <unistd.h>

#ifdef SV_USE_LIBTRACI
#include <libsumo/libtraci.h>
namespace lib = libtraci;
#else
#include <libsumo/libsumo.h>
namespace lib = libsumo;
#endif

namespace {

/* What the shim keeps per vehicle, from its departure (or its sv_bind) to its arrival. */
struct veh_rec {
    std::string id;
    /* facts that do not change while it drives: read once, again after setType/setLength */
    bool static_ok = false;
    std::string type;
    double length_m = 0.0;
    double min_gap_m = 0.0;
    int user = -1;         /* sv_bind */
    bool want_pos = false; /* sv_bind */
    bool live = false;     /* departed, not arrived or removed */
    std::string lane;      /* lane id at the last snapshot, and its key */
    int lane_key = -1;
    long seen = -1;        /* sv_sim.lists when a lane's vehicle list last named it */
    long snap_step = -1;   /* sv_sim.steps at its last snapshot, with the speed then */
    double snap_v = 0.0;
    double snap_a = 0.0;
};

} // namespace

struct sv_sim {
    int dead;
    char msg[512];
    /* every vehicle the shim knows, by id (node-based: the pointers below stay valid) */
    std::unordered_map<std::string, veh_rec> recs;
    std::vector<veh_rec *> live;      /* in the network, in departure order */
    std::vector<veh_rec *> snap;      /* entry k of the last snapshot */
    std::vector<std::string> departed, arrived; /* of the last step */
    std::unordered_map<std::string, int> lane_keys; /* lane id -> key */
    std::vector<int> lane_index;                     /* key -> lane index */
    std::vector<int> lane_edge;                      /* key -> edge key */
    std::unordered_map<std::string, int> edge_keys;  /* edge part of a lane id -> key */
    bool strings;     /* the last snapshot was taken with strings */
    std::vector<std::string> net_lanes; /* every lane of the network (read once) */
    bool net_lanes_read = false;
    long lists = 0;   /* snapshots that read the lanes' vehicle lists */
    bool check;       /* CP_SHIM_CHECK=1: every snapshot also read the plain way, compared */
    long steps;       /* sv_step calls */
    double ts;        /* SUMO's step length TS [s] (Simulation::getDeltaT) */
};

static bool g_open = false; /* libsumo is one instance per process */

static void sv_msg(sv_sim *s, const char *text) {
    std::snprintf(s->msg, sizeof s->msg, "%s", text);
}

template <class F> static int sv_guard(sv_sim *s, F &&body) noexcept {
    if (s == nullptr) {
        return CP_EINVAL;
    }
    if (s->dead) {
        return CP_ESUMO_FATAL;
    }
    try {
        return body();
    } catch (const libsumo::TraCIException &e) {
        sv_msg(s, e.what());
        return CP_ESUMO;
    } catch (const libsumo::FatalTraCIError &e) {
        sv_msg(s, e.what());
        s->dead = 1;
        return CP_ESUMO_FATAL;
    } catch (const std::bad_alloc &) {
        sv_msg(s, "out of memory");
        return CP_ENOMEM;
    } catch (const std::exception &e) {
        /* libsumo reports a broken simulation (ProcessError) as a plain exception */
        sv_msg(s, e.what());
        s->dead = 1;
        return CP_ESUMO_FATAL;
    } catch (...) {
        sv_msg(s, "unknown exception from SUMO");
        s->dead = 1;
        return CP_ESUMO_FATAL;
    }
}

static int copy_id(char *dst, const std::string &src) {
    if (src.size() >= SV_ID_MAX) {
        return CP_ERANGE;
    }
    std::memcpy(dst, src.c_str(), src.size() + 1);
    return CP_OK;
}

static int copy_ids(const std::vector<std::string> &v, char (*ids)[SV_ID_MAX], size_t cap,
                    size_t *n) {
    *n = v.size();
    for (size_t i = 0; i < v.size() && i < cap; i++) {
        if (copy_id(ids[i], v[i]) != CP_OK) {
            return CP_ERANGE;
        }
    }
    return v.size() > cap ? CP_ERANGE : CP_OK;
}

/* The static facts of r, read when missing. */
static const veh_rec &with_static(veh_rec &r) {
    if (!r.static_ok) {
        r.type = lib::Vehicle::getTypeID(r.id);
        r.length_m = lib::Vehicle::getLength(r.id);
        r.min_gap_m = lib::Vehicle::getMinGap(r.id);
        r.static_ok = true;
    }
    return r;
}

static veh_rec &rec_of(sv_sim *s, const std::string &id) {
    auto it = s->recs.find(id);
    if (it != s->recs.end()) {
        return it->second;
    }
    veh_rec &r = s->recs[id];
    r.id = id;
    return r;
}

/* Takes r out of the live list (arrived or removed). */
static void unlive(sv_sim *s, veh_rec &r) {
    if (!r.live) {
        return;
    }
    r.live = false;
    for (size_t i = 0; i < s->live.size(); i++) {
        if (s->live[i] == &r) {
            s->live.erase(s->live.begin() + (long)i);
            break;
        }
    }
}

/* The key of a lane id, and its index read once (a lane's index is the lane's, not the
** vehicle's: getLaneIndex is getLane()->getIndex(), as getLaneID is getLane()->getID()). */
static int lane_key_of(sv_sim *s, const std::string &lane, const std::string &veh_id) {
    auto it = s->lane_keys.find(lane);
    if (it != s->lane_keys.end()) {
        return it->second;
    }
    int key = (int)s->lane_index.size();
    s->lane_index.push_back(lib::Vehicle::getLaneIndex(veh_id));
    /* the edge as cavplatoon.h's edge_key: the id without "_<index>" (whole when empty) */
    size_t u = lane.rfind('_');
    std::string edge = u == std::string::npos || u == 0 ? lane : lane.substr(0, u);
    auto e = s->edge_keys.emplace(edge, (int)s->edge_keys.size()).first;
    s->lane_edge.push_back(e->second);
    s->lane_keys.emplace(lane, key);
    return key;
}

extern "C" {

int sv_open(sv_sim **out, int argc, const char *const *argv, cp_diag *d) {
    *out = nullptr;
    if (g_open) {
        return cp_diag_set(d, CP_ESTATE, nullptr, 0, "SUMO is already open in this process");
    }
    sv_sim *s = new (std::nothrow) sv_sim();
    if (s == nullptr) {
        return cp_diag_set(d, CP_ENOMEM, nullptr, 0, "out of memory");
    }
    std::vector<std::string> cmd;
#ifndef SV_USE_LIBTRACI
    /* SUMO prints the reason it cannot start ("No option with the name 'bogus-opt'
    ** exists.", "File 'x.net.xml' is not accessible") on stderr and then throws a generic
    ** "Could not parse commandline options." or "Could not load configuration": catch its
    ** stderr while it starts, pass it on, and keep its "Error:" lines for the message.
    ** (libtraci: sumo-gui is another process and keeps its own stderr.) */
    std::fflush(stderr);
    FILE *caught = std::tmpfile();
    int saved_stderr = caught != nullptr ? dup(2) : -1;
    if (saved_stderr >= 0 && dup2(fileno(caught), 2) < 0) {
        close(saved_stderr);
        saved_stderr = -1;
    }
#endif
    int rc = sv_guard(s, [&] {
        for (int i = 0; i < argc; i++) {
            cmd.emplace_back(argv[i]);
        }
        lib::Simulation::start(cmd);
        return CP_OK;
    });
    std::string reason;
#ifndef SV_USE_LIBTRACI
    if (saved_stderr >= 0) {
        std::fflush(stderr);
        dup2(saved_stderr, 2);
        close(saved_stderr);
        std::rewind(caught);
        char line[1024];
        bool in_error = false;
        while (std::fgets(line, sizeof line, caught) != nullptr) {
            std::fputs(line, stderr);
            std::string l(line);
            l.erase(l.find_last_not_of("\r\n") + 1);
            if (l.rfind("Error:", 0) == 0) {
                in_error = true;
                l.erase(0, 6);
            } else if (!(in_error && !l.empty() && l[0] == ' ')) {
                in_error = false; /* a warning or other message: not part of the reason */
                continue;
            }
            l.erase(0, l.find_first_not_of(' '));
            if (!l.empty()) {
                reason += (reason.empty() ? "" : " ") + l;
            }
        }
    }
    if (caught != nullptr) {
        std::fclose(caught);
    }
#endif
    if (rc != CP_OK) {
        /* the exception's own text last ("Could not load configuration 'x'"), unless it
        ** is the bare "Process Error" after a reason */
        if (reason.empty()) {
            reason = s->msg;
        } else if (std::strcmp(s->msg, "Process Error") != 0 &&
                   reason.find(s->msg) == std::string::npos) {
            reason += std::string(" ") + s->msg;
        }
        /* SUMO refusing to start is its options or input files (scenario.sumo_cfg and what
        ** it names, scenario.sumo_args) being wrong: bad input, exit 2, not a runtime
        ** failure. With libtraci a start can also fail for want of a display or a
        ** connection, a runtime failure: that build keeps SUMO's status. */
#ifdef SV_USE_LIBTRACI
        int code = rc;
#else
        int code = rc == CP_ENOMEM ? rc : CP_EINVAL;
#endif
        cp_diag_set(d, code, nullptr, 0, "SUMO did not start: %.440s", reason.c_str());
        delete s;
        return code;
    }
    /* vehicles already in the network (a loaded state) never "depart": take them as live */
    rc = sv_guard(s, [&] {
        s->ts = lib::Simulation::getDeltaT();
        const char *chk = std::getenv("CP_SHIM_CHECK");
        s->check = chk != nullptr && std::strcmp(chk, "1") == 0;
        for (const std::string &id : lib::Vehicle::getIDList()) {
            veh_rec &r = rec_of(s, id);
            r.live = true;
            s->live.push_back(&r);
        }
        return CP_OK;
    });
    if (rc != CP_OK) {
        cp_diag_set(d, rc, nullptr, 0, "SUMO: %s", s->msg);
        try {
            lib::Simulation::close();
        } catch (...) {
        }
        delete s;
        return rc;
    }
    g_open = true;
    *out = s;
    return CP_OK;
}

void sv_close(sv_sim *s) {
    if (s == nullptr) {
        return;
    }
    try {
        if (!s->dead) {
            lib::Simulation::close();
        }
    } catch (...) {
        /* closing a broken simulation may throw again; the handle goes anyway */
    }
    g_open = false;
    delete s;
}

const char *sv_errmsg(const sv_sim *s) {
    return s != nullptr ? s->msg : "no simulation";
}

int sv_version(sv_sim *s, char *buf, size_t cap) {
    return sv_guard(s, [&] {
        std::pair<int, std::string> v = lib::Simulation::getVersion();
        std::snprintf(buf, cap, "%s", v.second.c_str());
        return CP_OK;
    });
}

int sv_lib_version(char *buf, size_t cap) {
#ifdef SV_USE_LIBTRACI
    std::snprintf(buf, cap, "SUMO over libtraci");
    return CP_ESTATE;
#else
    try { /* libsumo answers from its build constants, no simulation needed */
        std::snprintf(buf, cap, "%s", lib::Simulation::getVersion().second.c_str());
        return CP_OK;
    } catch (...) {
        std::snprintf(buf, cap, "SUMO");
        return CP_ESUMO;
    }
#endif
}

int sv_step(sv_sim *s) {
    return sv_guard(s, [&] {
        lib::Simulation::step();
        s->steps++;
        /* the live list follows the step's departures and arrivals (kept for sv_departed
        ** and sv_arrived, which would otherwise ask for the same lists) */
        s->departed = lib::Simulation::getDepartedIDList();
        s->arrived = lib::Simulation::getArrivedIDList();
        for (const std::string &id : s->departed) {
            veh_rec &r = rec_of(s, id);
            if (!r.live) {
                r.live = true;
                s->live.push_back(&r);
            }
        }
        for (const std::string &id : s->arrived) {
            auto it = s->recs.find(id);
            if (it != s->recs.end()) {
                unlive(s, it->second);
                s->recs.erase(it);
            }
        }
        s->snap.clear(); /* its entries may be gone */
        return CP_OK;
    });
}

int sv_time(sv_sim *s, double *t_s) {
    return sv_guard(s, [&] {
        *t_s = lib::Simulation::getTime();
        return CP_OK;
    });
}

/* Fills v's leader fields from getLeader. */
static void leader_of(sv_sim *s, const std::string &id, double min_gap_m,
                      double look_ahead_m, sv_vehicle *v, bool strings) {
    std::pair<std::string, double> ld = lib::Vehicle::getLeader(id, look_ahead_m);
    /* getLeader reports the gap minus the ego's minGap, and may return a leader beyond the
    ** requested distance: both are fixed here. */
    double gap = ld.second + min_gap_m;
    if (ld.first.empty() || gap > look_ahead_m || ld.first.size() >= SV_ID_MAX) {
        v->has_leader = 0;
        v->leader[0] = '\0';
        v->leader_user = -1;
        v->gap_m = INFINITY;
    } else {
        v->has_leader = 1;
        v->gap_m = gap;
        auto it = s->recs.find(ld.first);
        v->leader_user = it != s->recs.end() ? it->second.user : -1;
        if (strings) {
            copy_id(v->leader, ld.first);
        } else {
            v->leader[0] = '\0';
        }
    }
}

int sv_leader(sv_sim *s, const char *id, double look_ahead_m, sv_vehicle *v) {
    return sv_guard(s, [&] {
        veh_rec &r = rec_of(s, id);
        leader_of(s, r.id, with_static(r).min_gap_m, look_ahead_m, v, true);
        return CP_OK;
    });
}

int sv_bind(sv_sim *s, const char *id, int user, int want_pos) {
    return sv_guard(s, [&] {
        veh_rec &r = rec_of(s, id);
        r.user = user;
        r.want_pos = want_pos != 0;
        return CP_OK;
    });
}

/* CP_SHIM_CHECK: the snapshot as the plain getters give it (getIDList, one getter per
** value, as before issue 17), compared with what the shortcuts made of it: the same
** vehicles, and for each the same lane, lane index, position, speed and acceleration (==
** on the doubles). Returns "" or the first difference. */
static std::string check_snapshot(sv_sim *s, const sv_vehicle *buf, size_t n) {
    std::vector<std::string> ids = lib::Vehicle::getIDList();
    if (ids.size() != n) {
        return "getIDList lists " + std::to_string(ids.size()) + " vehicles, the shim " +
               std::to_string(n);
    }
    std::unordered_map<std::string, size_t> at;
    for (size_t k = 0; k < n && k < s->snap.size(); k++) {
        at.emplace(s->snap[k]->id, k);
    }
    for (const std::string &id : ids) {
        auto it = at.find(id);
        if (it == at.end()) {
            return "vehicle " + id + " is missing from the shim's list";
        }
        const sv_vehicle &v = buf[it->second];
        const veh_rec &r = *s->snap[it->second];
        bool ok = lib::Vehicle::getLaneID(id) == r.lane &&
                  lib::Vehicle::getLaneIndex(id) == v.lane_index &&
                  lib::Vehicle::getLanePosition(id) == v.lane_pos_m &&
                  lib::Vehicle::getSpeed(id) == v.v_mps &&
                  lib::Vehicle::getAcceleration(id) == v.a_mps2;
        if (ok && v.has_pos) {
            libsumo::TraCIPosition p = lib::Vehicle::getPosition(id);
            ok = p.x == v.x_m && p.y == v.y_m;
        }
        if (!ok) {
            char msg[256];
            std::snprintf(msg, sizeof msg, "vehicle %s: a = %.17g (getter %.17g)", id.c_str(),
                          v.a_mps2, lib::Vehicle::getAcceleration(id));
            return msg;
        }
    }
    return "";
}

int sv_snapshot(sv_sim *s, sv_vehicle *buf, size_t cap, size_t *n, double look_ahead_m,
                int flags) {
    return sv_guard(s, [&] {
        const bool strings = !(flags & SV_SNAP_NO_STRINGS);
        const bool all_pos = !(flags & SV_SNAP_BOUND_POSITIONS);
        s->snap.clear();
        s->strings = strings;
        /* Each vehicle's lane: from the lanes' vehicle lists (one call per lane) when the
        ** network has no more lanes than vehicles in it, else one getLaneID per vehicle.
        ** Lane::getLastStepVehicleIDs lists MSLane's own vehicles, those whose getLane()
        ** it is: exactly the lane getLaneID names (CP_SHIM_CHECK compares the two). A
        ** vehicle no list names is off the lanes (parked, teleporting) and asks getLaneID. */
        if (!s->net_lanes_read) {
            s->net_lanes = lib::Lane::getIDList();
            s->net_lanes_read = true;
        }
        const bool by_lists = !s->net_lanes.empty() && s->net_lanes.size() <= s->live.size();
        if (by_lists) {
            s->lists++;
            for (const std::string &lane : s->net_lanes) {
                for (const std::string &id : lib::Lane::getLastStepVehicleIDs(lane)) {
                    auto it = s->recs.find(id);
                    if (it == s->recs.end() || !it->second.live) {
                        continue;
                    }
                    veh_rec &r = it->second;
                    r.seen = s->lists;
                    if (lane != r.lane) {
                        r.lane_key = lane_key_of(s, lane, r.id);
                        r.lane = lane;
                    }
                }
            }
        }
        size_t k = 0;
        for (veh_rec *rp : s->live) {
            veh_rec &r = *rp;
            const bool listed = by_lists && r.seen == s->lists;
            std::string lane = listed ? r.lane : lib::Vehicle::getLaneID(r.id);
            sv_vehicle *v = k < cap ? &buf[k] : nullptr;
            if (lane.empty()) {
                /* off the lanes: getIDList lists it only when parked (a teleporting
                ** vehicle is not listed); its values are SUMO's "invalid" ones */
                if (!(lib::Vehicle::getStopState(r.id) & 2)) {
                    continue;
                }
                r.lane.clear();
                r.lane_key = -1;
            } else if (lane != r.lane) {
                r.lane_key = lane_key_of(s, lane, r.id);
                r.lane = lane;
            }
            s->snap.push_back(&r);
            k++;
            if (v == nullptr) {
                continue; /* counted only */
            }
            with_static(r);
            if (strings) {
                if (copy_id(v->id, r.id) != CP_OK || copy_id(v->type, r.type) != CP_OK) {
                    sv_msg(s, "vehicle or type id longer than SV_ID_MAX");
                    return CP_ERANGE;
                }
                if (copy_id(v->lane, lane) != CP_OK) {
                    sv_msg(s, "lane id longer than SV_ID_MAX");
                    return CP_ERANGE;
                }
            } else {
                v->id[0] = v->type[0] = v->lane[0] = '\0';
            }
            v->lane_key = r.lane_key;
            v->edge_key = r.lane_key >= 0 ? s->lane_edge[(size_t)r.lane_key] : -1;
            v->lane_index = r.lane_key >= 0 ? s->lane_index[(size_t)r.lane_key]
                                            : lib::Vehicle::getLaneIndex(r.id);
            v->user = r.user;
            v->lane_pos_m = lib::Vehicle::getLanePosition(r.id);
            if (all_pos || r.want_pos) {
                libsumo::TraCIPosition p = lib::Vehicle::getPosition(r.id);
                v->x_m = p.x;
                v->y_m = p.y;
                v->has_pos = 1;
            } else {
                v->x_m = v->y_m = NAN;
                v->has_pos = 0;
            }
            v->v_mps = lib::Vehicle::getSpeed(r.id);
            if (r.lane_key < 0) {
                /* parked: off the lanes, the step does not update it; ask SUMO, and after */
                v->a_mps2 = lib::Vehicle::getAcceleration(r.id);
                r.snap_step = -2;
            } else if (r.snap_step == s->steps - 1) {
                /* SUMO's getAcceleration is MSVehicle::myAcceleration, which the step sets
                ** to SPEED2ACCEL(v_new - v_old) = (v_new - v_old) / TS (updateState;
                ** v_new = max(vNext, 0) is the new speed): the same double from the speed
                ** we read before the step, and one libsumo call less. A vehicle seen for
                ** the first time, or not at the previous step, asks SUMO. */
                v->a_mps2 = (v->v_mps - r.snap_v) / s->ts;
            } else if (r.snap_step == s->steps) {
                v->a_mps2 = r.snap_a; /* a second snapshot between the same steps */
            } else {
                v->a_mps2 = lib::Vehicle::getAcceleration(r.id);
            }
            r.snap_step = r.snap_step == -2 ? -1 : s->steps;
            r.snap_v = v->v_mps;
            r.snap_a = v->a_mps2;
            v->length_m = r.length_m;
            if (flags & SV_SNAP_LEADERS) {
                leader_of(s, r.id, r.min_gap_m, look_ahead_m, v, strings);
            } else {
                v->has_leader = 0;
                v->leader[0] = '\0';
                v->leader_user = -1;
                v->gap_m = INFINITY;
            }
        }
        *n = k;
        if (s->check && k <= cap) {
            std::string why = check_snapshot(s, buf, k);
            if (!why.empty()) {
                sv_msg(s, ("CP_SHIM_CHECK: " + why).c_str());
                return CP_ESUMO;
            }
        }
        return k > cap ? CP_ERANGE : CP_OK;
    });
}

int sv_position(sv_sim *s, sv_vehicle *buf, size_t k) {
    return sv_guard(s, [&] {
        if (k >= s->snap.size()) {
            sv_msg(s, "no such snapshot entry");
            return CP_EINVAL;
        }
        libsumo::TraCIPosition p = lib::Vehicle::getPosition(s->snap[k]->id);
        buf[k].x_m = p.x;
        buf[k].y_m = p.y;
        buf[k].has_pos = 1;
        return CP_OK;
    });
}

int sv_leader_k(sv_sim *s, sv_vehicle *buf, size_t k, double look_ahead_m) {
    return sv_guard(s, [&] {
        if (k >= s->snap.size()) {
            sv_msg(s, "no such snapshot entry");
            return CP_EINVAL;
        }
        veh_rec &r = *s->snap[k];
        leader_of(s, r.id, with_static(r).min_gap_m, look_ahead_m, &buf[k], s->strings);
        return CP_OK;
    });
}

int sv_set_speed_k(sv_sim *s, size_t k, double v_mps) {
    return sv_guard(s, [&] {
        if (k >= s->snap.size()) {
            sv_msg(s, "no such snapshot entry");
            return CP_EINVAL;
        }
        lib::Vehicle::setSpeed(s->snap[k]->id, v_mps);
        return CP_OK;
    });
}

int sv_departed(sv_sim *s, char (*ids)[SV_ID_MAX], size_t cap, size_t *n) {
    return sv_guard(s, [&] { return copy_ids(s->departed, ids, cap, n); });
}

int sv_arrived(sv_sim *s, char (*ids)[SV_ID_MAX], size_t cap, size_t *n) {
    return sv_guard(s, [&] { return copy_ids(s->arrived, ids, cap, n); });
}

int sv_pending(sv_sim *s, char (*ids)[SV_ID_MAX], size_t cap, size_t *n) {
    return sv_guard(s, [&] { return copy_ids(lib::Simulation::getPendingVehicles(), ids, cap, n); });
}

int sv_teleported(sv_sim *s, char (*ids)[SV_ID_MAX], size_t cap, size_t *n) {
    return sv_guard(s, [&] {
        return copy_ids(lib::Simulation::getStartingTeleportIDList(), ids, cap, n);
    });
}

int sv_remove(sv_sim *s, const char *id) {
    return sv_guard(s, [&] {
        lib::Vehicle::remove(id);
        auto it = s->recs.find(id);
        if (it != s->recs.end()) {
            unlive(s, it->second); /* gone now (getIDList no longer lists it either) */
            s->snap.clear();
        }
        return CP_OK;
    });
}

int sv_collisions(sv_sim *s, sv_collision *buf, size_t cap, size_t *n) {
    return sv_guard(s, [&] {
        std::vector<libsumo::TraCICollision> cs = lib::Simulation::getCollisions();
        *n = cs.size();
        for (size_t i = 0; i < cs.size() && i < cap; i++) {
            copy_id(buf[i].collider, cs[i].collider);
            copy_id(buf[i].victim, cs[i].victim);
            copy_id(buf[i].lane, cs[i].lane);
            buf[i].pos_m = cs[i].pos;
            buf[i].collider_v_mps = cs[i].colliderSpeed;
            buf[i].victim_v_mps = cs[i].victimSpeed;
        }
        return cs.size() > cap ? CP_ERANGE : CP_OK;
    });
}

int sv_add_vehicle(sv_sim *s, const sv_vehicle_spec *v) {
    return sv_guard(s, [&] {
        char lane[16], pos[32], speed[32];
        std::snprintf(lane, sizeof lane, "%d", v->lane_index);
        std::snprintf(pos, sizeof pos, "%.17g", v->pos_m);
        std::snprintf(speed, sizeof speed, "%.17g", v->v_mps);
        lib::Vehicle::add(v->id, v->route, v->type, "now", lane, pos, speed);
        return CP_OK;
    });
}

int sv_take_control(sv_sim *s, const char *id) {
    return sv_guard(s, [&] {
        lib::Vehicle::setSpeedMode(id, 0);
        lib::Vehicle::setLaneChangeMode(id, 512);
        return CP_OK;
    });
}

int sv_freeze_lanes(sv_sim *s, const char *id) {
    return sv_guard(s, [&] {
        lib::Vehicle::setLaneChangeMode(id, 0);
        return CP_OK;
    });
}

int sv_own_lane_changes(sv_sim *s, const char *id) {
    return sv_guard(s, [&] {
        lib::Vehicle::setLaneChangeMode(id, 1621);
        return CP_OK;
    });
}

int sv_set_speed(sv_sim *s, const char *id, double v_mps) {
    return sv_guard(s, [&] {
        lib::Vehicle::setSpeed(id, v_mps);
        return CP_OK;
    });
}

int sv_change_lane(sv_sim *s, const char *id, int lane_index, double duration_s) {
    return sv_guard(s, [&] {
        lib::Vehicle::changeLane(id, lane_index, duration_s);
        return CP_OK;
    });
}

int sv_set_tau(sv_sim *s, const char *id, double tau_s) {
    return sv_guard(s, [&] {
        lib::Vehicle::setTau(id, tau_s);
        return CP_OK;
    });
}

int sv_vehicle_type(sv_sim *s, const char *id, char *buf, size_t cap) {
    return sv_guard(s, [&] {
        std::snprintf(buf, cap, "%s", lib::Vehicle::getTypeID(id).c_str());
        return CP_OK;
    });
}

int sv_route_lanes(sv_sim *s, const char *route, char *edge, size_t cap, int *lanes) {
    return sv_guard(s, [&] {
        std::vector<std::string> edges = lib::Route::getEdges(route);
        if (edges.empty()) {
            sv_msg(s, "route has no edges");
            return CP_ENOTFOUND;
        }
        std::snprintf(edge, cap, "%s", edges[0].c_str());
        *lanes = lib::Edge::getLaneNumber(edges[0]);
        return CP_OK;
    });
}

int sv_lane_length(sv_sim *s, const char *edge, int lane_index, double *length_m) {
    return sv_guard(s, [&] {
        *length_m = lib::Lane::getLength(std::string(edge) + "_" + std::to_string(lane_index));
        return CP_OK;
    });
}

int sv_set_type(sv_sim *s, const char *id, const char *type) {
    return sv_guard(s, [&] {
        lib::Vehicle::setType(id, type);
        rec_of(s, id).static_ok = false;
        return CP_OK;
    });
}

int sv_type_exists(sv_sim *s, const char *type, int *exists) {
    return sv_guard(s, [&] {
        *exists = 0;
        for (const std::string &t : lib::VehicleType::getIDList()) {
            if (t == type) {
                *exists = 1;
            }
        }
        return CP_OK;
    });
}

int sv_type_ids(sv_sim *s, char (*ids)[SV_ID_MAX], size_t cap, size_t *n) {
    return sv_guard(s, [&] {
        const std::vector<std::string> all = lib::VehicleType::getIDList();
        *n = all.size();
        for (size_t i = 0; i < all.size() && i < cap; i++) {
            std::snprintf(ids[i], SV_ID_MAX, "%s", all[i].c_str());
        }
        return all.size() > cap ? CP_ERANGE : CP_OK;
    });
}

int sv_get_param(sv_sim *s, const char *id, const char *key, char *buf, size_t cap) {
    return sv_guard(s, [&] {
        std::snprintf(buf, cap, "%s", lib::Vehicle::getParameter(id, key).c_str());
        return CP_OK;
    });
}

int sv_set_length(sv_sim *s, const char *id, double length_m) {
    return sv_guard(s, [&] {
        lib::Vehicle::setLength(id, length_m);
        rec_of(s, id).static_ok = false;
        return CP_OK;
    });
}

int sv_set_param(sv_sim *s, const char *id, const char *key, const char *value) {
    return sv_guard(s, [&] {
        lib::Vehicle::setParameter(id, key, value);
        return CP_OK;
    });
}

int sv_set_color(sv_sim *s, const char *id, int r, int g, int b, int a) {
    return sv_guard(s, [&] {
        lib::Vehicle::setColor(id, libsumo::TraCIColor(r, g, b, a));
        return CP_OK;
    });
}

int sv_type_value(sv_sim *s, const char *type, const char *attr, char *buf, size_t cap) {
    return sv_guard(s, [&] {
        std::string a(attr);
        double x = NAN;
        if (a == "tau") {
            x = lib::VehicleType::getTau(type);
        } else if (a == "accel") {
            x = lib::VehicleType::getAccel(type);
        } else if (a == "decel") {
            x = lib::VehicleType::getDecel(type);
        } else if (a == "emergencyDecel") {
            x = lib::VehicleType::getEmergencyDecel(type);
        } else if (a == "minGap") {
            x = lib::VehicleType::getMinGap(type);
        } else if (a == "length") {
            x = lib::VehicleType::getLength(type);
        } else if (a == "maxSpeed") {
            x = lib::VehicleType::getMaxSpeed(type);
        } else if (a == "speedFactor") {
            x = lib::VehicleType::getSpeedFactor(type);
        } else if (a == "speedDeviation") {
            x = lib::VehicleType::getSpeedDeviation(type);
        } else {
            std::string v = lib::VehicleType::getParameter(type, a);
            std::snprintf(buf, cap, "%s", v.c_str());
            return CP_OK;
        }
        std::snprintf(buf, cap, "%.17g", x);
        return CP_OK;
    });
}

} // extern "C"

/* sumo-gui view (libtraci only; the in-process libsumo build has no view, and these calls
** do nothing there). */
int sv_gui_follow(sv_sim *s, const char *id, double window_m) {
#ifdef SV_USE_LIBTRACI
    return sv_guard(s, [&] {
        const std::string view = "View #0";
        libsumo::TraCIPosition p = lib::Vehicle::getPosition(id);
        double h = window_m / 2.0;
        lib::GUI::setBoundary(view, p.x - h, p.y - h, p.x + h, p.y + h);
        lib::GUI::trackVehicle(view, id);
        return CP_OK;
    });
#else
    (void)s, (void)id, (void)window_m;
    return CP_OK;
#endif
}

int sv_gui_legend(sv_sim *s, int n, const char *const *labels, const int (*rgb)[3],
                  int add) {
#ifdef SV_USE_LIBTRACI
    return sv_guard(s, [&] {
        const std::string view = "View #0";
        libsumo::TraCIPositionVector b = lib::GUI::getBoundary(view);
        if (b.value.size() < 2) {
            return CP_OK;
        }
        double x0 = b.value[0].x, y0 = b.value[0].y, x1 = b.value[1].x, y1 = b.value[1].y;
        double h = y1 - y0, w = x1 - x0;
        for (int i = 0; i < n; i++) {
            /* a dot in the mode's colour, and beside it a transparent POI whose type (the
            ** text the view settings show) is the label: a POI's text is centred on it */
            std::string dot = std::string("cavplatoon legend ") + labels[i];
            std::string text = dot + " (text)";
            double x = x0 + 0.02 * w, y = y1 - (0.06 + 0.04 * i) * h;
            double tx = x + 0.05 * w, ty = y + 0.012 * h;
            if (add) {
                lib::POI::add(dot, x, y,
                              libsumo::TraCIColor(rgb[i][0], rgb[i][1], rgb[i][2], 255), "",
                              100);
                lib::POI::add(text, tx, ty, libsumo::TraCIColor(255, 255, 255, 0), labels[i],
                              100);
            } else {
                lib::POI::setPosition(dot, x, y);
                lib::POI::setPosition(text, tx, ty);
            }
        }
        return CP_OK;
    });
#else
    (void)s, (void)n, (void)labels, (void)rgb, (void)add;
    return CP_OK;
#endif
}
