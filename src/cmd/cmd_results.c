/* The session's store of analysis results and written figures (cmd_results.h). */
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "cmd_results.h"

cmd_results *cmd_results_get(cmd_session *s) {
  if (!s->res) s->res = calloc(1, sizeof *s->res);
  return s->res;
}

void cmd_results_free(cmd_results *r) {
  if (!r) return;
  for (int i = 0; i < r->ncycles; i++) {
    ss_orbit_free(&r->cycles[i].orb);
    ss_run_free(r->cycles[i].path);
  }
  if (r->have_sweep) ss_sweep_result_free(&r->sweep);
  if (r->have_cbranch) ss_cycle_branch_free(&r->cbranch);
  if (r->have_sbranch) ss_branches_free(&r->sbranch);
  if (r->have_bif2) ss_bif2_free(&r->bif2);
  if (r->have_onset) ss_onset_free(&r->onset), ss_bif2_free(&r->onset_hopf);
  if (r->have_fatigue) ss_rainflow_free(&r->fat_rf);
  if (r->have_follow) ss_follow_result_free(&r->follow);
  if (r->have_basin) ss_basin_result_free(&r->basin);
  for (int i = 0; i < r->nfig; i++) free(r->figs[i].preview), free(r->figs[i].caption);
  free(r);
}

void cmd_results_add_figure(cmd_session *s, const char *path, const char *kind,
                            const char *caption) {
  cmd_results_add_figure_preview(s, path, kind, caption, NULL, 0);
}

void cmd_results_add_figure_preview(cmd_session *s, const char *path, const char *kind,
                                    const char *caption, unsigned char *png, size_t len) {
  cmd_results *r = cmd_results_get(s);
  char *cap = r ? strdup(caption) : NULL;
  if (!cap) {
    free(png);
    return;
  }
  int i;
  for (i = 0; i < r->nfig; i++)
    if (strcmp(r->figs[i].path, path) == 0) break;
  if (i == r->nfig) {
    if (r->nfig == CMD_RES_FIGS) {
      free(r->figs[0].preview), free(r->figs[0].caption);
      memmove(&r->figs[0], &r->figs[1], sizeof r->figs[0] * (CMD_RES_FIGS - 1));
      i = CMD_RES_FIGS - 1;
    } else {
      r->nfig++;
    }
  } else {
    free(r->figs[i].preview), free(r->figs[i].caption);
  }
  r->figs[i].preview = png;
  r->figs[i].preview_len = png ? len : 0;
  snprintf(r->figs[i].path, sizeof r->figs[i].path, "%s", path);
  snprintf(r->figs[i].kind, sizeof r->figs[i].kind, "%s", kind);
  r->figs[i].caption = cap;
}
