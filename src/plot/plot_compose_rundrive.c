/* Figures of a run on a drive description (plot.h, ss_compose_drive_*): the
 * description's series as the command computed them, each contact's stick
 * phases shaded so that several contacts stay legible, and the drive named
 * in the title and the caption.  The paper's drive of the parameter table
 * keeps plot_compose_run.c. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot_compose_text.h"

static size_t window_end(const ss_run *r, const ss_compose_opts *o) {
  return o->k1 ? o->k1 : r->n - 1;
}

/* The stick phases of panel pa over [t0, t1] (legend entries on the top
 * panel only); nspan[c]: each contact's count.  Two contacts: each alone in
 * its colour, both at once grey (the translucent colours would blend into
 * one the legend has not); three or more: contact c in the strip c of nc
 * from the top. */
static void shade(ss_panel *pa, const ss_compose_drive *d, double t0, double t1, double off,
                  int legend, size_t *nspan, long *nboth) {
  int nc = d->ncontacts;
  ssi_spans S[SS_DRIVE_CONTACTS_MAX];
  memset(S, 0, sizeof S);
  for (int c = 0; c < nc; c++) nspan[c] = ss_run_stick_spans(d->run, c, t0, t1, ssi_span_add, &S[c]);
  char lab[SS_DRIVE_NAME_MAX + 64];
  if (nc == 2) {
    char lab2[2][SS_DRIVE_NAME_MAX + 64];
    for (int w = 0; w < 2; w++) snprintf(lab2[w], sizeof lab2[w], "%s stuck", d->contact[w]);
    const char *labels[2] = {legend ? lab2[0] : NULL, legend ? lab2[1] : NULL};
    *nboth = ssi_shade_apart(pa, S, off, labels, d->contact_color, legend ? "both stuck" : NULL);
  } else {
    for (int c = 0; c < nc; c++) {
      if (nc == 1) snprintf(lab, sizeof lab, "%s stuck", d->contact[c]);
      else snprintf(lab, sizeof lab, "%s stuck (strip %d of %d)", d->contact[c], c + 1, nc);
      for (size_t i = 0; i < S[c].n; i++)
        ss_panel_add_xspan_part(pa, S[c].a[i] + off, S[c].b[i] + off, (double)c / nc,
                                (double)(c + 1) / nc, d->contact_color[c], nc == 1 ? 0.22 : 0.35,
                                legend ? lab : NULL);
    }
  }
  for (int c = 0; c < nc; c++) free(S[c].a), free(S[c].b);
}

/* "name, name (unit)", or each with its unit when they differ; more than
 * three counted. */
static void ylabel(const ss_compose_dseries *ser, int n, int p, ss_sbuf *yb, int *same) {
  const char *unit = NULL;
  int cnt = 0;
  *same = 1;
  for (int j = 0; j < n; j++) {
    if (ser[j].panel != p) continue;
    if (!unit) unit = ser[j].unit;
    else if (strcmp(unit, ser[j].unit) != 0) *same = 0;
  }
  for (int j = 0; j < n; j++) {
    if (ser[j].panel != p) continue;
    ss_sb_printf(yb, "%s%s", cnt ? ", " : "", ser[j].name);
    if (!*same && ser[j].unit[0]) ss_sb_printf(yb, " (%s)", ser[j].unit);
    cnt++;
  }
  if (*same && unit && unit[0]) ss_sb_printf(yb, " (%s)", unit);
  if (cnt > 3) {
    ss_sb_clear(yb);
    if (*same && unit && unit[0]) ss_sb_printf(yb, "%d series (%s)", cnt, unit);
    else ss_sb_printf(yb, "%d series (units in the legend)", cnt);
  }
}

/* The default title: the drive and its title (markup-safe: names are
 * letters, digits, _ and -; the title is escaped). */
static void title(ss_sbuf *tb, const ss_compose_drive *d) {
  ss_sb_printf(tb, "drive %s", d->drive);
  if (d->title && d->title[0]) {
    ss_sb_printf(tb, ": ");
    for (const char *c = d->title; *c; c++) {
      if (*c == '&') ss_sb_printf(tb, "&amp;");
      else if (*c == '<') ss_sb_printf(tb, "&lt;");
      else if (*c == '>') ss_sb_printf(tb, "&gt;");
      else ss_sb_printf(tb, "%c", *c);
    }
  }
}

static void caption_drive(ss_sbuf *cb, const ss_compose_drive *d) {
  ss_sb_printf(cb, "; drive %s%s%s", d->drive, d->title && d->title[0] ? " (" : "",
               d->title ? d->title : "");
  if (d->title && d->title[0]) ss_sb_printf(cb, ")");
  if (d->changed && d->changed[0]) ss_sb_printf(cb, " with %s", d->changed);
  else ss_sb_printf(cb, " as described");
}

static int check_in(const ss_compose_drive *d, const ss_compose_opts *o, ss_error *err) {
  const ss_run *r = d ? d->run : NULL;
  if (!r || r->n < 2 || d->ncontacts < 0 || d->ncontacts > SS_DRIVE_CONTACTS_MAX ||
      o->k0 >= window_end(r, o) || window_end(r, o) >= r->n) {
    ss_error_set(err, SS_EINVAL, "a figure of a description's run needs a run of 2 points or "
                 "more and a window inside it");
    return SS_EINVAL;
  }
  return SS_OK;
}

ss_figure *ss_compose_drive_time(const ss_compose_drive *d, const ss_compose_dseries *ser, int n,
                                 int npanels, const ss_compose_opts *o, char **caption,
                                 ss_error *err) {
  if (check_in(d, o, err)) return NULL;
  if (n < 1 || n > SS_COMPOSE_MAX_SERIES || npanels < 1 || npanels > 8) {
    ss_error_set(err, SS_EINVAL, "time histories need 1 to %d series in 1 to 8 panels",
                 SS_COMPOSE_MAX_SERIES);
    return NULL;
  }
  const ss_run *r = d->run;
  size_t k0 = o->k0, k1 = window_end(r, o), np = k1 - k0 + 1;
  double off = o->t_offset, t0 = r->t[k0], t1 = r->t[k1];
  ss_figure *fig = ssi_new_figure(npanels, o->stop, err);
  if (!fig) return NULL;
  double *x = malloc(sizeof(double) * np);
  if (!x) {
    ss_figure_free(fig);
    return ssi_no_memory(err);
  }
  for (size_t k = 0; k < np; k++) x[k] = r->t[k0 + k] + off;
  size_t nspan[SS_DRIVE_CONTACTS_MAX] = {0};
  long nboth = 0;
  static const ss_dash dashes[] = {SS_DASH_SOLID, SS_DASH_DASHED, SS_DASH_DOTTED,
                                   SS_DASH_DASHDOT};
  for (int p = 0; p < npanels; p++) {
    ss_panel *pa = ss_figure_panel(fig, p);
    shade(pa, d, t0, t1, off, p == 0, nspan, &nboth);
    int same, used[SS_NCOLORS] = {0};
    ss_sbuf yb = SS_SBUF_INIT;
    ylabel(ser, n, p, &yb, &same);
    for (int j = 0; j < n; j++) {
      if (ser[j].panel != p) continue;
      int col = ser[j].color >= 0 && ser[j].color < SS_NCOLORS ? ser[j].color : SS_COLOR_BLACK;
      ss_style st = {.color = col, .width = 1.1, .dash = dashes[used[col]++ % 4]};
      if (np <= 40) st.marker = SS_MARKER_CIRCLE, st.marker_size = 4;
      ss_sbuf lb = SS_SBUF_INIT;
      ss_sb_printf(&lb, "%s", ser[j].name);
      if (!same && ser[j].unit[0]) ss_sb_printf(&lb, " (%s)", ser[j].unit);
      ss_panel_add_series(pa, x, ser[j].v + k0, np, &st, ss_sb_str(&lb));
      ss_sb_free(&lb);
    }
    ss_panel_set_ylabel(pa, ss_sb_str(&yb));
    ss_sb_free(&yb);
    ss_panel_set_xrange(pa, t0 + off, t1 + off);
    ss_panel_set_legend(pa, SS_LEGEND_OUTSIDE);
    if (p == npanels - 1) ss_panel_set_xlabel(pa, "t (s)");
  }
  free(x);
  ss_sbuf tb = SS_SBUF_INIT, cb = SS_SBUF_INIT;
  title(&tb, d);
  ssi_set_title(fig, o->title, ss_sb_str(&tb));
  ss_sb_printf(&cb, "Time histories of the last run, t = %g to %g s%s: ", t0 + off, t1 + off,
               o->partial ? " (partial run)" : "");
  for (int p = 0; p < npanels; p++) {
    if (npanels > 1) ss_sb_printf(&cb, "%spanel %d: ", p ? "; " : "", p + 1);
    int first = 1;
    for (int j = 0; j < n; j++)
      if (ser[j].panel == p) {
        ss_sb_printf(&cb, "%s%s (%s%s%s)", first ? "" : ", ", ser[j].desc, ser[j].name,
                     ser[j].unit[0] ? ", " : "", ser[j].unit);
        first = 0;
      }
  }
  caption_drive(&cb, d);
  if (d->ncontacts) {
    ss_sb_printf(&cb, "; stick phases shaded%s (", d->ncontacts > 2 ? ", a strip per contact" : "");
    for (int c = 0; c < d->ncontacts; c++)
      ss_sb_printf(&cb, "%s%s: %zu", c ? ", " : "", d->contact[c], nspan[c]);
    ss_sb_printf(&cb, "%s)", nboth > 0 ? "; grey where both stick" : "");
  }
  return ssi_compose_done(fig, &tb, &cb, caption, err);
}

ss_figure *ss_compose_drive_phase(const ss_compose_drive *d, const ss_compose_dseries ser[2],
                                  const ss_compose_opts *o, char **caption, ss_error *err) {
  if (check_in(d, o, err)) return NULL;
  const ss_run *r = d->run;
  size_t k0 = o->k0, k1 = window_end(r, o), n = k1 - k0 + 1;
  double off = o->t_offset, tc = r->t[k0] + 0.8 * (r->t[k1] - r->t[k0]);
  size_t kc = ss_run_index(r, tc), cstart = kc <= k0 ? 0 : kc > k1 ? n : kc - k0;
  ss_figure *fig = ssi_new_figure(1, o->stop, err);
  if (!fig) return NULL;
  ss_panel *pa = ss_figure_panel(fig, 0);
  char tl[96], cl[96], sl[64];
  snprintf(tl, sizeof tl, "transient from t = %.4g s", r->t[k0] + off);
  snprintf(cl, sizeof cl, "last fifth, t \u2265 %.4g s", tc + off);
  const double *x = ser[0].v + k0, *y = ser[1].v + k0;
  int col = ser[0].color >= 0 && ser[0].color < SS_NCOLORS ? ser[0].color : SS_COLOR_BLACK;
  ss_panel_add_phase(pa, x, y, n, cstart, col, cstart > 0 ? tl : NULL, cstart < n ? cl : NULL);
  ss_style st = {.color = SS_COLOR_BLACK, .marker = SS_MARKER_CIRCLE, .marker_size = 6,
                 .marker_open = 1, .width = 1.2};
  snprintf(sl, sizeof sl, "start, t = %.4g s", r->t[k0] + off);
  ss_panel_add_point(pa, x[0], y[0], &st, NULL, SS_ANCHOR_NE, sl);
  for (int a = 0; a < 2; a++) {
    ss_sbuf lb = SS_SBUF_INIT;
    ss_sb_printf(&lb, "%s", ser[a].name);
    if (ser[a].unit[0]) ss_sb_printf(&lb, " (%s)", ser[a].unit);
    if (a == 0) ss_panel_set_xlabel(pa, ss_sb_str(&lb));
    else ss_panel_set_ylabel(pa, ss_sb_str(&lb));
    ss_sb_free(&lb);
  }
  ss_panel_set_legend(pa, SS_LEGEND_OUTSIDE);
  ss_sbuf tb = SS_SBUF_INIT, cb = SS_SBUF_INIT;
  title(&tb, d);
  ssi_set_title(fig, o->title, ss_sb_str(&tb));
  ss_sb_printf(&cb, "Phase portrait (%s, %s): %s against %s, t = %g to %g s", ser[0].name,
               ser[1].name, ser[1].desc, ser[0].desc, r->t[k0] + off, r->t[k1] + off);
  caption_drive(&cb, d);
  ss_sb_printf(&cb, "; the last fifth of the window (t >= %.4g s) emphasised", tc + off);
  return ssi_compose_done(fig, &tb, &cb, caption, err);
}
