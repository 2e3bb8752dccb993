/* The files of the characteristic (the tangent construction side by side
 * with the paper) and of the equilibria (stickslip/resultfile.h). */
#include <math.h>

#include "io_fmt.h"

/* ---- characteristic ------------------------------------------------------------ */

/* The fields of a construction, in the JSON's order. */
#define CF(m) SS_EMIT_F(#m, NULL, ss_characteristic, m)
static const ss_emit_field char_fields[] = {
    CF(rQ), CF(w_roll), CF(s_M), CF(w_M), CF(m_M), CF(tau_M), CF(s_I), CF(w_I), CF(m_I),
    CF(tau_I), CF(slope), CF(intercept), CF(w_R), CF(m_R), CF(k0), CF(M0), CF(Km),
    CF(d1_at_M), CF(d2_at_I)};
#undef CF

static ss_emit_val row_rounded(const void *rec, const void *ctx, int arg) {
  (void)arg;
  return ss_emit_num(((const ss_fmt_char *)ctx)->rd ? ((const ss_fmt_char_row *)rec)->paper_rounded
                                                   : NAN);
}

/* the reasons are about the paper's numbers */
static ss_emit_val row_reason(const void *rec, const void *ctx, int arg) {
  (void)arg;
  return ss_emit_str(((const ss_fmt_char *)ctx)->paper_case ? ((const ss_fmt_char_row *)rec)->reason
                                                           : "");
}

#define FILES (SS_EMIT_CSV | SS_EMIT_JSON)
/* A row of the side-by-side table. */
static const ss_emit_field char_row_fields[] = {
    {"name", NULL, SS_EMIT_STR, offsetof(ss_fmt_char_row, name), NULL, 0, 0, NULL, 0, 0},
    {"unit", NULL, SS_EMIT_STR, offsetof(ss_fmt_char_row, unit), NULL, 0, 0, NULL, 0, 0},
    SS_EMIT_F("exact", NULL, ss_fmt_char_row, exact),
    SS_EMIT_G("paper_rounded", NULL, SS_EMIT_NUM, row_rounded, 0, FILES),
    SS_EMIT_F("paper", NULL, ss_fmt_char_row, paper),
    {"description", NULL, SS_EMIT_STR, offsetof(ss_fmt_char_row, desc), NULL, 0, 0, NULL, 0, 0},
    SS_EMIT_G("reason", NULL, SS_EMIT_STR, row_reason, 0, FILES)};

static void json_char(FILE *f, const char *name, const ss_characteristic *c) {
  fprintf(f, "  ");
  ss_json_write_str(f, name);
  if (!c) {
    fputs(": null", f);
    return;
  }
  fputs(": ", f);
  ss_emit_json_obj(f, char_fields, SSI_NF(char_fields), c, NULL);
}

int ss_fmt_write_char(FILE *f, int fmt, const ss_fmt_char *x) {
  if (fmt == SS_FMT_CSV)
    return ssi_csv_table(f, char_row_fields, SSI_NF(char_row_fields), x->rows, sizeof *x->rows,
                         x->nrows, x);
  fputs("{\n  \"paper_case\": ", f);
  fputs(x->paper_case ? "true" : "false", f);
  fputs(",\n  \"params\": {", f);
  const char *names[] = {"Q", "r", "v", "u", "tau0", "a", "b", "c", "alpha", "beta", "delta"};
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
    fprintf(f, "%s\"%s\": ", i ? ", " : "", names[i]);
    ss_json_write_num(f, ss_param_get(x->p, ss_param_find(names[i])));
  }
  fputs("},\n  \"rows\": [\n", f);
  for (size_t i = 0; i < x->nrows; i++) {
    fputs("    ", f);
    ss_emit_json_obj(f, char_row_fields, SSI_NF(char_row_fields), &x->rows[i], x);
    fprintf(f, "%s\n", i + 1 < x->nrows ? "," : "");
  }
  fputs("  ],\n", f);
  json_char(f, "exact", x->ex);
  fputs(",\n", f);
  json_char(f, "paper_rounded", x->rd);
  fputs(",\n", f);
  json_char(f, "paper", x->paper_case ? x->paper : NULL);
  fputs("\n}\n", f);
  return ssi_done(f);
}

/* ---- equilibria ------------------------------------------------------------------ */

static ss_emit_val eq_get(const void *rec, const void *ctx, int arg) {
  (void)ctx;
  const ss_fmt_eq_rec *r = rec;
  const ss_equilibrium *q = r->q;
  switch (arg) {
  case 0: return ss_emit_int(r->i);
  case 1: return ss_emit_str(ss_eq_kind_name(q->kind));
  case 2: return ss_emit_str(ss_eq_branch_name(q->branch));
  case 3: return ss_emit_str(q->tangent ? "tangent" : ss_eq_branch_name(q->branch));
  case 4: return ss_emit_bool(q->tangent);
  case 5: return ss_emit_bool(q->stable);
  default: return ss_emit_str(q->stable ? "stable" : "unstable");
  }
}

/* a double of the state (the record holds a pointer: read through eq_num) */
static ss_emit_val eq_num(const void *rec, const void *ctx, int arg) {
  (void)ctx;
  return ss_emit_num(
      *(const double *)(const void *)((const char *)((const ss_fmt_eq_rec *)rec)->q + arg));
}
#define EQD(name, unit, member, where, label, fmt, dec) \
  {name, unit, SS_EMIT_NUM, 0, eq_num, (int)offsetof(ss_equilibrium, member), where, label, fmt, dec}
#define ALL SS_EMIT_ALL
#define TERM SS_EMIT_TERM
#define JSON SS_EMIT_JSON

/* A steady state: its CSV columns, JSON members and terminal columns. */
const ss_emit_field ss_fmt_eq_fields[] = {
    {"state", NULL, SS_EMIT_INT, 0, eq_get, 0, SS_EMIT_CSV | TERM, "#", 0, 0},
    {"kind", NULL, SS_EMIT_STR, 0, eq_get, 1, ALL, NULL, 0, 0},
    {"branch", NULL, SS_EMIT_STR, 0, eq_get, 2, FILES, NULL, 0, 0},
    {"branch", NULL, SS_EMIT_STR, 0, eq_get, 3, TERM, NULL, 0, 0},
    {"tangent", NULL, SS_EMIT_BOOL, 0, eq_get, 4, JSON, NULL, 0, 0},
    EQD("s", "m/s", s, ALL, "slip", 'g', 6),
    EQD("w", "rad/s", w, ALL, NULL, 'f', 6),
    EQD("wr", "rad/s", wr, ALL, NULL, 'f', 5),
    EQD("Mt", "Nm", Mt, ALL, NULL, 'f', 1),
    EQD("Mm", "Nm", Mm, ALL, NULL, 'f', 1),
    EQD("residual", "Nm", residual, ALL, NULL, 'g', 2),
    EQD("dMt_dw", "Nms/rad", dMt_dw, FILES, NULL, 0, 0),
    EQD("dline_dw", "Nms/rad", dline_dw, FILES, NULL, 0, 0),
    EQD("twist", "rad", twist, JSON, NULL, 0, 0),
    EQD("rtwist", "rad", rtwist, JSON, NULL, 0, 0),
    EQD("Mshaft", "Nm", Mshaft, FILES, NULL, 0, 0),
    EQD("max_re", "1/s", max_re, ALL, "max Re", 'g', 5),
    {"stable", NULL, SS_EMIT_BOOL, 0, eq_get, 5, SS_EMIT_CSV, NULL, 0, 0},
    EQD("bound_margin", "Nm", bound_margin, FILES, NULL, 0, 0),
    {"stable", NULL, SS_EMIT_BOOL, 0, eq_get, 5, JSON, NULL, 0, 0},
    {"verdict", NULL, SS_EMIT_STR, 0, eq_get, 6, TERM, NULL, 0, 0}};
const size_t ss_fmt_eq_nfields = SSI_NF(ss_fmt_eq_fields);
#undef EQD

/* An eigenvalue (ctx: its number from 1). */
static ss_emit_val eig_number(const void *rec, const void *ctx, int arg) {
  (void)rec, (void)arg;
  return ss_emit_int(*(const int *)ctx);
}
const ss_emit_field ss_fmt_eig_fields[] = {
    {"eig", NULL, SS_EMIT_INT, 0, eig_number, 0, SS_EMIT_CSV | TERM, "eigenvalue", 0, 0},
    {"re", "1/s", SS_EMIT_NUM, offsetof(ss_eigen, re), NULL, 0, ALL, "Re", 'f', 3},
    {"im", "1/s", SS_EMIT_NUM, offsetof(ss_eigen, im), NULL, 0, ALL, "Im", 'f', 3},
    {"freq", "Hz", SS_EMIT_NUM, offsetof(ss_eigen, freq), NULL, 0, ALL, "f", 'f', 3},
    {"zeta", NULL, SS_EMIT_NUM, offsetof(ss_eigen, zeta), NULL, 0, ALL, NULL, 'f', 4}};
const size_t ss_fmt_eig_nfields = SSI_NF(ss_fmt_eig_fields);
#undef ALL
#undef TERM
#undef JSON
#undef FILES

#define EQF ss_fmt_eq_fields, ss_fmt_eq_nfields
#define EIGF ss_fmt_eig_fields, ss_fmt_eig_nfields

/* one row per eigenvalue, the state's columns repeated (a long table) */
static int eq_csv(FILE *f, const ss_equilibria *E) {
  ss_emit_csv_header(f, EQF, 1);
  ss_emit_csv_header(f, EIGF, 0);
  fputc('\n', f);
  for (int i = 0; i < E->n; i++) {
    ss_fmt_eq_rec r = {&E->eq[i], i + 1};
    for (int k = 0; k < (r.q->neig > 0 ? r.q->neig : 1); k++) {
      ss_emit_csv_row(f, EQF, &r, NULL, 1);
      int num = k + 1;
      if (r.q->neig > 0) ss_emit_csv_row(f, EIGF, &r.q->eig[k], &num, 0);
      else fputs(",,,,,", f);
      fputc('\n', f);
    }
  }
  return ssi_done(f);
}

int ss_fmt_write_equilibria(FILE *f, int fmt, const ss_equilibria *E) {
  if (fmt == SS_FMT_CSV) return eq_csv(f, E);
  fprintf(f, "{\n  \"n\": %d,\n  \"n_stable\": %d,\n  \"s_max\": ", E->n, E->n_stable);
  ss_json_write_num(f, E->grid_s_max);
  fprintf(f, ",\n  \"complete\": %s", E->complete ? "true" : "false");
  fputs(",\n  \"states\": [", f);
  for (int i = 0; i < E->n; i++) {
    ss_fmt_eq_rec r = {&E->eq[i], i + 1};
    fprintf(f, "%s\n    {", i ? "," : "");
    ss_emit_json(f, EQF, &r, NULL, ", ", 1);
    fputs(",\n     \"eigenvalues\": [", f);
    for (int k = 0; k < r.q->neig; k++) {
      if (k) fputs(", ", f);
      ss_emit_json_obj(f, EIGF, &r.q->eig[k], NULL);
    }
    fputs("]}", f);
  }
  fputs("\n  ]\n}\n", f);
  return ssi_done(f);
}
