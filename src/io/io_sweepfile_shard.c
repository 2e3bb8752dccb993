/* A shard of a sweep or map read back (sweepfile.h): its JSON read and
 * checked, compared with another shard, the whole grid's spec and the points
 * read back from it, as io_sweepfile_json.c wrote them. */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "stickslip/sweepfile.h"

double ss_sweep_param_value(const ss_param_info *pi, const ss_json *v) {
  double x = NAN;
  if (v->t == SS_JSON_STR && (pi->flags & SS_PF_ENUM)) {
    for (int c = 0; pi->choices[c]; c++)
      if (strcmp(pi->choices[c], v->str) == 0) x = c;
  } else if (v->t == SS_JSON_NUM) {
    x = v->num;
  }
  return x;
}

void ss_sweep_shard_free(ss_sweep_shard *sh) {
  ss_json_free(&sh->doc);
  sh->command = sh->build = NULL;
}

/* The members a sweep's JSON has: SS_OK, or SS_EINVAL (sh->doc freed). */
static int shard_members(ss_sweep_shard *sh, ss_error *err) {
  const ss_json *d = &sh->doc, *sv = ss_json_get(d, "shard"), *pts = ss_json_get(d, "points");
  double tot, first, count;
  if (d->t != SS_JSON_OBJ || !ss_json_get(d, "param1") || !pts || pts->t != SS_JSON_ARR || !sv ||
      sv->t != SS_JSON_ARR || sv->n != 2 || ss_json_num_of(d, "total", &tot) ||
      ss_json_num_of(d, "first", &first) || ss_json_num_of(d, "count", &count)) {
    const ss_json *k = d->t == SS_JSON_OBJ ? ss_json_get(d, "kind") : NULL;
    int basin = k && k->t == SS_JSON_STR && k->str && strcmp(k->str, "basin") == 0;
    ss_sweep_shard_free(sh);
    if (basin)
      return ss_error_set(err, SS_EINVAL, "%s is a basin's JSON, not a sweep's: the shards merged "
                          "together are all of one kind", sh->path);
    return ss_error_set(err, SS_EINVAL, "%s is not the JSON of a sweep (sweep ... to FILE.json)",
                        sh->path);
  }
  const ss_json *c = ss_json_get(d, "command"), *b = ss_json_get(d, "build");
  if (!c || c->t != SS_JSON_STR || !b || b->t != SS_JSON_STR || !ss_json_get(d, "params") ||
      !ss_json_get(d, "track")) {
    ss_sweep_shard_free(sh);
    return ss_error_set(err, SS_EINVAL, "%s has no command, build or parameters in it (written by "
                                        "an older stickslip): compute the shard again",
                        sh->path);
  }
  sh->command = c->str, sh->build = b->str;
  sh->k = (int)sv->items[0].num, sh->n = (int)sv->items[1].num;
  sh->total = (size_t)tot, sh->first = (size_t)first, sh->count = (size_t)count;
  return SS_OK;
}

int ss_sweep_shard_read(const char *path, const char *what, const char *csv_note,
                        ss_sweep_shard *sh, ss_error *err) {
  memset(sh, 0, sizeof *sh);
  sh->path = path;
  const char *dot = strrchr(path, '.');
  if (dot && strcasecmp(dot, ".csv") == 0)
    return ss_error_set(err, SS_EINVAL, "%s: a CSV shard does not carry the command, the "
                                        "parameters and the build that merge checks; write the "
                                        "shards with to FILE.json%s",
                        path, csv_note);
  size_t len;
  ss_error e;
  char *text = ss_read_file(path, &len, &e);
  if (!text) return ss_error_set(err, e.code, "cannot read '%s': %s", path, e.msg);
  int rc = ss_json_parse(text, len, &sh->doc, &e);
  free(text);
  if (rc)
    return ss_error_set(err, SS_EINVAL, "%s is not valid JSON (%s): expected the JSON of a %s "
                                        "... to FILE.json",
                        path, e.msg, what);
  return SS_OK;
}

int ss_sweep_shard_load(const char *path, ss_sweep_shard *sh, ss_error *err) {
  int rc = ss_sweep_shard_read(path, "sweep", " (their CSV parts join with cat)", sh, err);
  if (rc) return rc;
  if ((rc = shard_members(sh, err))) return rc;
  size_t first = 0, count = 0;
  if (sh->n >= 1 && sh->k >= 1 && sh->k <= sh->n)
    ss_sweep_shard_range(sh->total, sh->k - 1, sh->n, &first, &count);
  if (sh->n < 1 || sh->k < 1 || sh->k > sh->n || sh->first + sh->count > sh->total ||
      sh->first != first || sh->count != count) {
    ss_sweep_shard_free(sh);
    return ss_error_set(err, SS_EINVAL, "%s: shard %d/%d with points %zu .. +%zu of %zu does not "
                                        "fit the grid",
                        path, sh->k, sh->n, sh->first, sh->count, sh->total);
  }
  return SS_OK;
}

int ss_sweep_shard_incomplete(const ss_sweep_shard *sh) {
  return ss_json_bool(&sh->doc, "partial") ||
         ss_json_num(&sh->doc, "done") != ss_json_num(&sh->doc, "count");
}

/* What the first differing parameter is, for the message. */
void ss_sweep_params_diff(const ss_json *a, const ss_json *b, char *buf, size_t size) {
  for (size_t i = 0; a && b && a->t == SS_JSON_OBJ && b->t == SS_JSON_OBJ && i < a->n; i++) {
    const ss_json *vb = ss_json_get(b, a->keys[i]);
    if (!ss_json_equal(&a->items[i], vb)) {
      char x[64], y[64];
      ss_json_text(&a->items[i], x, sizeof x), ss_json_text(vb, y, sizeof y);
      snprintf(buf, size, "%s = %s against %s", a->keys[i], y, x);
      return;
    }
  }
  snprintf(buf, size, "a parameter the other does not have");
}

int ss_sweep_shard_same_origin(const ss_sweep_shard *a, const ss_sweep_shard *b, ss_error *err) {
  if (strcmp(a->command, b->command) != 0)
    return ss_error_set(err, SS_EINVAL, "%s is a shard of another command: '%s' against '%s' in %s",
                        b->path, b->command, a->command, a->path);
  if (strcmp(a->build, b->build) != 0)
    return ss_error_set(err, SS_EINVAL, "%s was computed by another build: '%s' against '%s' in %s",
                        b->path, b->build, a->build, a->path);
  const ss_json *pa = ss_json_get(&a->doc, "params"), *pb = ss_json_get(&b->doc, "params");
  if (!ss_json_equal(pa, pb)) {
    char why[200];
    ss_sweep_params_diff(pa, pb, why, sizeof why);
    return ss_error_set(err, SS_EINVAL, "%s has a different parameter set: %s in %s", b->path,
                        why, a->path);
  }
  return SS_OK;
}

int ss_sweep_shard_same(const ss_sweep_shard *a, const ss_sweep_shard *b, ss_error *err) {
  const ss_json *da = ss_json_get(&a->doc, "drive"), *db = ss_json_get(&b->doc, "drive");
  if (da || db) { /* a description's sweep: the same drive, element for element */
    const ss_json *na = da ? ss_json_get(da, "name") : NULL, *nb = db ? ss_json_get(db, "name") : NULL;
    char wa[96], wb[96];
    snprintf(wa, sizeof wa, "drive %s", na && na->t == SS_JSON_STR ? na->str : "?");
    snprintf(wb, sizeof wb, "drive %s", nb && nb->t == SS_JSON_STR ? nb->str : "?");
    const char *sa = da ? wa : "the paper's drive (the parameter table)";
    const char *sb = db ? wb : "the paper's drive (the parameter table)";
    if (!da || !db || !ss_json_equal(ss_json_get(da, "text"), ss_json_get(db, "text")))
      return ss_error_set(err, SS_EINVAL, "%s is a sweep of %s, %s of %s%s: shards of "
                          "different drives are not merged", b->path, sb, a->path, sa,
                          da && db && strcmp(sa, sb) == 0 ? " (its elements or parameters differ)"
                                                          : "");
  }
  int rc = ss_sweep_shard_same_origin(a, b, err);
  if (rc) return rc;
  static const char *const same[] = {"param1", "param2", "transient", "track", "boundary_tol",
                                     "total"};
  for (size_t k = 0; k < sizeof same / sizeof same[0]; k++)
    if (!ss_json_equal(ss_json_get(&a->doc, same[k]), ss_json_get(&b->doc, same[k])))
      return ss_error_set(err, SS_EINVAL, "%s has a different %s than %s", b->path, same[k],
                          a->path);
  if (b->n != a->n)
    return ss_error_set(err, SS_EINVAL, "%s is shard %d of %d, %s is of %d", b->path, b->k, b->n,
                        a->path, a->n);
  return SS_OK;
}

int ss_sweep_shard_params(const ss_sweep_shard *sh, ss_params *p, const char *note,
                          ss_error *err) {
  const ss_json *params = ss_json_get(&sh->doc, "params");
  for (size_t i = 0; params->t == SS_JSON_OBJ && i < params->n; i++) {
    const ss_param_info *pi = ss_param_find(params->keys[i]);
    if (!pi)
      return ss_error_set(err, SS_EINVAL, "%s: unknown parameter '%s'%s", sh->path,
                          params->keys[i], note);
    double x = ss_sweep_param_value(pi, &params->items[i]);
    ss_error e;
    if (ss_param_set(p, pi, x, &e)) return ss_error_set(err, SS_EINVAL, "%s: %s", sh->path, e.msg);
  }
  return SS_OK;
}

/* "param1" and "param2": the grid. */
static int spec_grid(const ss_sweep_shard *sh, ss_sweep_spec *sp, ss_error *err) {
  for (int pass = 0; pass < 2; pass++) {
    const ss_json *p = ss_json_get(&sh->doc, pass ? "param2" : "param1");
    if (pass && (!p || p->t == SS_JSON_NULL)) break;
    const ss_json *name = ss_json_get(p, "name"), *unit = ss_json_get(p, "unit");
    const ss_param_info *pi = !name || name->t != SS_JSON_STR ? NULL
                              : sp->drive_text ? ss_sweep_drive_param(name->str, unit && unit->t == SS_JSON_STR ? unit->str : "")
                                               : ss_param_find(name->str);
    double from = ss_json_num(p, "from"), to = ss_json_num(p, "to"), n = ss_json_num(p, "n");
    if (!pi || !isfinite(from) || !isfinite(to) || !(n >= 1))
      return ss_error_set(err, SS_EINVAL, "%s: the grid of %s is not readable", sh->path,
                          pass ? "param2" : "param1");
    if (pass) sp->p2 = pi, sp->from2 = from, sp->to2 = to, sp->n2 = (int)n;
    else sp->p1 = pi, sp->from1 = from, sp->to1 = to, sp->n1 = (int)n;
  }
  return SS_OK;
}

/* "track" and "transient". */
static int spec_track(const ss_sweep_shard *sh, ss_sweep_spec *sp, ss_error *err) {
  const ss_json *tr = ss_json_get(&sh->doc, "track");
  sp->track = -1;
  for (int i = 0; i < 3; i++)
    if (tr && tr->t == SS_JSON_STR && strcmp(tr->str, ss_sweep_track_names[i]) == 0) sp->track = i;
  if (sp->track < 0) return ss_error_set(err, SS_EINVAL, "%s: unknown track", sh->path);
  const ss_json *t = ss_json_get(&sh->doc, "transient");
  if (!t || t->t != SS_JSON_OBJ) return SS_OK;
  sp->transient = 1;
  sp->t_end = ss_json_num(t, "t_end");
  sp->t_settle = ss_json_num(t, "t_settle");
  const ss_json *ser = ss_json_get(t, "series");
  if (!ser || ser->t != SS_JSON_ARR || ser->n > SS_SWEEP_MAX_SERIES)
    return ss_error_set(err, SS_EINVAL, "%s: the transient's series are not readable", sh->path);
  sp->nseries = (int)ser->n;
  for (size_t j = 0; j < ser->n; j++) {
    sp->series[j] = ser->items[j].t != SS_JSON_STR ? NULL
                    : sp->drive_text ? ss_sweep_drive_series(ser->items[j].str, NULL)
                                     : ss_series_find(ser->items[j].str);
    if (!sp->series[j])
      return ss_error_set(err, SS_EINVAL, "%s: unknown series in the transient", sh->path);
  }
  const ss_json *pk = ss_json_get(t, "peaks");
  if (pk) { /* an orbit diagram's */
    double K = ss_json_num(t, "returns");
    sp->peaks = pk->t == SS_JSON_STR ? ss_series_find(pk->str) : NULL;
    if (!sp->peaks || !sp->peaks->eval || !(K >= 1 && K <= SS_SWEEP_MAX_PEAKS) || K != floor(K))
      return ss_error_set(err, SS_EINVAL, "%s: the transient's peaks or returns are not readable",
                          sh->path);
    sp->peaks_returns = (int)K;
  }
  return SS_OK;
}

int ss_sweep_shard_spec(const ss_sweep_shard *sh, ss_sweep_spec *sp, ss_error *err) {
  ss_sweep_spec_default(sp);
  const ss_json *dv = ss_json_get(&sh->doc, "drive");
  if (dv) { /* a description's sweep: its text and name (borrowed from sh->doc) */
    const ss_json *t = ss_json_get(dv, "text"), *nm = ss_json_get(dv, "name");
    if (!t || t->t != SS_JSON_STR || !nm || nm->t != SS_JSON_STR)
      return ss_error_set(err, SS_EINVAL, "%s: the drive is not readable", sh->path);
    sp->drive_text = t->str;
    snprintf(sp->drive_name, sizeof sp->drive_name, "%s", nm->str);
  }
  int rc;
  if ((rc = ss_sweep_shard_params(sh, &sp->base, " (a shard of another version)", err)) ||
      (rc = spec_grid(sh, sp, err)) || (rc = spec_track(sh, sp, err)))
    return rc;
  if ((size_t)sp->n1 * (size_t)(sp->p2 ? sp->n2 : 1) != sh->total)
    return ss_error_set(err, SS_EINVAL, "%s: %zu points, but the grid has %d x %d", sh->path,
                        sh->total, sp->n1, sp->p2 ? sp->n2 : 1);
  return SS_OK;
}

/* The states of a point. */
static int point_states(const ss_sweep_shard *sh, const ss_json *st, size_t gi,
                        ss_sweep_point *pt, ss_error *err) {
  pt->n_eq = (int)st->n;
  for (size_t k = 0; k < st->n; k++) {
    const ss_json *q = &st->items[k];
    const ss_json *kn = ss_json_get(q, "kind"), *bn = ss_json_get(q, "branch");
    int kind = kn && kn->t == SS_JSON_STR ? ss_eq_kind_of(kn->str) : -1;
    int br = bn && bn->t == SS_JSON_STR ? ss_eq_branch_of(bn->str) : -1;
    if (kind < 0 || br < 0)
      return ss_error_set(err, SS_EINVAL, "%s: point %zu: unknown kind or branch of a state",
                          sh->path, gi);
    pt->eq[k] = (ss_sweep_eq){kind, br, ss_json_bool(q, "stable"), ss_json_num(q, "s"),
                              ss_json_num(q, "max_re"), ss_json_num(q, "freq")};
  }
  return SS_OK;
}

/* The transient's results of a point. */
static int point_transient(const ss_sweep_shard *sh, const ss_sweep_spec *sp, const ss_json *o,
                           size_t gi, ss_sweep_point *pt, ss_error *err) {
  const ss_json *ser = ss_json_get(o, "series"), *sf = ss_json_get(o, "stick_frac");
  for (int j = 0; j < sp->nseries; j++) {
    const ss_json *mm = ss_json_get(ser, sp->series[j]->name);
    if (!mm || mm->t != SS_JSON_ARR || mm->n != 2)
      return ss_error_set(err, SS_EINVAL, "%s: point %zu: no series %s", sh->path, gi,
                          sp->series[j]->name);
    pt->smin[j] = mm->items[0].t == SS_JSON_NUM ? mm->items[0].num : NAN;
    pt->smax[j] = mm->items[1].t == SS_JSON_NUM ? mm->items[1].num : NAN;
  }
  if (!sf || sf->t != SS_JSON_ARR || sf->n != 2)
    return ss_error_set(err, SS_EINVAL, "%s: point %zu: no stick_frac", sh->path, gi);
  for (int w = 0; w < 2; w++)
    pt->stick_frac[w] = sf->items[w].t == SS_JSON_NUM ? sf->items[w].num : NAN;
  pt->sim_status = (int)ss_json_num(o, "sim_status");
  pt->cycle_found = ss_json_bool(o, "cycle_found");
  pt->cycle_converged = ss_json_bool(o, "cycle_converged");
  pt->period = ss_json_num(o, "period");
  if (!sp->peaks) return SS_OK;
  const ss_json *pk = ss_json_get(o, "peaks");
  if (!pk || pk->t != SS_JSON_ARR || pk->n > (size_t)sp->peaks_returns)
    return ss_error_set(err, SS_EINVAL, "%s: point %zu: no peaks (or more than %d)", sh->path, gi,
                        sp->peaks_returns);
  if (pk->n) {
    pt->peaks = malloc(sizeof *pt->peaks * pk->n);
    if (!pt->peaks) return ss_error_set(err, SS_ENOMEM, "out of memory");
  }
  pt->npeaks = (int)pk->n;
  for (size_t k = 0; k < pk->n; k++) {
    if (pk->items[k].t != SS_JSON_NUM)
      return ss_error_set(err, SS_EINVAL, "%s: point %zu: peak %zu is not a number", sh->path, gi,
                          k + 1);
    pt->peaks[k] = pk->items[k].num;
  }
  return SS_OK;
}

int ss_sweep_shard_point(const ss_sweep_shard *sh, const ss_sweep_spec *sp, const ss_json *o,
                         size_t gi, ss_sweep_point *pt, ss_error *err) {
  memset(pt, 0, sizeof *pt);
  if (!o || o->t != SS_JSON_OBJ || ss_json_num(o, "index") != (double)gi)
    return ss_error_set(err, SS_EINVAL, "%s: point %zu is not the grid's point %zu", sh->path,
                        (size_t)(gi - sh->first), gi);
  pt->index = gi;
  pt->i1 = (int)ss_json_num(o, "i1");
  pt->i2 = (int)ss_json_num(o, "i2");
  pt->x1 = ss_json_num(o, "x1");
  pt->x2 = sp->p2 ? ss_json_num(o, "x2") : 0;
  pt->done = ss_json_bool(o, "done");
  pt->eq_status = (int)ss_json_num(o, "eq_status");
  pt->tracked = (int)ss_json_num(o, "tracked");
  pt->sigma = ss_json_num(o, "sigma");
  pt->sigma_freq = ss_json_num(o, "freq");
  pt->period = NAN;
  const ss_json *st = ss_json_get(o, "states");
  if (!st || st->t != SS_JSON_ARR || st->n > SS_EQ_MAX || pt->tracked >= (int)st->n ||
      !isfinite(ss_json_num(o, "eq_status")))
    return ss_error_set(err, SS_EINVAL, "%s: point %zu is not readable (states)", sh->path, gi);
  int rc = point_states(sh, st, gi, pt, err);
  if (!rc && sp->transient && pt->done) rc = point_transient(sh, sp, o, gi, pt, err);
  if (rc) return rc;
  const ss_json *m = ss_json_get(o, "message");
  const char *msg = m && m->t == SS_JSON_STR ? m->str : "";
  int n = snprintf(pt->msg, sizeof pt->msg, "%s", msg);
  if (n >= (int)sizeof pt->msg) { /* as the library shortens it */
    memcpy(pt->msg + sizeof pt->msg - 4, "...", 4);
    pt->msg_full = strdup(msg);
    if (!pt->msg_full) return ss_error_set(err, SS_ENOMEM, "out of memory");
  }
  return SS_OK;
}

char *ss_sweep_shard_sibling(const ss_sweep_shard *sh, int j) {
  const char *base = strrchr(sh->path, '/');
  base = base ? base + 1 : sh->path;
  char kt[16];
  snprintf(kt, sizeof kt, "%d", sh->k);
  const char *hit = NULL;
  for (const char *q = base; (q = strstr(q, kt)); q++) {
    int before = q > base && q[-1] >= '0' && q[-1] <= '9';
    int after = q[strlen(kt)] >= '0' && q[strlen(kt)] <= '9';
    if (!before && !after) hit = q;
  }
  if (!hit) return NULL;
  size_t len = strlen(sh->path) + 16;
  char *out = malloc(len);
  if (out)
    snprintf(out, len, "%.*s%d%s", (int)(hit - sh->path), sh->path, j, hit + strlen(kt));
  return out;
}
