/*
** sumo.h: the few libsumo calls the example client needs, as C functions (libsumo is C++;
** sumo.cpp wraps it). This is the client's own code, not cavplatoon's: a user's loop would
** have its own (or be Python/TraCI). Every function returns 0, or -1 with the message in
** sumo_error().
*/
#ifndef CLIENT_SUMO_H
#define CLIENT_SUMO_H
#include <stddef.h>
#ifdef __cplusplus
extern "C" {
#endif
#define ID_MAX 64
typedef char sumo_id[ID_MAX];

const char *sumo_error(void);
int sumo_start(int argc, const char *const *argv);
void sumo_close(void);
int sumo_version(char *buf, size_t cap);
int sumo_step(double *t_s);
/* ids into buf (cap entries), *n how many there are */
int sumo_vehicles(sumo_id *buf, size_t cap, size_t *n);
int sumo_departed(sumo_id *buf, size_t cap, size_t *n);
int sumo_arrived(sumo_id *buf, size_t cap, size_t *n);
int sumo_teleported(sumo_id *buf, size_t cap, size_t *n);
int sumo_pending(size_t *n);
int sumo_vtypes(sumo_id *buf, size_t cap, size_t *n);
/* one vehicle's state: lane id, lane index, lane position, x, y, speed, accel, length, minGap */
int sumo_state(const char *id, char *lane, int *lane_index, double *pos, double *x, double *y,
               double *v, double *a, double *length, double *min_gap);
/* getLeader(id, dist): *found, leader id, its distance (SUMO's: without the ego's minGap) */
int sumo_leader(const char *id, double dist, int *found, char *leader, double *d);
int sumo_collisions(char (*collider)[ID_MAX], char (*victim)[ID_MAX], char (*lane)[ID_MAX],
                    double *pos, double *cv, double *vv, size_t cap, size_t *n);
int sumo_route_first_edge(const char *route, char *edge, int *lanes);
int sumo_lane_length(const char *lane, double *len);
int sumo_add(const char *id, const char *route, const char *type, int lane, double pos,
             double v);
int sumo_type_of(const char *id, char *type);
int sumo_param(const char *id, const char *key, char *buf, size_t cap);
int sumo_type_tau_mingap(const char *type, double *tau, double *min_gap);
int sumo_has_type(const char *type, int *yes);
int sumo_set_type(const char *id, const char *type);
int sumo_set_length(const char *id, double len);
int sumo_set_speed_mode(const char *id, int mode);
int sumo_set_lc_mode(const char *id, int mode);
int sumo_set_tau(const char *id, double tau);
int sumo_set_param(const char *id, const char *key, const char *value);
int sumo_set_color(const char *id, int r, int g, int b, int a);
int sumo_change_lane(const char *id, int lane, double duration);
int sumo_set_speed(const char *id, double v);
int sumo_remove(const char *id);
#ifdef __cplusplus
}
#endif
#endif
