/* The file of a fatigue estimate: the rainflow histogram with its damage
 * per bin (CSV), or the count, the S-N curve and the damage (JSON)
 * (stickslip/resultfile.h). */
#include "io_fmt.h"

/* Bin i (rec: &i) of the histogram (ctx: the ss_fmt_fatigue). */
static ss_emit_val bin_get(const void *rec, const void *ctx, int arg) {
  const ss_fmt_fatigue *x = ctx;
  int i = *(const int *)rec;
  double spu = x->sn->stress_per_unit, lo = x->edges[i], hi = x->edges[i + 1];
  char a[32], b[32];
  switch (arg) {
  case 0: return ss_emit_int(i + 1);
  case 1: return ss_emit_num(lo);
  case 2: return ss_emit_num(hi);
  case 3: return ss_emit_num(lo * spu / 1e6);
  case 4: return ss_emit_num(hi * spu / 1e6);
  case 5: return ss_emit_num(x->counts[i]);
  case 6: return ss_emit_num(x->bdamage[i]);
  case 7: return ss_emit_num(x->bdamage[i] / x->d->duration);
  case 8: return ss_emit_text("%s .. %s", ss_emit_fix(lo, 1, a, sizeof a), ss_emit_fix(hi, 1, b, sizeof b));
  case 9:
    return ss_emit_text("%s .. %s", ss_emit_fix(lo * spu / 1e6, 2, a, sizeof a),
                     ss_emit_fix(hi * spu / 1e6, 2, b, sizeof b));
  default: return ss_emit_num(x->d->damage > 0 ? 100 * x->bdamage[i] / x->d->damage : 0);
  }
}

#define BIN(name, unit, kind, arg, where, label, fmt, dec) \
  {name, unit, kind, 0, bin_get, arg, where, label, fmt, dec}
/* A bin: the CSV row, the JSON object and the terminal row (the range's unit
 * is the series', a torque: Nm). */
const ss_emit_field ss_fmt_bin_fields[] = {
    BIN("bin", NULL, SS_EMIT_INT, 0, SS_EMIT_CSV | SS_EMIT_TERM, NULL, 0, 0),
    BIN("range_lo", "Nm", SS_EMIT_NUM, 1, SS_EMIT_CSV, NULL, 0, 0),
    BIN("lo", NULL, SS_EMIT_NUM, 1, SS_EMIT_JSON, NULL, 0, 0),
    BIN("range_hi", "Nm", SS_EMIT_NUM, 2, SS_EMIT_CSV, NULL, 0, 0),
    BIN("hi", NULL, SS_EMIT_NUM, 2, SS_EMIT_JSON, NULL, 0, 0),
    BIN("range", "Nm", SS_EMIT_STR, 8, SS_EMIT_TERM, NULL, 'r', 0),
    BIN("stress_lo", "MPa", SS_EMIT_NUM, 3, SS_EMIT_CSV, NULL, 0, 0),
    BIN("stress_hi", "MPa", SS_EMIT_NUM, 4, SS_EMIT_CSV, NULL, 0, 0),
    BIN("stress range", "MPa", SS_EMIT_STR, 9, SS_EMIT_TERM, NULL, 'r', 0),
    BIN("cycles", NULL, SS_EMIT_NUM, 5, SS_EMIT_ALL, NULL, 'd', 1),
    BIN("damage", NULL, SS_EMIT_NUM, 6, SS_EMIT_ALL, NULL, 'g', 4),
    BIN("damage_per_second", "1/s", SS_EMIT_NUM, 7, SS_EMIT_CSV, NULL, 0, 0),
    BIN("share", "%", SS_EMIT_NUM, 10, SS_EMIT_TERM, NULL, 'f', 1)};
#undef BIN
const size_t ss_fmt_bin_nfields = SSI_NF(ss_fmt_bin_fields);

/* The totals in the JSON. */
static ss_emit_val total_get(const void *rec, const void *ctx, int arg) {
  (void)ctx;
  const ss_fmt_fatigue *x = rec;
  return ss_emit_num(arg == 0 ? x->rf->full : x->rf->half);
}
static const ss_emit_field damage_fields[] = {
    SS_EMIT_F("damage", NULL, ss_damage, damage),     SS_EMIT_F("duration", NULL, ss_damage, duration),
    SS_EMIT_F("per_second", NULL, ss_damage, per_second), SS_EMIT_F("life_s", NULL, ss_damage, life_s),
    SS_EMIT_F("life_h", NULL, ss_damage, life_h),     SS_EMIT_F("S_max", NULL, ss_damage, S_max),
    SS_EMIT_F("cycles", NULL, ss_damage, cycles)};
static const ss_emit_field count_fields[] = {SS_EMIT_G("full", NULL, SS_EMIT_NUM, total_get, 0, SS_EMIT_JSON),
                                          SS_EMIT_G("half", NULL, SS_EMIT_NUM, total_get, 1, SS_EMIT_JSON)};
static const ss_emit_field sn_fields[] = {
    SS_EMIT_F("k", NULL, ss_sn_curve, k), SS_EMIT_F("S_ref", NULL, ss_sn_curve, S_ref),
    SS_EMIT_F("N_ref", NULL, ss_sn_curve, N_ref), SS_EMIT_F("S_cut", NULL, ss_sn_curve, S_cut),
    SS_EMIT_F("stress_per_unit", NULL, ss_sn_curve, stress_per_unit)};

int ss_fmt_write_fatigue(FILE *f, int fmt, const ss_fmt_fatigue *x) {
  if (fmt == SS_FMT_CSV) {
    ss_emit_csv_header(f, ss_fmt_bin_fields, ss_fmt_bin_nfields, 1);
    fputc('\n', f);
    for (int i = 0; i < x->nbins; i++) {
      ss_emit_csv_row(f, ss_fmt_bin_fields, ss_fmt_bin_nfields, &i, x, 1);
      fputc('\n', f);
    }
    return ssi_done(f);
  }
  fputs("{\n  \"series\": ", f);
  ss_json_write_str(f, x->series);
  fputs(", \"unit\": ", f);
  ss_json_write_str(f, x->unit);
  fputs(", \"window\": ", f);
  ss_json_write_str(f, x->window);
  ss_fmt_json_member(f, "t0", x->t0);
  ss_fmt_json_member(f, "t1", x->t1);
  fprintf(f, ", \"periodic\": %s,\n  \"sn_curve\": ", x->periodic ? "true" : "false");
  ss_emit_json_obj(f, sn_fields, SSI_NF(sn_fields), x->sn, NULL);
  fputs(",\n  \"damage\": {", f);
  ss_emit_json(f, damage_fields, SSI_NF(damage_fields), x->d, NULL, ", ", 1);
  ss_emit_json(f, count_fields, SSI_NF(count_fields), x, NULL, ", ", 0);
  fputs("},\n  \"bins\": [", f);
  for (int i = 0; i < x->nbins; i++) {
    fprintf(f, "%s\n    ", i ? "," : "");
    ss_emit_json_obj(f, ss_fmt_bin_fields, ss_fmt_bin_nfields, &i, x);
  }
  fputs("\n  ],\n  \"cycles\": [", f);
  for (size_t i = 0; i < x->rf->n; i++) {
    fprintf(f, "%s[", i ? ", " : "");
    ss_json_write_num(f, x->rf->c[i].range);
    fputs(", ", f);
    ss_json_write_num(f, x->rf->c[i].mean);
    fputs(", ", f);
    ss_json_write_num(f, x->rf->c[i].count);
    fputc(']', f);
  }
  fputs("]\n}\n", f);
  return ssi_done(f);
}
