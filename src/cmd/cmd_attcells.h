/* An attractor (stickslip/attractor.h) as table cells, shared by basin and
 * sweep ... follow (src/cmd/cmd_basin.c); their files are the library's
 * (stickslip/resultfile.h). */
#ifndef STICKSLIP_CMD_ATTCELLS_H
#define STICKSLIP_CMD_ATTCELLS_H

#include "stickslip/attractor.h"

/* kind, period, w1 range, Mshaft range, |mu|, note */
void cmd_att_cells(const ss_attractor *a, char v[6][64]);

#endif
