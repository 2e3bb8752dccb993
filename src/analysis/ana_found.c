/* The folds and boundaries of a sweep in arrays grown until all fit: what a
 * sweep and a merge of its shards search over their grid. */
#include <stdlib.h>
#include <string.h>

#include "stickslip/analysis.h"

void ss_sweep_found_free(ss_sweep_found *t) {
  free(t->b), free(t->f);
  memset(t, 0, sizeof *t);
}

int ss_sweep_find_transitions(const ss_sweep_spec *spec, const ss_sweep_result *r, double tol,
                              int max, ss_sweep_found *out, ss_error *err) {
  memset(out, 0, sizeof *out);
  for (int cap = max < 256 ? max : 256;; cap = cap > max / 4 ? max : cap * 4) {
    ss_sweep_found_free(out);
    out->b = malloc(sizeof *out->b * (size_t)(cap > 0 ? cap : 1));
    out->f = malloc(sizeof *out->f * (size_t)(cap > 0 ? cap : 1));
    if (!out->b || !out->f) {
      ss_sweep_found_free(out);
      return ss_error_set(err, SS_ENOMEM, "out of memory for %d boundaries and folds", cap);
    }
    int rc = ss_sweep_transitions(spec, r, tol, out->b, cap, &out->nb, out->f, cap, &out->nf, err);
    if (rc != SS_ELIMIT || cap >= max) return rc;
  }
}
