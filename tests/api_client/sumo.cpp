// sumo.cpp: sumo.h over libsumo (the client's own glue; see sumo.h).
#include "sumo.h"

#include <libsumo/libsumo.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

static std::string g_err;

template <class F> static int guard(F f) {
    try {
        f();
        return 0;
    } catch (const std::exception &e) {
        g_err = e.what();
    } catch (...) {
        g_err = "unknown libsumo error";
    }
    return -1;
}

static void copy(char *dst, const std::string &s) { std::snprintf(dst, ID_MAX, "%s", s.c_str()); }

static int ids(const std::vector<std::string> &v, sumo_id *buf, size_t cap, size_t *n) {
    *n = v.size();
    for (size_t i = 0; i < v.size() && i < cap; i++) copy(buf[i], v[i]);
    return 0;
}

extern "C" {
const char *sumo_error(void) { return g_err.c_str(); }
int sumo_start(int argc, const char *const *argv) {
    return guard([&] {
        std::vector<std::string> a(argv, argv + argc);
        libsumo::Simulation::start(a);
    });
}
void sumo_close(void) { guard([] { libsumo::Simulation::close(); }); }
int sumo_version(char *buf, size_t cap) {
    return guard([&] { std::snprintf(buf, cap, "%s", libsumo::Simulation::getVersion().second.c_str()); });
}
int sumo_step(double *t) {
    return guard([&] {
        libsumo::Simulation::step();
        *t = libsumo::Simulation::getTime();
    });
}
int sumo_vehicles(sumo_id *b, size_t c, size_t *n) { return guard([&] { ids(libsumo::Vehicle::getIDList(), b, c, n); }); }
int sumo_departed(sumo_id *b, size_t c, size_t *n) { return guard([&] { ids(libsumo::Simulation::getDepartedIDList(), b, c, n); }); }
int sumo_arrived(sumo_id *b, size_t c, size_t *n) { return guard([&] { ids(libsumo::Simulation::getArrivedIDList(), b, c, n); }); }
int sumo_teleported(sumo_id *b, size_t c, size_t *n) { return guard([&] { ids(libsumo::Simulation::getStartingTeleportIDList(), b, c, n); }); }
int sumo_pending(size_t *n) { return guard([&] { *n = libsumo::Simulation::getPendingVehicles().size(); }); }
int sumo_vtypes(sumo_id *b, size_t c, size_t *n) { return guard([&] { ids(libsumo::VehicleType::getIDList(), b, c, n); }); }
int sumo_state(const char *id, char *lane, int *li, double *pos, double *x, double *y, double *v,
               double *a, double *len, double *mg) {
    return guard([&] {
        copy(lane, libsumo::Vehicle::getLaneID(id));
        *li = libsumo::Vehicle::getLaneIndex(id);
        *pos = libsumo::Vehicle::getLanePosition(id);
        libsumo::TraCIPosition p = libsumo::Vehicle::getPosition(id);
        *x = p.x;
        *y = p.y;
        *v = libsumo::Vehicle::getSpeed(id);
        *a = libsumo::Vehicle::getAcceleration(id);
        *len = libsumo::Vehicle::getLength(id);
        *mg = libsumo::Vehicle::getMinGap(id);
    });
}
int sumo_leader(const char *id, double dist, int *found, char *leader, double *d) {
    return guard([&] {
        std::pair<std::string, double> l = libsumo::Vehicle::getLeader(id, dist);
        *found = !l.first.empty();
        copy(leader, l.first);
        *d = l.second;
    });
}
int sumo_collisions(char (*co)[ID_MAX], char (*vi)[ID_MAX], char (*la)[ID_MAX], double *pos,
                    double *cv, double *vv, size_t cap, size_t *n) {
    return guard([&] {
        std::vector<libsumo::TraCICollision> cs = libsumo::Simulation::getCollisions();
        *n = cs.size();
        for (size_t i = 0; i < cs.size() && i < cap; i++) {
            copy(co[i], cs[i].collider);
            copy(vi[i], cs[i].victim);
            copy(la[i], cs[i].lane);
            pos[i] = cs[i].pos;
            cv[i] = cs[i].colliderSpeed;
            vv[i] = cs[i].victimSpeed;
        }
    });
}
int sumo_route_first_edge(const char *route, char *edge, int *lanes) {
    return guard([&] {
        std::vector<std::string> e = libsumo::Route::getEdges(route);
        if (e.empty()) throw std::runtime_error("empty route");
        copy(edge, e[0]);
        *lanes = libsumo::Edge::getLaneNumber(e[0]);
    });
}
int sumo_lane_length(const char *lane, double *len) { return guard([&] { *len = libsumo::Lane::getLength(lane); }); }
int sumo_add(const char *id, const char *route, const char *type, int lane, double pos, double v) {
    return guard([&] {
        char l[16], p[32], s[32];
        std::snprintf(l, sizeof l, "%d", lane);
        std::snprintf(p, sizeof p, "%.17g", pos);
        std::snprintf(s, sizeof s, "%.17g", v);
        libsumo::Vehicle::add(id, route, type, "now", l, p, s);
    });
}
int sumo_type_of(const char *id, char *type) { return guard([&] { copy(type, libsumo::Vehicle::getTypeID(id)); }); }
int sumo_param(const char *id, const char *key, char *buf, size_t cap) {
    return guard([&] { std::snprintf(buf, cap, "%s", libsumo::Vehicle::getParameter(id, key).c_str()); });
}
int sumo_type_tau_mingap(const char *type, double *tau, double *mg) {
    return guard([&] {
        *tau = libsumo::VehicleType::getTau(type);
        *mg = libsumo::VehicleType::getMinGap(type);
    });
}
int sumo_has_type(const char *type, int *yes) {
    return guard([&] {
        *yes = 0;
        for (const std::string &t : libsumo::VehicleType::getIDList()) *yes |= t == type;
    });
}
int sumo_set_type(const char *id, const char *t) { return guard([&] { libsumo::Vehicle::setType(id, t); }); }
int sumo_set_length(const char *id, double l) { return guard([&] { libsumo::Vehicle::setLength(id, l); }); }
int sumo_set_speed_mode(const char *id, int m) { return guard([&] { libsumo::Vehicle::setSpeedMode(id, m); }); }
int sumo_set_lc_mode(const char *id, int m) { return guard([&] { libsumo::Vehicle::setLaneChangeMode(id, m); }); }
int sumo_set_tau(const char *id, double t) { return guard([&] { libsumo::Vehicle::setTau(id, t); }); }
int sumo_set_param(const char *id, const char *k, const char *v) { return guard([&] { libsumo::Vehicle::setParameter(id, k, v); }); }
int sumo_set_color(const char *id, int r, int g, int b, int a) {
    return guard([&] { libsumo::Vehicle::setColor(id, libsumo::TraCIColor(r, g, b, a)); });
}
int sumo_change_lane(const char *id, int l, double d) { return guard([&] { libsumo::Vehicle::changeLane(id, l, d); }); }
int sumo_set_speed(const char *id, double v) { return guard([&] { libsumo::Vehicle::setSpeed(id, v); }); }
int sumo_remove(const char *id) { return guard([&] { libsumo::Vehicle::remove(id); }); }
}
