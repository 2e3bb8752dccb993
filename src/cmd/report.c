/* report FILE: a self-contained report of what the session computed, as
 * Markdown (figures linked beside it) and HTML (figures embedded), written so
 * that a railway engineer can read it without the program: the parameters,
 * every number the paper prints against the exact and the paper-rounded
 * value with the reason for each difference, the paper's claims of section 3
 * checked one by one against the simulation, the equilibria, limit cycles,
 * stability boundary and fatigue estimate the session computed, and each
 * figure with its caption.
 *
 * The claims are checked on two fresh 10 s transients (M0 = 15300 and
 * 17000 Nm, every other parameter as in the session), so the verdicts do not
 * depend on what the user happened to run last; everything else comes from
 * the session's results (results.h) or, for the characteristic and the
 * equilibria, is computed for the current parameters when missing. */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cmd.h"
#include "results.h"

/* ---- A writer of both formats at once ---------------------------------------- */

typedef struct doc {
  FILE *md, *html;
  char dir[PATH_MAX]; /* directory of the report, for relative figure links */
  int in_table;
  int err;            /* a figure could not be read */
  char errmsg[PATH_MAX + 256];
} doc;

/* Writes text to the HTML file with &, <, > escaped; pango/HTML <sub> and
 * <sup> tags are kept when keep_tags. */
static void html_text(FILE *f, const char *t, int keep_tags) {
  for (; *t; t++) {
    if (keep_tags && (!strncmp(t, "<sub>", 5) || !strncmp(t, "</sub>", 6) ||
                      !strncmp(t, "<sup>", 5) || !strncmp(t, "</sup>", 6))) {
      const char *e = strchr(t, '>');
      fwrite(t, 1, (size_t)(e - t + 1), f);
      t = e;
    } else if (*t == '&') {
      fputs("&amp;", f);
    } else if (*t == '<') {
      fputs("&lt;", f);
    } else if (*t == '>') {
      fputs("&gt;", f);
    } else {
      fputc(*t, f);
    }
  }
}

/* Markdown text: sub/sup tags dropped ("M<sub>0</sub>" -> "M0"), table
 * pipes escaped. */
static void md_text(FILE *f, const char *t) {
  for (; *t; t++) {
    if (!strncmp(t, "<sub>", 5) || !strncmp(t, "</sub>", 6) || !strncmp(t, "<sup>", 5) ||
        !strncmp(t, "</sup>", 6)) {
      t = strchr(t, '>');
    } else if (*t == '|') {
      fputs("\\|", f);
    } else {
      fputc(*t, f);
    }
  }
}

static void doc_h(doc *d, int level, const char *text) {
  fprintf(d->md, "\n%.*s ", level, "######");
  md_text(d->md, text);
  fputs("\n\n", d->md);
  fprintf(d->html, "<h%d>", level);
  html_text(d->html, text, 1);
  fprintf(d->html, "</h%d>\n", level);
}

static void doc_p(doc *d, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void doc_p(doc *d, const char *fmt, ...) {
  char buf[4096];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  md_text(d->md, buf);
  fputs("\n\n", d->md);
  fputs("<p>", d->html);
  html_text(d->html, buf, 1);
  fputs("</p>\n", d->html);
}

static void doc_row(doc *d, int n, const char *const *cells, int head) {
  fputs("|", d->md);
  for (int i = 0; i < n; i++) {
    fputc(' ', d->md);
    md_text(d->md, cells[i] ? cells[i] : "");
    fputs(" |", d->md);
  }
  fputs("\n", d->md);
  if (head) {
    fputs("|", d->md);
    for (int i = 0; i < n; i++) fputs(" --- |", d->md);
    fputs("\n", d->md);
    fputs("<table>\n<tr>", d->html);
  } else {
    fputs("<tr>", d->html);
  }
  for (int i = 0; i < n; i++) {
    fputs(head ? "<th>" : "<td>", d->html);
    html_text(d->html, cells[i] ? cells[i] : "", 1);
    fputs(head ? "</th>" : "</td>", d->html);
  }
  fputs("</tr>\n", d->html);
}

static void doc_table_end(doc *d) {
  fputs("\n", d->md);
  fputs("</table>\n", d->html);
}

/* Variadic convenience: doc_rowv(d, head, n, "a", "b", ...). */
static void doc_rowv(doc *d, int head, int n, ...) {
  const char *cells[16];
  va_list ap;
  va_start(ap, n);
  for (int i = 0; i < n && i < 16; i++) cells[i] = va_arg(ap, const char *);
  va_end(ap);
  doc_row(d, n, cells, head);
}

static const char b64[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

static void base64(FILE *f, const unsigned char *p, size_t n) {
  for (size_t i = 0; i < n; i += 3) {
    unsigned v = (unsigned)p[i] << 16;
    if (i + 1 < n) v |= (unsigned)p[i + 1] << 8;
    if (i + 2 < n) v |= p[i + 2];
    fputc(b64[(v >> 18) & 63], f);
    fputc(b64[(v >> 12) & 63], f);
    fputc(i + 1 < n ? b64[(v >> 6) & 63] : '=', f);
    fputc(i + 2 < n ? b64[v & 63] : '=', f);
  }
}

static unsigned char *slurp(const char *path, size_t *n) {
  FILE *f = fopen(path, "rb");
  if (!f) return NULL;
  size_t cap = 1 << 16, len = 0;
  unsigned char *buf = malloc(cap);
  while (buf) {
    size_t got = fread(buf + len, 1, cap - len, f);
    len += got;
    if (len < cap) break;
    unsigned char *nb = realloc(buf, cap *= 2);
    if (!nb) {
      free(buf);
      buf = NULL;
    }
    buf = nb;
  }
  fclose(f);
  *n = len;
  return buf;
}

/* Path of target relative to directory dir (both absolute). */
static void relpath(const char *dir, const char *target, char *out, size_t size) {
  size_t common = 0, i = 0;
  while (dir[i] && target[i] && dir[i] == target[i]) {
    if (dir[i] == '/') common = i + 1;
    i++;
  }
  if (!dir[i] && (target[i] == '/' || !target[i])) common = i + (target[i] == '/');
  out[0] = 0;
  for (const char *p = dir + common; *p;) {
    strncat(out, "../", size - strlen(out) - 1);
    const char *s = strchr(p, '/');
    if (!s) break;
    p = s + 1;
  }
  strncat(out, target + common, size - strlen(out) - 1);
}

/* Writes len bytes to path through a temporary file renamed into place;
 * 0, or -1 with errno set. */
static int write_file(const char *path, const unsigned char *data, size_t len) {
  char tmp[PATH_MAX + 16];
  snprintf(tmp, sizeof tmp, "%s.tmp-XXXXXX", path);
  int fd = mkstemp(tmp);
  if (fd < 0) return -1;
  FILE *f = fdopen(fd, "wb");
  if (!f) {
    close(fd);
    unlink(tmp);
    return -1;
  }
  int ok = fwrite(data, 1, len, f) == len;
  ok = (fclose(f) == 0) && ok;
  mode_t um = umask(0);
  umask(um);
  if (ok) chmod(tmp, 0666 & ~um);
  if (!ok || rename(tmp, path) != 0) {
    int e = errno;
    unlink(tmp);
    errno = e ? e : EIO;
    return -1;
  }
  return 0;
}

/* One figure.  PNG and SVG figures are embedded in the HTML as images (an
 * SVG as its own document, so the ids cairo gives glyphs, surfaces and clip
 * paths in every file cannot collide between figures); a PDF figure is shown
 * through the PNG of the same drawing that `plot` kept (written beside the
 * report as BASE-figureN.png for the Markdown) and linked. */
static void doc_figure(doc *d, int num, const char *path, const char *caption,
                       const unsigned char *preview, size_t preview_len, const char *base) {
  char abs[PATH_MAX], rel[PATH_MAX * 2];
  const char *ext = strrchr(path, '.');
  int is_pdf = ext && !strcasecmp(ext, ".pdf"), is_svg = ext && !strcasecmp(ext, ".svg");
  if (!realpath(path, abs)) {
    doc_p(d, "Figure %d (%s) is missing: %s.", num, path, strerror(errno));
    return;
  }
  relpath(d->dir, abs, rel, sizeof rel);
  const unsigned char *img = NULL;
  size_t n = 0;
  unsigned char *data = NULL;
  char prev_path[PATH_MAX], prev_rel[PATH_MAX * 2] = "";
  if (is_pdf) {
    if (preview) {
      snprintf(prev_path, sizeof prev_path, "%s-figure%d.png", base, num);
      char pabs[PATH_MAX];
      if (write_file(prev_path, preview, preview_len) != 0) {
        d->err = 1;
        snprintf(d->errmsg, sizeof d->errmsg, "cannot write the PNG of figure %d '%s': %s", num,
                 prev_path, strerror(errno));
        return;
      }
      if (realpath(prev_path, pabs)) relpath(d->dir, pabs, prev_rel, sizeof prev_rel);
      else snprintf(prev_rel, sizeof prev_rel, "%s", prev_path);
      img = preview;
      n = preview_len;
    }
  } else {
    data = slurp(path, &n);
    if (!data) {
      d->err = 1;
      snprintf(d->errmsg, sizeof d->errmsg, "cannot read figure '%s': %s", path, strerror(errno));
      return;
    }
    img = data;
  }

  if (is_pdf && prev_rel[0])
    fprintf(d->md, "[![Figure %d](%s)](%s)\n\n*Figure %d.* ", num, prev_rel, rel, num);
  else if (is_pdf)
    fprintf(d->md, "[Figure %d (PDF)](%s)\n\n*Figure %d.* ", num, rel, num);
  else
    fprintf(d->md, "![Figure %d](%s)\n\n*Figure %d.* ", num, rel, num);
  md_text(d->md, caption);
  if (is_pdf && prev_rel[0])
    fprintf(d->md, " (`%s`, shown through `%s`, a PNG of the same drawing)\n\n", rel, prev_rel);
  else
    fprintf(d->md, " (`%s`)\n\n", rel);

  fputs("<figure>\n", d->html);
  if (img) {
    fprintf(d->html, "<img alt=\"Figure %d\" src=\"data:image/%s;base64,", num,
            is_svg ? "svg+xml" : "png");
    base64(d->html, img, n);
    fputs("\">\n", d->html);
  } else {
    fputs("<p>[no picture of this PDF figure was kept: open the file]</p>\n", d->html);
  }
  free(data);
  fprintf(d->html, "<figcaption><b>Figure %d.</b> ", num);
  html_text(d->html, caption, 1);
  if (is_pdf) {
    fputs(" (<a href=\"", d->html);
    html_text(d->html, rel, 0);
    fputs("\">", d->html);
    html_text(d->html, rel, 0);
    fputs("</a>", d->html);
    fputs(img ? ", shown here as a PNG of the same drawing)" : ")", d->html);
  }
  fputs("</figcaption>\n</figure>\n", d->html);
}

/* ---- Numbers ------------------------------------------------------------------ */

static const char *num(double x, int decimals, char *buf, size_t size) {
  if (isnan(x)) {
    snprintf(buf, size, "-");
  } else if (decimals < 0) {
    cmd_fmt(x, buf, size);
  } else {
    snprintf(buf, size, "%.*f", decimals, x);
    if (!strncmp(buf, "-0", 2) && strspn(buf + 1, "0.") == strlen(buf + 1)) memmove(buf, buf + 1, strlen(buf));
  }
  return buf;
}

/* A fresh 10 s run of the session's parameters with M0 replaced, and what
 * the claims need from it. */
typedef struct claim_case {
  double M0;
  ss_run *run;
  ss_cycle cyc;
  int cyc_ok;
  double wmin_all;          /* rad/s, lowest wheel rate of either wheel, whole run */
  double wmax_cycle;        /* rad/s, peak of w1 on the limit cycle */
  double wmax_cycle_reg;    /* rad/s, the same with the regularised law (set by the caller) */
  int n_stick, n_through;
  double stick_w_err;       /* rad/s, largest |w - v/r| at a stick entry */
  double w_at_peak_friction;/* rad/s, mean w1 where Mt1 peaks in each slip episode */
  int episodes;
  double amp_first, amp_last; /* rad/s, w1 range of the first and the last cycle */
  double t_conv;            /* s, from then on every cycle's range is within 1% */
  double wr_fundamental;    /* share of wr's variance in the fundamental */
  double w_M;               /* rad/s, abscissa of the characteristic's maximum */
  double creep_time;        /* s, mean time from break-away until w1 passes w_M */
  ss_damage dmg;            /* fatigue of Mshaft over the limit cycle (exact turning points) */
  int dmg_ok;
  ss_orbit orb;             /* the periodic orbit by shooting from the run's end */
  int orb_ok;               /* orb is a cycle */
} claim_case;

/* Output step of the claim runs: fine enough that extremes read off the grid
 * are within 1e-5 rad/s of the dense solution's. */
#define CLAIM_DT 1e-4
/* A wheel stuck for less than this fraction of the time does not stick-slip. */
#define STICK_NEGLIGIBLE 1e-3

static int claim_run(ss_session *s, double M0, int regularised, claim_case *c, char *msg,
                     size_t size) {
  memset(c, 0, sizeof *c);
  c->M0 = M0;
  ss_params p = s->p;
  p.M0 = M0;
  p.dt = fmin(p.dt, CLAIM_DT);
  if (p.maxpoints < 10 / p.dt + 2) p.maxpoints = ceil(10 / p.dt + 2);
  if (regularised) p.friction = SS_FRICTION_REGULARISED, p.eps = fmin(p.eps, 1e-4);
  ss_error e;
  ss_characteristic ch;
  c->w_M = ss_characteristic_compute(&p, SS_CHAR_EXACT, NULL, &ch, &e) == SS_OK ? ch.w_M : NAN;
  int rc = ss_simulate(&p, 10, s->stop, &c->run, &e);
  if (rc) {
    snprintf(msg, size, "%s", e.msg);
    ss_run_free(c->run);
    c->run = NULL;
    return rc;
  }
  const ss_run *r = c->run;
  const ss_series_info *sw1 = ss_series_find("w1"), *sw2 = ss_series_find("w2"),
                       *smt = ss_series_find("Mt1"), *swr = ss_series_find("wr");
  c->wmin_all = INFINITY;
  for (size_t k = 0; k < r->n; k++)
    c->wmin_all = fmin(c->wmin_all, fmin(ss_series_value(r, sw1, k), ss_series_value(r, sw2, k)));
  /* Stick entries: the speed at which the slip vanished. */
  double roll = p.v / p.r;
  double t_sticks[4096];
  int ns1 = 0;
  for (size_t i = 0; i < r->nev; i++) {
    const ss_event *ev = &r->ev[i];
    if (ev->kind == SS_EV_THROUGH) c->n_through++;
    if (ev->kind != SS_EV_STICK) continue;
    c->n_stick++;
    if (ev->wheel == 0 && ns1 < 4096) t_sticks[ns1++] = ev->t;
  }
  /* The stored state right after a stick is the stuck state: w = v/r. */
  for (size_t k = 0; k < r->n; k++)
    for (int w = 0; w < 2; w++)
      if (r->mode[2 * k + w] == SS_STUCK)
        c->stick_w_err = fmax(c->stick_w_err, fabs(ss_abs_rate(&p, w, r->y + k * SS_NY) - roll));
  /* Where the friction torque of wheel 1 peaks in each slip episode after 5 s. */
  double sum = 0;
  for (size_t i = 0; i < r->nev; i++) {
    const ss_event *ev = &r->ev[i];
    if (ev->wheel != 0 || ev->kind != SS_EV_BREAK || ev->t < 5) continue;
    double t_end = r->t[r->n - 1];
    for (size_t j = i + 1; j < r->nev; j++)
      if (r->ev[j].wheel == 0 && (r->ev[j].kind == SS_EV_STICK || r->ev[j].kind == SS_EV_THROUGH)) {
        t_end = r->ev[j].t;
        break;
      }
    size_t k0 = ss_run_index(r, ev->t), k1 = ss_run_index(r, t_end), kbest = k0;
    double best = -INFINITY;
    for (size_t k = k0; k <= k1 && k < r->n; k++) {
      double m = ss_series_value(r, smt, k);
      if (m > best) best = m, kbest = k;
    }
    if (k1 > k0 + 1) {
      sum += ss_series_value(r, sw1, kbest);
      c->episodes++;
    }
  }
  c->w_at_peak_friction = c->episodes ? sum / c->episodes : NAN;
  /* Creep: from each break-away of wheel 1 (t > 5 s) until w1 passes w_M. */
  double csum = 0;
  int nc = 0;
  for (size_t i = 0; i < r->nev && !isnan(c->w_M); i++) {
    const ss_event *ev = &r->ev[i];
    if (ev->wheel != 0 || ev->kind != SS_EV_BREAK || ev->t < 5) continue;
    for (size_t k = ss_run_index(r, ev->t); k < r->n; k++)
      if (ss_series_value(r, sw1, k) > c->w_M) {
        csum += r->t[k] - ev->t;
        nc++;
        break;
      }
  }
  c->creep_time = nc ? csum / nc : NAN;
  /* Cycle ranges between successive stick entries of wheel 1. */
  double final_amp = NAN;
  c->amp_first = c->amp_last = NAN;
  c->t_conv = NAN;
  if (ns1 >= 3) {
    double amps[4096];
    int na = 0;
    for (int i = 0; i + 1 < ns1; i++) {
      size_t k0 = ss_run_index(r, t_sticks[i]), k1 = ss_run_index(r, t_sticks[i + 1]);
      double lo = INFINITY, hi = -INFINITY;
      for (size_t k = k0; k <= k1; k++) {
        double v = ss_series_value(r, sw1, k);
        lo = fmin(lo, v);
        hi = fmax(hi, v);
      }
      amps[na++] = hi - lo;
    }
    c->amp_first = amps[0];
    c->amp_last = final_amp = amps[na - 1];
    int i = na - 1;
    while (i > 0 && fabs(amps[i - 1] - final_amp) <= 0.01 * final_amp) i--;
    c->t_conv = t_sticks[i];
  }
  /* The limit cycle (after 5 s) and the harmonic content of wr on it. */
  ss_cycle_opts o;
  ss_cycle_opts_default(&o);
  o.t_settle = 5;
  ss_error ce;
  c->cyc_ok = ss_cycle_analyse(r, &o, &c->cyc, &ce) == SS_OK && c->cyc.found;
  c->wmax_cycle = NAN;
  c->wr_fundamental = NAN;
  if (c->cyc_ok) {
    size_t k0 = ss_run_index(r, c->cyc.t_start), k1 = ss_run_index(r, c->cyc.t_end);
    double hi = -INFINITY, mean = 0, var = 0;
    size_t n = k1 > k0 ? k1 - k0 : 0;
    for (size_t k = k0; k < k1; k++) {
      hi = fmax(hi, ss_series_value(r, sw1, k));
      mean += ss_series_value(r, swr, k);
    }
    c->wmax_cycle = hi;
    if (n > 8) {
      mean /= (double)n;
      for (size_t k = k0; k < k1; k++) {
        double x = ss_series_value(r, swr, k) - mean;
        var += x * x;
      }
      /* Projection on the fundamental of the cycle (the sampled cycle is
       * one period long, so cos/sin of 2 pi j/n are orthogonal). */
      double a = 0, b = 0;
      for (size_t k = k0; k < k1; k++) {
        double ph = 2 * M_PI * (double)(k - k0) / (double)n;
        double x = ss_series_value(r, swr, k) - mean;
        a += x * cos(ph);
        b += x * sin(ph);
      }
      double p1 = 2 * (a * a + b * b) / (double)n;
      c->wr_fundamental = var > 0 ? p1 / var : NAN;
    }
  }
  /* The periodic orbit itself, by shooting from the run's end: its exact
   * extremes and turning points replace what the grid shows. */
  ss_error oe;
  c->orb_ok = ss_orbit_find(&p, &r->end, NULL, s->stop, &c->orb, &oe) == SS_OK &&
              c->orb.verdict == SS_ORBIT_CYCLE;
  if (c->orb_ok) {
    const ss_orbit_series *w1 = ss_orbit_series_find(&c->orb, "w1");
    if (w1) c->wmax_cycle = w1->max;
    ss_sn_curve sn;
    ss_sn_curve_default(&sn);
    ss_error fe;
    c->dmg_ok = ss_orbit_fatigue(&c->orb, "Mshaft", &sn, NULL, &c->dmg, &fe) == SS_OK;
  }
  return SS_OK;
}

static void claim_free(claim_case *c) {
  ss_run_free(c->run);
  ss_cycle_free(&c->cyc);
  ss_orbit_free(&c->orb);
}

/* ---- Sections ------------------------------------------------------------------ */

static void section_parameters(doc *d, const ss_session *s) {
  doc_h(d, 2, "1. Parameters");
  doc_p(d, "Values used for everything computed in this session (SI units). Values that differ "
           "from the paper's (eqs 11, 16, 18, 19) are marked with *. The initial rates 'rolling' "
           "are v/r for the wheels and u v/r for the rotor (paper eq 19: 3.2 and 11.68 rad/s).");
  doc_rowv(d, 1, 5, "name", "value", "unit", "paper / default", "meaning");
  ss_params def;
  ss_params_default(&def);
  for (size_t i = 0; i < ss_param_count(); i++) {
    const ss_param_info *pi = ss_param_at(i);
    char v[48], dv[40], name[48];
    double x = ss_param_get(&s->p, pi), dx = ss_param_get(&def, pi);
    int changed = !(x == dx || (isnan(x) && isnan(dx)));
    ss_param_format(pi, x, v, sizeof v);
    ss_param_format(pi, dx, dv, sizeof dv);
    snprintf(name, sizeof name, "%s%s", pi->name, changed ? " *" : "");
    doc_rowv(d, 0, 5, name, v, pi->unit, dv, pi->desc);
  }
  doc_table_end(d);
}

/* Why the exact and the paper-rounded columns differ, from the session's
 * own construction (outside the paper's case, whose reasons quote the
 * paper's numbers). */
static void char_reason(const ss_char_row *rw, const ss_characteristic *ex,
                        const ss_characteristic *pr, char *buf, size_t size) {
  if (!pr) {
    snprintf(buf, size, "the paper's rounding cannot be repeated for these parameters");
    return;
  }
  double dx = rw->paper_rounded - rw->exact;
  double rel = rw->exact != 0 ? 100 * dx / fabs(rw->exact) : NAN;
  const char *nm = rw->name;
  if (!strcmp(nm, "w_M") || !strcmp(nm, "w_I"))
    snprintf(buf, size, "the paper's rounding of the abscissa of %c to 0.01 rad/s (%.4f -> %.2f)",
             nm[2], rw->exact, rw->paper_rounded);
  else if (!strcmp(nm, "k0"))
    snprintf(buf, size,
             "a slope over w_R - w_M: %.4f rad/s exactly, %.4f with the rounded w_M, so the "
             "rounding moves k0 by %+.1f%% (%.0f -> %.0f)",
             ex->w_R - ex->w_M, pr->w_R - pr->w_M, rel, rw->exact, rw->paper_rounded);
  else if (!strcmp(nm, "M0"))
    snprintf(buf, size, "2 m_R / u: follows m_R (%+.1f Nm, %+.2f%%)", dx, rel);
  else if (!strcmp(nm, "Km"))
    snprintf(buf, size, "2 k0 / u^2: follows k0 (%+.1f Nms/rad, %+.1f%%)", dx, rel);
  else if (!strcmp(nm, "s_M") || !strcmp(nm, "s_I"))
    snprintf(buf, size, "r w - v at the abscissa of %c (the paper prints no slips)", nm[2]);
  else if (fabs(dx) <= 0.5)
    snprintf(buf, size, "the paper's rounding to 1 %s (%+.2g %s)", rw->unit, dx, rw->unit);
  else
    snprintf(buf, size, "from the rounded abscissas of M and I: %+.4g %s (%+.2f%%)", dx, rw->unit,
             rel);
}

static void section_construction(doc *d, ss_session *s, const claim_case *paper) {
  doc_h(d, 2, "2. The tangent construction and every number the paper prints");
  cmd_results *res = cmd_results_get(s);
  ss_characteristic ex, pr;
  int have_pr = 0, paper_case = ss_characteristic_is_paper_case(&s->p);
  ss_error e;
  if (res && res->have_char) {
    ex = res->chr_exact;
    pr = res->chr_paper;
    have_pr = res->chr_paper_ok;
  } else if (ss_characteristic_compute(&s->p, SS_CHAR_EXACT, NULL, &ex, &e) == SS_OK) {
    have_pr = ss_characteristic_compute(&s->p, SS_CHAR_PAPER, NULL, &pr, &e) == SS_OK;
  } else {
    doc_p(d, "The construction could not be made for these parameters: %s", e.msg);
    return;
  }
  doc_p(d, "On the friction torque M_t(w) = r Q tau(r w - v) of one wheel: M is the maximum "
           "(adhesion limit), I the inflection point of the descending branch, R the point of "
           "the tangent at I on the vertical w = v/r; the line RM is the steepest motor "
           "characteristic that still meets the curve once, and gives the limiting M0 and Km "
           "(paper eqs 1-9, Fig. 2bis). 'exact' is computed at full precision; 'paper-rounded' "
           "repeats the paper's own rounding (abscissas of M and I to 0.01 rad/s); 'paper' is "
           "the printed value.");
  ss_char_row rows[SS_CHAR_ROWS];
  size_t n = ss_characteristic_compare(&ex, have_pr ? &pr : &ex, paper_case, rows);
  doc_rowv(d, 1, 6, "quantity", "unit", "exact", "paper-rounded", "paper", "why they differ");
  for (size_t i = 0; i < n; i++) {
    char a[40], b[40], c[40], why[400];
    int dec = strcmp(rows[i].unit, "rad/s") == 0 ? 4 : strcmp(rows[i].unit, "m/s") == 0 ? 6 : 0;
    if (!strcmp(rows[i].name, "M0") || !strcmp(rows[i].name, "Km")) dec = 1;
    /* The library's reasons are about the paper's own numbers: outside its
     * case the column says what these parameters give. */
    const char *reason = rows[i].reason ? rows[i].reason : "";
    if (!paper_case) {
      reason = why;
      char_reason(&rows[i], &ex, have_pr ? &pr : NULL, why, sizeof why);
    }
    doc_rowv(d, 0, 6, rows[i].name, rows[i].unit, num(rows[i].exact, dec, a, sizeof a),
             have_pr ? num(rows[i].paper_rounded, dec, b, sizeof b) : "-",
             num(rows[i].paper, dec == 1 ? 0 : dec, c, sizeof c), reason);
  }
  /* The numbers of section 3 the simulation gives. */
  if (paper) {
    char a[40], b[40], why[400];
    double roll = s->p.v / s->p.r;
    snprintf(why, sizeof why, "v/r = %g / %g; every stick entry of the simulation happens there%s",
             s->p.v, s->p.r,
             fabs(roll - 3.2) < 5e-3 ? "" : " (these parameters are not the paper's: it differs)");
    doc_rowv(d, 0, 6, "w at zero slip", "rad/s", num(roll, 4, a, sizeof a), "-", "3.2", why);
    snprintf(why, sizeof why,
             "simulated, M0 = 15300 Nm: mean wheel rate at which the friction torque peaks in a "
             "slip episode%s (the paper calls the creep before it \"stick\")",
             fabs(paper->w_at_peak_friction - ex.w_M) < 0.01
                 ? ", i.e. the curve's maximum w_M"
                 : "; the curve's maximum w_M lies elsewhere");
    doc_rowv(d, 0, 6, "w where the creep ends (slip runs away)", "rad/s",
             num(paper->w_at_peak_friction, 4, a, sizeof a), "-", "3.24", why);
    double rel = 100 * (paper->wmax_cycle - 4.4) / 4.4;
    if (paper_case)
      snprintf(why, sizeof why,
               "simulated, %+.1f%% from 4.4; the regularised law (no stuck mode) gives %.4f, so "
               "the difference is not the stuck mode: most likely the paper's solver, and a "
               "reading off its figure (claim 4 below)",
               rel, paper->wmax_cycle_reg);
    else
      snprintf(why, sizeof why,
               "simulated with this session's parameters (not the paper's), %+.1f%% from the "
               "paper's 4.4; the regularised law gives %.4f",
               rel, paper->wmax_cycle_reg);
    doc_rowv(d, 0, 6, "peak wheel rate, M0 = 15300 Nm", "rad/s",
             num(paper->wmax_cycle, 4, b, sizeof b), "-", "about 4.4", why);
  }
  doc_rowv(d, 0, 6, "gear term of eq 15, second equation", "Nm", "kr u (u phi2 - phir)", "-",
           "kr u (phi2 - phir)",
           "the printed form is dimensionally inconsistent with the third equation and makes "
           "the solution blow up; the form used is derived from the elastic energy "
           "kr (phir - u phi2)^2 / 2 (section 7), so every simulated number rests on it");
  {
    /* The motor line of the session's Km through M: the steady state then
     * sits at the maximum, where the descending branch begins. */
    char a[40], b[40], why[400];
    double km = s->p.Km, roll = s->p.v / s->p.r;
    double m0x = 2 * ex.m_M / s->p.u - km * s->p.u * (ex.w_M - roll);
    double m0r = have_pr ? 2 * pr.m_M / s->p.u - km * s->p.u * (pr.w_M - roll) : NAN;
    if (paper_case)
      snprintf(why, sizeof why,
               "the steady state sits at M, where the falling branch begins; the eigenvalues put "
               "the loss of stability a few Nm higher (section 5: the axle mode is slightly "
               "damped). The paper's 15275 is the line RM (Km = -9931) through its rounded M: "
               "the 0.004 rad/s rounding of w_M moves it by about 150 Nm");
    else
      snprintf(why, sizeof why,
               "the steady state sits at M, where the falling branch begins; the rounding of w_M "
               "(%.4f -> %.2f rad/s) moves this M0 by %+.1f Nm",
               ex.w_M, have_pr ? pr.w_M : NAN, m0r - m0x);
    char label[96];
    snprintf(label, sizeof label, "M0 of the motor line through M, Km = %.0f", km);
    doc_rowv(d, 0, 6, label, "Nm", num(m0x, 1, a, sizeof a), num(m0r, 1, b, sizeof b), "-", why);
  }
  doc_table_end(d);
  if (paper_case)
    doc_p(d, "The intercept printed in eq 2 (188223 Nm) is a typo: -49483 x 3.2 + 188223 = 29877, "
             "while eq 3 uses m_R = 27877, which the point-slope form through I gives "
             "(intercept 186223). k_0 is a slope over a 0.04 rad/s interval, so the paper's "
             "rounding of the abscissas of M and I moves it by about 10%%: exact %.0f, paper "
             "%.0f Nms/rad.",
             ex.k0, -66150.0);
}

static void section_claims(doc *d, const ss_params *sp, const claim_case *p15,
                           const claim_case *p17, const claim_case *preg,
                           const cmd_results *res) {
  int paper_case = ss_characteristic_is_paper_case(sp);
  double roll = sp->v / sp->r;
  doc_h(d, 2, "3. The paper's claims (section 3) checked against the simulation");
  doc_p(d, "Each claim of the paper's section 3 is checked on fresh 10 s transients from the "
           "paper's start (eq 19) with M0 = 15300 Nm (Figs 6-10) and M0 = 17000 Nm (Fig. 11), "
           "every other parameter as in section 1, exact stick/slip.");
  doc_rowv(d, 1, 4, "#", "the paper says", "the simulation gives", "verdict");
  char t[1024], a[32], b[32], c[32];
  double werr = fmax(p15->stick_w_err, p17->stick_w_err);
  if (werr == 0)
    snprintf(t, sizeof t,
             "every one of the %d (M0 = 15300) and %d (M0 = 17000) stick entries happens at "
             "w = v/r, and a stuck wheel stays exactly at v/r",
             p15->n_stick, p17->n_stick);
  else
    snprintf(t, sizeof t,
             "every one of the %d (M0 = 15300) and %d (M0 = 17000) stick entries happens at "
             "w = v/r: |w - v/r| <= %.1e rad/s while stuck",
             p15->n_stick, p17->n_stick, werr);
  char v1[300];
  if (fabs(roll - 3.2) < 5e-3)
    snprintf(v1, sizeof v1, "confirmed, by construction: zero slip is w = v/r = %.4g rad/s, and "
                            "the stuck mode holds it", roll);
  else
    snprintf(v1, sizeof v1, "differs: with v = %g m/s and r = %g m zero slip is at w = v/r = "
                            "%.4g rad/s, not 3.2 (these parameters are not the paper's)",
             sp->v, sp->r, roll);
  doc_rowv(d, 0, 4, "1", "the relative wheel-rail speed becomes zero at 3.2 rad/s", t, v1);
  snprintf(t, sizeof t,
           "M0 = 15300: lowest wheel rate %s rad/s (%d passages through zero slip): the stuck "
           "wheel is held at v/r; M0 = 17000: lowest %s rad/s, %d passages through zero into "
           "backward slip",
           num(p15->wmin_all, 6, a, sizeof a), p15->n_through, num(p17->wmin_all, 4, b, sizeof b),
           p17->n_through);
  doc_rowv(d, 0, 4, "2", "the motion continues below 3.2 rad/s due to the inertia", t,
           p15->n_through ? "confirmed" : "not for M0 = 15300 (a wheel that sticks stays at v/r); yes for M0 = 17000");
  snprintf(t, sizeof t,
           "after each break-away the wheel creeps on the ascending branch, its slip tiny, for "
           "%s s on average (M0 = 15300, t > 5 s), until it passes the curve's maximum at "
           "w_M = %s rad/s; then the slip runs away (the friction torque peaks at w = %s rad/s)",
           num(p15->creep_time, 3, a, sizeof a), num(p15->w_M, 4, b, sizeof b),
           num(p15->w_at_peak_friction, 4, c, sizeof c));
  char v3[300];
  if (p15->episodes > 0 && p15->creep_time > 0.01 && fabs(p15->w_M - 3.24) < 0.01)
    snprintf(v3, sizeof v3, "confirmed: a creep, not a stick, up to the maximum of the characteristic");
  else if (p15->episodes > 0 && p15->creep_time > 0.01)
    snprintf(v3, sizeof v3, "differs: a creep up to the maximum of the characteristic, which lies "
                            "at %.4g rad/s, not 3.24", p15->w_M);
  else if (p15->episodes > 0 && p15->creep_time > 0)
    snprintf(v3, sizeof v3, "partly: a creep of only %.3g s on average up to the maximum of the "
                            "characteristic at %.4g rad/s", p15->creep_time, p15->w_M);
  else
    snprintf(v3, sizeof v3, "differs: no creep after the break-aways (%d slip episodes)",
             p15->episodes);
  doc_rowv(d, 0, 4, "3", "stick maintains itself up to 3.24 rad/s", t, v3);
  double rel = (p15->wmax_cycle - 4.4) / 4.4;
  char rg[32];
  snprintf(t, sizeof t,
           "peak of w1 on the limit cycle: %s rad/s (M0 = 15300), %s rad/s (M0 = 17000); %+.1f%% "
           "from 4.4. The regularised law tanh(s/eps) tau, which has no stuck mode, peaks at %s "
           "rad/s (eps = 1e-4 m/s) as well",
           num(p15->wmax_cycle, 4, a, sizeof a), num(p17->wmax_cycle, 4, b, sizeof b), 100 * rel,
           num(preg->wmax_cycle, 4, rg, sizeof rg));
  char v4[600];
  int reg_agrees = fabs(preg->wmax_cycle - p15->wmax_cycle) <= 0.01 * fabs(p15->wmax_cycle);
  if (isnan(rel))
    snprintf(v4, sizeof v4, "not checked: no limit cycle at M0 = 15300");
  else if (fabs(rel) < 0.03)
    snprintf(v4, sizeof v4, "confirmed (%+.1f%%)", 100 * rel);
  else if (paper_case && reg_agrees)
    snprintf(v4, sizeof v4,
             "differs by %.0f%%: not the stuck mode (the regularised law agrees); most likely the "
             "paper's coarse solver (a generic solver at loose tolerance passes through zero slip "
             "and peaks at 4.37 on a wrong cycle, see the README's benchmark), and 4.4 is read off "
             "a figure",
             100 * fabs(rel));
  else
    snprintf(v4, sizeof v4, "differs by %.0f%%%s%s", 100 * fabs(rel),
             reg_agrees ? ": not the stuck mode (the regularised law agrees)"
                        : "; the regularised law differs too",
             paper_case ? "" : "; these parameters are not the paper's");
  doc_rowv(d, 0, 4, "4", "the wheel speed reaches a maximum of about 4.4 rad/s", t, v4);
  snprintf(t, sizeof t,
           "range of w1 over the first cycle %s rad/s, over the last %s rad/s (M0 = 15300); "
           "shooting finds %s (period %s s, largest free multiplier %.3g)",
           num(p15->amp_first, 4, a, sizeof a), num(p15->amp_last, 4, b, sizeof b),
           !p15->orb_ok ? "no periodic orbit"
           : p15->orb.stability == SS_STAB_STABLE ? "a stable periodic orbit"
                                                  : "an unstable periodic orbit",
           num(p15->orb_ok ? p15->orb.period : NAN, 6, c, sizeof c),
           p15->orb_ok ? p15->orb.mu_max : NAN);
  int converged = p15->orb_ok && p15->orb.stability == SS_STAB_STABLE;
  const char *v5 = !converged ? "not confirmed: no converged cycle"
                   : p15->amp_first < 0.95 * p15->amp_last
                       ? "confirmed"
                       : "partly: the cycle is reached within its first period, without a visible growth";
  doc_rowv(d, 0, 4, "5", "the amplitudes increase and reach a limit cycle (Figs 9, 10)", t, v5);
  snprintf(t, sizeof t,
           "every later cycle's w1 range within 1%% of the final one from t = %s s (M0 = 15300) "
           "and from t = %s s (M0 = 17000)",
           num(p15->t_conv, 2, a, sizeof a), num(p17->t_conv, 2, b, sizeof b));
  doc_rowv(d, 0, 4, "6", "with a larger M0 the motion stabilises faster", t,
           p17->t_conv < p15->t_conv ? "confirmed" : "not confirmed");
  snprintf(t, sizeof t, "%.0f%% of the variance of the rotor rate on the limit cycle is in its fundamental",
           100 * p15->wr_fundamental);
  doc_rowv(d, 0, 4, "7", "the motor shaft motion is approximately harmonic (Fig. 8)", t,
           p15->wr_fundamental > 0.9 ? "confirmed" : "partly");
  if (res && res->nbound > 0) {
    /* Along the sweep: where the steady state loses (and regains) stability,
     * and above which value no attractor sticks any more. */
    const ss_boundary *lose = NULL, *regain = NULL;
    for (int i = 0; i < res->nbound; i++) {
      /* the loss of the last stable state: not a state that loses stability
       * while another stays stable beside it */
      if (res->bound[i].destabilising && res->bound[i].other_stable < 0 && !lose)
        lose = &res->bound[i];
      if (!res->bound[i].destabilising && lose && !regain) regain = &res->bound[i];
    }
    double no_stick_from = NAN, xmax = -INFINITY;
    int above = 0;
    if (res->have_sweep && res->sweep_spec.transient && lose)
      for (size_t i = 0; i < res->sweep.count; i++) {
        const ss_sweep_point *pt = &res->sweep.pts[i];
        if (!pt->done || pt->sim_status != SS_OK || pt->x1 <= lose->x) continue;
        above++;
        xmax = fmax(xmax, pt->x1);
        int sticks = pt->stick_frac[0] + pt->stick_frac[1] > STICK_NEGLIGIBLE;
        if (sticks) no_stick_from = NAN;
        else if (isnan(no_stick_from)) no_stick_from = pt->x1;
      }
    const char *name = lose ? lose->param->name : res->bound[0].param->name;
    char r2[160] = "";
    if (regain) snprintf(r2, sizeof r2, "; it is stable again above %s = %.1f", name, regain->x);
    if (!lose) {
      snprintf(t, sizeof t, "the sweep found no loss of stability");
    } else if (above == 0) {
      snprintf(t, sizeof t, "the steady state loses stability at %s = %.1f (%.1f Hz mode)%s; the sweep ran no transients above it",
               name, lose->x, lose->freq, r2);
    } else if (!isnan(no_stick_from)) {
      snprintf(t, sizeof t,
               "the steady state loses stability at %s = %.1f (%.1f Hz mode); above it the "
               "attractors of the sweep stick-slip, from %s = %.0f on they oscillate without "
               "sticking (less than 0.1%% of the time stuck)%s",
               name, lose->x, lose->freq, name, no_stick_from, r2);
    } else {
      snprintf(t, sizeof t,
               "the steady state loses stability at %s = %.1f (%.1f Hz mode); every attractor of "
               "the sweep above it, up to %.0f, still sticks%s",
               name, lose->x, lose->freq, xmax, r2);
    }
    doc_rowv(d, 0, 4, "8", "for larger M0 stick-slip may not take place (self-vibrations)", t,
             !lose || above == 0 ? "not checked above the boundary"
             : !isnan(no_stick_from) ? "confirmed: self-vibrations without stick at large M0"
                                     : "not confirmed in the range swept");
  } else {
    doc_rowv(d, 0, 4, "8", "for larger M0 stick-slip may not take place (self-vibrations)",
             "not checked: this session ran no sweep with a stability boundary", "-");
  }
  doc_table_end(d);
}

/* One table of states and one of their eigenvalues, for parameters p. */
static void equilibria_tables(doc *d, const ss_params *p, const ss_equilibria *eq) {
  char a[32], b[32], c[32], f[32], g[32];
  doc_p(d, "M0 = %s Nm, Km = %s Nms/rad: %d steady state%s.", num(p->M0, -1, a, sizeof a),
        num(p->Km, -1, b, sizeof b), eq->n, eq->n == 1 ? "" : "s");
  if (eq->n == 0) return;
  static const char *kinds[] = {"?", "sliding forward", "sliding backward", "stuck (pure rolling)"};
  static const char *branches[] = {"-", "flat zone", "ascending", "descending"};
  doc_rowv(d, 1, 7, "state", "kind, branch", "slip s [m/s]", "wheel rate [rad/s]",
           "friction torque [Nm]", "largest real part [1/s]", "verdict");
  for (int i = 0; i < eq->n; i++) {
    const ss_equilibrium *q = &eq->eq[i];
    char kind[64], idx[16];
    snprintf(idx, sizeof idx, "%d", i + 1);
    snprintf(kind, sizeof kind, "%s, %s", kinds[q->kind & 3], branches[q->branch & 3]);
    doc_rowv(d, 0, 7, idx, kind, num(q->s, 6, a, sizeof a), num(q->w, 5, b, sizeof b),
             num(q->Mt, 0, c, sizeof c), num(q->max_re, 3, f, sizeof f),
             q->stable ? "stable" : "unstable");
  }
  doc_table_end(d);
  doc_rowv(d, 1, 5, "state", "mode", "eigenvalue [1/s]", "frequency [Hz]", "damping ratio");
  for (int i = 0; i < eq->n; i++)
    for (int k = 0; k < eq->eq[i].neig; k++) {
      const ss_eigen *ev = &eq->eq[i].eig[k];
      char st[16], md[16], z[48];
      snprintf(st, sizeof st, "%d", i + 1);
      snprintf(md, sizeof md, "%d", k + 1);
      snprintf(z, sizeof z, "%.4g %+.4g i", ev->re, ev->im);
      doc_rowv(d, 0, 5, st, md, z, num(ev->freq, 2, g, sizeof g), num(ev->zeta, 4, f, sizeof f));
    }
  doc_table_end(d);
}

static void section_equilibria(doc *d, ss_session *s) {
  doc_h(d, 2, "4. Steady rolling states and their stability");
  doc_p(d, "Both wheels at the same slip, where the motor line (u/2)(M0 + Km u (w - v/r)) meets "
           "the friction torque. Stability from the eigenvalues of the drive linearised in "
           "relative coordinates (two twists, three rates); a negative damping ratio is a mode "
           "that grows.");
  double cases[3] = {15300, 17000, NAN};
  cmd_results *res = cmd_results_get(s);
  if (res && res->have_eq && res->eq_p.M0 != 15300 && res->eq_p.M0 != 17000)
    cases[2] = res->eq_p.M0;
  for (int c = 0; c < 3; c++) {
    if (isnan(cases[c])) continue;
    ss_params p = s->p;
    p.M0 = cases[c];
    ss_equilibria eq;
    ss_error e;
    if (c == 2) p = res->eq_p;
    if (ss_equilibria_find(&p, NULL, &eq, &e) != SS_OK) {
      doc_p(d, "M0 = %g Nm: the steady states could not be computed: %s", p.M0, e.msg);
      continue;
    }
    equilibria_tables(d, &p, &eq);
  }
}

static void orbit_row(doc *d, const char *lab, const ss_orbit *y) {
  char a[32], b[32], c[32], e[32], f[32], m[32];
  const ss_orbit_series *ms = ss_orbit_series_find(y, "Mshaft");
  snprintf(e, sizeof e, "%.1f%%", 100 * y->stick_frac[0]);
  snprintf(f, sizeof f, "%.1f%%", 100 * y->stick_frac[1]);
  snprintf(m, sizeof m, "%.4g", y->mu_max);
  doc_rowv(d, 0, 8, lab, num(y->period, 6, a, sizeof a), num(y->freq, 3, b, sizeof b),
           y->stability == SS_STAB_STABLE ? "stable" : y->stability == SS_STAB_UNSTABLE ? "UNSTABLE"
                                                                                   : "not hyperbolic",
           m, e, f, ms ? num(ms->max - ms->min, 0, c, sizeof c) : "-");
}

static void section_cycles(doc *d, const cmd_results *res, const claim_case *p15,
                           const claim_case *p17, double s_km) {
  doc_h(d, 2, "5. Limit cycles, stability boundary and shaft fatigue");
  char a[32], b[32], c[32];
  doc_p(d, "Periodic orbits computed by Newton shooting on a Poincare section (a stick entry of "
           "wheel 1, where the state is exactly known), started from the end of each 10 s run. "
           "Their stability comes from the Floquet multipliers: the eigenvalues of the monodromy "
           "matrix, built from the variational equations along each smooth segment and a "
           "saltation matrix at every event (stick, break-away, arming restart, reversal), in the "
           "coordinates with the rigid-body rotation removed. One multiplier is the trivial 1 "
           "along the orbit; each stuck phase contributes exact zeros (the stuck wheel's rate is "
           "forgotten); the cycle is stable when the others lie inside the unit circle. Extremes "
           "and the axle torque range are located on the integrator's dense output, independent "
           "of the output step.");
  doc_rowv(d, 1, 8, "case", "period [s]", "frequency [Hz]", "stability", "largest free |mu|",
           "wheel 1 stuck", "wheel 2 stuck", "axle torque range [Nm]");
  const claim_case *cc[2] = {p15, p17};
  for (int i = 0; i < 2; i++) {
    char lab[64];
    snprintf(lab, sizeof lab, "M0 = %.0f Nm", cc[i]->M0);
    if (!cc[i]->orb_ok) {
      doc_rowv(d, 0, 8, lab, "-", "-", "no cycle", "-", "-", "-", "-");
      continue;
    }
    orbit_row(d, lab, &cc[i]->orb);
  }
  if (res)
    for (int i = 0; i < res->ncycles; i++) {
      const ss_orbit *y = &res->cycles[i].orb;
      double m0 = res->cycles[i].p.M0;
      int same = memcmp(&res->cycles[i].p.Km, &s_km, sizeof s_km) == 0 && (m0 == 15300 || m0 == 17000);
      if (y->verdict != SS_ORBIT_CYCLE || same) continue; /* the fresh runs above show these */
      char lab[96];
      snprintf(lab, sizeof lab, "%s (session)", res->cycles[i].label);
      orbit_row(d, lab, y);
    }
  doc_table_end(d);
  if (res && res->nbound > 0) {
    doc_p(d, "Stability boundaries found by the session's sweep (where the largest real part of "
             "a steady state's eigenvalues crosses zero while the number of states stays the "
             "same, by bisection; a change in the number of states is a fold, not listed here):");
    doc_rowv(d, 1, 6, "parameter", "unit", "value", "tolerance", "mode frequency [Hz]", "as it increases");
    for (int i = 0; i < res->nbound; i++) {
      const ss_boundary *bd = &res->bound[i];
      snprintf(a, sizeof a, "%.2f", bd->x);
      snprintf(b, sizeof b, "%.2g", bd->tol);
      doc_rowv(d, 0, 6, bd->param ? bd->param->name : "?", bd->param ? bd->param->unit : "", a, b,
               num(bd->freq, 2, c, sizeof c),
               bd->destabilising ? "loses stability" : "becomes stable");
    }
    doc_table_end(d);
  } else {
    doc_p(d, "No stability boundary was computed in this session (command sweep).");
  }
  {
    ss_sn_curve sn;
    ss_sn_curve_default(&sn);
    double d_axle = cbrt(16 / (M_PI * sn.stress_per_unit));
    doc_p(d, "Fatigue of the axle in sustained stick-slip, from the exact turning points of one "
             "period of each limit cycle (rainflow per ASTM E1049, Miner's rule; shear stress 16 M/(pi d^3) in a solid axle "
             "of d = %.2f m; S-N curve N = %.0e (%.0f MPa / S)^%.0f, the IIW shear curve, without "
             "an endurance limit: a placeholder for a real axle's data):",
          d_axle, sn.N_ref, sn.S_ref / 1e6, sn.k);
    doc_rowv(d, 1, 5, "case", "axle torque range [Nm]", "largest stress range [MPa]",
             "damage per second", "life in sustained stick-slip [h]");
    for (int i = 0; i < 2; i++) {
      char lab[32], x[32], y[32], z[32], w[32];
      snprintf(lab, sizeof lab, "M0 = %.0f Nm", cc[i]->M0);
      const ss_orbit_series *ms = cc[i]->orb_ok ? ss_orbit_series_find(&cc[i]->orb, "Mshaft") : NULL;
      if (!cc[i]->dmg_ok || !ms) {
        doc_rowv(d, 0, 5, lab, "-", "-", "-", "-");
        continue;
      }
      snprintf(z, sizeof z, "%.3g", cc[i]->dmg.per_second);
      doc_rowv(d, 0, 5, lab, num(ms->max - ms->min, 0, x, sizeof x),
               num(cc[i]->dmg.S_max / 1e6, 1, y, sizeof y), z, num(cc[i]->dmg.life_h, 0, w, sizeof w));
    }
    doc_table_end(d);
  }
  if (res && res->have_fatigue) {
    const ss_damage *dm = &res->fat_damage;
    char t0[32], t1[32], nref[32], sref[32], k[32], per[32], life[32], smax[32], ncyc[32];
    snprintf(per, sizeof per, "%.3g", dm->per_second);
    doc_p(d,
          "The session's own estimate (command fatigue): rainflow counting of %s over t = %s .. %s s%s, "
          "Miner's rule with the S-N curve N = %s (%s MPa / S)^%s (a placeholder for a real "
          "axle's data). Damage %s per second of operation: the axle would reach Miner sum 1 "
          "after %s hours of sustained stick-slip; largest stress range %s MPa, %s cycles counted.",
          res->fat_series, num(res->fat_t0, 3, t0, sizeof t0), num(res->fat_t1, 3, t1, sizeof t1),
          res->fat_periodic ? " (one period of the limit cycle)" : "",
          num(res->fat_sn.N_ref, -1, nref, sizeof nref),
          num(res->fat_sn.S_ref / 1e6, -1, sref, sizeof sref), num(res->fat_sn.k, -1, k, sizeof k),
          per, num(dm->life_h, 0, life, sizeof life), num(dm->S_max / 1e6, 1, smax, sizeof smax),
          num(dm->cycles, 1, ncyc, sizeof ncyc));
  } else {
    doc_p(d, "The session computed no fatigue estimate of its own (command fatigue).");
  }
}

/* The onset as curves over Km: the session's branch onset when it was run for
 * these parameters, with the row of the branch above (lamH, ns, fold at the
 * session's Km) in its place when the onset has none there. */
static void onset_over_km(doc *d, ss_session *s, double lamH, int sub, double ns, double fold) {
  const ss_param_info *pm = ss_param_find("M0"), *pk = ss_param_find("Km");
  const cmd_results *res = s->res;
  const ss_onset *O = NULL;
  if (res && res->have_onset && res->onset.p1 == pm && res->onset.p2 == pk) {
    ss_params q = res->onset_p;
    q.M0 = s->p.M0, q.Km = s->p.Km;
    if (memcmp(&q, &s->p, sizeof q) == 0) O = &res->onset;
  }
  if (!O) {
    doc_p(d, "The same over the motor line's slope Km was not computed in this session "
             "(branch onset M0 Km FROM TO N computes the Hopf point, the lowest stable stick-slip "
             "cycle, the fold of cycles and the band as curves over Km; plot onset draws them).");
    return;
  }
  ss_characteristic ch;
  ss_error e;
  double tM0 = ss_characteristic_compute(&s->p, SS_CHAR_EXACT, NULL, &ch, &e) == SS_OK ? ch.M0 : NAN;
  doc_p(d, "The same over the motor line's slope Km (for each Km, the Hopf point and the branch of "
           "cycles born there, continued until it is back above the Hopf point; each value is "
           "located on its own branch; branch onset of this session):");
  doc_rowv(d, 1, 7, "Km [Nms/rad]", "Hopf point [Nm]", "Hopf", "stable stick-slip from [Nm]",
           "fold of cycles [Nm]", "band [Nm]", "tangent construction [Nm]");
  /* a row of the onset at the session's Km (the grid's -12000 + 2000 may be
   * -10000 to roundoff) makes the branch's own row a duplicate */
  int row_here = 0, has_km = 0;
  for (int i = 0; i < O->n; i++)
    has_km |= fabs(O->pt[i].x2 - s->p.Km) <= 1e-9 * fmax(1, fabs(s->p.Km));
  for (int i = 0; i <= O->n; i++) {
    /* the session's Km in its place among the rows (from the branch above) */
    int here = !row_here && !isnan(lamH) && (i == O->n || O->pt[i].x2 > s->p.Km) &&
               !has_km;
    char a[32], b[32], c[32], f[32], g[32], t[32];
    if (here) {
      row_here = 1;
      doc_rowv(d, 0, 7, num(s->p.Km, 0, a, sizeof a), num(lamH, 2, b, sizeof b),
               sub == 1 ? "subcritical" : sub == 0 ? "supercritical" : "?",
               num(ns, 1, c, sizeof c), num(fold, 1, f, sizeof f),
               num(isnan(ns) ? NAN : lamH - ns, 0, g, sizeof g), num(tM0, 1, t, sizeof t));
    }
    if (i == O->n) break;
    const ss_onset_point *r = &O->pt[i];
    doc_rowv(d, 0, 7, num(r->x2, 0, a, sizeof a), num(r->hopf, 2, b, sizeof b),
             r->status != SS_OK ? "-" : r->subcritical == 1 ? "subcritical"
                                      : r->subcritical == 0 ? "supercritical"
                                                            : "?",
             num(r->stable_min, 1, c, sizeof c), num(r->fold, 1, f, sizeof f),
             num(r->band, 0, g, sizeof g), num(tM0, 1, t, sizeof t));
  }
  doc_table_end(d);
  doc_p(d, "For a design this means: the tangent construction's M0 = 2 m_R/u does not depend on Km "
           "and the Hopf point moves only slowly with it, but the lowest torque at which a stable "
           "stick-slip cycle exists moves fast: a weaker motor line (Km closer to zero) widens the "
           "hysteresis band to thousands of Nm (stick-slip that has started survives far below "
           "both linear limits), a stiffer one narrows it and can close it (where the band is "
           "negative the stable stick-slip cycles begin only above the Hopf point). A safe limit "
           "of the motor torque is the lower of the Hopf point and the stable-cycle onset at the "
           "drive's own Km, with its margin taken from the band; the linear criteria alone are "
           "safe only where the band is closed (plot onset draws these curves; branch onset "
           "computes them for any range).");
}

/* Where stick-slip really starts along M0: the Hopf point of the steady
 * state and its criticality, the 40 Hz stick-slip branch of M0 = 17000 Nm
 * followed down to where it loses stability and where it ends. */
static void section_onset(doc *d, ss_session *s) {
  doc_h(d, 3, "Where stick-slip really starts (along M0)");
  ss_params p = s->p;
  const ss_param_info *pm = ss_param_find("M0");
  ss_boundary hb;
  ss_error e;
  double lo = fmax(1000, 0.6 * p.M0), hi = 1.4 * p.M0;
  if (ss_stability_boundary(&p, pm, lo, hi, 1e-3, SS_TRACK_LARGEST_SLIP, NULL, &hb, &e) != SS_OK) {
    doc_p(d, "Not computed for these parameters: no loss of stability of the steady state between "
             "M0 = %.0f and %.0f Nm (%s).", lo, hi, e.msg);
    return;
  }
  double lamH = hb.x;
  ss_orbit small;
  double lam_small = NAN;
  int sub = -1;
  if (ss_orbit_from_hopf(&p, pm, lamH, -2, s->stop, &small, &lam_small, &sub, &e) != SS_OK) sub = -1;
  ss_orbit_free(&small);
  ss_params q = p;
  q.M0 = fmax(17000, lamH + 1500);
  ss_orbit big;
  ss_cycle_branch b;
  memset(&b, 0, sizeof b);
  int have_b = 0;
  if (ss_orbit_find(&q, NULL, NULL, s->stop, &big, &e) == SS_OK && big.verdict == SS_ORBIT_CYCLE) {
    ss_cycle_branch_opts bo;
    ss_cycle_branch_opts_default(&bo);
    bo.max_points = 80;
    have_b = ss_cycle_continue(&q, pm, lamH - 3000, &big, &bo, s->stop, &b, &e) == SS_OK;
  }
  ss_orbit_free(&big);
  double ns = NAN, fold = NAN, fold_T = NAN;
  for (int i = 0; have_b && i < b.nspecial; i++) {
    if (b.special[i].kind == SS_CP_NS && b.special[i].lambda < lamH && isnan(ns))
      ns = b.special[i].lambda;
    if (b.special[i].kind == SS_CP_FOLD && isnan(fold))
      fold = b.special[i].lambda, fold_T = b.special[i].period;
  }
  doc_p(d, "The steady state loses stability at M0 = %.2f Nm (Hopf point, %.2f Hz), below the "
           "tangent construction's %s. %s",
        lamH, hb.freq, "M0 = 2 m_R/u (section 2)",
        sub == 1 ? "The Hopf point is subcritical: just below it an unstable small cycle (found "
                   "by shooting from the critical eigenvector) surrounds the stable steady "
                   "state; it is the edge of the steady state's basin, and it shrinks to zero "
                   "at the Hopf point."
        : sub == 0 ? "The Hopf point is supercritical: a small stable cycle grows beyond it."
                   : "Its criticality was not determined (no small cycle found beside it).");
  if (have_b) {
    char a[64], c[64];
    snprintf(a, sizeof a, "%.1f", ns);
    snprintf(c, sizeof c, "%.1f", fold);
    char st[96];
    if (b.n)
      snprintf(st, sizeof st, "wheel 1 sticks %d, wheel 2 %d time%s a period, %.1f Hz",
               b.pt[0].nstick[0], b.pt[0].nstick[1], b.pt[0].nstick[1] == 1 ? "" : "s",
               1 / b.pt[0].period);
    else
      snprintf(st, sizeof st, "no point");
    doc_p(d, "The stick-slip cycle of M0 = %.0f Nm (%s), followed down in M0 by continuation "
             "(%zu cycles computed, each with its Floquet multipliers): it stays stable down "
             "to %s Nm%s, and unstable stick-slip cycles exist down to %s Nm%s.",
          q.M0, st, b.n, isnan(ns) ? "the end of the branch" : a,
          isnan(ns) ? "" : ", where a complex pair of multipliers leaves the unit circle "
                           "(Neimark-Sacker)",
          isnan(fold) ? "the end of the branch" : c,
          isnan(fold) ? "" : ", a fold where the branch turns back");
    if (!isnan(ns) && ns < lamH)
      doc_p(d, "So between M0 = %.1f and %.2f Nm stable rolling and a stable stick-slip "
               "cycle coexist (a hysteresis band of %.0f Nm): which one the drive shows depends "
               "on its history. Stick-slip that has started need not stop when M0 falls below "
               "the Hopf point, and in the band a large enough disturbance starts it (near the "
               "Hopf point, the unstable small cycle measures how large). The linear criteria "
               "(the tangent construction, the Hopf point) are therefore not a safe limit: a "
               "design margin should be taken from the lower end of the band, %.1f Nm, and "
               "below it from the unstable cycles that reach down to %.1f Nm.",
            ns, lamH, lamH - ns, ns, fold);
    (void)fold_T;
  } else {
    doc_p(d, "The stick-slip branch below the Hopf point was not computed (%s).", e.msg);
  }
  ss_cycle_branch_free(&b);
  onset_over_km(d, s, lamH, sub, ns, fold);
}

/* The comparison of the `control` command (control.c), when the session ran it. */
static void section_control(doc *d, const cmd_results *res) {
  if (!res || !res->have_control) return;
  const ss_params *p = &res->ctl_p;
  doc_h(d, 3, "Adhesion control: the paper's proposal tried");
  doc_p(d, "The paper ends by proposing traction control at the adhesion limit. The slip "
           "controller (set control slip) holds the slip measured at the rotor at s_ref = %g m/s, "
           "left of the maximum of the %s friction law, by cutting the motor line's torque by "
           "max(0, kp (s - s_ref) + ki integral) with kp = %g Ns, ki = %g N and a first-order "
           "actuator lag of %g s. Each M0 was run from eq 19 for %g s without and with it, and "
           "measured after %g s.",
        p->ctl_sref, ss_law_get(p)->name, p->ctl_kp, p->ctl_ki, p->ctl_T, res->ctl_T,
        res->ctl_settle);
  doc_rowv(d, 1, 8, "M0 [Nm]", "control", "stick entries", "mean tau used", "mean slip [m/s]",
           "Mshaft min .. max [Nm]", "range [Nm]", "axle life [h]");
  for (int c = 0; c < res->ctl_n; c++)
    for (int k = 0; k < 2; k++) {
      char b[7][64];
      snprintf(b[0], 64, "%.0f", res->ctl[c].M0);
      snprintf(b[1], 64, "%d", res->ctl[c].sticks[k]);
      snprintf(b[2], 64, "%.4f", res->ctl[c].tau[k]);
      snprintf(b[3], 64, "%.4f", res->ctl[c].slip[k]);
      snprintf(b[4], 64, "%.0f .. %.0f", res->ctl[c].msh_min[k], res->ctl[c].msh_max[k]);
      snprintf(b[5], 64, "%.0f", res->ctl[c].msh_max[k] - res->ctl[c].msh_min[k]);
      if (isfinite(res->ctl[c].life_h[k]))
        snprintf(b[6], 64, "%.4g", res->ctl[c].life_h[k]);
      else
        snprintf(b[6], 64, "unlimited (no load cycles)");
      doc_rowv(d, 0, 8, b[0], k ? "slip" : "none", b[1], b[2], b[3], b[4], b[5], b[6]);
    }
  doc_table_end(d);
  int gone = 1;
  for (int c = 0; c < res->ctl_n; c++) gone = gone && res->ctl[c].sticks[1] == 0;
  doc_p(d, "%s The controlled drive uses a steady adhesion of tau(s_ref) (the friction law at the "
           "set point), whatever the demand above it, while the uncontrolled drive's mean "
           "adhesion falls as its stick-slip cycle spends time on the descending branch; the "
           "axle then carries a steady torque instead of the stick-slip cycle's, and its "
           "fatigue damage vanishes. The price: the controller needs about a second to build "
           "the torque up, and it gives away the adhesion between tau(s_ref) and the maximum.",
        gone ? "With the controller no wheel sticks after the settling time at any M0 tried."
             : "With the controller some wheels still stick after the settling time (see the "
               "table): the set point or the gains do not hold the slip there.");
}

/* Coexisting attractors, from sweeps that follow the attractor up from rolling and down from
 * the 40 Hz stick-slip cycle (src/analysis/attractor.c): where each leaves its attractor, and
 * what the drive shows at one M0 depending on its history. */
static const char *att_text(const ss_attractor *a, char *buf, size_t size) {
  switch (a->kind) {
  case SS_ATT_STEADY: snprintf(buf, size, "rolling (slip %.4f m/s)", a->slip); break;
  case SS_ATT_CYCLE:
    snprintf(buf, size, "cycle %.4f s (%.1f Hz), w1 %.3f..%.3f rad/s, |mu| %.3f", a->period,
             a->freq, a->w1_min, a->w1_max, a->mu_max);
    break;
  case SS_ATT_IRREGULAR:
    if (isfinite(a->lyapunov))
      snprintf(buf, size, "irregular, w1 %.2f..%.2f rad/s, Lyapunov %+.1f 1/s", a->w1_min,
               a->w1_max, a->lyapunov);
    else
      snprintf(buf, size, "irregular, w1 %.2f..%.2f rad/s (near an unstable %.3f s cycle)",
               a->w1_min, a->w1_max, a->unstable_period);
    break;
  case SS_ATT_UNSETTLED: snprintf(buf, size, "unsettled (growing slowly)"); break;
  case SS_ATT_FAILED: snprintf(buf, size, "failed: %.100s", a->msg); break;
  default: snprintf(buf, size, "not computed"); break;
  }
  return buf;
}

static void section_coexist(doc *d, ss_session *s) {
  doc_h(d, 3, "Coexisting attractors: following the attractor up and down in M0");
  ss_params q = s->p, def;
  ss_params_default(&def);
  q.M0 = def.M0;
  if (memcmp(&q, &def, sizeof q) != 0) {
    doc_p(d, "Computed for the paper's drive only (every parameter but M0 at its default): "
             "sweep M0 FROM TO N follow both and basin compute it for others.");
    return;
  }
  ss_follow_spec f;
  ss_follow_spec_default(&f);
  f.base = s->p;
  f.param = ss_param_find("M0");
  f.from = 14900, f.to = 15650, f.n = 16; /* 50 Nm apart */
  f.dirs = SS_FOLLOW_BOTH;
  ss_follow_result r;
  /* the session's own sweep M0 14900 15650 16 follow both, when it has it */
  const cmd_results *res = s->res;
  ss_params fb = res && res->have_follow ? res->follow_spec.base : def;
  fb.M0 = def.M0;
  int mine = res && res->have_follow && !res->follow.partial && res->follow_spec.param == f.param &&
             res->follow_spec.from == f.from && res->follow_spec.to == f.to &&
             res->follow_spec.n == f.n && res->follow_spec.dirs == f.dirs &&
             memcmp(&res->follow_spec.att, &f.att, sizeof f.att) == 0 &&
             memcmp(&fb, &def, sizeof fb) == 0;
  if (!mine) {
    /* 32 points of transients and shooting take half a minute: not by default */
    doc_p(d, "Not in this session: sweep M0 14900 15650 16 follow both (at the paper's "
             "parameters) computes it, and the report then shows it here; share/examples/paper.ss "
             "does. Its numbers are in the README.");
    return;
  }
  r = res->follow;
  doc_p(d, "Each point starts where the previous point's attractor is (its cycle's section "
           "state, or the end of its transient), a 5 s transient, then shooting for a periodic "
           "orbit (a stable cycle counts when the motion stays on it; an unstable cycle or a "
           "motion without a positive Lyapunov exponent lets the transient go on twice more). "
           "Up starts from eq 19 at M0 = %.0f Nm, down from eq 19 at %.0f Nm (where the drive "
           "reaches the 40 Hz cycle of the axle mode).", f.from, f.to);
  doc_rowv(d, 1, 3, "M0 (Nm)", "going up (from rolling)", "going down (from the 40 Hz cycle)");
  size_t n = (size_t)f.n;
  double up_leave = NAN, down_leave = NAN; /* first M0 off the start attractor */
  const ss_attractor *up_to = NULL, *down_to = NULL;
  for (size_t i = 0; i < n; i++) {
    const ss_follow_point *u = &r.pt[i], *w = &r.pt[2 * n - 1 - i];
    char a[160], b[160], x[32];
    snprintf(x, sizeof x, "%.0f", u->x);
    doc_rowv(d, 0, 3, x, att_text(&u->a, a, sizeof a), att_text(&w->a, b, sizeof b));
    if (isnan(up_leave) && u->a.kind != SS_ATT_STEADY) up_leave = u->x, up_to = &u->a;
  }
  for (size_t i = n; i < 2 * n; i++)
    if (isnan(down_leave) && (r.pt[i].a.kind != SS_ATT_CYCLE || r.pt[i].a.period > 0.03))
      down_leave = r.pt[i].x, down_to = &r.pt[i].a;
  doc_table_end(d);
  double step = (f.to - f.from) / (f.n - 1);
  char ta[160];
  if (up_to)
    doc_p(d, "Going up, the drive stays rolling up to M0 = %.0f Nm and has left it at %.0f Nm "
             "(%s): past the Hopf point, not at the lower end of the stable stick-slip cycle.",
          up_leave - step, up_leave, att_text(up_to, ta, sizeof ta));
  if (down_to)
    doc_p(d, "Going down, it stays on the 40 Hz stick-slip cycle down to M0 = %.0f Nm, below "
             "the Hopf point, and is off it at %.0f Nm (%s): the hysteresis band of the "
             "continuation (between its Neimark-Sacker point and the Hopf point), seen in "
             "transients.",
          down_leave + step, down_leave, att_text(down_to, ta, sizeof ta));
  /* the band just above the Hopf point */
  const ss_attractor *irr = NULL;
  double irr_x = NAN;
  for (size_t i = 0; i < n; i++)
    if (r.pt[i].a.kind == SS_ATT_IRREGULAR && r.pt[i].x > 15100 && r.pt[i].x < 15250 &&
        (!irr || r.pt[i].a.w1_max > irr->w1_max))
      irr = &r.pt[i].a, irr_x = r.pt[i].x;
  const ss_follow_point *d40 = NULL;
  for (size_t i = n; i < 2 * n; i++)
    if (fabs(r.pt[i].x - irr_x) < 1e-6) d40 = &r.pt[i];
  if (irr && d40 && d40->a.kind == SS_ATT_CYCLE) {
    char a[160], b[160];
    doc_p(d, "Just above the Hopf point, where the steady state is unstable, two attractors "
             "coexist: at M0 = %.0f Nm the drive coming from rolling moves on an irregular "
             "stick-slip attractor (%s): it peaks near the paper's \"about 4.4 rad/s\" of "
             "Fig. 6 and dips below 3.2 rad/s, while the drive coming down from larger torque "
             "keeps the 40 Hz cycle (%s). Which one a train shows depends on how the torque "
             "got there; between the two the basins decide (basin).",
          irr_x, att_text(irr, a, sizeof a), att_text(&d40->a, b, sizeof b));
  }
}

static void section_figures(doc *d, const cmd_results *res, const char *base) {
  doc_h(d, 2, "6. Figures");
  if (!res || res->nfig == 0) {
    doc_p(d, "No figure was written in this session (command plot).");
    return;
  }
  for (int i = 0; i < res->nfig; i++)
    doc_figure(d, i + 1, res->figs[i].path, res->figs[i].caption, res->figs[i].preview,
               res->figs[i].preview_len, base);
}

static void section_model(doc *d, const ss_session *s) {
  doc_h(d, 2, "7. The model and where it departs from the paper");
  ss_characteristic ch;
  ss_error e;
  double tau_max = ss_characteristic_compute(&s->p, SS_CHAR_EXACT, NULL, &ch, &e) == SS_OK
                       ? ch.tau_M
                       : NAN;
  if (ss_law_get(&s->p) != ss_law_at(SS_LAW_PAPER)) { /* another law of friction.h */
    char law[400];
    ss_law_get(&s->p)->describe(&s->p, law, sizeof law);
    doc_p(d, "Friction law: not the paper's eq 10 but %s (%s); treatment at zero slip: %s%s. The "
             "paper's claims above are checked with it, so they test that law, not the paper.",
          ss_law_get(&s->p)->title, law, ss_friction_label(&s->p),
          ss_friction_modes(&s->p) ? " (a stuck mode per wheel)"
                                   : " (the law passes through zero slip: no wheel sticks)");
  } else {
  doc_p(d, "Friction law (eq 10, 11): tau(s) = tau0 + a (s - b)^alpha exp(-c s^beta) for slip "
           "s = r w - v >= b, tau = tau0 below b (the paper leaves 0 <= s < b undefined), odd "
           "below zero. At zero slip the law is set-valued: a wheel sticks while the torque that "
           "holds it stays inside +/- r Q tau(0+) and breaks away when it leaves that band; this "
           "is simulated exactly with a stuck mode per wheel (SUNDIALS CVODE, BDF, restarted at "
           "every switch). The infinite slope of (s - b)^alpha at b is removed by a C1 blend over "
           "[b, b + delta], delta = %g m/s%s",
        s->p.delta,
        ss_characteristic_is_paper_case(&s->p)
            ? ", without visible effect (in the paper's case the peak wheel speed changes by 3e-7 "
              "relative between delta = 3e-9 and 1e-6 m/s)."
            : ".");
  doc_p(d, "What a stuck wheel can hold: the static bound is tau(0+) r Q = %.0f Nm (tau0 = %g; "
           "the paper's eq 10 has 0.1), only %.0f%% of the adhesion maximum. While a wheel is stuck it carries at most "
           "that torque; the rest of the cycle's traction comes from the creep on the ascending "
           "branch, where the friction rises to the maximum within a few hundredths of a m/s of "
           "slip. This follows from the paper's law, not from the simulation.",
        s->p.r * s->p.Q * ss_tau_static(&s->p), ss_tau_static(&s->p),
        100 * ss_tau_static(&s->p) / tau_max);
  }
  doc_p(d, "Equations of motion (eq 15): the paper prints the gear term of the second equation as "
           "kr u (phi2 - phir), which is dimensionally inconsistent with the third and makes the "
           "solution blow up; the model uses kr u (u phi2 - phir), derived from the elastic energy "
           "k1 (phi1 - phi2)^2/2 + kr (phir - u phi2)^2/2. Energy is conserved to the solver's "
           "accuracy through every stick phase (motor work minus friction work equals the change "
           "of kinetic plus elastic energy to 1e-9 relative at rtol 1e-10).");
  doc_p(d, "Solver: rtol %g, atol %g, output step %g s; friction treatment %s.", s->p.rtol,
        s->p.atol, s->p.dt, ss_friction_label(&s->p));
}

/* ---- The command ----------------------------------------------------------------- */

static int report_cmd(ss_session *s, int argc, char **argv) {
  if (cmd_check_argc(s, argc, argv, 1, 1, "report file name")) return CMD_ERR;
  char base[4000], md[4096], html[4096];
  snprintf(base, sizeof base, "%s", argv[1]);
  size_t L = strlen(base);
  if (L > 3 && !strcmp(base + L - 3, ".md")) base[L - 3] = 0;
  else if (L > 5 && !strcmp(base + L - 5, ".html")) base[L - 5] = 0;
  if (!*base || base[strlen(base) - 1] == '/')
    return cmd_fail(s, 1, "'%s' is not a file name: expected e.g. report.md", argv[1]);
  snprintf(md, sizeof md, "%s.md", base);
  snprintf(html, sizeof html, "%s.html", base);

  claim_case c15, c17, creg;
  char msg[512];
  if (claim_run(s, 15300, 0, &c15, msg, sizeof msg))
    return cmd_fail(s, -1, "M0 = 15300 Nm run: %s", msg);
  if (claim_run(s, 17000, 0, &c17, msg, sizeof msg)) {
    claim_free(&c15);
    return cmd_fail(s, -1, "M0 = 17000 Nm run: %s", msg);
  }
  if (claim_run(s, 15300, 1, &creg, msg, sizeof msg)) {
    claim_free(&c15);
    claim_free(&c17);
    return cmd_fail(s, -1, "M0 = 15300 Nm regularised run: %s", msg);
  }
  cmd_atomic am, ah;
  if (cmd_atomic_open(s, 1, md, &am)) {
    claim_free(&c15);
    claim_free(&c17);
    claim_free(&creg);
    return CMD_ERR;
  }
  if (cmd_atomic_open(s, 1, html, &ah)) {
    cmd_atomic_abort(&am);
    claim_free(&c15);
    claim_free(&c17);
    claim_free(&creg);
    return CMD_ERR;
  }
  doc d = {.md = am.f, .html = ah.f};
  char *slash = strrchr(md, '/');
  if (slash) {
    char dir[4096];
    snprintf(dir, sizeof dir, "%.*s", (int)(slash - md), md);
    if (!realpath(*dir ? dir : "/", d.dir)) snprintf(d.dir, sizeof d.dir, "%s", dir);
  } else if (!getcwd(d.dir, sizeof d.dir)) {
    snprintf(d.dir, sizeof d.dir, ".");
  }

  fputs("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n"
        "<title>stickslip report</title>\n<style>\n"
        "body{font-family:'DejaVu Sans',sans-serif;max-width:60em;margin:2em auto;padding:0 1em;"
        "line-height:1.45;color:#222}\n"
        "table{border-collapse:collapse;margin:1em 0;font-size:90%}\n"
        "th,td{border:1px solid #bbb;padding:.25em .5em;text-align:left;vertical-align:top}\n"
        "th{background:#eee}\nfigure{margin:1.5em 0}\nfigure img{width:100%;"
        "height:auto}\nfigcaption{font-size:90%;color:#444}\n</style></head><body>\n",
        d.html);
  doc_h(&d, 1, "Stick-slip of a traction wheelset drive: report");
  doc_p(&d, "Written by stickslip %s from the session that ran the commands. It reproduces the "
            "paper \"On the stick-slip phenomena in traction railway vehicles\": the "
            "drive of one wheelset (two wheels on an elastic axle, a motor on an elastic shaft "
            "through a gear) whose wheels stick and slip on the rail when the motor torque meets "
            "the descending branch of the friction characteristic.",
        SS_VERSION);
  section_parameters(&d, s);
  c15.wmax_cycle_reg = creg.wmax_cycle;
  section_construction(&d, s, &c15);
  section_claims(&d, &s->p, &c15, &c17, &creg, s->res);
  section_equilibria(&d, s);
  section_cycles(&d, s->res, &c15, &c17, s->p.Km);
  section_onset(&d, s);
  section_coexist(&d, s);
  section_control(&d, s->res);
  section_figures(&d, s->res, base);
  section_model(&d, s);
  fputs("</body></html>\n", d.html);
  claim_free(&c15);
  claim_free(&c17);
  claim_free(&creg);
  if (d.err) {
    cmd_atomic_abort(&am);
    cmd_atomic_abort(&ah);
    return cmd_fail(s, 1, "%s", d.errmsg);
  }
  if (cmd_atomic_commit(s, 1, &am)) {
    cmd_atomic_abort(&ah);
    return CMD_ERR;
  }
  if (cmd_atomic_commit(s, 1, &ah)) {
    unlink(md); /* both or neither */
    return CMD_ERR;
  }
  cmd_remember(s, "report", argc, argv);
  if (!s->quiet) fprintf(s->out, "wrote %s and %s\n", md, html);
  return CMD_OK;
}

static const cmd_syntax report_syntax[] = {{NULL, "file", NULL, NULL}, {NULL, NULL, NULL, NULL}};

static const cmd_def cmds[] = {
    {"report", "report FILE[.md|.html]", "write the session's report as Markdown and HTML",
     "report FILE writes FILE.md (figures linked beside it) and FILE.html (figures\n"
     "embedded) from what the session computed: the parameters; every number the\n"
     "paper prints beside the exact and the paper-rounded value, with the reason\n"
     "for each difference; the paper's claims of section 3 checked one by one on\n"
     "fresh 10 s transients (M0 = 15300 and 17000 Nm, the other parameters as set);\n"
     "the steady states and their stability (computed now when `equilibria` was\n"
     "not run); the limit cycles, stability boundaries and fatigue estimate of the\n"
     "session; and every figure written with `plot`, with its caption.\n"
     "Both files are written completely or not at all.\n"
     "Example:\n"
     "  report paper\n",
     report_cmd, NULL, CMD_ARG_FILE, report_syntax},
    {NULL, NULL, NULL, NULL, NULL, NULL, 0, NULL}};

const cmd_family cmd_family_report = {"report", "Reports", cmds};
