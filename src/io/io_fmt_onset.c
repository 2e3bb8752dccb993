/* The file of branch onset: the onset of stick-slip in PARAM1 over PARAM2,
 * row by row, with the Hopf curve (stickslip/resultfile.h). */
#include <math.h>

#include "io_fmt.h"

int ss_fmt_write_onset(FILE *f, int fmt, const ss_fmt_onset *x) {
  const ss_onset *O = x->O;
  const char *n1 = O->p1->name, *u1 = O->p1->unit, *n2 = O->p2->name, *u2 = O->p2->unit;
  if (fmt == SS_FMT_CSV) {
    fprintf(f, "%s [%s],hopf [%s],hopf_freq [Hz],hopf_kind,stable_from [%s],stable_bound,"
               "sticking_from [%s],fold [%s],band [%s],stable_period [s],fold_period [s],"
               "cycles,reached,status,"
               "sticking_bound,without_stick_from [%s],without_stick_to [%s],without_stick_bound,"
               "onset,onset_at [%s],probe_at [%s],probe_w1_min [rad/s],probe_w1_max [rad/s],"
               "periodic_from [%s],periodic_period [s],text\n",
            n2, u2, u1, u1, u1, u1, u1, u1, u1, u1, u1, u1);
    for (int i = 0; i < O->n; i++) {
      const ss_onset_point *r = &O->pt[i];
      ss_csv_write_num(f, r->x2), fputc(',', f);
      ss_csv_write_num(f, r->hopf), fputc(',', f);
      ss_csv_write_num(f, r->hopf_freq), fputc(',', f);
      fprintf(f, "%s,", ss_fmt_hopf_kind_name(r->subcritical));
      ss_csv_write_num(f, r->stable_min), fputc(',', f);
      ss_csv_write_str(f, isnan(r->stable_min) ? "" : ss_fmt_onset_bound_name(r->stable_kind)), fputc(',', f);
      const double v[] = {r->stick_min, r->fold, r->band, r->stable_period, r->fold_period};
      ssi_csv_nums(f, v, sizeof v / sizeof v[0]);
      fprintf(f, "%zu,%d,", r->npoints, r->reached);
      ss_csv_write_str(f, r->status == SS_OK ? "ok" : r->msg), fputc(',', f);
      ss_csv_write_str(f, isnan(r->stick_min) ? "" : ss_fmt_onset_bound_name(r->stick_kind)), fputc(',', f);
      ss_csv_write_num(f, r->slide_lo), fputc(',', f);
      ss_csv_write_num(f, r->slide_hi), fputc(',', f);
      ss_csv_write_str(f, isnan(r->slide_lo) ? "" : ss_fmt_onset_bound_name(r->slide_kind)), fputc(',', f);
      ss_csv_write_str(f, ss_onset_kind_name(r->onset)), fputc(',', f);
      const double w[] = {r->onset_at, r->probe_at, r->probe_w1_min, r->probe_w1_max,
                          r->periodic_from, r->periodic_period};
      ssi_csv_nums(f, w, sizeof w / sizeof w[0]);
      char text[1400];
      ss_onset_describe(r, O->p1, text, sizeof text);
      ss_csv_write_str(f, text);
      fputc('\n', f);
    }
    (void)n1;
    return ssi_done(f);
  }
  fprintf(f, "{\n  \"p1\": \"%s\", \"unit1\": \"%s\", \"p2\": \"%s\", \"unit2\": \"%s\",\n",
          n1, u1, n2, u2);
  fputs("  \"tangent_construction_M0\": ", f);
  ss_json_write_num(f, x->tangent_M0);
  fputs(",\n  \"rows\": [", f);
  for (int i = 0; i < O->n; i++) {
    const ss_onset_point *r = &O->pt[i];
    ss_fmt_json_row(f, (size_t)i, "x2", r->x2);
    static const char *const hopf_names[] = {"hopf", "hopf_freq"};
    ss_fmt_json_members(f, hopf_names, (const double[]){r->hopf, r->hopf_freq}, 2);
    fprintf(f, ", \"hopf_kind\": \"%s\", \"stable_from\": ", ss_fmt_hopf_kind_name(r->subcritical));
    ss_json_write_num(f, r->stable_min);
    fputs(", \"stable_bound\": ", f);
    ss_json_write_str(f, isnan(r->stable_min) ? "" : ss_fmt_onset_bound_name(r->stable_kind));
    static const char *const names[] = {"sticking_from", "fold", "band", "stable_period",
                                        "fold_period"};
    const double v[] = {r->stick_min, r->fold, r->band, r->stable_period, r->fold_period};
    ss_fmt_json_members(f, names, v, 5);
    fputs(", \"sticking_bound\": ", f);
    ss_json_write_str(f, isnan(r->stick_min) ? "" : ss_fmt_onset_bound_name(r->stick_kind));
    static const char *const sl[] = {"without_stick_from", "without_stick_to"};
    ss_fmt_json_members(f, sl, (const double[]){r->slide_lo, r->slide_hi}, 2);
    fputs(", \"without_stick_bound\": ", f);
    ss_json_write_str(f, isnan(r->slide_lo) ? "" : ss_fmt_onset_bound_name(r->slide_kind));
    fputs(", \"onset\": ", f);
    ss_json_write_str(f, ss_onset_kind_name(r->onset));
    static const char *const on[] = {"onset_at", "probe_at", "probe_w1_min", "probe_w1_max",
                                     "periodic_from", "periodic_period", "probed_to"};
    ss_fmt_json_members(f, on, (const double[]){r->onset_at, r->probe_at, r->probe_w1_min,
                                               r->probe_w1_max, r->periodic_from,
                                               r->periodic_period, r->probe_to}, 7);
    char text[1400];
    ss_onset_describe(r, O->p1, text, sizeof text);
    fputs(", \"text\": ", f);
    ss_json_write_str(f, text);
    fprintf(f, ", \"cycles\": %zu, \"reached\": %s, \"status\": ", r->npoints,
            r->reached ? "true" : "false");
    ss_json_write_str(f, r->status == SS_OK ? "ok" : r->msg);
    fputs(", \"end\": ", f);
    ss_json_write_str(f, r->end);
    fputc('}', f);
  }
  fputs("\n  ],\n  \"hopf_curve\": [", f);
  if (x->hopf_curve >= 0) {
    const ss_curve2 *c = &x->H->curves[x->hopf_curve];
    for (size_t j = 0; j < c->n; j++) {
      fputs(j ? ", [" : "[", f);
      ss_json_write_num(f, c->pt[j].x1), fputs(", ", f);
      ss_json_write_num(f, c->pt[j].x2), fputs(", ", f);
      ss_json_write_num(f, c->pt[j].freq), fputc(']', f);
    }
  }
  fputs("],\n  \"hopf_curve_columns\": [\"x1\", \"x2\", \"freq\"]\n}\n", f);
  return ssi_done(f);
}
