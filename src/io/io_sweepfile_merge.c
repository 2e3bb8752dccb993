/* The shards of one sweep or map joined into the whole grid (sweepfile.h):
 * each shard checked against the first, its points filled into the grid as
 * it is read, and the boundaries and folds searched over the whole grid
 * again, as the unsharded sweep searches them. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stickslip/sweepfile.h"

/* Folds and boundaries a merge keeps at the most (each). */
#define MERGE_MAX_TRANSITIONS (1 << 24)

void ss_sweep_merge_free(ss_sweep_merge *m) {
  ss_sweep_result_free(&m->r);
  for (int i = 0; i < m->nsh; i++) ss_sweep_shard_free(&m->sh[i]);
  free(m->sh);
  free(m->by_k);
  memset(m, 0, sizeof *m);
}

int ss_sweep_merge_init(ss_sweep_merge *m, int cap, ss_error *err) {
  memset(m, 0, sizeof *m);
  m->sh = calloc(cap > 0 ? (size_t)cap : 1, sizeof *m->sh);
  if (!m->sh) return ss_error_set(err, SS_ENOMEM, "out of memory");
  m->cap = cap;
  return SS_OK;
}

/* Sets up the whole grid from the first shard. */
static int grid_from_first(ss_sweep_merge *m, ss_error *err) {
  const ss_sweep_shard *s0 = &m->sh[0];
  int rc = ss_sweep_shard_spec(s0, &m->sp, err);
  if (rc) return rc;
  m->N = s0->n;
  m->by_k = calloc((size_t)m->N, sizeof *m->by_k);
  ss_sweep_result *r = &m->r;
  r->total = s0->total;
  r->first = 0;
  r->count = r->total;
  r->done = r->total;
  r->n1 = m->sp.n1;
  r->n2 = m->sp.p2 ? m->sp.n2 : 1;
  r->pts = calloc(r->count ? r->count : 1, sizeof *r->pts);
  if (!m->by_k || !r->pts)
    return ss_error_set(err, SS_ENOMEM, "out of memory for %zu points", r->count);
  return SS_OK;
}

/* The points of a complete shard b into the grid (their JSON freed then). */
static int fill_points(ss_sweep_merge *m, ss_sweep_shard *b, ss_error *err) {
  ss_json *pts = (ss_json *)ss_json_get(&b->doc, "points");
  if (pts->n != b->count)
    return ss_error_set(err, SS_EINVAL, "%s: %zu points listed, the shard has %zu", b->path,
                        pts->n, b->count);
  m->named = 0;
  for (size_t j = 0; j < b->count; j++) {
    int rc = ss_sweep_shard_point(b, &m->sp, &pts->items[j], b->first + j,
                                  &m->r.pts[b->first + j], err);
    if (rc) return rc;
  }
  ss_json_free(pts);
  return SS_OK;
}

int ss_sweep_merge_add(ss_sweep_merge *m, const char *path, ss_error *err) {
  m->named = 1;
  if (m->nsh == m->cap)
    return ss_error_set(err, SS_EINVAL, "%s: more shards than the %d given", path, m->cap);
  ss_sweep_shard *b = &m->sh[m->nsh];
  int rc = ss_sweep_shard_load(path, b, err);
  if (rc) return rc;
  m->nsh++;
  if (m->nsh == 1) {
    m->named = 0;
    if ((rc = grid_from_first(m, err))) return rc;
    m->named = 1;
  } else if ((rc = ss_sweep_shard_same(&m->sh[0], b, err))) {
    return rc;
  }
  ss_sweep_shard **slot = &m->by_k[b->k - 1];
  if (*slot)
    return ss_error_set(err, SS_EINVAL, "shard %d/%d given twice: %s and %s", b->k, m->N,
                        (*slot)->path, b->path);
  *slot = b;
  if (ss_sweep_shard_incomplete(b)) return SS_OK; /* ss_sweep_merge_lacks says so */
  return fill_points(m, b, err);
}

int ss_sweep_merge_lacks(const ss_sweep_merge *m, int k) {
  const ss_sweep_shard *x = m->by_k[k];
  return !x ? 1 : ss_sweep_shard_incomplete(x) ? 2 : 0;
}

int ss_sweep_merge_transitions(const ss_sweep_merge *m, double *tol, ss_sweep_found *t,
                               ss_error *err) {
  memset(t, 0, sizeof *t);
  *tol = ss_json_num(&m->sh[0].doc, "boundary_tol");
  if (!(isfinite(*tol) && *tol > 0)) {
    *tol = NAN;
    return SS_OK;
  }
  return ss_sweep_find_transitions(&m->sp, &m->r, *tol, MERGE_MAX_TRANSITIONS, t, err);
}
