/* Figures of sweeps (plot.h, figures of results): a one-parameter sweep (the
 * tracked equilibrium, its stability, the attractor's range) and a following
 * sweep (the attractor up and down, the cycle's period). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_compose_text.h"

/* ---- A one-parameter sweep ------------------------------------------------------------ */

/* More points than markers can be told apart on a figure: the curves alone. */
enum { SWEEP_MANY_POINTS = 60 };

/* The value of a series at a steady rolling state of slip sl of kind
 * (SS_EQ_*) for parameters p, or NaN when the series has no steady value. */
static double eq_series_value(const ss_params *p, int kind, double sl,
                              const ss_series_info *si) {
  static const char *const steady[] = {"w1", "w2", "wr", "s1", "s2", "tau1", "tau2",
                                       "Mt1", "Mt2", "twist", "Mshaft", "rtwist",
                                       "Mcoupling", "Mm", "mode1", "mode2", NULL};
  int ok = 0;
  for (int i = 0; steady[i]; i++)
    if (strcmp(steady[i], si->name) == 0) ok = 1;
  if (!ok || !isfinite(sl)) return NAN;
  double y[SS_NY], y0[SS_NY];
  signed char m[2];
  double Mt = ss_equilibrium_state(p, kind, sl, y, m);
  ss_initial_state(p, y0);
  if (kind == SS_EQ_STUCK && (strcmp(si->name, "Mt1") == 0 || strcmp(si->name, "Mt2") == 0 ||
                              strcmp(si->name, "tau1") == 0 || strcmp(si->name, "tau2") == 0))
    return strncmp(si->name, "tau", 3) == 0 ? Mt / (p->r * p->Q) : Mt;
  return si->eval(p, 0, y, m, y0);
}

static void point_params(const ss_sweep_spec *sp, const ss_sweep_point *pt, ss_params *p) {
  ss_error e;
  *p = sp->base;
  ss_param_set(p, sp->p1, pt->x1, &e);
  if (sp->p2) ss_param_set(p, sp->p2, pt->x2, &e);
}

/* The curves of a sweep: per point the tracked equilibrium's value (stable
 * in ys, unstable in yu), sigma, the attractor's range; the two branches as
 * polylines with NaN breaks (bs*, bu*). */
typedef struct sweep_data {
  size_t n;
  double *x, *ys, *yu, *sg, *amin, *amax;
  size_t nbs, nbu;
  double *bsx, *bsy, *bux, *buy;
  int nattr, nstab, nuns;
  size_t npeaks;        /* an orbit diagram's maxima (px[k], py[k]) */
  double *px, *py;
} sweep_data;

static void sweep_data_free(sweep_data *d) {
  free(d->x), free(d->ys), free(d->yu), free(d->sg), free(d->amin), free(d->amax);
  free(d->bsx), free(d->bsy), free(d->bux), free(d->buy);
  free(d->px), free(d->py);
}

static int sweep_data_alloc(sweep_data *d, size_t n) {
  memset(d, 0, sizeof *d);
  d->n = n;
  size_t bcap = 3 * n + 4;
  d->x = malloc(sizeof(double) * n), d->ys = malloc(sizeof(double) * n);
  d->yu = malloc(sizeof(double) * n), d->sg = malloc(sizeof(double) * n);
  d->amin = malloc(sizeof(double) * n), d->amax = malloc(sizeof(double) * n);
  d->bsx = malloc(sizeof(double) * bcap), d->bsy = malloc(sizeof(double) * bcap);
  d->bux = malloc(sizeof(double) * bcap), d->buy = malloc(sizeof(double) * bcap);
  return d->x && d->ys && d->yu && d->sg && d->amin && d->amax && d->bsx && d->bsy && d->bux &&
         d->buy;
}

/* The maxima of an orbit diagram (sp->peaks) as points; 0 or -1 (memory). */
static int sweep_peaks(sweep_data *d, const ss_sweep_spec *sp, const ss_sweep_result *sw) {
  size_t m = 0;
  for (size_t i = 0; i < sw->count; i++)
    if (sw->pts[i].done && sw->pts[i].peaks) m += (size_t)sw->pts[i].npeaks;
  if (!sp->peaks || m == 0) return 0;
  d->px = malloc(sizeof(double) * m), d->py = malloc(sizeof(double) * m);
  if (!d->px || !d->py) return -1;
  for (size_t i = 0; i < sw->count; i++) {
    const ss_sweep_point *pt = &sw->pts[i];
    if (!pt->done || !pt->peaks) continue;
    for (int k = 0; k < pt->npeaks; k++)
      d->px[d->npeaks] = pt->x1, d->py[d->npeaks++] = pt->peaks[k];
  }
  return 0;
}

static void sweep_values(sweep_data *d, const ss_sweep_spec *sp, const ss_sweep_result *sw,
                         const ss_series_info *si, int kept) {
  for (size_t i = 0; i < d->n; i++) {
    const ss_sweep_point *pt = &sw->pts[i];
    ss_params p;
    d->x[i] = pt->x1;
    d->ys[i] = d->yu[i] = d->amin[i] = d->amax[i] = NAN;
    d->sg[i] = pt->done ? pt->sigma : NAN;
    /* a description's steady states keep no state to evaluate a series at */
    if (pt->done && pt->tracked >= 0 && !sp->drive_name[0]) {
      point_params(sp, pt, &p);
      const ss_sweep_eq *q = &pt->eq[pt->tracked];
      double v = eq_series_value(&p, q->kind, q->s, si);
      /* Plain if/else, not (st ? ys : yu)[i]: gcc 14's -fsanitize=object-size
       * (Debian 13) reports such a store through a conditional pointer as
       * out of bounds although it is not. */
      if (q->stable) {
        d->ys[i] = v;
        d->nstab++;
      } else {
        d->yu[i] = v;
        d->nuns++;
      }
    }
    /* the attractor only where a transient computed it (issue 25: a sweep
     * without one drew its unset columns as zeros) */
    if (kept >= 0 && sp->transient && kept < sp->nseries && pt->done && pt->sim_status == SS_OK &&
        isfinite(pt->smin[kept]) && isfinite(pt->smax[kept])) {
      d->amin[i] = pt->smin[kept];
      d->amax[i] = pt->smax[kept];
      d->nattr++;
    }
  }
}

/* Where the stability changes between x0 and x1: the computed boundary when
 * the sweep found one there, else where sigma interpolates to 0. */
static double change_at(const ss_boundary *bound, int nbound, const ss_sweep_spec *sp,
                        const sweep_data *d, size_t i) {
  double x0 = d->x[i - 1], x1 = d->x[i], xb = NAN;
  for (int k = 0; k < nbound; k++)
    if (bound[k].param == sp->p1 && (bound[k].x - x0) * (bound[k].x - x1) <= 0)
      xb = bound[k].x;
  if (!isfinite(xb))
    xb = isfinite(d->sg[i - 1]) && isfinite(d->sg[i]) && d->sg[i - 1] != d->sg[i]
             ? x0 + (x1 - x0) * d->sg[i - 1] / (d->sg[i - 1] - d->sg[i])
             : (x0 + x1) / 2;
  return xb;
}

/* The two branches as polylines, split where the stability changes. */
static void sweep_branches(sweep_data *d, const ss_boundary *bound, int nbound,
                           const ss_sweep_spec *sp) {
  const double *ys = d->ys, *yu = d->yu, *x = d->x;
  for (size_t i = 1; i < d->n; i++) {
    double v0 = isfinite(ys[i - 1]) ? ys[i - 1] : yu[i - 1], v1 = isfinite(ys[i]) ? ys[i] : yu[i];
    if (!isfinite(v0) || !isfinite(v1)) continue;
    int s0 = isfinite(ys[i - 1]), s1 = isfinite(ys[i]);
    double x0 = x[i - 1], x1 = x[i], xb = s0 != s1 ? change_at(bound, nbound, sp, d, i) : x1;
    double yb = x1 != x0 ? v0 + (v1 - v0) * (xb - x0) / (x1 - x0) : v1;
    /* segment (x0,v0)-(xb,yb) on branch s0, then (xb,yb)-(x1,v1) on s1 */
    for (int part = 0; part < (s0 != s1 ? 2 : 1); part++) {
      int st = part ? s1 : s0;
      double ax = part ? xb : x0, ay = part ? yb : v0, ex = part ? x1 : xb, ey = part ? v1 : yb;
      double *bx = st ? d->bsx : d->bux, *by = st ? d->bsy : d->buy;
      size_t *nb = st ? &d->nbs : &d->nbu;
      if (!(*nb && bx[*nb - 1] == ax && by[*nb - 1] == ay)) {
        if (*nb) bx[*nb] = by[*nb] = NAN, (*nb)++;
        bx[*nb] = ax, by[*nb] = ay, (*nb)++;
      }
      bx[*nb] = ex, by[*nb] = ey, (*nb)++;
    }
  }
}

/* The upper panel: the equilibrium's branches and the attractor's range. */
static void sweep_upper(ss_panel *pa, const sweep_data *d, const ss_sweep_spec *sp,
                        const ss_series_info *si) {
  size_t n = d->n;
  ss_style es = {.color = SS_COLOR_BLACK, .width = 1.8};
  ss_style eu = {.color = SS_COLOR_BLACK, .width = 1.4, .dash = SS_DASH_DASHED};
  /* a lone point of a branch (its neighbours not computed) as a marker */
  ss_style esp = {.color = SS_COLOR_BLACK, .marker = SS_MARKER_CIRCLE, .marker_size = 4,
                  .no_line = 1};
  ss_style eup = {.color = SS_COLOR_BLACK, .marker = SS_MARKER_CIRCLE, .marker_size = 4,
                  .no_line = 1, .marker_open = 1};
  if (d->nbs) ss_panel_add_series(pa, d->bsx, d->bsy, d->nbs, &es, d->nstab ? "equilibrium, stable" : NULL);
  else if (d->nstab) ss_panel_add_series(pa, d->x, d->ys, n, &esp, "equilibrium, stable");
  if (d->nbu) ss_panel_add_series(pa, d->bux, d->buy, d->nbu, &eu, d->nuns ? "equilibrium, unstable" : NULL);
  else if (d->nuns) ss_panel_add_series(pa, d->x, d->yu, n, &eup, "equilibrium, unstable");
  if (sp->peaks == si && d->npeaks) { /* an orbit diagram: its maxima as points */
    ss_style pk = {.color = ssi_series_color(si), .marker = SS_MARKER_CIRCLE,
                   .marker_size = n > 400 ? 1.2 : n > SWEEP_MANY_POINTS ? 1.7 : 2.2, .no_line = 1};
    char l1[160];
    snprintf(l1, sizeof l1, "maxima of %s on the attractor", si->label);
    ss_panel_add_series(pa, d->px, d->py, d->npeaks, &pk, l1);
  } else if (d->nattr) {
    int col = ssi_series_color(si);
    double ms = n > SWEEP_MANY_POINTS ? 2.5 : 5; /* 10 000 of them side by side: smaller */
    ss_style mx = {.color = col, .marker = SS_MARKER_TRIANGLE, .marker_size = ms, .no_line = 1};
    ss_style mn = {.color = col, .marker = SS_MARKER_TRIANGLE, .marker_size = ms, .no_line = 1,
                   .marker_open = 1};
    char l1[128], l2[128];
    snprintf(l1, sizeof l1, "attractor, max %s (t \u2265 %g s)", si->label, sp->t_settle);
    snprintf(l2, sizeof l2, "attractor, min %s", si->label);
    ss_panel_add_series(pa, d->x, d->amax, n, &mx, l1);
    ss_panel_add_series(pa, d->x, d->amin, n, &mn, l2);
  }
}

/* sigma below, the stability boundaries in both panels, the axes. */
static void sweep_lower(ss_panel *pa, ss_panel *pb, const sweep_data *d, const ss_boundary *bound,
                        int nbound, const ss_sweep_spec *sp, const ss_series_info *si) {
  /* sigma as computed: a marker at each point, joined where the line
   * does not contradict the computation: between points of one sign, and
   * through a computed boundary (sigma = 0 there) between points of both;
   * a sign change without a boundary found in it stays a gap (a straight
   * line would put the zero where nothing was computed) */
  size_t n = d->n, m = 0;
  double *lx = malloc(sizeof(double) * (4 * n + 1)), *ly = lx ? lx + 2 * n : NULL;
  if (lx) {
    for (size_t i = 0; i < n; i++) {
      if (!isfinite(d->sg[i])) continue;
      if (i > 0 && isfinite(d->sg[i - 1])) {
        double s0 = d->sg[i - 1], s1 = d->sg[i], x0 = d->x[i - 1], x1 = d->x[i];
        if ((s0 < 0) != (s1 < 0)) {
          double xb = NAN;
          for (int k = 0; k < nbound; k++)
            if (bound[k].param == sp->p1 && (bound[k].x - x0) * (bound[k].x - x1) <= 0)
              xb = bound[k].x;
          if (isfinite(xb)) {
            lx[m] = xb, ly[m++] = 0;
          } else {
            lx[m] = NAN, ly[m++] = NAN;
          }
        }
      } else if (m > 0) {
        lx[m] = NAN, ly[m++] = NAN;
      }
      lx[m] = d->x[i], ly[m++] = d->sg[i];
    }
    ss_style sgl = {.color = SS_COLOR_BLACK, .width = 1.4};
    ss_panel_add_series(pb, lx, ly, m, &sgl, NULL);
    free(lx);
  }
  /* a marker per point while they are told apart; many points (10 000): the
   * line alone (markers side by side made a thick blob of it), except where
   * a point stands alone between gaps */
  ss_style sgs = {.color = SS_COLOR_BLACK, .marker = SS_MARKER_CIRCLE, .marker_size = 3,
                  .no_line = 1};
  if (n <= SWEEP_MANY_POINTS) {
    ss_panel_add_series(pb, d->x, d->sg, d->n, &sgs, NULL);
  } else {
    double *ax = malloc(sizeof(double) * 2 * n);
    size_t na = 0;
    for (size_t i = 0; ax && i < n; i++) {
      int prev = i > 0 && isfinite(d->sg[i - 1]), next = i + 1 < n && isfinite(d->sg[i + 1]);
      if (isfinite(d->sg[i]) && !prev && !next) ax[na] = d->x[i], ax[n + na++] = d->sg[i];
    }
    if (na) ss_panel_add_series(pb, ax, ax + n, na, &sgs, NULL);
    free(ax);
  }
  ss_style zl = {.color = SS_COLOR_GREY, .width = 0.8};
  ss_panel_add_hline(pb, 0, &zl, NULL, NULL);
  ss_style bl = {.color = SS_COLOR_VERMILLION, .width = 1.1, .dash = SS_DASH_DOTTED};
  char lab[160], a1[48];
  for (int b = 0; b < nbound; b++) {
    const ss_boundary *bd = &bound[b];
    if (bd->param != sp->p1) continue;
    snprintf(lab, sizeof lab, "%s = %s%s%s", bd->param->symbol, ssi_plot_num(bd->x, 6, a1, sizeof a1),
             bd->param->unit[0] ? " " : "", bd->param->unit);
    ss_panel_add_vline(pa, bd->x, &bl, lab, b == 0 ? "stability boundary" : NULL);
    ss_panel_add_vline(pb, bd->x, &bl, NULL, NULL);
  }
  ss_sbuf yb = SS_SBUF_INIT, xb = SS_SBUF_INIT;
  ssi_axis_label(&yb, si);
  ss_panel_set_ylabel(pa, ss_sb_str(&yb));
  ss_panel_set_ylabel(pb, "\u03c3 = max Re \u03bb (1/s)");
  ssi_param_axis(&xb, sp->p1);
  ss_panel_set_xlabel(pb, ss_sb_str(&xb));
  ss_sb_free(&yb), ss_sb_free(&xb);
  ss_panel_set_legend(pa, SS_LEGEND_OUTSIDE);
  ss_panel_set_legend(pb, SS_LEGEND_NONE);
  double lo = sp->from1 < sp->to1 ? sp->from1 : sp->to1, hi = sp->from1 < sp->to1 ? sp->to1 : sp->from1;
  if (hi > lo) ss_panel_set_xrange(pa, lo, hi);
}

static void sweep_caption(ss_sbuf *cb, int nbound, const ss_sweep_spec *sp,
                          const ss_series_info *si, int nattr, size_t npeaks) {
  if (sp->drive_name[0])
    ss_sb_printf(cb, "Sweep of drive %s's %s from %g to %g %s (%d points)", sp->drive_name,
                 sp->p1->name, sp->from1, sp->to1, sp->p1->unit, sp->n1);
  else
    ss_sb_printf(cb, "Sweep of %s from %g to %g %s (%d points): %s of the tracked equilibrium "
                     "(solid stable, dashed unstable)",
                 sp->p1->name, sp->from1, sp->to1, sp->p1->unit, sp->n1, si->name);
  int dv = sp->drive_name[0] != 0;
  if (npeaks)
    ss_sb_printf(cb, "%s as points, the maxima of %s on the attractor (%zu in all): at each "
                     "point up to %d of them after a %g s transient (one value: a cycle with "
                     "one maximum; a few: a periodic window; a cloud: irregular motion)",
                 dv ? ":" : " and,", si->name, npeaks, sp->peaks_returns, sp->t_end);
  else if (nattr)
    ss_sb_printf(cb, "%s min/max of %s on the attractor of a %g s transient after t = %g s",
                 dv ? ":" : " and", si->name, sp->t_end, sp->t_settle);
  else
    ss_sb_printf(cb, "; no attractor: %s", sp->transient ? "no transient of the sweep ended" : "the sweep ran no transient");
  if (sp->drive_name[0]) /* the description's states are not drawn above */
    ss_sb_printf(cb, "; below: the largest real part sigma of the tracked steady state's "
                     "eigenvalues");
  else
    ss_sb_printf(cb, "; below: the largest real part sigma of its eigenvalues");
  if (nbound) ss_sb_printf(cb, "; %d stability boundaries marked", nbound);
  ssi_caption_spec_params(cb, sp);
}

ss_figure *ss_compose_sweep(const ss_sweep_spec *sp, const ss_sweep_result *sw,
                            const ss_boundary *bound, int nbound, const ss_series_info *si,
                            int kept, const ss_compose_opts *o, char **caption, ss_error *err) {
  if (!si) si = ss_series_find("w1");
  sweep_data d;
  if (!sweep_data_alloc(&d, sw->count)) {
    sweep_data_free(&d);
    return ssi_no_memory(err);
  }
  sweep_values(&d, sp, sw, si, kept);
  if (sp->peaks == si && sweep_peaks(&d, sp, sw)) {
    sweep_data_free(&d);
    return ssi_no_memory(err);
  }
  sweep_branches(&d, bound, nbound, sp);
  ss_figure *fig = ssi_new_figure(2, o->stop, err);
  if (!fig) {
    sweep_data_free(&d);
    return NULL;
  }
  ss_panel *pa = ss_figure_panel(fig, 0), *pb = ss_figure_panel(fig, 1);
  ss_panel_set_height(pa, 2.2);
  sweep_upper(pa, &d, sp, si);
  sweep_lower(pa, pb, &d, bound, nbound, sp, si);
  int nattr = d.nattr;
  size_t npeaks = sp->peaks == si ? d.npeaks : 0;
  sweep_data_free(&d);

  ss_sbuf tb = SS_SBUF_INIT, cb = SS_SBUF_INIT;
  if (npeaks)
    ss_sb_printf(&tb, "Orbit diagram in %s: the maxima of %s", sp->p1->symbol, si->label);
  else if (sp->drive_name[0])
    ss_sb_printf(&tb, "Drive %s, sweep of %s: %s", sp->drive_name, sp->p1->symbol,
                 nattr ? "attractor and stability" : "stability");
  else
    ss_sb_printf(&tb, "Sweep of %s: equilibrium%s", sp->p1->symbol, nattr ? " and attractor" : "");
  ssi_set_title(fig, o->title, ss_sb_str(&tb));
  sweep_caption(&cb, nbound, sp, si, npeaks ? 0 : nattr, npeaks);
  return ssi_compose_done(fig, &tb, &cb, caption, err);
}

/* ---- A following sweep ---------------------------------------------------------------- */

/* The last following sweep (sweep ... follow): w1's max and min on the
 * attractor each point reached, up (blue) and down (vermillion) in their own
 * markers, joined in sweep order; below, the period of the cycle. */
ss_figure *ss_compose_follow(const ss_follow_spec *sp, const ss_follow_result *r,
                             const ss_compose_opts *o, char **caption, ss_error *err) {
  size_t n = r->n;
  double *x;
  ss_figure *fig = ssi_new_figure_cols(2, o->stop, 4, n + 1, &x, err);
  if (!fig) return NULL;
  double *hi = x + (n + 1), *lo = hi + (n + 1), *per = lo + (n + 1);
  ss_panel *pa = ss_figure_panel(fig, 0), *pb = ss_figure_panel(fig, 1);
  ss_panel_set_height(pa, 2.2);
  int nper = 0;
  for (int d = SS_FOLLOW_UP; d <= SS_FOLLOW_DOWN; d++) {
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
      const ss_follow_point *q = &r->pt[i];
      if (q->dir != d || !q->done) continue;
      x[m] = q->x;
      int ok = q->a.kind != SS_ATT_FAILED;
      hi[m] = ok ? q->a.w1_max : NAN;
      lo[m] = ok ? q->a.w1_min : NAN;
      per[m] = q->a.kind == SS_ATT_CYCLE ? q->a.period : NAN;
      if (isfinite(per[m])) nper++;
      m++;
    }
    if (!m) continue;
    int up = d == SS_FOLLOW_UP;
    int col = up ? SS_COLOR_BLUE : SS_COLOR_VERMILLION;
    /* up: larger open circles, down: smaller filled diamonds, so that points
     * where both directions agree show both */
    ss_style sh = {.color = col, .width = 0.9, .marker = up ? SS_MARKER_CIRCLE : SS_MARKER_DIAMOND,
                   .marker_size = up ? 7 : 4.5, .marker_open = up,
                   .dash = up ? SS_DASH_SOLID : SS_DASH_DASHED};
    ss_style sl = sh;
    sl.marker = up ? SS_MARKER_SQUARE : SS_MARKER_TRIANGLE;
    char l1[160], l2[160];
    snprintf(l1, sizeof l1, "%s: max " SSI_PHID "<sub>1</sub>", up ? "up" : "down");
    snprintf(l2, sizeof l2, "%s: min " SSI_PHID "<sub>1</sub>", up ? "up" : "down");
    ss_panel_add_series(pa, x, hi, m, &sh, l1);
    ss_panel_add_series(pa, x, lo, m, &sl, l2);
    ss_style sp2 = sh;
    sp2.no_line = 1;
    ss_panel_add_series(pb, x, per, m, &sp2, up ? "up" : "down");
  }
  free(x);
  ss_style zl = {.color = SS_COLOR_GREY, .width = 0.8, .dash = SS_DASH_DOTTED};
  ss_panel_add_hline(pa, sp->base.v / sp->base.r, &zl, "v/r", NULL);
  ss_sbuf xb = SS_SBUF_INIT;
  ssi_param_axis(&xb, sp->param);
  ss_panel_set_xlabel(pb, ss_sb_str(&xb));
  ss_panel_set_ylabel(pa, SSI_PHID "<sub>1</sub> on the attractor (rad/s)");
  ss_panel_set_ylabel(pb, "cycle period (s)");
  ss_panel_set_legend(pa, SS_LEGEND_OUTSIDE);
  ss_panel_set_legend(pb, nper ? SS_LEGEND_OUTSIDE : SS_LEGEND_NONE);
  ss_panel_set_xrange(pa, sp->from, sp->to);
  ss_sbuf tb = SS_SBUF_INIT, cb = SS_SBUF_INIT;
  /* the directions computed (follow up: up only; the title said up and down) */
  int has_dir[2] = {0, 0};
  for (size_t i = 0; i < n; i++)
    if (r->pt[i].done) has_dir[r->pt[i].dir == SS_FOLLOW_UP ? 0 : 1] = 1;
  const char *dirs = has_dir[0] && has_dir[1] ? "up and down" : has_dir[1] ? "down" : "up";
  ss_sb_printf(&tb, "Following the attractor in %s: %s", sp->param->symbol, dirs);
  ssi_set_title(fig, o->title, ss_sb_str(&tb));
  ss_sb_printf(&cb, "Sweep of %s from %g to %g %s (%d points) %s, each point started "
                 "from the previous point's attractor (a %g s transient, then shooting): max "
                 "and min of w1 on the attractor (a steady state: one value); below, the period "
                 "of the stable cycle (none where the attractor is steady or irregular); other "
                 "parameters: ",
            sp->param->name, sp->from, sp->to, sp->param->unit, sp->n, dirs, sp->att.t_transient);
  ssi_caption_params_x(&cb, &sp->base, sp->param, NULL);
  ss_sb_free(&xb);
  return ssi_compose_done(fig, &tb, &cb, caption, err);
}
