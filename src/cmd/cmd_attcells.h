/* An attractor (stickslip/attractor.h) as table cells, shared by basin and
 * sweep ... follow (src/cmd/cmd_basin.c), and a point of a branch of cycles
 * as cells, shared by the paper's and a description's branch cycles
 * (src/cmd/cmd_branch_cycle.c); their files are the library's
 * (stickslip/resultfile.h). */
#ifndef STICKSLIP_CMD_ATTCELLS_H
#define STICKSLIP_CMD_ATTCELLS_H

#include "stickslip/attractor.h"
#include "stickslip/branch.h"

/* kind, period, w1 range, Mshaft range, |mu|, note */
void cmd_att_cells(const ss_attractor *a, char v[6][64]);

/* The parameter (in lambda_fmt, a printf format of a double), period,
 * w1 range, Mshaft range, |mu|, stability, sticks of wheels 1/2 */
void cmd_cycle_cells(const ss_cycle_point *q, const char *lambda_fmt, char v[7][48]);

struct cmd_session;
/* A following sweep's table (its points done; the parameter pname in punit,
 * the columns hw and hm the w1 and Mshaft ranges) and the lines where a
 * direction leaves its attractor (ss_follow_jump), shared by the paper's and
 * a description's sweep ... follow (src/cmd/cmd_follow.c). */
void cmd_follow_rows(struct cmd_session *s, const ss_follow_result *r, const char *pname,
                     const char *punit, const char *hw, const char *hm);

/* A following sweep's FROM TO N (argv[2..4]; N 2 .. 10000, FROM < TO), or
 * CMD_ERR with the message. */
int cmd_follow_range(struct cmd_session *s, char **argv, double *from, double *to, long *n);

#endif
