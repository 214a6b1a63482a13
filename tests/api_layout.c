/*
** api_layout.c: prints the size and every field offset of the public structures of
** cavplatoon.h as JSON, as this C compiler lays them out. tests/ttest_python_binding.py
** compares them with the ctypes declarations of tools/python/cavplatoon, so that a change
** of the header that the binding misses fails a test instead of corrupting memory.
*/
#include <stddef.h>
#include <stdio.h>

#include "cavplatoon.h"

static int first, first_field;

static void begin(const char *name, size_t size) {
    printf("%s\"%s\": {\"size\": %zu, \"fields\": {", first ? "" : ", ", name, size);
    first = 0;
    first_field = 1;
}

static void field(const char *name, size_t offset) {
    printf("%s\"%s\": %zu", first_field ? "" : ", ", name, offset);
    first_field = 0;
}

/* The fields of each structure, in the header's order: F(T, name) for each. */
#define CP_VEHICLE_INIT_FIELDS(T, F) F(T, handle) F(T, id) F(T, type) F(T, route) \
    F(T, role) F(T, lane_index) F(T, pos_m) F(T, v_mps)
#define CP_VEHICLE_STATE_FIELDS(T, F) F(T, id) F(T, lane) F(T, lane_index) \
    F(T, lane_pos_m) F(T, x_m) F(T, y_m) F(T, v_mps) F(T, a_mps2) F(T, length_m) \
    F(T, has_leader) F(T, leader) F(T, gap_m)
#define CP_DEPARTURE_FIELDS(T, F) F(T, id) F(T, type) F(T, length_m) F(T, role) \
    F(T, type_tau_s) F(T, type_min_gap_m)
#define CP_COLLISION_INFO_FIELDS(T, F) F(T, collider) F(T, victim) F(T, lane) \
    F(T, pos_m) F(T, collider_v_mps) F(T, victim_v_mps)
#define CP_COMMAND_FIELDS(T, F) F(T, id) F(T, handle) F(T, flags) F(T, type) \
    F(T, length_m) F(T, tau_s) F(T, mode) F(T, mode_name) F(T, rgba) F(T, svis_changed) \
    F(T, svis) F(T, svis_name) F(T, lane_index) F(T, lane_hold_s) F(T, v_mps)

/* One structure's entry: its size, then each field of its list with its offset. */
#define FIELD(type, f) field(#f, offsetof(type, f));
#define LAYOUT(type, fields)        \
    do {                            \
        begin(#type, sizeof(type)); \
        fields(type, FIELD)         \
        printf("}}");               \
    } while (0)

int main(void) {
    first = 1;
    printf("{");
    LAYOUT(cp_vehicle_init, CP_VEHICLE_INIT_FIELDS);
    LAYOUT(cp_vehicle_state, CP_VEHICLE_STATE_FIELDS);
    LAYOUT(cp_departure, CP_DEPARTURE_FIELDS);
    LAYOUT(cp_collision_info, CP_COLLISION_INFO_FIELDS);
    LAYOUT(cp_command, CP_COMMAND_FIELDS);
    printf(", \"flags\": {\"TYPE\": %d, \"TYPE_IF_DEFINED\": %d, \"LENGTH\": %d, "
           "\"TAKE_CONTROL\": %d, \"FREEZE_LANES\": %d, \"TAU\": %d, \"MODE\": %d, "
           "\"SVIS\": %d, \"LANE\": %d, \"SPEED\": %d, \"OWN_LANE_CHANGES\": %d}",
           CP_CMD_TYPE, CP_CMD_TYPE_IF_DEFINED, CP_CMD_LENGTH, CP_CMD_TAKE_CONTROL,
           CP_CMD_FREEZE_LANES, CP_CMD_TAU, CP_CMD_MODE, CP_CMD_SVIS, CP_CMD_LANE,
           CP_CMD_SPEED, CP_CMD_OWN_LANE_CHANGES);
    printf(", \"roles\": {\"DEFAULT\": %d, \"THV\": %d, \"CHV\": %d, \"AV\": %d, \"CAV\": %d, "
           "\"CAVU\": %d, \"CAVU_LC\": %d, \"DRAW\": %d, \"LEAD\": %d}",
           CP_ROLE_DEFAULT, CP_ROLE_THV, CP_ROLE_CHV, CP_ROLE_AV, CP_ROLE_CAV, CP_ROLE_CAVU,
           CP_ROLE_CAVU_LC, CP_ROLE_DRAW, CP_ROLE_LEAD);
    printf(", \"modes\": {\"ACC\": %d, \"CACC\": %d, \"CACCU\": %d, \"HUMAN\": %d, \"LEAD\": %d}",
           CP_MODE_ACC, CP_MODE_CACC, CP_MODE_CACCU, CP_MODE_HUMAN, CP_MODE_LEAD);
    printf(", \"api_version\": %d, \"id_max\": %d}\n", CAVPLATOON_API_VERSION, CP_ID_MAX);
    return 0;
}
