/* sim_gui.c: the sumo-gui view of a --gui run (see sim_gui.h). */
#include "sim_gui.h"

#include <errno.h>
#include <stdio.h>
#include <string.h>

#include "mode_colours.h"
#include "rundir.h"

/* What is shown must not end a run: a view call SUMO refused (CP_ESUMO) is let pass; a dead
** connection (CP_ESUMO_FATAL, e.g. the window was closed) is the run's end anyway. */
static int view_only(int rc) {
    return rc == CP_ESUMO_FATAL ? rc : CP_OK;
}

int cp_gui_write_settings(cp_gui_view *g, const char *dir, cp_diag *d) {
    snprintf(g->path, sizeof g->path, "%s/gui-settings.xml", dir);
    FILE *f = fopen(g->path, "w");
    if (f == NULL) {
        int rc = cp_diag_set(d, CP_ERR, g->path, 0, "cannot write: %s", strerror(errno));
        g->path[0] = '\0';
        return rc;
    }
    /* Vehicles keep the colour the loop gives them (scheme 0, given colour); lanes are drawn
    ** mid grey so that LEAD (black) and every mode colour stand out on them; POI types are
    ** the legend's text. The first viewport is replaced as soon as a vehicle departs. */
    fprintf(f,
            "<viewsettings>\n"
            "    <scheme name=\"cavplatoon\">\n"
            "        <background backgroundColor=\"255,255,255\" showGrid=\"0\"/>\n"
            "        <edges laneEdgeMode=\"0\" laneShowBorders=\"1\" showLinkDecals=\"0\">\n"
            "            <colorScheme name=\"uniform\">\n"
            "                <entry color=\"95,99,104\" name=\"road\"/>\n"
            "            </colorScheme>\n"
            "        </edges>\n"
            "        <vehicles vehicleMode=\"0\" vehicleQuality=\"2\" minVehicleSize=\"1\"/>\n"
            "        <pois poiDetail=\"16\" poi_constantSize=\"1\" poi_exaggeration=\"1\"\n"
            "              poiType_show=\"1\" poiType_size=\"60\" poiType_color=\"32,33,36\"\n"
            "              poiType_constantSize=\"1\"/>\n"
            "        <legend showSizeLegend=\"1\"/>\n"
            "    </scheme>\n"
            "</viewsettings>\n");
    return cp_rundir_close(f, g->path, d);
}

int cp_gui_departed(cp_gui_view *g, sv_sim *sumo, const char *id, int automated) {
    int want = automated ? 2 : 1;
    if (g->following >= want) {
        return CP_OK;
    }
    g->following = want;
    return view_only(sv_gui_follow(sumo, id, CP_GUI_WINDOW_M));
}

int cp_gui_step(cp_gui_view *g, sv_sim *sumo) {
    int rc = sv_gui_legend(sumo, CP_COLOUR_COUNT, cp_mode_label, cp_mode_rgb, !g->legend);
    g->legend = 1;
    return view_only(rc);
}

void cp_gui_done(cp_gui_view *g) {
    if (g->path[0] != '\0') {
        remove(g->path);
        g->path[0] = '\0';
    }
}
