/* The measures of a drive description's transient (ss_sys_run_measure,
 * stickslip/fatigue.h): what `control` compares, as ss_run_drive_measure
 * gives them for the paper's drive, taken while the integrator runs from its
 * dense output: the contacts' mean adhesion and slip by Gauss-Legendre
 * quadrature on every step, a link's torque's turning points located on the
 * dense output (sign changes of its time derivative bisected within a step,
 * and at the step boundaries where an event turns it), so independent of
 * any output step; the rainflow count and Miner life of those turning
 * points; the stick entries from the event log. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "stickslip/fatigue.h"
#include "stickslip/sweep.h"

typedef struct meas {
  const ss_system *S;
  int link;
  double t0;
  double tau_int, slip_int;
  int have;             /* a previous sample */
  double pt, pm, pd;    /* its time, torque and derivative */
  double lo, hi;
  double *tv;           /* the turning points' values */
  size_t n, cap;
  int nomem;
  double *y, *yd;
} meas;

/* The link's torque and its time derivative at t inside the step. */
static void torque_at(meas *m, const ss_integrator *it, double t, double *M, double *dM) {
  const ss_system *S = m->S;
  const struct ss_sys_link *L = &S->link[m->link];
  int n = S->n;
  ss_integrator_dky(it, t, 0, m->y);
  ss_integrator_dky(it, t, 1, m->yd);
  double gb = L->b >= 0 ? L->gb : 0;
  int b = L->b >= 0 ? L->b : L->a;
  double e = L->ga * m->y[L->a] - gb * m->y[b];
  double ed = L->ga * m->y[n + L->a] - gb * m->y[n + b];
  double edd = L->ga * m->yd[n + L->a] - gb * m->yd[n + b];
  *M = L->k * e + L->c * ed;
  *dM = L->k * ed + L->c * edd;
}

static void push(meas *m, double v) {
  if (m->n == m->cap) {
    size_t c = m->cap ? 2 * m->cap : 256;
    double *t = realloc(m->tv, sizeof(double) * c);
    if (!t) {
      m->nomem = 1;
      return;
    }
    m->tv = t, m->cap = c;
  }
  m->tv[m->n++] = v;
}

static void sample(meas *m, double M) {
  if (M < m->lo) m->lo = M;
  if (M > m->hi) m->hi = M;
}

static int on_step(void *ud, const ss_integrator *it, double ta, double tb) {
  meas *m = ud;
  const ss_system *S = m->S;
  double a = fmax(ta, m->t0), b = tb;
  if (!(b > a)) return 0;
  /* the means: 3-point Gauss-Legendre on [a, b] in the step's modes */
  const int *mode = ss_integrator_modes(it);
  static const double gx[3] = {-0.7745966692414834, 0, 0.7745966692414834};
  static const double gw[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
  double h = 0.5 * (b - a), c = 0.5 * (a + b);
  for (int k = 0; k < 3; k++) {
    ss_integrator_dky(it, c + h * gx[k], 0, m->y);
    double ts = 0, ss = 0;
    for (int q = 0; q < S->nc; q++) {
      const ss_params *p = &S->contact[q].p;
      ts += ss_system_friction(S, q, mode[q], m->y, NULL) / (p->r * p->Q);
      ss += ss_system_slip(S, q, m->y);
    }
    m->tau_int += gw[k] * h * ts / S->nc;
    m->slip_int += gw[k] * h * ss / S->nc;
  }
  if (m->link < 0) return 0;
  /* the torque's turning points: 8 samples a step, a sign change of the
   * derivative bisected; one across the step's start (an event's kink) is
   * the turning point there */
  enum { NS = 8 };
  double M, d;
  torque_at(m, it, a, &M, &d);
  if (!m->have) {
    push(m, M);
    sample(m, M);
  } else if ((m->pd > 0 && d < 0) || (m->pd < 0 && d > 0)) {
    push(m, M);
  }
  sample(m, M);
  /* pd: the last derivative that is not zero (a plateau turns nothing) */
  double pt = a, pd = d != 0 ? d : m->have ? m->pd : 0, pm = M;
  for (int j = 1; j <= NS; j++) {
    double t = a + (b - a) * j / NS, Mt, dt;
    torque_at(m, it, t, &Mt, &dt);
    if ((pd > 0 && dt < 0) || (pd < 0 && dt > 0)) {
      double lo = fmax(pt, a), hi = t, dlo = pd;
      for (int it2 = 0; it2 < 60 && hi - lo > 1e-12 * fmax(1, fabs(hi)); it2++) {
        double mid = 0.5 * (lo + hi), Mm, dm;
        torque_at(m, it, mid, &Mm, &dm);
        if ((dlo > 0) == (dm > 0)) lo = mid, dlo = dm;
        else hi = mid;
      }
      double Mx, dx;
      torque_at(m, it, 0.5 * (lo + hi), &Mx, &dx);
      push(m, Mx);
      sample(m, Mx);
    }
    sample(m, Mt);
    if (dt != 0) pt = t, pd = dt;
    pm = Mt;
  }
  m->have = 1;
  m->pt = pt, m->pd = pd, m->pm = pm;
  return 0;
}

/* The integrator of a transient from start (NULL: the rolling state, *st). */
static int begin(const ss_system *S, const ss_params *p, const ss_sys_state *start,
                 ss_sys_state *st, ss_integrator **it, ss_error *err) {
  if (start) *st = *start;
  else ss_sys_initial_state(S, st);
  return ss_sys_integrator_new_transient(S, p, st, it, err);
}

int ss_sys_run_measure(const ss_system *S, const ss_params *p, const ss_sys_state *start,
                       double T, double t0, int link, const volatile sig_atomic_t *stop,
                       ss_drive_measure *out, ss_error *err) {
  memset(out, 0, sizeof *out);
  out->tau = out->slip = out->msh_min = out->msh_max = out->life_h = NAN;
  if (!(T > 0) || !(t0 >= 0 && t0 < T))
    return ss_error_set(err, SS_EINVAL, "measure: T = %g s, from %g s: need 0 <= from < T", T,
                        t0);
  if (link >= S->nl)
    return ss_error_set(err, SS_EINVAL, "measure: link %d of %d", link, S->nl);
  ss_sys_state st;
  ss_integrator *it = NULL;
  int rc = begin(S, p, start, &st, &it, err);
  if (rc) return rc;
  meas m = {.S = S, .link = link, .t0 = st.t + t0, .lo = INFINITY, .hi = -INFINITY};
  m.y = calloc((size_t)S->dim + 8, sizeof(double));
  m.yd = calloc((size_t)S->dim + 8, sizeof(double));
  if (!m.y || !m.yd) {
    free(m.y), free(m.yd);
    ss_integrator_free(it);
    return ss_error_set(err, SS_ENOMEM, "measure: out of memory");
  }
  ss_integrator_set_observer(it, on_step, NULL, &m);
  int why = SS_ADV_END;
  rc = ss_integrator_advance(it, st.t + T, NULL, stop, &why, err);
  if (rc == SS_OK) {
    size_t nev = 0;
    const ss_event *ev = ss_integrator_events(it, &nev);
    for (size_t i = 0; i < nev; i++)
      if (ev[i].t >= m.t0 && ev[i].kind == SS_EV_STICK) out->sticks++;
    double dur = T - t0;
    out->tau = m.tau_int / dur;
    out->slip = m.slip_int / dur;
    if (link >= 0 && !m.nomem && m.have) {
      push(&m, m.pm); /* the end */
      out->msh_min = m.lo, out->msh_max = m.hi;
      ss_rainflow rf;
      ss_sn_curve sn;
      ss_sn_curve_default(&sn);
      ss_damage d;
      ss_error e;
      if (!m.nomem && ss_rainflow_count(m.tv, m.n, 1.0, &rf, &e) == SS_OK) {
        if (ss_miner_damage(&rf, &sn, dur, &d, &e) == SS_OK) out->life_h = d.life_h;
        ss_rainflow_free(&rf);
      }
    }
    if (m.nomem) rc = ss_error_set(err, SS_ENOMEM, "measure: out of memory");
  }
  free(m.tv), free(m.y), free(m.yd);
  ss_integrator_free(it);
  return rc;
}

/* ---- The maxima of a quantity on the dense output (ss_sys_run_peaks) ---- */

typedef struct pk {
  const ss_system *S;
  const ss_quantity *q;
  double *y;
  double *v; /* the maxima */
  int n, cap, nomem;
  int have;       /* samples of earlier steps */
  double prev;    /* the sample before the last step's end */
  double end_max; /* the largest value in the last step's final interval (rising to its end) */
} pk;

static double q_at(pk *m, const ss_integrator *it, double t) {
  ss_integrator_dky(it, t, 0, m->y);
  return ss_quantity_value(m->S, m->q, m->y, ss_integrator_modes(it));
}

/* The largest value of q on [a, b] inside the step, by golden sections
 * (unimodal there: bracketed by the samples). */
static double golden_max(pk *m, const ss_integrator *it, double a, double b) {
  const double g = 0.6180339887498949;
  double c = b - g * (b - a), d = a + g * (b - a), fc = q_at(m, it, c), fd = q_at(m, it, d);
  for (int k = 0; k < 80 && b - a > 1e-12 * fmax(1, fabs(b)); k++) {
    if (fc >= fd) b = d, d = c, fd = fc, c = b - g * (b - a), fc = q_at(m, it, c);
    else a = c, c = d, fc = fd, d = a + g * (b - a), fd = q_at(m, it, d);
  }
  return fmax(fmax(fc, fd), fmax(q_at(m, it, a), q_at(m, it, b)));
}

static void pk_push(pk *m, double x) {
  if (m->n == m->cap) {
    int c = m->cap ? 2 * m->cap : 64;
    double *t = realloc(m->v, sizeof(double) * (size_t)c);
    if (!t) {
      m->nomem = 1;
      return;
    }
    m->v = t, m->cap = c;
  }
  m->v[m->n++] = x;
}

/* Each step sampled at NS + 1 points; a sample above the one before and
 * not below the one after brackets a maximum, refined by golden sections in
 * the step (across a step boundary: in both steps' intervals, the earlier
 * one's refined before its step is left). */
static int pk_step(void *ud, const ss_integrator *it, double ta, double tb) {
  pk *m = ud;
  enum { NS = 8 };
  double v[NS + 1], t[NS + 1];
  if (!(tb > ta)) return 0;
  for (int j = 0; j <= NS; j++) t[j] = ta + (tb - ta) * j / NS, v[j] = q_at(m, it, t[j]);
  if (m->have && v[0] > m->prev && v[0] >= v[1])
    pk_push(m, fmax(m->end_max, golden_max(m, it, t[0], t[1])));
  for (int j = 1; j < NS; j++)
    if (v[j] > v[j - 1] && v[j] >= v[j + 1]) pk_push(m, golden_max(m, it, t[j - 1], t[j + 1]));
  m->prev = v[NS - 1];
  m->end_max = v[NS] > v[NS - 1] ? golden_max(m, it, t[NS - 1], t[NS]) : v[NS];
  m->have = 1;
  return 0;
}

int ss_sys_run_peaks(const ss_system *S, const ss_params *p, const ss_sys_state *start,
                     const ss_quantity *q, double piece, int pieces, int K,
                     const volatile sig_atomic_t *stop, double **peaks, int *n, ss_error *err) {
  *peaks = NULL, *n = 0;
  if (!(piece > 0) || pieces < 1 || K < 1)
    return ss_error_set(err, SS_EINVAL, "peaks: %d pieces of %g s, %d maxima: need more than 0",
                        pieces, piece, K);
  ss_sys_state st;
  ss_integrator *it = NULL;
  int rc = begin(S, p, start, &st, &it, err);
  if (rc) return rc;
  pk m = {.S = S, .q = q};
  m.y = calloc((size_t)S->dim + 8, sizeof(double));
  if (!m.y) rc = ss_error_set(err, SS_ENOMEM, "peaks: out of memory");
  else ss_integrator_set_observer(it, pk_step, NULL, &m);
  for (int k = 0; rc == SS_OK && k < pieces && m.n < K && !m.nomem; k++) {
    int why = SS_ADV_END;
    rc = ss_integrator_advance(it, st.t + piece * (k + 1), NULL, stop, &why, err);
  }
  if (rc == SS_OK && m.nomem) rc = ss_error_set(err, SS_ENOMEM, "peaks: out of memory");
  if (rc == SS_EINTR || m.nomem) {
    free(m.v);
  } else {
    *peaks = m.v, *n = m.n < K ? m.n : K;
  }
  free(m.y);
  ss_integrator_free(it);
  return rc;
}
