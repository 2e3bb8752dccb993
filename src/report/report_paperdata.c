/* The paper's printed construction and the reasons for each difference
 * (stickslip/report.h): a table, and the comparison built from it. */
#include "stickslip/report.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static const ss_characteristic paper = {
    .variant = SS_CHAR_PAPER,
    .rQ = 51250,
    .w_roll = 3.2,
    .s_M = NAN, .w_M = 3.24, .m_M = 25231, .tau_M = NAN,
    .s_I = NAN, .w_I = 3.31, .m_I = 22433, .tau_I = NAN,
    .slope = -49483, .intercept = 188223,
    .w_R = 3.2, .m_R = 27877,
    .k0 = -66150, .M0 = 15275, .Km = -9931,
    .d1_at_M = NAN, .d2_at_I = NAN,
};

const ss_characteristic *ss_characteristic_paper(void) { return &paper; }

int ss_characteristic_is_paper_case(const ss_params *p) {
  ss_params d;
  ss_params_default(&d);
  return ss_law_get(p) == ss_law_at(0) && p->Q == d.Q && p->r == d.r && p->v == d.v &&
         p->u == d.u && p->tau0 == d.tau0 && p->a == d.a && p->b == d.b && p->c == d.c &&
         p->alpha == d.alpha && p->beta == d.beta;
}

/* The rows: the quantity, its field of ss_characteristic, and why the paper's
 * number differs from the exact one. */
#define F(field) offsetof(ss_characteristic, field)
static const struct {
  const char *name, *unit, *desc;
  size_t field;
  const char *reason;
} rows_def[SS_CHAR_ROWS] = {
    {"w_M", "rad/s", "wheel rate at the maximum M", F(w_M),
     "the paper rounds the abscissa of M to 0.01 rad/s (exact 3.2359 -> 3.24)"},
    {"m_M", "Nm", "friction torque at the maximum M", F(m_M),
     "the exact maximum rounded to 1 Nm (the curve at the rounded 3.24 would give 25210)"},
    {"w_I", "rad/s", "wheel rate at the inflection I", F(w_I),
     "the paper rounds the abscissa of I to 0.01 rad/s (exact 3.3143 -> 3.31)"},
    {"m_I", "Nm", "friction torque at the inflection I", F(m_I),
     "paper-rounded is the curve at the rounded abscissa 3.31 (22435); the paper's 22433 is "
     "2 Nm lower, reproduced by no rounding tried; the exact I lies at 3.3143 where the "
     "curve is 22222; m_I enters nothing else"},
    {"slope", "Nms/rad", "slope of the tangent at I", F(slope),
     "the tangent is taken at the exact I and its slope rounded to 1 (at 3.31 it would be "
     "-49441)"},
    {"intercept", "Nm", "the tangent's value at w = 0", F(intercept),
     "the paper prints 188223, a typo for 186223 (the exact 186222.7 rounded): it then uses "
     "m(3.2) = 27877 = -49483*3.2 + 186223, whereas -49483*3.2 + 188223 = 29877"},
    {"m_R", "Nm", "the tangent at w = v/r (point R)", F(m_R),
     "the paper evaluates the rounded coefficients: -49483*3.2 + 186223 = 27877.4 -> 27877; "
     "at full precision 27878.2"},
    {"k0", "Nms/rad", "slope of the line RM", F(k0),
     "a slope over w_R - w_M: -0.0359 rad/s exactly, -0.04 with w_M rounded to 3.24, so the "
     "rounding moves k0 by 10% (exact -73792, rounded (27877-25231)/(-0.04) = -66150)"},
    {"M0", "Nm", "limiting motor torque 2 m_R/u", F(M0),
     "follows m_R (2/u = 0.548 Nm per Nm of m_R); the paper prints ~15275"},
    {"Km", "Nms/rad", "limiting motor slope 2 k0/u^2", F(Km),
     "follows k0 (exact -11078 vs -9931 from the rounded k0)"},
    {"s_M", "m/s", "slip velocity at M, r w_M - v", F(s_M),
     "the paper does not print slips; paper-rounded is r*3.24 - v"},
    {"s_I", "m/s", "slip velocity at I, r w_I - v", F(s_I),
     "the paper does not print slips; paper-rounded is r*3.31 - v"},
};
#undef F

static double field(const ss_characteristic *c, size_t off) {
  double x;
  memcpy(&x, (const char *)c + off, sizeof x);
  return x;
}

size_t ss_characteristic_compare(const ss_characteristic *e, const ss_characteristic *r,
                                 int paper_case, ss_char_row rows[SS_CHAR_ROWS]) {
  for (size_t i = 0; i < SS_CHAR_ROWS; i++) {
    size_t f = rows_def[i].field;
    rows[i] = (ss_char_row){rows_def[i].name, rows_def[i].unit, rows_def[i].desc, field(e, f),
                            field(r, f), paper_case ? field(&paper, f) : NAN,
                            rows_def[i].reason};
  }
  return SS_CHAR_ROWS;
}

void ss_char_reason(const ss_char_row *rw, const ss_characteristic *ex,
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
