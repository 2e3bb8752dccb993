/* The names of the results' kinds as the files write them
 * (stickslip/resultfile.h), and the JSON helpers of the formats (io_fmt.h). */
#include <math.h>

#include "io_fmt.h"

const char *ss_fmt_orbit_verdict(const ss_orbit *o) {
  if (o->verdict == SS_ORBIT_STEADY) return "no cycle";
  if (o->verdict == SS_ORBIT_IRREGULAR) return "not periodic";
  return o->stability == SS_STAB_STABLE     ? "stable cycle"
         : o->stability == SS_STAB_UNSTABLE ? "unstable cycle"
                                            : "cycle, not hyperbolic";
}

const char *ss_fmt_mult_kind_name(int k) {
  return k == SS_MULT_FLOW ? "flow" : k == SS_MULT_LOCKED ? "locked" : "free";
}

const char *ss_fmt_event_name(int k) {
  switch (k) {
  case SS_EV_STICK: return "stick";
  case SS_EV_BREAK: return "break-away";
  case SS_EV_THROUGH: return "through zero";
  case SS_EV_ARM: return "arm";
  default: return "overshoot";
  }
}

const char *ss_fmt_stab_name(int s) {
  return s == SS_STAB_STABLE ? "stable" : s == SS_STAB_UNSTABLE ? "unstable" : "not hyperbolic";
}

void ss_fmt_section_text(const ss_section *sec, char *buf, size_t size) {
  if (sec->kind == SS_SEC_STICK)
    snprintf(buf, size, "stick entries of wheel %d", sec->wheel + 1);
  else
    snprintf(buf, size, "upward crossings of w%d = v/r %+.6g rad/s", sec->wheel + 1, sec->level);
}

const char *ss_fmt_bend_name(int e) {
  switch (e) {
  case SS_BEND_LIMIT: return "range end";
  case SS_BEND_FLAT: return "slip reaches b (flat zone / stuck state)";
  case SS_BEND_SLIP: return "slip beyond 1e6 m/s";
  case SS_BEND_STEP: return "corrector failed at the smallest step";
  case SS_BEND_POINTS: return "point limit";
  case SS_BEND_RANGE: return "parameter's table limit";
  default: return "?";
  }
}

const char *ss_fmt_cend_name(int e) {
  switch (e) {
  case SS_CEND_LIMIT2: return "range end";
  case SS_CEND_LIMIT1: return "PARAM1 leaves its range";
  case SS_CEND_FLAT: return "slip reaches b";
  case SS_CEND_REAL: return "the pair turns real (Bogdanov-Takens)";
  case SS_CEND_STEP: return "corrector failed";
  case SS_CEND_POINTS: return "point limit";
  default: return "?";
  }
}

const char *ss_fmt_sp_name(int k) { return k == SS_SP_FOLD ? "fold" : k == SS_SP_HOPF ? "Hopf" : "?"; }

void ss_fmt_name_unit(const ss_param_info *pi, char *buf, size_t size) {
  if (*pi->unit) snprintf(buf, size, "%s [%s]", pi->name, pi->unit);
  else snprintf(buf, size, "%s", pi->name);
}

const char *ss_fmt_attractor_kind_name(int k) {
  switch (k) {
  case SS_ATT_STEADY: return "steady";
  case SS_ATT_CYCLE: return "cycle";
  case SS_ATT_IRREGULAR: return "irregular";
  case SS_ATT_FAILED: return "failed";
  case SS_ATT_UNSETTLED: return "unsettled";
  default: return "not done";
  }
}

const char *ss_fmt_follow_dir_name(int d) { return d == SS_FOLLOW_UP ? "up" : "down"; }

const char *ss_fmt_onset_bound_name(int k) {
  switch (k) {
  case 0: return "Hopf point";
  case SS_CP_FOLD: return "fold";
  case SS_CP_STAB_REAL: return "branch point";
  case SS_CP_PD: return "period doubling";
  case SS_CP_NS: return "Neimark-Sacker";
  case SS_CP_EVENTS: return "starts sticking";
  default: return "branch end";
  }
}

const char *ss_fmt_hopf_kind_name(int c) {
  return c == 1 ? "subcritical" : c == 0 ? "supercritical" : "unknown";
}

void ss_fmt_json_row(FILE *f, size_t i, const char *name, double v) {
  fprintf(f, "%s\n    {\"%s\": ", i ? "," : "", name);
  ss_json_write_num(f, v);
}

void ss_fmt_json_member(FILE *f, const char *name, double v) {
  fprintf(f, ", \"%s\": ", name);
  ss_json_write_num(f, v);
}

void ss_fmt_json_members(FILE *f, const char *const *names, const double *v, size_t n) {
  for (size_t i = 0; i < n; i++) ss_fmt_json_member(f, names[i], v[i]);
}

void ssi_csv_nums(FILE *f, const double *v, size_t n) {
  for (size_t i = 0; i < n; i++) ss_csv_write_num(f, v[i]), fputc(',', f);
}

int ssi_done(FILE *f) { return ferror(f) ? -1 : 0; }

int ssi_csv_table(FILE *f, const ss_emit_field *F, size_t nf, const void *recs, size_t size,
                  size_t n, const void *ctx) {
  ss_emit_csv_header(f, F, nf, 1);
  fputc('\n', f);
  for (size_t i = 0; i < n; i++) {
    ss_emit_csv_row(f, F, nf, (const char *)recs + i * size, ctx, 1);
    fputc('\n', f);
  }
  return ssi_done(f);
}
