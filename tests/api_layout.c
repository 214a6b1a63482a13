/*
** api_layout.c: prints the size and every field offset of the public structures of
** cavplatoon.h as JSON, as this C compiler lays them out. tests/ttest_python_binding.py
** compares them with the ctypes declarations of tools/python/cavplatoon, so that a change
** of the header that the binding misses fails a test instead of corrupting memory.
*/
#include <stddef.h>
#include <stdio.h>

#include "cavplatoon.h"

static int first;

static void begin(const char *name, size_t size) {
    printf("%s\"%s\": {\"size\": %zu, \"fields\": {", first ? "" : ", ", name, size);
    first = 0;
}

#define FIELD(type, f, sep) printf("%s\"%s\": %zu", sep, #f, offsetof(type, f))

int main(void) {
    first = 1;
    printf("{");
    begin("cp_vehicle_init", sizeof(cp_vehicle_init));
    FIELD(cp_vehicle_init, handle, "");
    FIELD(cp_vehicle_init, id, ", ");
    FIELD(cp_vehicle_init, type, ", ");
    FIELD(cp_vehicle_init, route, ", ");
    FIELD(cp_vehicle_init, role, ", ");
    FIELD(cp_vehicle_init, lane_index, ", ");
    FIELD(cp_vehicle_init, pos_m, ", ");
    FIELD(cp_vehicle_init, v_mps, ", ");
    printf("}}");
    begin("cp_vehicle_state", sizeof(cp_vehicle_state));
    FIELD(cp_vehicle_state, id, "");
    FIELD(cp_vehicle_state, lane, ", ");
    FIELD(cp_vehicle_state, lane_index, ", ");
    FIELD(cp_vehicle_state, lane_pos_m, ", ");
    FIELD(cp_vehicle_state, x_m, ", ");
    FIELD(cp_vehicle_state, y_m, ", ");
    FIELD(cp_vehicle_state, v_mps, ", ");
    FIELD(cp_vehicle_state, a_mps2, ", ");
    FIELD(cp_vehicle_state, length_m, ", ");
    FIELD(cp_vehicle_state, has_leader, ", ");
    FIELD(cp_vehicle_state, leader, ", ");
    FIELD(cp_vehicle_state, gap_m, ", ");
    printf("}}");
    begin("cp_departure", sizeof(cp_departure));
    FIELD(cp_departure, id, "");
    FIELD(cp_departure, type, ", ");
    FIELD(cp_departure, length_m, ", ");
    FIELD(cp_departure, role, ", ");
    FIELD(cp_departure, type_tau_s, ", ");
    FIELD(cp_departure, type_min_gap_m, ", ");
    printf("}}");
    begin("cp_collision_info", sizeof(cp_collision_info));
    FIELD(cp_collision_info, collider, "");
    FIELD(cp_collision_info, victim, ", ");
    FIELD(cp_collision_info, lane, ", ");
    FIELD(cp_collision_info, pos_m, ", ");
    FIELD(cp_collision_info, collider_v_mps, ", ");
    FIELD(cp_collision_info, victim_v_mps, ", ");
    printf("}}");
    begin("cp_command", sizeof(cp_command));
    FIELD(cp_command, id, "");
    FIELD(cp_command, handle, ", ");
    FIELD(cp_command, flags, ", ");
    FIELD(cp_command, type, ", ");
    FIELD(cp_command, length_m, ", ");
    FIELD(cp_command, tau_s, ", ");
    FIELD(cp_command, mode, ", ");
    FIELD(cp_command, mode_name, ", ");
    FIELD(cp_command, rgba, ", ");
    FIELD(cp_command, svis_changed, ", ");
    FIELD(cp_command, svis, ", ");
    FIELD(cp_command, svis_name, ", ");
    FIELD(cp_command, lane_index, ", ");
    FIELD(cp_command, lane_hold_s, ", ");
    FIELD(cp_command, v_mps, ", ");
    printf("}}");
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
