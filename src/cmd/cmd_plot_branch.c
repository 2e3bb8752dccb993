/* plot branch and plot onset: the bifurcation diagram and the onset of
 * stick-slip over a second parameter (cmd_plot.h). */
#include <string.h>

#include "cmd_plot.h"

/* The steady branch kept by branch steady belongs to the diagram of a branch
 * of cycles in the same parameter with the same other parameters. */
static int same_case(const ss_params *a, const ss_params *b, const ss_param_info *x) {
  ss_params q = *a;
  ss_param_set(&q, x, ss_param_get(b, x), NULL);
  return memcmp(&q, b, sizeof q) == 0;
}


ss_figure *plot_branch(cmd_session *s, const plot_opts *o, plot_job *j) {
  (void)o;
  const cmd_results *res = s->res;
  int hc = res && res->have_cbranch && res->cbranch.n >= 2;
  int hs = res && res->have_sbranch && res->sbranch.nb > 0 &&
           (!hc || (res->sbranch.param == res->cbranch.param &&
                    same_case(&res->sbranch_p, &res->cbranch_p, res->cbranch.param)));
  if (!hc && !hs)
    return PLOT_FAIL(s, -1, "no branch of cycles or steady states yet: use branch cycle or branch "
                           "steady first (help branch)");
  return ss_compose_branch(hc ? &res->cbranch : NULL, res->cbranch_label,
                                     hs ? &res->sbranch : NULL,
                                     hc ? &res->cbranch_p : &res->sbranch_p, &j->co, &j->cap, &j->e);
}

/* ---- plot onset: the onset of stick-slip over a second parameter ------------------- */

ss_figure *plot_onset(cmd_session *s, const plot_opts *o, plot_job *j) {
  (void)o;
  const cmd_results *res = s->res;
  if (!res || !res->have_onset || res->onset.n < 1)
    return PLOT_FAIL(s, -1, "no onset curve yet: use branch onset first (help branch)");
  int hc = ss_onset_hopf_curve(&res->onset, &res->onset_hopf);
  return ss_compose_onset(&res->onset, &res->onset_p,
                                    hc >= 0 ? &res->onset_hopf.curves[hc] : NULL,
                                    res->onset_tangent_M0, &j->co, &j->cap, &j->e);
}
