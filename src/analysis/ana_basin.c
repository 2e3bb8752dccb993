/* Basins of attraction: a grid of start states over two coordinates, each
 * point's attractor (ss_attractor_find) on a pool of threads (ssi_parallel_for)
 * that take the next index from a shared counter and write into their own
 * slot; then the attractors grouped into categories in grid order
 * (stickslip/attractor.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ana_internal.h"
#include "stickslip/attractor.h"

static const struct {
  const char *name, *unit, *label;
} coords[SS_BC_COUNT] = {
    {"w1", "rad/s", "\u03c6\u0307<sub>1</sub>(0)"},
    {"w2", "rad/s", "\u03c6\u0307<sub>2</sub>(0)"},
    {"wr", "rad/s", "\u03c6\u0307<sub>r</sub>(0)"},
    {"twist", "rad", "\u03c6<sub>2</sub>(0) \u2212 \u03c6<sub>1</sub>(0)"},
    {"rtwist", "rad", "\u03c6<sub>r</sub>(0) \u2212 u\u2009\u03c6<sub>2</sub>(0)"},
};

const char *ss_basin_coord_name(int c) { return c >= 0 && c < SS_BC_COUNT ? coords[c].name : NULL; }
const char *ss_basin_coord_unit(int c) { return c >= 0 && c < SS_BC_COUNT ? coords[c].unit : NULL; }
const char *ss_basin_coord_label(int c) {
  return c >= 0 && c < SS_BC_COUNT ? coords[c].label : NULL;
}

int ss_basin_coord_find(const char *name) {
  for (int c = 0; c < SS_BC_COUNT; c++)
    if (strcmp(name, coords[c].name) == 0) return c;
  return -1;
}

const char *ss_basin_spec_name(const ss_basin_spec *s, int which) {
  int k = which == 1 ? 0 : 1;
  return s->sys ? s->sc[k].name : ss_basin_coord_name(k ? s->c2 : s->c1);
}
const char *ss_basin_spec_unit(const ss_basin_spec *s, int which) {
  int k = which == 1 ? 0 : 1;
  return s->sys ? (s->sc[k].kind == SS_BSC_RATE ? "rad/s" : "rad")
                : ss_basin_coord_unit(k ? s->c2 : s->c1);
}
const char *ss_basin_spec_label(const ss_basin_spec *s, int which) {
  int k = which == 1 ? 0 : 1;
  return s->sys ? s->sc[k].name : ss_basin_coord_label(k ? s->c2 : s->c1);
}

double ss_basin_base_value(const ss_basin_spec *sp, const ss_basin_result *r, int which) {
  int k = which == 1 ? 0 : 1;
  if (sp->sys) {
    const ss_system *S = sp->sys;
    const ss_basin_sysc *c = &sp->sc[k];
    ss_quantity q = {.kind = c->kind == SS_BSC_RATE ? SS_QTY_RATE : SS_QTY_TWIST, .idx = c->idx,
                     .g = c->g};
    int mode[SS_SYS_NC_MAX] = {0};
    return ss_quantity_value(S, &q, r->sys_x0, mode);
  }
  const ss_params *p = &sp->base;
  const double *x = r->x0;
  double wv = p->v / p->r;
  switch (k ? sp->c2 : sp->c1) {
  case SS_BC_W1: return x[SS_Z1] + wv;
  case SS_BC_W2: return x[SS_Z2] + wv;
  case SS_BC_WR: return x[SS_ZR] + p->u * wv;
  case SS_BC_TWIST: return x[SS_TH2] - x[SS_TH1];
  case SS_BC_RTWIST: return x[SS_THR] - p->u * x[SS_TH2];
  default: return NAN;
  }
}

void ss_basin_spec_default(ss_basin_spec *s) {
  memset(s, 0, sizeof *s);
  ss_params_default(&s->base);
  s->c1 = SS_BC_W1;
  s->c2 = SS_BC_W2;
  s->n1 = s->n2 = 1;
  ss_attractor_opts_default(&s->att);
  s->shard_n = 1;
}

static double grid_value(double from, double to, int n, int i) {
  if (n <= 1) return from;
  if (i == n - 1) return to;
  return from + (to - from) * (double)i / (double)(n - 1);
}

double ss_basin_value(const ss_basin_spec *s, int which, int i) {
  return which == 1 ? grid_value(s->from1, s->to1, s->n1, i) : grid_value(s->from2, s->to2, s->n2, i);
}

/* The start state: the base with coordinate c set to v (in the order rates,
 * axle twist, motor shaft twist, so that both twists can be set). */
static void set_coord(const ss_params *p, double *y, int c, double v) {
  double w = p->v / p->r;
  switch (c) {
  case SS_BC_W1: y[SS_Z1] = v - w; break;
  case SS_BC_W2: y[SS_Z2] = v - w; break;
  case SS_BC_WR: y[SS_ZR] = v - p->u * w; break;
  case SS_BC_TWIST: {
    double rt = y[SS_THR] - p->u * y[SS_TH2];
    y[SS_TH2] = y[SS_TH1] + v;
    y[SS_THR] = p->u * y[SS_TH2] + rt; /* keeps the motor shaft's twist */
    break;
  }
  case SS_BC_RTWIST: y[SS_THR] = p->u * y[SS_TH2] + v; break;
  default: break;
  }
}

void ss_basin_start(const ss_basin_spec *sp, const double x0[SS_NY], int i1, int i2,
                    ss_sim_state *st) {
  double v1 = ss_basin_value(sp, 1, i1), v2 = ss_basin_value(sp, 2, i2);
  double y[SS_NY];
  memcpy(y, x0, sizeof y);
  int a = sp->c1, b = sp->c2;
  double va = v1, vb = v2;
  if (a > b) { /* twist before rtwist */
    int t = a;
    a = b, b = t;
    double tv = va;
    va = vb, vb = tv;
  }
  set_coord(&sp->base, y, a, va);
  set_coord(&sp->base, y, b, vb);
  ss_sim_state_from_y(&sp->base, 0, y, st);
}

typedef struct basin_job {
  const ss_basin_spec *sp;
  ss_basin_result *r;
} basin_job;

/* Point i of the shard: its start state and attractor; done unless stopped. */
static int basin_task(void *ctx, size_t i) {
  const basin_job *J = ctx;
  const ss_basin_spec *sp = J->sp;
  ss_basin_result *r = J->r;
  if (sp->only && !sp->only[i]) return 0; /* left as a stop leaves it */
  size_t gi = r->first + i;
  int i1 = (int)(gi % (size_t)sp->n1), i2 = (int)(gi / (size_t)sp->n1);
  ss_error e;
  if (sp->sys) {
    ss_sys_state st;
    if (ss_basin_start_sys(sp, r->sys_x0, i1, i2, &st, &e)) {
      memset(&r->pt[i], 0, sizeof r->pt[i]);
      r->pt[i].kind = SS_ATT_FAILED, r->pt[i].status = SS_EINVAL;
      snprintf(r->pt[i].msg, sizeof r->pt[i].msg, "%.150s", e.msg);
      return 1;
    }
    /* the spec's two quantities; each part's steady state; a cycle reduced */
    ss_attractor_opts o = sp->att;
    o.orbit.qty = sp->qty;
    o.orbit.nqty = sp->qty[1].kind >= 0 ? 2 : 1;
    ss_sys_attractor_way way = {.q_w = 0, .q_m = o.orbit.nqty - 1 ? 1 : -1,
                                .match = SS_ATT_MATCH_PARTS, .eq = r->eq, .reduce = 1};
    ss_sys_attractor_find(sp->sys, &sp->base, &st, &o, &way, sp->stop, &r->pt[i], &e);
  } else {
    ss_sim_state st;
    ss_basin_start(sp, r->x0, i1, i2, &st);
    ss_attractor_find(&sp->base, &st, &sp->att, sp->stop, &r->pt[i], &e);
  }
  return r->pt[i].kind != SS_ATT_NONE && r->pt[i].status != SS_EINTR;
}

void ss_basin_result_free(ss_basin_result *r) {
  if (!r) return;
  free(r->cat);
  free(r->pt);
  free(r->eq);
  free(r->sys);
  r->eq = NULL;
  r->sys = NULL;
  r->cat = NULL;
  r->pt = NULL;
  r->count = r->done = 0;
  r->ncat = 0;
}

static int kind_rank(int k) {
  switch (k) {
  case SS_ATT_STEADY: return 0;
  case SS_ATT_CYCLE: return 1;
  case SS_ATT_IRREGULAR: return 2;
  case SS_ATT_UNSETTLED: return 3;
  default: return 4;
  }
}

static int cat_cmp(const void *va, const void *vb) {
  const ss_basin_cat *a = va, *b = vb;
  int ra = kind_rank(a->a.kind), rb = kind_rank(b->a.kind);
  if (ra != rb) return ra < rb ? -1 : 1;
  double ka = a->a.kind == SS_ATT_STEADY ? a->a.slip : a->a.period;
  double kb = b->a.kind == SS_ATT_STEADY ? b->a.slip : b->a.period;
  if (ka != kb && !isnan(ka) && !isnan(kb)) return ka < kb ? -1 : 1;
  return a->id - b->id; /* first found first */
}

/* A description's steady states as "#1" or "#1+#3" (equilibria's numbers). */
static void eq_names(unsigned set, char *buf, size_t size) {
  buf[0] = 0;
  for (int i = 0; i < 32; i++)
    if (set & (1u << i)) {
      size_t l = strlen(buf);
      snprintf(buf + l, size - l, "%s#%d", l ? "+" : "", i + 1);
    }
}

static void cat_label_sys(const ss_basin_spec *sp, ss_basin_cat *c) {
  const ss_attractor *a = &c->a;
  char set[64];
  switch (a->kind) {
  case SS_ATT_STEADY:
    eq_names(a->eq_set, set, sizeof set);
    if (a->eq_kind == SS_EQ_STUCK)
      snprintf(c->label, sizeof c->label, "steady %s, stuck", set);
    else
      snprintf(c->label, sizeof c->label, "steady %s, slip %.3g m/s", set, a->slip);
    break;
  case SS_ATT_CYCLE:
    snprintf(c->label, sizeof c->label, "cycle %.5g s (%.3g Hz), %.24s %.3f..%.3f rad/s",
             a->period, a->freq, sp->qname[0], a->w1_min, a->w1_max);
    break;
  case SS_ATT_IRREGULAR:
    snprintf(c->label, sizeof c->label, "irregular, %.24s %.2f..%.2f rad/s", sp->qname[0],
             a->w1_min, a->w1_max);
    break;
  case SS_ATT_UNSETTLED:
    snprintf(c->label, sizeof c->label, "unsettled (small, drifting)");
    break;
  default: snprintf(c->label, sizeof c->label, "failed"); break;
  }
}

static void cat_label(const ss_params *p, ss_basin_cat *c) {
  const ss_attractor *a = &c->a;
  switch (a->kind) {
  case SS_ATT_STEADY:
    if (a->eq_kind == SS_EQ_STUCK)
      snprintf(c->label, sizeof c->label, "steady, stuck");
    else
      snprintf(c->label, sizeof c->label, "steady rolling, slip %.3g m/s", a->slip);
    break;
  case SS_ATT_CYCLE:
    snprintf(c->label, sizeof c->label, "cycle %.5g s (%.3g Hz), w1 %.3f..%.3f rad/s", a->period,
             a->freq, a->w1_min, a->w1_max);
    break;
  case SS_ATT_IRREGULAR:
    snprintf(c->label, sizeof c->label, "irregular, w1 %.2f..%.2f rad/s", a->w1_min, a->w1_max);
    break;
  case SS_ATT_UNSETTLED:
    snprintf(c->label, sizeof c->label, "unsettled (small, drifting)");
    break;
  default: snprintf(c->label, sizeof c->label, "failed"); break;
  }
  (void)p;
}

/* Groups the points' attractors (grid order: deterministic), then orders the
 * categories and renumbers the points. */
void ss_basin_categorise(const ss_basin_spec *sp, ss_basin_result *r) {
  r->ncat = 0;
  for (size_t i = 0; i < r->count; i++) {
    const ss_attractor *a = &r->pt[i];
    r->cat[i] = -1;
    if (a->kind == SS_ATT_NONE || a->status == SS_EINTR) continue;
    int c = -1;
    for (int k = 0; k < r->ncat && c < 0; k++)
      if (ss_attractor_same(&r->cats[k].a, a, &sp->att)) c = k;
    if (c < 0) {
      if (r->ncat < SS_BASIN_MAX_CAT) {
        c = r->ncat++;
        memset(&r->cats[c], 0, sizeof r->cats[c]);
        r->cats[c].id = c;
        r->cats[c].a = *a;
      } else {
        c = SS_BASIN_MAX_CAT - 1; /* "other" */
      }
    }
    r->cats[c].count++;
    r->cat[i] = c;
  }
  qsort(r->cats, (size_t)r->ncat, sizeof r->cats[0], cat_cmp);
  int map[SS_BASIN_MAX_CAT];
  for (int k = 0; k < r->ncat; k++) map[r->cats[k].id] = k;
  for (int k = 0; k < r->ncat; k++) {
    r->cats[k].id = k;
    if (sp->sys) cat_label_sys(sp, &r->cats[k]);
    else cat_label(&sp->base, &r->cats[k]);
  }
  if (r->ncat == SS_BASIN_MAX_CAT)
    snprintf(r->cats[SS_BASIN_MAX_CAT - 1].label, sizeof r->cats[0].label, "other");
  for (size_t i = 0; i < r->count; i++)
    if (r->cat[i] >= 0) r->cat[i] = map[r->cat[i]];
}

static int base_state(const ss_basin_spec *sp, double *y, ss_error *err) {
  ss_initial_state(&sp->base, y);
  if (sp->base_state == SS_BASE_GIVEN) {
    for (int i = 0; i < SS_NY; i++)
      if (!isfinite(sp->given[i]))
        return ss_error_set(err, SS_EINVAL, "basin: the given base state is not finite");
    memcpy(y, sp->given, sizeof(double) * SS_NY);
    for (int i = SS_WM; i < SS_NY; i++) y[i] = 0;
    return SS_OK;
  }
  if (sp->base_state != SS_BASE_STEADY) return SS_OK;
  ss_equilibria e;
  int rc = ss_equilibria_find(&sp->base, NULL, &e, err);
  if (rc) return rc;
  int best = -1;
  for (int i = 0; i < e.n; i++)
    if (e.eq[i].stable && e.eq[i].kind != SS_EQ_STUCK &&
        (best < 0 || fabs(e.eq[i].s) > fabs(e.eq[best].s)))
      best = i;
  if (best < 0)
    return ss_error_set(err, SS_ENOTFOUND,
                        "basin: no stable sliding steady state at these parameters to take the "
                        "other coordinates from (use the initial state)");
  const ss_equilibrium *q = &e.eq[best];
  memset(y, 0, sizeof(double) * SS_NY);
  y[SS_TH1] = 0;
  y[SS_TH2] = q->twist;
  y[SS_THR] = sp->base.u * q->twist + q->rtwist;
  y[SS_Z1] = y[SS_Z2] = q->s / sp->base.r;
  y[SS_ZR] = sp->base.u * q->s / sp->base.r;
  return SS_OK;
}

/* A description's base state: its rolling state, or the stable sliding
 * steady state of each part (of largest slip) merged. */
static int base_state_sys(const ss_basin_spec *sp, ss_basin_result *r, ss_error *err) {
  const ss_system *S = sp->sys;
  ss_sys_state st;
  ss_sys_initial_state(S, &st);
  memcpy(r->sys_x0, st.y, sizeof(double) * (size_t)S->dim);
  if (sp->base_state == SS_BASE_INITIAL) return SS_OK;
  if (sp->base_state != SS_BASE_STEADY)
    return ss_error_set(err, SS_EINVAL, "basin: on drive %s the other coordinates come from "
                        "the rolling state (around initial) or the stable steady state (around "
                        "steady)", sp->drive);
  int done[SS_SYS_MAX] = {0};
  for (int part = 0; part < S->nparts; part++) {
    if (done[part]) continue;
    int best = -1;
    for (int i = 0; i < r->eq->n; i++) {
      const ss_sys_steady *q = &r->eq->st[i];
      if ((q->part != part && q->other != part) || !q->stable || q->nstuck) continue;
      if (best < 0 || fabs(q->sigma) > fabs(r->eq->st[best].sigma)) best = i;
    }
    if (best < 0)
      return ss_error_set(err, SS_ENOTFOUND,
                          "basin: drive %s has no stable sliding steady state%s at these "
                          "parameters to take the other coordinates from (use around initial, "
                          "the rolling state)", sp->drive,
                          S->nparts > 1 ? " of one of its parts" : "");
    const ss_sys_steady *q = &r->eq->st[best];
    done[q->part] = 1;
    if (q->other >= 0) done[q->other] = 1;
    for (int j = 0; j < S->n; j++)
      if (S->part[j] == q->part || S->part[j] == q->other)
        r->sys_x0[j] = q->y[j], r->sys_x0[S->n + j] = q->y[S->n + j];
  }
  return SS_OK;
}

/* The checks of a description's basin, its steady states and base state. */
static int sys_prepare(const ss_basin_spec *sp, ss_basin_result *out, ss_error *err) {
  const ss_system *S = sp->sys;
  int rc = ss_system_need_constant(S, "basins of attraction", err);
  if (rc) return rc;
  for (int k = 0; k < 2; k++) {
    const ss_basin_sysc *c = &sp->sc[k];
    if ((c->kind == SS_BSC_RATE && (c->idx < 0 || c->idx >= S->n || !(c->g != 0))) ||
        (c->kind == SS_BSC_TWIST && (c->idx < 0 || c->idx >= S->nl)) ||
        (c->kind != SS_BSC_RATE && c->kind != SS_BSC_TWIST))
      return ss_error_set(err, SS_EINVAL, "basin: coordinate %d (%s) is not one of drive %s's",
                          k + 1, c->name, sp->drive);
  }
  if (sp->sc[0].kind == sp->sc[1].kind && sp->sc[0].idx == sp->sc[1].idx)
    return ss_error_set(err, SS_EINVAL, "basin: %s and %s are one coordinate of drive %s (%s)",
                        sp->sc[0].name, sp->sc[1].name, sp->drive,
                        sp->sc[0].kind == SS_BSC_RATE ? "inertias a rigid gear joins turn together"
                                                      : "the same link");
  if (sp->qty[0].kind != SS_QTY_RATE)
    return ss_error_set(err, SS_EINVAL, "basin: the attractors' first quantity must be a rate");
  out->eq = malloc(sizeof *out->eq);
  out->sys = malloc(sizeof *out->sys);
  if (!out->eq || !out->sys) return ss_error_set(err, SS_ENOMEM, "basin: out of memory");
  *out->sys = *S;
  if ((rc = ss_system_steady_all(S, out->eq, err))) return rc;
  return base_state_sys(sp, out, err);
}

int ss_basin_run(const ss_basin_spec *sp, ss_basin_result *out, ss_error *err) {
  memset(out, 0, sizeof *out);
  int rc0 = sp->sys ? SS_OK : ss_params_need_plain(&sp->base, "basins of attraction", err);
  if (rc0) return rc0;
  if (!sp->sys && (sp->c1 < 0 || sp->c1 >= SS_BC_COUNT || sp->c2 < 0 || sp->c2 >= SS_BC_COUNT))
    return ss_error_set(err, SS_EINVAL, "basin: coordinates %d, %d: accepted 0 .. %d", sp->c1,
                        sp->c2, SS_BC_COUNT - 1);
  if (sp->c1 == sp->c2)
    return ss_error_set(err, SS_EINVAL, "basin: coordinate %s given twice",
                        ss_basin_coord_name(sp->c1));
  if (sp->n1 < 1 || sp->n2 < 1 || (double)sp->n1 * sp->n2 > 1e6)
    return ss_error_set(err, SS_EINVAL, "basin: %d x %d points, need 1 .. 1e6 in all", sp->n1,
                        sp->n2);
  if (!isfinite(sp->from1) || !isfinite(sp->to1) || !isfinite(sp->from2) || !isfinite(sp->to2))
    return ss_error_set(err, SS_EINVAL, "basin: the ranges must be finite");
  if (sp->shard_n < 1 || sp->shard_k < 0 || sp->shard_k >= sp->shard_n)
    return ss_error_set(err, SS_EINVAL, "basin: shard %d/%d, need 0 <= K < N", sp->shard_k,
                        sp->shard_n);
  if (sp->threads < 0) return ss_error_set(err, SS_EINVAL, "basin: %d threads", sp->threads);
  int rc = ss_params_check(&sp->base, err);
  if (rc) return rc;
  if (sp->sys) {
    if ((rc = sys_prepare(sp, out, err))) {
      ss_basin_result_free(out);
      return rc;
    }
    for (int k = 0; k < 2; k++) {
      double lim = sp->sc[k].kind == SS_BSC_RATE ? 1e4 : 1e6;
      double a = k ? sp->from2 : sp->from1, b = k ? sp->to2 : sp->to1;
      if (fmax(fabs(a), fabs(b)) > lim) {
        ss_basin_result_free(out);
        return ss_error_set(err, SS_EINVAL, "basin: %s's range exceeds |%g| %s", sp->sc[k].name,
                            lim, ss_basin_spec_unit(sp, k + 1));
      }
    }
  } else if ((rc = base_state(sp, out->x0, err))) {
    return rc;
  }
  /* the rates of the grid's corners must be inside the table's range of
   * initial rates (|w| <= 1e4 rad/s) */
  const double lim[SS_BC_COUNT] = {1e4, 1e4, 1e4, 1e6, 1e6};
  if (!sp->sys && (fmax(fabs(sp->from1), fabs(sp->to1)) > lim[sp->c1] ||
                    fmax(fabs(sp->from2), fabs(sp->to2)) > lim[sp->c2]))
    return ss_error_set(err, SS_EINVAL, "basin: a coordinate's range exceeds |%g| (%s) or |%g| (%s)",
                        lim[sp->c1], ss_basin_coord_name(sp->c1), lim[sp->c2],
                        ss_basin_coord_name(sp->c2));
  out->n1 = sp->n1, out->n2 = sp->n2;
  out->total = (size_t)sp->n1 * (size_t)sp->n2;
  ss_sweep_shard_range(out->total, sp->shard_k, sp->shard_n, &out->first, &out->count);
  out->pt = calloc(out->count ? out->count : 1, sizeof *out->pt);
  out->cat = calloc(out->count ? out->count : 1, sizeof *out->cat);
  if (!out->pt || !out->cat) {
    ss_basin_result_free(out); /* eq too */
    return ss_error_set(err, SS_ENOMEM, "basin: out of memory for %zu points", out->count);
  }
  basin_job job = {sp, out};
  ssi_pool_spec ps = {.n = out->count, .threads = sp->threads, .task = basin_task, .ctx = &job,
                      .progress = sp->progress, .user = sp->user, .stop = sp->stop};
  out->done = ssi_parallel_for(&ps);
  ss_basin_categorise(sp, out);
  return ssi_pool_finish(sp->only, out->count, out->done, &out->partial, "basin", err);
}
