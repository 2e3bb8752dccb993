/* Figures of continuation (plot.h, figures of results): the bifurcation
 * diagram of a branch of cycles and of the steady states, and the onset of
 * stick-slip over a second parameter. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_compose_text.h"

/* A vertex of a drawn branch: its parameter value, the two amplitude
 * measures (equal for a steady state), the stability, and whether it is a
 * located change of stability (it then ends one part and starts the next). */
typedef struct bvert {
  double x, hi, lo;
  int stable, change;
} bvert;

/* Draws a branch's vertices as solid (stable) and dashed (unstable) curves of
 * hi and lo (lo only when two_sided), each part ending exactly at the located
 * changes; legend labels only the first time (*shown). */
static void draw_bverts(ss_panel *pa, const bvert *v, size_t n, int two_sided, int color,
                        const char *lst, const char *lun, int *shown) {
  double *x = malloc(sizeof(double) * (n ? n : 1)), *y[4];
  for (int k = 0; k < 4; k++) y[k] = malloc(sizeof(double) * (n ? n : 1));
  if (!x || !y[0] || !y[1] || !y[2] || !y[3]) goto out;
  int nst = 0, nun = 0;
  for (size_t i = 0; i < n; i++) {
    x[i] = v[i].x;
    int st = v[i].change || v[i].stable, un = v[i].change || !v[i].stable;
    y[0][i] = st ? v[i].hi : NAN, y[1][i] = st ? v[i].lo : NAN;
    y[2][i] = un ? v[i].hi : NAN, y[3][i] = un ? v[i].lo : NAN;
    nst += !v[i].change && v[i].stable, nun += !v[i].change && !v[i].stable;
  }
  ss_style ss = {.color = color, .width = 1.8};
  ss_style su = {.color = color, .width = 1.4, .dash = SS_DASH_DASHED};
  if (nst) {
    ss_panel_add_series(pa, x, y[0], n, &ss, shown[0]++ ? NULL : lst);
    if (two_sided) ss_panel_add_series(pa, x, y[1], n, &ss, NULL);
  }
  if (nun) {
    ss_panel_add_series(pa, x, y[2], n, &su, shown[1]++ ? NULL : lun);
    if (two_sided) ss_panel_add_series(pa, x, y[3], n, &su, NULL);
  }
out:
  free(x);
  for (int k = 0; k < 4; k++) free(y[k]);
}

/* The steady states: w (= w1 there) on every sliding branch, grey, and its
 * Hopf points and folds; returns how many of those. */
static int branch_steady(ss_panel *pa, const ss_branches *B, int shown_leg[8]) {
  int nsp = 0;
  int sh[2] = {0, 0};
  for (int i = 0; i < B->nb; i++) {
    const ss_branch *sb = &B->b[i];
    bvert *v = malloc(sizeof *v * (sb->n ? sb->n : 1));
    if (!v) break;
    for (size_t j = 0; j < sb->n; j++) {
      const ss_branch_point *q = &sb->pt[j];
      v[j] = (bvert){q->x, q->w, q->w, q->stable, 0};
      if (q->special >= 0) {
        const ss_branch_special *sp = &B->sp[q->special];
        v[j].change = sp->stable_before != sp->stable_after;
      }
    }
    draw_bverts(pa, v, sb->n, 0, SS_COLOR_GREY, "steady state, stable (its w1)",
                "steady state, unstable", sh);
    free(v);
  }
  /* the Hopf points' and folds' values in their legend entries, not as
   * labels beside the markers, where they ran over the curves */
  ss_sbuf lab[2] = {SS_SBUF_INIT, SS_SBUF_INIT};
  int cnt[2] = {0, 0};
  for (int i = 0; i < B->nsp; i++) {
    const ss_branch_special *sp = &B->sp[i];
    int hopf = sp->kind == SS_SP_HOPF;
    char nb[32];
    ss_sb_printf(&lab[hopf], "%s%s", cnt[hopf]++ ? ", " : "", ssi_plot_num(sp->x, 6, nb, sizeof nb));
  }
  char head[2][160];
  for (int h = 0; h < 2; h++)
    snprintf(head[h], sizeof head[h], "%s at %s = %s", h ? (cnt[1] > 1 ? "Hopf points" : "Hopf point")
             : (cnt[0] > 1 ? "folds of steady states" : "fold of steady states"),
             B->param->symbol, ss_sb_str(&lab[h]) ? ss_sb_str(&lab[h]) : "");
  for (int i = 0; i < B->nsp; i++) {
    const ss_branch_special *sp = &B->sp[i];
    int hopf = sp->kind == SS_SP_HOPF;
    ss_style pst = {.color = SS_COLOR_BLACK, .marker = hopf ? SS_MARKER_CIRCLE : SS_MARKER_TRIANGLE,
                    .marker_size = 8, .marker_open = 1, .width = 1.4};
    ss_panel_add_point(pa, sp->x, sp->w, &pst, NULL, SS_ANCHOR_NE,
                       shown_leg[hopf ? 6 : 7]++ ? NULL : head[hopf]);
    nsp++;
  }
  ss_sb_free(&lab[0]), ss_sb_free(&lab[1]);
  return nsp;
}

/* Where lambda lies between the cycles A and q: 0 at A, 1 at q (clamped). */
static double at_lambda(const ss_cycle_point *A, const ss_cycle_point *q, double lambda) {
  double f = q->lambda != A->lambda ? (lambda - A->lambda) / (q->lambda - A->lambda) : 0;
  return fmin(fmax(f, 0), 1);
}

/* The branch of cycles: max and min of w1, the largest free multiplier
 * below, the special points marked; returns how many of those. */
enum { MANY_POINTS = 60 };
#define MU_CUT 3.0

static int branch_cycles(ss_panel *pa, ss_panel *pb, const ss_cycle_branch *b,
                         int shown_leg[8], int *mu_cut) {
  static const char *const kname[] = {"", "fold of cycles (LPC)", "branch point (BP)",
                                      "period doubling (PD)", "Neimark-Sacker (NS)",
                                      "event sequence changes (GS, CS...: named in the table)"};
  static const char *const kshort[] = {"", "LPC", "BP", "PD", "NS", ""};
  static const int kcol[] = {0, SS_COLOR_VERMILLION, SS_COLOR_ORANGE, SS_COLOR_PURPLE,
                             SS_COLOR_BLUE, SS_COLOR_GREEN};
  int nsp = 0;
  size_t n = b->n;
  /* the vertices: every point, and each located change of stability at its
   * value (interpolated between its neighbours) */
  bvert *v = calloc(n + (size_t)b->nspecial + 1, sizeof *v);
  double *x = malloc(sizeof(double) * n), *mu = malloc(sizeof(double) * n);
  size_t m = 0;
  if (v && x && mu) {
    for (size_t i = 0; i < n; i++) {
      const ss_cycle_point *q = &b->pt[i];
      for (int k = 0; k < b->nspecial && i > 0; k++) {
        const ss_cycle_special *sp = &b->special[k];
        const ss_cycle_point *A = &b->pt[i - 1];
        if (sp->point != i || sp->kind == SS_CP_EVENTS ||
            (A->stability == SS_STAB_STABLE) == (q->stability == SS_STAB_STABLE))
          continue;
        double f = at_lambda(A, q, sp->lambda);
        v[m++] = (bvert){sp->lambda, A->w1_max + f * (q->w1_max - A->w1_max),
                         A->w1_min + f * (q->w1_min - A->w1_min), 0, 1};
      }
      v[m++] = (bvert){q->lambda, q->w1_max, q->w1_min, q->stability == SS_STAB_STABLE, 0};
      x[i] = q->lambda;
      mu[i] = q->mu_max;
    }
    int sh[2] = {0, 0};
    draw_bverts(pa, v, m, 1, SS_COLOR_BLACK, "cycle, stable (max and min of w1)",
                "cycle, unstable", sh);
    /* a marker per cycle while they are told apart; many points: the line
     * alone, thinner (177 made a thick blob) */
    ss_style ms = {.color = SS_COLOR_BLACK, .width = n > MANY_POINTS ? 1.0 : 1.4,
                   .marker = n > MANY_POINTS ? SS_MARKER_NONE : SS_MARKER_CIRCLE,
                   .marker_size = 3};
    ss_panel_add_series(pb, x, mu, n, &ms, NULL);
    ss_style one = {.color = SS_COLOR_GREY, .width = 0.8};
    ss_panel_add_hline(pb, 1, &one, NULL, NULL);
    /* an axis cut at MU_CUT: on a linear axis to 30 the stable part (< 1)
     * was squeezed into one line */
    double top = 0;
    for (size_t i = 0; i < n; i++)
      if (isfinite(mu[i])) top = fmax(top, mu[i]);
    if (top > MU_CUT) {
      ss_panel_set_yrange(pb, 0, MU_CUT);
      *mu_cut = 1;
    } else { /* a modulus: from 0 (the automatic range went below it), 1 inside */
      double lo = 0, hi = fmax(top, 1.0) * 1.05;
      ssi_nice_range(&lo, &hi);
      ss_panel_set_yrange(pb, 0, hi);
    }
  }
  free(x), free(mu);
  /* special points: a marker on the w1-max curve at the located value */
  for (int i = 0; i < b->nspecial; i++) {
    const ss_cycle_special *sp = &b->special[i];
    double yv = NAN;
    if (sp->point >= 1 && sp->point < n) {
      const ss_cycle_point *A = &b->pt[sp->point - 1], *q = &b->pt[sp->point];
      double f = at_lambda(A, q, sp->lambda);
      yv = A->w1_max + f * (q->w1_max - A->w1_max);
    }
    int k = sp->kind >= 1 && sp->kind <= 5 ? sp->kind : 5;
    ss_style pst = {.color = kcol[k], .marker = k == 5 ? SS_MARKER_SQUARE : SS_MARKER_DIAMOND,
                    .marker_size = k == 5 ? 5 : 8};
    char ann[64], nb[32], lab[16];
    /* the label the table and the files give it (PD1, GS2), with its value;
     * a change of the event sequence by its label alone when it was named,
     * unnamed ones (a new mode on the section) unlabelled */
    ss_cycle_special_label(b, i, lab, sizeof lab);
    (void)kshort;
    if (k == 5) snprintf(ann, sizeof ann, "%s", lab);
    else snprintf(ann, sizeof ann, "%s %s", lab, ssi_plot_num(sp->lambda, 6, nb, sizeof nb));
    ss_panel_add_point(pa, sp->lambda, yv, &pst, k == 5 && !sp->nsb ? NULL : ann, SS_ANCHOR_NE,
                       shown_leg[k]++ ? NULL : kname[k]);
    ss_style vl = {.color = kcol[k], .width = 0.8, .dash = SS_DASH_DOTTED};
    if (k != 5) ss_panel_add_vline(pb, sp->lambda, &vl, NULL, NULL);
    nsp++;
  }
  free(v);
  return nsp;
}

ss_figure *ss_compose_branch(const ss_cycle_branch *b, const char *cycle_label,
                             const ss_branches *B, const ss_params *p, const ss_compose_opts *o,
                             char **caption, ss_error *err) {
  if (!b && !B) {
    ss_error_set(err, SS_EINVAL, "a bifurcation diagram needs a branch of cycles or steady states");
    return NULL;
  }
  int hc = b != NULL;
  const ss_param_info *param = b ? b->param : B->param;
  ss_figure *fig = ssi_new_figure(hc ? 2 : 1, o->stop, err);
  if (!fig) return NULL;
  ss_panel *pa = ss_figure_panel(fig, 0), *pb = hc ? ss_figure_panel(fig, 1) : NULL;
  if (hc) ss_panel_set_height(pa, 2.2);
  int shown_leg[8] = {0}, nsp = 0, mu_cut = 0;
  if (B) nsp += branch_steady(pa, B, shown_leg);
  if (b) nsp += branch_cycles(pa, pb, b, shown_leg, &mu_cut);
  ss_sbuf xb = SS_SBUF_INIT;
  ssi_param_axis(&xb, param);
  ss_panel_set_xlabel(hc ? pb : pa, ss_sb_str(&xb));
  ss_panel_set_ylabel(pa, SSI_PHID "<sub>1</sub> (rad/s)");
  if (pb) ss_panel_set_ylabel(pb, mu_cut ? "largest free |\u03bc| (cut at 3)" : "largest free |\u03bc|");
  ss_panel_set_legend(pa, SS_LEGEND_OUTSIDE);
  if (pb) ss_panel_set_legend(pb, SS_LEGEND_NONE);
  ss_sbuf tb = SS_SBUF_INIT, cb = SS_SBUF_INIT;
  if (b && B)
    ss_sb_printf(&tb, "Bifurcation diagram in %s: steady states and the cycles of %s", param->symbol,
              cycle_label);
  else if (b)
    ss_sb_printf(&tb, "Branch of cycles in %s from the limit cycle %s", param->symbol,
              cycle_label);
  else
    ss_sb_printf(&tb, "Steady states in %s", param->symbol);
  ssi_set_title(fig, o->title, ss_sb_str(&tb));
  if (B)
    ss_sb_printf(&cb, "Steady states in %s (%d branch%s by pseudo-arclength continuation, the wheel "
                   "rate, grey, solid where stable, dashed where not, switching at the located "
                   "Hopf points and folds)%s", param->name, B->nb, B->nb == 1 ? "" : "es",
              b ? "; " : "");
  if (b)
    ss_sb_printf(&cb, "periodic orbits in %s (%zu cycles by pseudo-arclength continuation from the "
                   "limit cycle %s): max and min of w1 on each cycle, solid where it is stable, "
                   "dashed where not, switching at the located special points; below: the "
                   "largest free Floquet multiplier, the cycle is stable below 1",
              param->name, b->n, cycle_label);
  ss_sb_printf(&cb, "; %d special points marked; other parameters: ", nsp);
  ssi_caption_params_x(&cb, p, param, NULL);
  ss_sb_free(&xb);
  return ssi_compose_done(fig, &tb, &cb, caption, err);
}
/* ---- The onset of stick-slip over a second parameter ------------------------------ */

ss_figure *ss_compose_onset(const ss_onset *O, const ss_params *p, const ss_curve2 *hopf,
                            double tangent_M0, const ss_compose_opts *o, char **caption,
                            ss_error *err) {
  if (O->n < 1) {
    ss_error_set(err, SS_EINVAL, "an onset figure needs one point or more");
    return NULL;
  }
  int n = O->n;
  double *x = malloc(sizeof(double) * n), *yh = malloc(sizeof(double) * n),
         *ys = malloc(sizeof(double) * n), *yk = malloc(sizeof(double) * n),
         *yf = malloc(sizeof(double) * n), *lo = malloc(sizeof(double) * n);
  int mem = x && yh && ys && yk && yf && lo;
  ss_figure *fig = mem ? ssi_new_figure(1, o->stop, err) : NULL;
  if (!fig) {
    free(x), free(yh), free(ys), free(yk), free(yf), free(lo);
    return mem ? NULL : ssi_no_memory(err);
  }
  int nband = 0, nstick = 0, nirr = 0;
  double *yi = malloc(sizeof(double) * n), *yp = malloc(sizeof(double) * n);
  for (int i = 0; i < n && yi && yp; i++) {
    const ss_onset_point *r = &O->pt[i];
    x[i] = r->x2;
    /* the lowest stable stick-slip cycle; the upper end of a stable
     * oscillation without stick; where stick-slip begins irregularly, and
     * where the transients above it become periodic */
    yh[i] = r->hopf, ys[i] = r->stick_min, yf[i] = r->fold;
    yk[i] = isfinite(r->slide_lo) ? r->slide_hi : NAN;
    nstick += !isnan(yk[i]);
    yi[i] = r->onset == SS_ONSET_IRREGULAR ? r->onset_at : NAN;
    yp[i] = r->onset == SS_ONSET_IRREGULAR ? r->periodic_from : NAN;
    nirr += !isnan(yi[i]);
    /* the band where stable rolling and stable stick-slip coexist */
    lo[i] = r->band > 0 ? r->stick_min : NAN;
    nband += !isnan(lo[i]);
  }
  ss_panel *pa = ss_figure_panel(fig, 0);
  if (nband) ss_panel_add_band(pa, x, lo, yh, (size_t)n, SS_COLOR_ORANGE, 0.3,
                               "hysteresis band (stable rolling and stick-slip)");
  ss_style hs = {.color = SS_COLOR_BLACK, .width = 1.8};
  ss_style hm = {.color = SS_COLOR_BLACK, .marker = SS_MARKER_CIRCLE, .marker_size = 5,
                 .no_line = hopf != NULL};
  if (hopf) {
    const ss_curve2 *c = hopf;
    double *cx = malloc(sizeof(double) * c->n), *cy = malloc(sizeof(double) * c->n);
    if (cx && cy) {
      for (size_t j = 0; j < c->n; j++) cx[j] = c->pt[j].x2, cy[j] = c->pt[j].x1;
      ss_panel_add_series(pa, cx, cy, c->n, &hs, "Hopf point (continued)");
    }
    free(cx), free(cy);
  }
  ss_panel_add_series(pa, x, yh, (size_t)n, &hm, hopf ? NULL : "Hopf point");
  ss_style ss = {.color = SS_COLOR_BLUE, .width = 1.8, .marker = SS_MARKER_DIAMOND, .marker_size = 7};
  ss_panel_add_series(pa, x, ys, (size_t)n, &ss, "lowest stable stick-slip cycle");
  if (nstick) {
    ss_style ks = {.color = SS_COLOR_SKYBLUE, .width = 1.2, .dash = SS_DASH_DOTTED,
                   .marker = SS_MARKER_SQUARE, .marker_size = 5};
    ss_panel_add_series(pa, x, yk, (size_t)n, &ks, "oscillation without stick stable up to");
  }
  if (nirr && yi && yp) {
    ss_style is = {.color = SS_COLOR_PURPLE, .marker = SS_MARKER_CROSS, .marker_size = 7,
                   .no_line = 1};
    ss_panel_add_series(pa, x, yi, (size_t)n, &is, "irregular stick-slip from");
    ss_style ps = {.color = SS_COLOR_GREEN, .marker = SS_MARKER_PLUS, .marker_size = 7,
                   .no_line = 1};
    ss_panel_add_series(pa, x, yp, (size_t)n, &ps, "periodic stick-slip from (transients)");
  }
  free(yi), free(yp);
  ss_style fs = {.color = SS_COLOR_VERMILLION, .width = 1.4, .dash = SS_DASH_DASHED,
                 .marker = SS_MARKER_TRIANGLE, .marker_size = 6};
  ss_panel_add_series(pa, x, yf, (size_t)n, &fs, "fold of cycles");
  ssi_onset_frame(pa, O->p1, O->p2, tangent_M0);
  free(x), free(yh), free(ys), free(yk), free(yf), free(lo);
  ss_sbuf tb = SS_SBUF_INIT, cb = SS_SBUF_INIT;
  ss_sb_printf(&tb, "Onset of stick-slip: %s over %s", O->p1->symbol, O->p2->symbol);
  ssi_set_title(fig, o->title, ss_sb_str(&tb));
  ss_sb_printf(&cb, "Onset of stick-slip in %s over %s (%d values, each located on the branch of "
                 "cycles continued from its Hopf point): the Hopf point of the steady state, the "
                 "lowest %s of a stable stick-slip cycle, the lowest fold of cycles%s%s, the "
                 "hysteresis band between the first two shaded (stable rolling and stable "
                 "stick-slip)%s; other parameters: ",
            O->p1->name, O->p2->name, n, O->p1->name,
            nstick ? ", where a cycle without stick (an oscillation of the sliding drive) stops "
                     "being stable" : "",
            nirr ? ", where stick-slip begins as irregular motion and where transients above it "
                   "become periodic" : "",
            isfinite(tangent_M0) ? ", the tangent construction's M0" : "");
  ssi_caption_params_x(&cb, p, O->p1, O->p2);
  return ssi_compose_done(fig, &tb, &cb, caption, err);
}

/* ---- Several onsets in one figure (plot onset of A B) ------------------------------ */

/* A legend entry of a curve's style alone (a series of no points: drawn
 * nowhere, no range). */
static void key_entry(ss_panel *pa, const ss_style *st, const char *label) {
  ss_panel_add_series(pa, NULL, NULL, 0, st, label);
}

/* The curves of one onset result in colour c: the band, the Hopf curve (its
 * legend entry the result's label), the stable stick-slip onset dashed, the
 * fold of cycles dotted; from the chart's continued curves where it has them.
 * Returns 0, or SS_ENOMEM. */
static int onset_curves(ss_panel *pa, const ss_compose_onset_in *in, int c) {
  const ss_onset *O = in->O;
  int n = O->n;
  double *col = malloc(sizeof(double) * (size_t)n * 5);
  if (!col) return SS_ENOMEM;
  double *x = col, *yh = col + n, *ys = col + 2 * n, *yf = col + 3 * n, *lo = col + 4 * n;
  int nband = 0;
  for (int i = 0; i < n; i++) {
    const ss_onset_point *r = &O->pt[i];
    x[i] = r->x2, yh[i] = r->hopf, ys[i] = r->stick_min, yf[i] = r->fold;
    lo[i] = r->band > 0 ? r->stick_min : NAN;
    nband += !isnan(lo[i]);
  }
  if (nband) ss_panel_add_band(pa, x, lo, yh, (size_t)n, c, 0.18, NULL);
  ss_style hs = {.color = c, .width = 1.8, .marker = in->hopf ? SS_MARKER_NONE : SS_MARKER_CIRCLE,
                 .marker_size = 5};
  ss_style ss = {.color = c, .width = 1.5, .dash = SS_DASH_DASHED, .marker = SS_MARKER_DIAMOND,
                 .marker_size = 7};
  ss_style fs = {.color = c, .width = 1.3, .dash = SS_DASH_DOTTED, .marker = SS_MARKER_TRIANGLE,
                 .marker_size = 6};
  if (in->hopf) {
    const ss_curve2 *h = in->hopf;
    double *hx = malloc(sizeof(double) * (h->n ? h->n : 1) * 2);
    if (!hx) {
      free(col);
      return SS_ENOMEM;
    }
    for (size_t j = 0; j < h->n; j++) hx[j] = h->pt[j].x2, hx[h->n + j] = h->pt[j].x1;
    ss_panel_add_series(pa, hx, hx + h->n, h->n, &hs, in->label);
    free(hx);
  } else {
    ss_panel_add_series(pa, x, yh, (size_t)n, &hs, in->label);
  }
  const ss_onset_chart *C = in->chart;
  for (int k = 0; C && k < 2; k++) { /* the continued curves, p2 on x */
    const ss_c2c_curve *cv = k ? &C->lpc : &C->ns;
    if (!(k ? C->have_lpc : C->have_ns) || cv->n < 1) continue;
    double *cx = malloc(sizeof(double) * cv->n * 2);
    if (!cx) continue;
    for (size_t j = 0; j < cv->n; j++) cx[j] = cv->pt[j].x2, cx[cv->n + j] = cv->pt[j].x1;
    ss_style st = k ? fs : ss;
    st.marker = SS_MARKER_NONE;
    ss_panel_add_series(pa, cx, cx + cv->n, cv->n, &st, NULL);
    free(cx);
  }
  if (C) ss.no_line = 1, fs.no_line = 1; /* the rows on the continued curves */
  ss_panel_add_series(pa, x, ys, (size_t)n, &ss, NULL);
  if (!C || !C->have_lpc) ss_panel_add_series(pa, x, yf, (size_t)n, &fs, NULL);
  free(col);
  return 0;
}

ss_figure *ss_compose_onsets(const ss_compose_onset_in *in, int n, const ss_compose_opts *o,
                             char **caption, ss_error *err) {
  int ok = in && n >= 1 && n <= SS_COMPOSE_MAX_RUNS;
  for (int i = 0; ok && i < n; i++)
    ok = in[i].O && in[i].O->n >= 1 && in[i].label && in[i].O->p1 == in[0].O->p1 &&
         in[i].O->p2 == in[0].O->p2;
  if (!ok) {
    ss_error_set(err, SS_EINVAL, "onsets side by side need 1 to %d onsets of one row or more "
                 "in the same two parameters, each with a label", SS_COMPOSE_MAX_RUNS);
    return NULL;
  }
  ss_figure *fig = ssi_new_figure(1, o->stop, err);
  if (!fig) return NULL;
  ss_panel *pa = ss_figure_panel(fig, 0);
  const ss_param_info *p1 = in[0].O->p1, *p2 = in[0].O->p2;
  /* the key of the curves' styles (black), then each result in its colour */
  ss_style kh = {.color = SS_COLOR_BLACK, .width = 1.8};
  ss_style ks = {.color = SS_COLOR_BLACK, .width = 1.5, .dash = SS_DASH_DASHED,
                 .marker = SS_MARKER_DIAMOND, .marker_size = 7};
  ss_style kf = {.color = SS_COLOR_BLACK, .width = 1.3, .dash = SS_DASH_DOTTED,
                 .marker = SS_MARKER_TRIANGLE, .marker_size = 6};
  key_entry(pa, &kh, "solid: Hopf point");
  key_entry(pa, &ks, "dashed: lowest stable stick-slip cycle");
  key_entry(pa, &kf, "dotted: fold of cycles");
  int nband = 0;
  for (int i = 0; i < n; i++)
    for (int k = 0; k < in[i].O->n; k++) nband += in[i].O->pt[k].band > 0;
  if (nband)
    ss_panel_add_band(pa, NULL, NULL, NULL, 0, SS_COLOR_GREY, 0.3,
                      "shaded: hysteresis band (stable rolling and stick-slip)");
  for (int i = 0; i < n; i++)
    if (onset_curves(pa, &in[i], ss_compose_run_color(i))) {
      ss_figure_free(fig);
      return ssi_no_memory(err);
    }
  /* the tangent construction's M0: one line when all share it, else each named */
  int same = 1;
  for (int i = 1; i < n; i++)
    same &= in[i].tangent_M0 == in[0].tangent_M0 ||
            (isnan(in[i].tangent_M0) && isnan(in[0].tangent_M0));
  ssi_onset_frame(pa, p1, p2, same ? in[0].tangent_M0 : NAN);
  for (int i = 0; !same && i < n && strcmp(p1->name, "M0") == 0; i++)
    if (isfinite(in[i].tangent_M0)) {
      ss_style ts = {.color = SS_COLOR_GREY, .width = 1.2, .dash = SS_DASH_DASHDOT};
      char ann[160], nb[32];
      ss_sbuf nm = SS_SBUF_INIT;
      ss_sb_escape(&nm, in[i].name);
      snprintf(ann, sizeof ann, "%s: 2 m<sub>R</sub>/u = %s Nm", ss_sb_str(&nm),
               ssi_plot_num(in[i].tangent_M0, 6, nb, sizeof nb));
      ss_sb_free(&nm);
      ss_panel_add_hline(pa, in[i].tangent_M0, &ts, ann, "tangent construction's M<sub>0</sub>");
    }
  ss_panel_set_legend(pa, SS_LEGEND_OUTSIDE);
  ss_sbuf tb = SS_SBUF_INIT, cb = SS_SBUF_INIT;
  ss_sb_printf(&tb, "Onset of stick-slip: %s over %s, ", p1->symbol, p2->symbol);
  for (int i = 0; i < n; i++) ss_sb_printf(&tb, "%s", i ? ", " : ""), ss_sb_escape(&tb, in[i].name);
  ssi_set_title(fig, o->title, ss_sb_str(&tb));
  static const char *const color_names[] = {"blue", "vermillion", "green", "orange", "purple",
                                            "sky blue", "black", "grey"};
  ss_sb_printf(&cb, "%d onsets of stick-slip in %s over %s: the Hopf point of the steady state "
                    "(solid), the lowest %s of a stable stick-slip cycle (dashed, diamonds), the "
                    "lowest fold of cycles (dotted, triangles), the hysteresis band between the "
                    "first two shaded; each in its colour:", n, p1->name, p2->name, p1->name);
  for (int i = 0; i < n; i++)
    ss_sb_printf(&cb, "%s %s %s (%d rows%s)", i ? ";" : "", color_names[i], in[i].label,
                 in[i].O->n, in[i].chart ? ", continued curves" : "");
  ss_sb_printf(&cb, "; other parameters of %s: ", in[0].name);
  ssi_caption_params_x(&cb, in[0].p, p1, p2);
  return ssi_compose_done(fig, &tb, &cb, caption, err);
}
