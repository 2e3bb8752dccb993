/* The Floquet figure (plot.h, figures of results): the multipliers of a
 * periodic orbit, or of every cycle of a branch, in the complex plane with
 * the unit circle (inside: the direction decays from one return to the
 * next; outside: it grows). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_compose_text.h"

/* A branch's plane is cut at this modulus (a linear plane out to |mu| = 30
 * shrinks the unit circle to a dot); a single cycle's shows all of them. */
#define MULT_CUT 3.0

/* The unit circle and the axes through 0. */
static void unit_circle(ss_panel *pa) {
  enum { NC = 361 };
  double cx[NC], cy[NC];
  for (int i = 0; i < NC; i++) {
    double a = 2 * M_PI * i / (NC - 1);
    cx[i] = cos(a), cy[i] = sin(a);
  }
  ss_style ax = {.color = SS_COLOR_GREY, .width = 0.6};
  ss_panel_add_hline(pa, 0, &ax, NULL, NULL);
  ss_panel_add_vline(pa, 0, &ax, NULL, NULL);
  ss_style uc = {.color = SS_COLOR_BLACK, .width = 1.0};
  ss_panel_add_series(pa, cx, cy, NC, &uc, "unit circle |\u03bc| = 1");
}

/* The plane's half width: the largest modulus drawn, at least a bit beyond
 * the unit circle, at most cut (when cut > 0). */
static double plane_radius(double maxabs, double cut) {
  double R = fmax(1.2, 1.08 * maxabs);
  if (cut > 0 && R > cut) R = cut;
  return R;
}

static void plane_axes(ss_figure *fig, ss_panel *pa, double R) {
  ss_panel_set_xrange(pa, -R, R);
  ss_panel_set_yrange(pa, -R, R);
  ss_panel_set_equal_aspect(pa, 1);
  ss_panel_set_xlabel(pa, "Re \u03bc");
  ss_panel_set_ylabel(pa, "Im \u03bc");
  ss_panel_set_legend(pa, SS_LEGEND_OUTSIDE);
  (void)fig;
}

/* The multipliers of one orbit: the free ones filled (blue inside the unit
 * circle, vermillion outside), the locked ones (exact zeros: a stuck phase
 * erases a wheel's rate) as open squares at 0, the trivial one along the
 * orbit as a plus at 1. */
static ss_figure *orbit_plane(const ss_orbit *orb, const char *label, const ss_params *p,
                              const char *about, const ss_compose_opts *o, char **caption,
                              ss_error *err) {
  ss_figure *fig = ssi_new_figure(1, o->stop, err);
  if (!fig) return NULL;
  ss_panel *pa = ss_figure_panel(fig, 0);
  unit_circle(pa);
  double maxabs = 1;
  int nin = 0, nout = 0, nlock = 0, nflow = 0;
  double xin[SS_ORBIT_NRED_MAX], yin[SS_ORBIT_NRED_MAX], xout[SS_ORBIT_NRED_MAX],
      yout[SS_ORBIT_NRED_MAX];
  double flow_re = 1, flow_im = 0;
  for (int k = 0; k < orb->nmult && k < SS_ORBIT_NRED_MAX; k++) {
    double re = orb->mult_re[k], im = orb->mult_im[k], a = hypot(re, im);
    if (orb->mult_kind[k] == SS_MULT_LOCKED) {
      nlock++;
      continue;
    }
    if (orb->mult_kind[k] == SS_MULT_FLOW) {
      flow_re = re, flow_im = im;
      nflow++;
      continue;
    }
    if (!isfinite(a)) continue;
    maxabs = fmax(maxabs, a);
    if (a < 1) xin[nin] = re, yin[nin++] = im;
    else xout[nout] = re, yout[nout++] = im;
  }
  char ll[160];
  if (nlock) {
    ss_style ls = {.color = SS_COLOR_BLACK, .marker = SS_MARKER_SQUARE, .marker_size = 9,
                   .marker_open = 1, .no_line = 1};
    snprintf(ll, sizeof ll, "locked: %d \u00d7 0 (a stuck phase erases a wheel's rate)", nlock);
    double z = 0; /* a series of one point: drawn in order, under the free ones */
    ss_panel_add_series(pa, &z, &z, 1, &ls, ll);
  }
  if (nflow) {
    ss_style fs = {.color = SS_COLOR_BLACK, .marker = SS_MARKER_PLUS, .marker_size = 9, .no_line = 1};
    ss_panel_add_series(pa, &flow_re, &flow_im, 1, &fs, "trivial 1 (along the orbit)");
  }
  /* the free ones last, over the locked zeros (a free multiplier near 0 stays seen) */
  ss_style fin = {.color = SS_COLOR_BLUE, .marker = SS_MARKER_CIRCLE, .marker_size = 7, .no_line = 1};
  ss_style fout = fin;
  fout.color = SS_COLOR_VERMILLION;
  if (nin) ss_panel_add_series(pa, xin, yin, (size_t)nin, &fin, "free, |\u03bc| &lt; 1 (decays)");
  if (nout) ss_panel_add_series(pa, xout, yout, (size_t)nout, &fout, "free, |\u03bc| \u2265 1 (grows)");

  double R = plane_radius(maxabs, 0);
  plane_axes(fig, pa, R);
  ss_sbuf tb = SS_SBUF_INIT, cb = SS_SBUF_INIT;
  char a1[48], a2[48];
  ss_sb_printf(&tb, "Floquet multipliers of the cycle%s%s (T = %s s)", label && label[0] ? " " : "",
               label ? label : "", ssi_plot_num(orb->period, 5, a1, sizeof a1));
  ssi_set_title(fig, o->title, ss_sb_str(&tb));
  ss_sb_printf(&cb, "Floquet multipliers of the periodic orbit%s%s (period %.6g s) in the complex "
                    "plane with the unit circle: %d free (the largest |mu| = %s, %s), %d locked "
                    "(exact zeros: a stuck phase erases a wheel's rate), the trivial 1 along "
                    "the orbit; parameters: ",
               label && label[0] ? " " : "", label ? label : "", orb->period, nin + nout,
               ssi_plot_num(orb->mu_max, 6, a2, sizeof a2),
               orb->stability == SS_STAB_STABLE     ? "stable"
               : orb->stability == SS_STAB_UNSTABLE ? "unstable"
                                                    : "on the unit circle",
               nlock);
  if (about) ss_sb_printf(&cb, "%s", about);
  else ssi_caption_params(&cb, p);
  return ssi_compose_done(fig, &tb, &cb, caption, err);
}

/* A plane of one panel with the unit circle, and 4 scratch columns of cap
 * doubles each (*cols, freed by the caller); NULL with err set. */
static ss_figure *plane_new(const ss_compose_opts *o, size_t cap, double **cols, ss_panel **pa,
                            ss_error *err) {
  ss_figure *fig = ssi_new_figure_cols(1, o->stop, 4, cap, cols, err);
  if (!fig) return NULL;
  *pa = ss_figure_panel(fig, 0);
  unit_circle(*pa);
  return fig;
}

/* A branch: the free multipliers of every cycle, blue where the cycle is
 * stable, vermillion where not; the multipliers where the special points
 * cross the circle as black diamonds; the locked ones once at 0. */
static ss_figure *branch_plane(const ss_cycle_branch *b, const char *label, const ss_params *p,
                               const ss_compose_opts *o, char **caption, ss_error *err) {
  size_t n = b->n, cap = n * SS_ORBIT_NRED + 1;
  double *sx;
  ss_panel *pa;
  ss_figure *fig = plane_new(o, cap, &sx, &pa, err);
  if (!fig) return NULL;
  double *sy = sx + cap, *ux = sy + cap, *uy = ux + cap;
  size_t ns = 0, nu = 0, beyond = 0, nlock = 0;
  double maxabs = 1;
  for (size_t i = 0; i < n; i++) {
    const ss_cycle_point *q = &b->pt[i];
    for (int k = 0; k < SS_ORBIT_NRED; k++) {
      double re = q->mult_re[k], im = q->mult_im[k], a = hypot(re, im);
      if (q->mult_kind[k] == SS_MULT_LOCKED) nlock++;
      if (q->mult_kind[k] != SS_MULT_FREE || !isfinite(a)) continue;
      maxabs = fmax(maxabs, a);
      if (a > MULT_CUT) beyond++;
      if (q->stability == SS_STAB_STABLE) sx[ns] = re, sy[ns++] = im;
      else ux[nu] = re, uy[nu++] = im;
    }
  }
  double ms = n > 60 ? 3 : 5;
  ss_style st = {.color = SS_COLOR_BLUE, .marker = SS_MARKER_CIRCLE, .marker_size = ms, .no_line = 1};
  ss_style un = st;
  un.color = SS_COLOR_VERMILLION;
  un.marker_open = 1;
  if (nlock) {
    ss_style ls = {.color = SS_COLOR_BLACK, .marker = SS_MARKER_SQUARE, .marker_size = 9,
                   .marker_open = 1, .no_line = 1};
    double z = 0; /* a series of one point: drawn in order, under the free ones */
    ss_panel_add_series(pa, &z, &z, 1, &ls,
                        "locked (exact zeros: a stuck phase erases a wheel's rate)");
  }
  if (ns) ss_panel_add_series(pa, sx, sy, ns, &st, "free, of a stable cycle");
  if (nu) ss_panel_add_series(pa, ux, uy, nu, &un, "free, of an unstable cycle");
  free(sx);
  int nsp = 0;
  for (int k = 0; k < b->nspecial; k++) {
    const ss_cycle_special *c = &b->special[k];
    if (!isfinite(c->mu_re) || !isfinite(c->mu_im) || (c->mu_re == 0 && c->mu_im == 0)) continue;
    ss_style ds = {.color = SS_COLOR_BLACK, .marker = SS_MARKER_DIAMOND, .marker_size = 8,
                   .no_line = 1};
    ss_panel_add_point(pa, c->mu_re, c->mu_im, &ds, NULL, SS_ANCHOR_NE,
                       "where a special point crosses the circle");
    nsp++;
  }
  double R = plane_radius(maxabs, MULT_CUT);
  plane_axes(fig, pa, R);
  ss_sbuf tb = SS_SBUF_INIT, cb = SS_SBUF_INIT;
  ss_sb_printf(&tb, "Floquet multipliers along the branch in %s", b->param->symbol);
  ssi_set_title(fig, o->title, ss_sb_str(&tb));
  ss_sb_printf(&cb, "Free Floquet multipliers of the %zu cycles of the branch in %s%s%s%s (from "
                    "%g to %g %s) in the complex plane with the unit circle: filled where the "
                    "cycle is stable, open where it is not",
               n, b->param->name, label && label[0] ? " started from " : "", label ? label : "",
               "", n ? b->pt[0].lambda : NAN, n ? b->pt[n - 1].lambda : NAN, b->param->unit);
  if (nsp) ss_sb_printf(&cb, "; %d special point%s where a multiplier crosses it", nsp, nsp == 1 ? "" : "s");
  if (nlock) ss_sb_printf(&cb, "; locked multipliers (exact zeros) at 0");
  if (beyond)
    ss_sb_printf(&cb, "; the plane is cut at |mu| = %g: %zu multipliers beyond it (up to %.4g) "
                      "are not shown",
                 MULT_CUT, beyond, maxabs);
  ss_sb_printf(&cb, "; other parameters: ");
  ssi_caption_params_x(&cb, p, b->param, NULL);
  return ssi_compose_done(fig, &tb, &cb, caption, err);
}

ss_figure *ss_compose_multipliers(const ss_orbit *orb, const ss_cycle_branch *b, const char *label,
                                  const ss_params *p, const ss_compose_opts *o, char **caption,
                                  ss_error *err) {
  if (b) return branch_plane(b, label, p, o, caption, err);
  if (orb) return orbit_plane(orb, label, p, NULL, o, caption, err);
  ss_error_set(err, SS_EINVAL, "no cycle and no branch to draw the multipliers of");
  return NULL;
}

ss_figure *ss_compose_multipliers_drive(const ss_orbit *orb, const char *label, const char *about,
                                        const ss_compose_opts *o, char **caption, ss_error *err) {
  return orbit_plane(orb, label, NULL, about ? about : "a drive description", o, caption, err);
}

/* ---- Several cycles or branches on one plane (plot multipliers of A B) --------------- */

ss_figure *ss_compose_multipliers_of(const ss_compose_mult_in *in, int n, const ss_compose_opts *o,
                                     char **caption, ss_error *err) {
  int ok = in && n >= 1 && n <= SS_COMPOSE_MAX_RUNS, nb = 0;
  for (int i = 0; ok && i < n; i++) ok = (in[i].orb || in[i].b) && in[i].label && in[i].p, nb += in[i].b != NULL;
  if (!ok) {
    ss_error_set(err, SS_EINVAL, "multipliers side by side need 1 to %d cycles or branches, "
                 "each with a label", SS_COMPOSE_MAX_RUNS);
    return NULL;
  }
  size_t cap = SS_ORBIT_NRED_MAX + 1;
  for (int i = 0; i < n; i++)
    if (in[i].b && in[i].b->n * SS_ORBIT_NRED + 1 > cap) cap = in[i].b->n * SS_ORBIT_NRED + 1;
  double *sx;
  ss_panel *pa;
  ss_figure *fig = plane_new(o, cap, &sx, &pa, err);
  if (!fig) return NULL;
  double *sy = sx + cap, *ux = sy + cap, *uy = ux + cap;
  int nlock = 0, nflow = 0;
  size_t beyond = 0;
  double maxabs = 1;
  for (int i = 0; i < n; i++) { /* the marks every result shares, under the free ones */
    const ss_orbit *orb = in[i].orb;
    for (int k = 0; !in[i].b && k < orb->nmult && k < SS_ORBIT_NRED_MAX; k++)
      nlock += orb->mult_kind[k] == SS_MULT_LOCKED, nflow += orb->mult_kind[k] == SS_MULT_FLOW;
    for (size_t q = 0; in[i].b && q < in[i].b->n; q++)
      for (int k = 0; k < SS_ORBIT_NRED; k++) nlock += in[i].b->pt[q].mult_kind[k] == SS_MULT_LOCKED;
  }
  if (nlock) {
    ss_style ls = {.color = SS_COLOR_BLACK, .marker = SS_MARKER_SQUARE, .marker_size = 11,
                   .marker_open = 1, .no_line = 1};
    double z = 0;
    ss_panel_add_series(pa, &z, &z, 1, &ls, "locked (exact zeros: a stuck phase erases a wheel's rate)");
  }
  if (nflow) {
    ss_style fs = {.color = SS_COLOR_BLACK, .marker = SS_MARKER_PLUS, .marker_size = 11, .no_line = 1};
    double one = 1, zero = 0;
    ss_panel_add_series(pa, &one, &zero, 1, &fs, "trivial 1 (along the orbit)");
  }
  static const ss_marker marks[] = {SS_MARKER_CIRCLE, SS_MARKER_SQUARE, SS_MARKER_TRIANGLE,
                                    SS_MARKER_DIAMOND};
  ss_sbuf cb = SS_SBUF_INIT, lb = SS_SBUF_INIT;
  static const char *const color_names[] = {"blue", "vermillion", "green", "orange", "purple",
                                            "sky blue", "black", "grey"};
  ss_sb_printf(&cb, "Floquet multipliers of %d %s in the complex plane with the unit circle, "
                    "each in its colour and marker%s:", n,
               nb == n ? "branches of cycles" : nb ? "cycles and branches" : "cycles",
               nb ? " (a branch's filled where its cycle is stable, open where not)" : "");
  for (int i = 0; i < n; i++) {
    size_t ns = 0, nu = 0, nfree = 0;
    const ss_cycle_branch *b = in[i].b;
    for (size_t q = 0; q < (b ? b->n : 1); q++)
      for (int k = 0; k < (b ? SS_ORBIT_NRED : in[i].orb->nmult) && k < SS_ORBIT_NRED_MAX; k++) {
        double re = b ? b->pt[q].mult_re[k] : in[i].orb->mult_re[k];
        double im = b ? b->pt[q].mult_im[k] : in[i].orb->mult_im[k], a = hypot(re, im);
        if ((b ? b->pt[q].mult_kind[k] : in[i].orb->mult_kind[k]) != SS_MULT_FREE || !isfinite(a))
          continue;
        maxabs = fmax(maxabs, a), nfree++;
        if (nb && a > MULT_CUT) beyond++;
        if (!b || b->pt[q].stability == SS_STAB_STABLE) sx[ns] = re, sy[ns++] = im;
        else ux[nu] = re, uy[nu++] = im;
      }
    int c = ss_compose_run_color(i);
    ss_style st = {.color = c, .marker = marks[i % 4], .marker_size = b ? (b->n > 60 ? 3.5 : 5) : 9 - i % 4,
                   .no_line = 1, .width = 1.2};
    ss_style un = st;
    un.marker_open = 1;
    char a1[48];
    ss_sb_clear(&lb);
    ss_sb_printf(&lb, "%s", in[i].label);
    if (!b)
      ss_sb_printf(&lb, " (|\u03bc|<sub>max</sub> = %s, %s)",
                   ssi_plot_num(in[i].orb->mu_max, 4, a1, sizeof a1),
                   in[i].orb->stability == SS_STAB_STABLE ? "stable" : "unstable");
    /* the legend entry on a series of no points when the result has none */
    ss_panel_add_series(pa, sx, sy, ns, &st, ss_sb_str(&lb));
    if (nu) ss_panel_add_series(pa, ux, uy, nu, &un, NULL);
    if (b)
      ss_sb_printf(&cb, "%s %s %s (a branch in %s of %zu cycles, %zu free multipliers)", i ? ";" : "",
                   color_names[i], in[i].label, b->param->name, b->n, nfree);
    else
      ss_sb_printf(&cb, "%s %s %s (period %.6g s, %zu free, the largest |mu| = %.6g, %s)",
                   i ? ";" : "", color_names[i], in[i].label, in[i].orb->period, nfree,
                   in[i].orb->mu_max, in[i].orb->stability == SS_STAB_STABLE ? "stable" : "unstable");
  }
  free(sx);
  ss_sb_free(&lb);
  if (nlock) ss_sb_printf(&cb, "; the locked multipliers (exact zeros) at 0");
  if (nflow) ss_sb_printf(&cb, "; the trivial 1 along the orbit");
  if (beyond)
    ss_sb_printf(&cb, "; the plane is cut at |mu| = %g: %zu multipliers beyond it (up to %.4g) "
                      "are not shown", MULT_CUT, beyond, maxabs);
  ss_sb_printf(&cb, "; parameters of %s: ", in[0].name);
  ssi_caption_params(&cb, in[0].p);
  double R = plane_radius(maxabs, nb ? MULT_CUT : 0);
  plane_axes(fig, pa, R);
  ss_sbuf tb = SS_SBUF_INIT;
  ss_sb_printf(&tb, "Floquet multipliers of ");
  for (int i = 0; i < n; i++) ss_sb_printf(&tb, "%s", i ? ", " : ""), ss_sb_escape(&tb, in[i].name);
  ssi_set_title(fig, o->title, ss_sb_str(&tb));
  return ssi_compose_done(fig, &tb, &cb, caption, err);
}
