/* The shards of one basin joined into the whole grid (sweepfile.h): each
 * shard's JSON (basin ... shard K/N to FILE.json) read and checked against
 * the first, its points' attractors filled into the grid as they were
 * computed; the categories are the analysis library's (ss_basin_categorise). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "stickslip/resultfile.h"
#include "stickslip/sweepfile.h"

int ss_basin_file_is(const char *path) {
  size_t len;
  ss_error e;
  char *text = ss_read_file(path, &len, &e);
  if (!text) return 0;
  ss_json d;
  int rc = ss_json_parse(text, len, &d, &e);
  free(text);
  if (rc) return 0;
  const ss_json *k = d.t == SS_JSON_OBJ ? ss_json_get(&d, "kind") : NULL;
  int is = k && k->t == SS_JSON_STR && strcmp(k->str, "basin") == 0;
  ss_json_free(&d);
  return is;
}

int ss_basin_merge_init(ss_basin_merge *m, int cap, ss_error *err) {
  memset(m, 0, sizeof *m);
  m->sh = calloc(cap > 0 ? (size_t)cap : 1, sizeof *m->sh);
  m->partial = calloc(cap > 0 ? (size_t)cap : 1, sizeof *m->partial);
  if (!m->sh || !m->partial) return ss_error_set(err, SS_ENOMEM, "out of memory");
  m->cap = cap;
  return SS_OK;
}

void ss_basin_merge_free(ss_basin_merge *m) {
  for (int i = 0; i < m->nsh; i++) ss_sweep_shard_free(&m->sh[i]);
  free(m->sh);
  free(m->by_k);
  free(m->partial);
  ss_basin_result_free(&m->r);
  memset(m, 0, sizeof *m);
}

/* Two numbers of an array member, or NaN. */
static void pair_of(const ss_json *d, const char *key, double *a, double *b) {
  const ss_json *v = ss_json_get(d, key);
  *a = *b = NAN;
  if (v && v->t == SS_JSON_ARR && v->n == 2 && v->items[0].t == SS_JSON_NUM &&
      v->items[1].t == SS_JSON_NUM)
    *a = v->items[0].num, *b = v->items[1].num;
}

static const char *str_of(const ss_json *d, const char *key) {
  const ss_json *v = ss_json_get(d, key);
  return v && v->t == SS_JSON_STR ? v->str : NULL;
}

/* The shard's metadata: SS_OK, or SS_EINVAL naming what is missing. */
static int basin_load(const char *path, ss_sweep_shard *sh, int *partial, ss_error *err) {
  int rc = ss_sweep_shard_read(path, "basin", "", sh, err);
  if (rc) return rc;
  const ss_json *d = &sh->doc;
  const char *kind = d->t == SS_JSON_OBJ ? str_of(d, "kind") : NULL;
  if (!kind || strcmp(kind, "basin") != 0) {
    ss_sweep_shard_free(sh);
    return ss_error_set(err, SS_EINVAL, "%s is not a basin's JSON: the shards merged together are "
                        "all of one kind", path);
  }
  sh->command = str_of(d, "command"), sh->build = str_of(d, "build");
  if (!sh->command || !sh->build || !ss_json_get(d, "params")) {
    ss_sweep_shard_free(sh);
    return ss_error_set(err, SS_EINVAL, "%s has no command, build or parameters in it (written by "
                        "an older stickslip): compute the shard again", path);
  }
  double k, n, n1, n2, first, count;
  pair_of(d, "shard", &k, &n);
  pair_of(d, "n", &n1, &n2);
  const ss_json *pts = ss_json_get(d, "points");
  if (!(k >= 1 && n >= 1 && k <= n && n1 >= 1 && n2 >= 1) || ss_json_num_of(d, "first", &first) ||
      ss_json_num_of(d, "count", &count) || !pts || pts->t != SS_JSON_ARR) {
    ss_sweep_shard_free(sh);
    return ss_error_set(err, SS_EINVAL, "%s: the basin's shard, grid or points are missing or not "
                        "numbers", path);
  }
  sh->k = (int)k, sh->n = (int)n;
  sh->total = (size_t)n1 * (size_t)n2, sh->first = (size_t)first, sh->count = (size_t)count;
  size_t f0, c0;
  ss_sweep_shard_range(sh->total, sh->k - 1, sh->n, &f0, &c0);
  if (sh->first != f0 || sh->count != c0) {
    ss_sweep_shard_free(sh);
    return ss_error_set(err, SS_EINVAL, "%s: shard %d/%d with points %zu .. +%zu of %zu does not "
                        "fit the grid", path, sh->k, sh->n, sh->first, sh->count, sh->total);
  }
  *partial = ss_json_bool(d, "partial") || pts->n != sh->count;
  return SS_OK;
}

/* Shard b against a: SS_OK, or SS_EINVAL naming what differs. */
static int basin_same(const ss_sweep_shard *a, const ss_sweep_shard *b, ss_error *err) {
  int rc = ss_sweep_shard_same_origin(a, b, err);
  if (rc) return rc;
  static const char *const same[] = {"coordinates", "from", "to", "n", "around", "transient",
                                     "base_state"};
  for (size_t k = 0; k < sizeof same / sizeof same[0]; k++) {
    const ss_json *va = ss_json_get(&a->doc, same[k]), *vb = ss_json_get(&b->doc, same[k]);
    if (!ss_json_equal(va, vb)) {
      char x[160] = "none", y[160] = "none", at[80] = "";
      if (va && vb && va->t == SS_JSON_ARR && vb->t == SS_JSON_ARR && va->n == vb->n) {
        for (size_t j = 0; j < va->n; j++) /* the first element that differs */
          if (!ss_json_equal(&va->items[j], &vb->items[j])) {
            snprintf(at, sizeof at, "%s[%zu] = ", same[k], j);
            va = &va->items[j], vb = &vb->items[j];
            break;
          }
      }
      if (va) ss_json_text(va, x, sizeof x);
      if (vb) ss_json_text(vb, y, sizeof y);
      return ss_error_set(err, SS_EINVAL, "%s has a different %s: %s%s against %s in %s", b->path,
                          same[k], at, y, x, a->path);
    }
  }
  if (b->n != a->n)
    return ss_error_set(err, SS_EINVAL, "%s is shard %d of %d, %s is of %d", b->path, b->k, b->n,
                        a->path, a->n);
  return SS_OK;
}

/* The whole grid's spec and result from the first shard. */
static int grid_from_first(ss_basin_merge *m, ss_error *err) {
  const ss_sweep_shard *s0 = &m->sh[0];
  const ss_json *d = &s0->doc;
  ss_basin_spec *sp = &m->sp;
  ss_basin_spec_default(sp);
  ss_params_default(&sp->base);
  int rc = ss_sweep_shard_params(s0, &sp->base, "", err);
  if (rc) return rc;
  const ss_json *c = ss_json_get(d, "coordinates");
  sp->c1 = c && c->t == SS_JSON_ARR && c->n == 2 && c->items[0].t == SS_JSON_STR
               ? ss_basin_coord_find(c->items[0].str) : -1;
  sp->c2 = c && c->t == SS_JSON_ARR && c->n == 2 && c->items[1].t == SS_JSON_STR
               ? ss_basin_coord_find(c->items[1].str) : -1;
  double n1, n2;
  pair_of(d, "from", &sp->from1, &sp->from2);
  pair_of(d, "to", &sp->to1, &sp->to2);
  pair_of(d, "n", &n1, &n2);
  sp->n1 = (int)n1, sp->n2 = (int)n2;
  const char *around = str_of(d, "around");
  sp->base_state = !around ? -1 : strcmp(around, "steady") == 0 ? SS_BASE_STEADY
                   : strcmp(around, "cycle") == 0            ? SS_BASE_GIVEN
                   : strcmp(around, "initial") == 0          ? SS_BASE_INITIAL : -1;
  sp->att.t_transient = ss_json_num(d, "transient");
  const ss_json *x0 = ss_json_get(d, "base_state");
  if (sp->c1 < 0 || sp->c2 < 0 || sp->base_state < 0 || !isfinite(sp->from1) ||
      !isfinite(sp->to2) || !(sp->att.t_transient >= 0) || !x0 || x0->t != SS_JSON_ARR ||
      x0->n != 6)
    return ss_error_set(err, SS_EINVAL, "%s: the basin's coordinates, range, around, transient or "
                        "base state are missing or unknown", s0->path);
  m->N = s0->n;
  m->by_k = malloc(sizeof *m->by_k * (size_t)m->N);
  ss_basin_result *r = &m->r;
  r->n1 = sp->n1, r->n2 = sp->n2;
  r->total = r->count = s0->total;
  r->first = 0;
  r->cat = malloc(sizeof *r->cat * (r->count ? r->count : 1));
  r->pt = calloc(r->count ? r->count : 1, sizeof *r->pt);
  if (!m->by_k || !r->cat || !r->pt)
    return ss_error_set(err, SS_ENOMEM, "out of memory for %zu points", r->count);
  for (int k = 0; k < m->N; k++) m->by_k[k] = -1;
  for (size_t i = 0; i < r->count; i++) r->cat[i] = -1, r->pt[i].kind = SS_ATT_NONE;
  for (int k = 0; k < 6; k++) {
    r->x0[k] = x0->items[k].t == SS_JSON_NUM ? x0->items[k].num : NAN;
    if (sp->base_state == SS_BASE_GIVEN) sp->given[k] = r->x0[k];
  }
  return SS_OK;
}

static int kind_of(const char *name) {
  static const int kinds[] = {SS_ATT_STEADY, SS_ATT_CYCLE, SS_ATT_IRREGULAR, SS_ATT_FAILED,
                              SS_ATT_UNSETTLED};
  for (size_t k = 0; k < sizeof kinds / sizeof kinds[0]; k++)
    if (strcmp(name, ss_fmt_attractor_kind_name(kinds[k])) == 0) return kinds[k];
  return -1;
}

/* A point's attractor from its JSON (every member the basin writes). */
static int point_of(const ss_sweep_shard *sh, const ss_json *o, ss_attractor *a, size_t *gi,
                    ss_error *err) {
  memset(a, 0, sizeof *a);
  double idx;
  const char *kind = o->t == SS_JSON_OBJ ? str_of(o, "attractor") : NULL;
  int k = kind ? kind_of(kind) : -1;
  const ss_json *st = o->t == SS_JSON_OBJ ? ss_json_get(o, "sticks") : NULL;
  const char *msg = o->t == SS_JSON_OBJ ? str_of(o, "message") : NULL;
  if (k < 0 || ss_json_num_of(o, "index", &idx) || !(idx >= (double)sh->first) ||
      !(idx < (double)(sh->first + sh->count)) || !st || st->t != SS_JSON_ARR || st->n != 2 || !msg)
    return ss_error_set(err, SS_EINVAL, "%s: a point without its index in the shard, attractor, "
                        "sticks or message", sh->path);
  *gi = (size_t)idx;
  a->kind = k;
  a->status = SS_OK;
  a->period = ss_json_num(o, "period");
  a->freq = ss_json_num(o, "freq");
  a->w1_min = ss_json_num(o, "w1_min");
  a->w1_max = ss_json_num(o, "w1_max");
  a->Mshaft_min = ss_json_num(o, "Mshaft_min");
  a->Mshaft_max = ss_json_num(o, "Mshaft_max");
  a->mu_max = ss_json_num(o, "mu_max");
  a->slip = ss_json_num(o, "slip");
  a->lyapunov = ss_json_num(o, "lyapunov");
  a->unstable_period = ss_json_num(o, "unstable_period");
  a->nstick[0] = (int)st->items[0].num, a->nstick[1] = (int)st->items[1].num;
  const char *eq = str_of(o, "eq");
  a->eq_kind = k == SS_ATT_STEADY && eq ? ss_eq_kind_of(eq) : 0;
  snprintf(a->msg, sizeof a->msg, "%s", msg);
  return SS_OK;
}

int ss_basin_merge_add(ss_basin_merge *m, const char *path, ss_error *err) {
  m->named = 1;
  if (m->nsh == m->cap)
    return ss_error_set(err, SS_EINVAL, "%s: more shards than the %d given", path, m->cap);
  ss_sweep_shard *b = &m->sh[m->nsh];
  int rc = basin_load(path, b, &m->partial[m->nsh], err);
  if (rc) return rc;
  int me = m->nsh++;
  if (me == 0) {
    if ((rc = grid_from_first(m, err))) return rc;
  } else if ((rc = basin_same(&m->sh[0], b, err))) {
    return rc;
  }
  if (m->by_k[b->k - 1] >= 0)
    return ss_error_set(err, SS_EINVAL, "shard %d/%d given twice: %s and %s", b->k, m->N,
                        m->sh[m->by_k[b->k - 1]].path, b->path);
  m->by_k[b->k - 1] = me;
  if (m->partial[me]) return SS_OK; /* ss_basin_merge_lacks says so */
  const ss_json *pts = ss_json_get(&b->doc, "points");
  for (size_t j = 0; j < pts->n; j++) {
    size_t gi = 0;
    ss_attractor a;
    if ((rc = point_of(b, &pts->items[j], &a, &gi, err))) return rc;
    m->r.pt[gi] = a;
    m->r.cat[gi] = 0; /* computed: ss_basin_categorise numbers it */
    m->r.done++;
  }
  return SS_OK;
}

int ss_basin_merge_lacks(const ss_basin_merge *m, int k) {
  int i = m->by_k[k];
  return i < 0 ? 1 : m->partial[i] ? 2 : 0;
}
