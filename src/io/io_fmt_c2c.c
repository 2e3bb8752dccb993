/* The file of branch lpc|ns|pd: a curve of cycle bifurcations in two parameters, point by
 * point, with its codimension-two points (stickslip/resultfile.h). */
#include <math.h>

#include "io_fmt.h"

int ss_fmt_write_c2c(FILE *f, int fmt, const ss_c2c_curve *c) {
  const char *n1 = c->p1->name, *u1 = c->p1->unit, *n2 = c->p2->name, *u2 = c->p2->unit;
  if (fmt == SS_FMT_CSV) {
    fprintf(f, "%s [%s],%s [%s],period [s],mu_re,mu_im,theta [rad],condition,z1_min [rad/s],"
               "z1_max [rad/s],sticks1,sticks2,events,unstable,start\n", n2, u2, n1, u1);
    for (size_t i = 0; i < c->n; i++) {
      const ss_c2c_point *q = &c->pt[i];
      const double v[] = {q->x2, q->x1, q->period, q->mu_re, q->mu_im, q->theta, q->g,
                          q->z1_lo, q->z1_hi};
      ssi_csv_nums(f, v, SSI_NF(v));
      fprintf(f, "%d,%d,%d,%d,%d\n", q->nstick[0], q->nstick[1], q->nevents, q->n_out,
              (int)i == c->start);
    }
    return ssi_done(f);
  }
  fprintf(f, "{\n  \"kind\": \"%s\", \"p1\": \"%s\", \"unit1\": \"%s\", \"p2\": \"%s\", "
             "\"unit2\": \"%s\",\n  \"start\": %d, \"ends\": [", ss_c2c_kind_name(c->kind), n1, u1,
          n2, u2, c->start);
  for (int e = 0; e < 2; e++) {
    fputs(e ? ", " : "", f);
    ss_json_write_str(f, ss_c2c_end_name(c->end[e]));
  }
  fputs("], \"ends_why\": [", f);
  for (int e = 0; e < 2; e++) {
    fputs(e ? ", " : "", f);
    ss_json_write_str(f, c->end_what[e]);
  }
  fputs("],\n  \"points\": [", f);
  for (size_t i = 0; i < c->n; i++) {
    const ss_c2c_point *q = &c->pt[i];
    ss_fmt_json_row(f, i, "x2", q->x2);
    static const char *const names[] = {"x1", "period", "mu_re", "mu_im", "theta", "condition",
                                        "z1_min", "z1_max"};
    const double v[] = {q->x1, q->period, q->mu_re, q->mu_im, q->theta, q->g, q->z1_lo, q->z1_hi};
    ss_fmt_json_members(f, names, v, SSI_NF(v));
    fprintf(f, ", \"sticks\": [%d, %d], \"events\": %d, \"unstable\": %d, \"multipliers\": [",
            q->nstick[0], q->nstick[1], q->nevents, q->n_out);
    for (int k = 0; k < q->nmult; k++) {
      fputs(k ? ", [" : "[", f);
      ss_json_write_num(f, q->mult_re[k]), fputs(", ", f);
      ss_json_write_num(f, q->mult_im[k]), fputc(']', f);
    }
    fputs("]}", f);
  }
  fputs("\n  ],\n  \"special\": [", f);
  for (int i = 0; i < c->nspecial; i++) {
    const ss_c2c_special *s = &c->special[i];
    fprintf(f, "%s\n    {\"kind\": \"%s\", \"point\": %zu, \"x1\": ", i ? "," : "",
            ss_c2c_special_name(s->kind), s->point);
    ss_json_write_num(f, s->x1);
    fputs(", \"x2\": ", f);
    ss_json_write_num(f, s->x2);
    fputs(", \"what\": ", f);
    ss_json_write_str(f, s->what);
    fputc('}', f);
  }
  fputs(c->nspecial ? "\n  ]\n}\n" : "]\n}\n", f);
  return ssi_done(f);
}
