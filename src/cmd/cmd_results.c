/* The session's store of analysis results and written figures (cmd_results.h). */
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "cmd_journal.h"
#include "cmd_results.h"

#define CMD_RESULT_ADDR(k) &k,
static const cmd_result_kind *const kinds[] = {CMD_RESULT_KINDS(CMD_RESULT_ADDR) NULL};
#undef CMD_RESULT_ADDR

const cmd_result_kind *cmd_result_kind_at(size_t i) {
  return i < sizeof kinds / sizeof kinds[0] ? kinds[i] : NULL;
}

cmd_results *cmd_results_get(cmd_session *s) {
  if (!s->res) s->res = calloc(1, sizeof *s->res);
  return s->res;
}

static void result_free(cmd_result *r) {
  if (r->kind->free) r->kind->free(r->value);
  free(r->value);
  r->value = NULL;
}

void cmd_results_free(cmd_results *r) {
  if (!r) return;
  for (int i = 0; i < r->n; i++) result_free(&r->r[i]);
  free(r->r);
  for (int i = 0; i < r->nfig; i++) free(r->figs[i].preview), free(r->figs[i].caption);
  free(r);
}

static cmd_result *keep(cmd_session *s, const cmd_result_kind *k, const char *name, void *value,
                        int named) {
  cmd_results *res = cmd_results_get(s);
  void *v = res ? malloc(k->size) : NULL;
  if (!name) name = "";
  int at = -1, count = 0, first = -1;
  for (int i = 0; v && i < res->n; i++) {
    if (res->r[i].kind != k) continue;
    if (strcmp(res->r[i].name, name) == 0) at = i;
    if (res->r[i].named) continue; /* the user's: kept until dropped */
    if (first < 0) first = i;
    count++;
  }
  if (v && at < 0 && !named && count >= (k->max > 0 ? k->max : 1)) {
    result_free(&res->r[first]); /* the first kept of the kind goes */
    memmove(&res->r[first], &res->r[first + 1], sizeof res->r[0] * (size_t)(res->n - first - 1));
    res->n--;
  }
  if (v && at < 0 && res->n == res->cap) {
    int cap = res->cap ? 2 * res->cap : 16;
    cmd_result *nr = realloc(res->r, sizeof *nr * (size_t)cap);
    if (nr) res->r = nr, res->cap = cap;
    else free(v), v = NULL;
  }
  if (!v) {
    if (k->free) k->free(value);
    return NULL;
  }
  memcpy(v, value, k->size);
  cmd_result *r;
  if (at >= 0) {
    r = &res->r[at];
    result_free(r);
  } else {
    r = &res->r[res->n++];
    memset(r, 0, sizeof *r);
    r->kind = k;
    snprintf(r->name, sizeof r->name, "%s", name);
  }
  r->value = v;
  r->named |= named;
  r->serial = ++res->serial;
  return r;
}

cmd_result *cmd_result_keep(cmd_session *s, const cmd_result_kind *k, const char *name,
                            void *value) {
  return keep(s, k, name, value, 0);
}

cmd_result *cmd_result_keep_named(cmd_session *s, const cmd_result_kind *k, const char *name,
                                  void *value) {
  return keep(s, k, name, value, 1);
}

void cmd_result_drop(cmd_session *s, const cmd_result *r) {
  cmd_results *res = s->res;
  if (!res || r < res->r || r >= res->r + res->n) return;
  int i = (int)(r - res->r);
  result_free(&res->r[i]);
  memmove(&res->r[i], &res->r[i + 1], sizeof res->r[0] * (size_t)(res->n - i - 1));
  res->n--;
}

void cmd_headline_add(cmd_headline *h, const char *name, const char *unit, double v) {
  if (h->n >= CMD_HEADLINE_MAX) return;
  snprintf(h->row[h->n].name, sizeof h->row[h->n].name, "%s", name);
  snprintf(h->row[h->n].unit, sizeof h->row[h->n].unit, "%s", unit ? unit : "");
  h->row[h->n].v = v;
  h->n++;
}

void cmd_headline_range(cmd_headline *h, const char *name, const char *unit, double lo,
                        double hi) {
  char nm[48];
  snprintf(nm, sizeof nm, "%s max", name);
  cmd_headline_add(h, nm, unit, hi);
  snprintf(nm, sizeof nm, "%s min", name);
  cmd_headline_add(h, nm, unit, lo);
}

void cmd_headline_multipliers(cmd_headline *h, const ss_orbit *o) {
  cmd_headline_add(h, "largest free |multiplier|", "", o->mu_max);
  int k = 0;
  for (int i = 0; i < o->nmult && k < 4; i++)
    if (o->mult_kind[i] != SS_MULT_LOCKED && o->mult_kind[i] != SS_MULT_FLOW) {
      char nm[48];
      snprintf(nm, sizeof nm, "|multiplier %d|", ++k);
      cmd_headline_add(h, nm, "", o->mult_abs[i]);
    }
}

const cmd_result *cmd_result_next(const cmd_session *s, const cmd_result_kind *k,
                                  const cmd_result *prev) {
  const cmd_results *res = s->res;
  if (!res) return NULL;
  for (int i = prev ? (int)(prev - res->r) + 1 : 0; i < res->n; i++)
    if (res->r[i].kind == k) return &res->r[i];
  return NULL;
}

const cmd_result *cmd_result_last(const cmd_session *s, const cmd_result_kind *k) {
  const cmd_result *best = NULL;
  for (const cmd_result *r = NULL; (r = cmd_result_next(s, k, r));)
    if (!best || r->serial > best->serial) best = r;
  return best;
}

void *cmd_result_value(const cmd_session *s, const cmd_result_kind *k) {
  const cmd_result *r = cmd_result_last(s, k);
  return r ? r->value : NULL;
}

const cmd_result *cmd_result_named(const cmd_session *s, const cmd_result_kind *k,
                                   const char *name) {
  for (const cmd_result *r = NULL; (r = cmd_result_next(s, k, r));)
    if (strcmp(r->name, name) == 0) return r;
  return NULL;
}

void cmd_result_slot(const cmd_result *r, char *buf, size_t size) {
  /* a named result's slot is "cycle:NAME": outside the journal's bounded
   * families ("cycle "), so that every named one is replayed until dropped */
  if (r->named) snprintf(buf, size, "%s:%s", r->kind->name, r->name);
  else if (r->kind->max > 1) snprintf(buf, size, "%s %s", r->kind->name, r->name);
  else snprintf(buf, size, "%s", r->kind->name);
}

long cmd_result_remember(cmd_session *s, const cmd_result *r, int argc, char **argv,
                         const char *const *from) {
  /* on a description save replays its parameters and last run (its named
   * results by cmd_drive_named.c): an entry would replay the command on
   * whatever drive is loaded when save runs */
  if (s->drv) return 0;
  char slot[96], words[CMD_LINE_MAX];
  cmd_result_slot(r, slot, sizeof slot);
  int partial = r->kind->save ? r->kind->save(r->value, words, sizeof words) : 0;
  if (partial <= 0) {
    long id = cmd_journal_record(s, slot, NULL, argc, argv, from);
    if (partial < 0)
      cmd_journal_note(s, id, "the %s is partial and cannot be replayed as it was computed",
                       r->kind->name);
    return id;
  }
  /* the command with the kind's words after it, replacing the same option
   * given before (a partial replay interrupted again) */
  char *av[CMD_ARGS_MAX + 1], *wv[8];
  int nw = 0;
  for (char *t = strtok(words, " "); t && nw < 8; t = strtok(NULL, " ")) wv[nw++] = t;
  int n = 0;
  for (int i = 0; i < argc && n < CMD_ARGS_MAX - nw; i++) {
    if (nw && strcmp(argv[i], wv[0]) == 0 && i + 1 < argc) {
      i++; /* the option and its value */
      continue;
    }
    av[n++] = argv[i];
  }
  for (int i = 0; i < nw; i++) av[n++] = wv[i];
  av[n] = NULL;
  return cmd_journal_record(s, slot, NULL, n, av, from);
}

long cmd_result_remember_stopped(cmd_session *s, const cmd_result *r, int argc, char **argv,
                                 const char *const *from) {
  if (r->kind->save) return cmd_result_remember(s, r, argc, argv, from);
  char slot[96];
  cmd_result_slot(r, slot, sizeof slot);
  long id = cmd_journal_record(s, slot, NULL, argc, argv, from);
  cmd_journal_note(s, id, "it was interrupted, and a replay would compute the whole %s",
                   r->kind->name);
  return id;
}

void cmd_results_add_figure(cmd_session *s, const char *path, const char *kind,
                            const char *caption) {
  cmd_results_add_figure_preview(s, path, kind, caption, NULL, 0);
}

void cmd_results_add_figure_preview(cmd_session *s, const char *path, const char *kind,
                                    const char *caption, unsigned char *png, size_t len) {
  cmd_results *r = cmd_results_get(s);
  char *cap = r ? strdup(caption) : NULL;
  if (!cap) {
    free(png);
    return;
  }
  int i;
  for (i = 0; i < r->nfig; i++)
    if (strcmp(r->figs[i].path, path) == 0) break;
  if (i == r->nfig) {
    if (r->nfig == CMD_RES_FIGS) {
      free(r->figs[0].preview), free(r->figs[0].caption);
      memmove(&r->figs[0], &r->figs[1], sizeof r->figs[0] * (CMD_RES_FIGS - 1));
      i = CMD_RES_FIGS - 1;
    } else {
      r->nfig++;
    }
  } else {
    free(r->figs[i].preview), free(r->figs[i].caption);
  }
  r->figs[i].preview = png;
  r->figs[i].preview_len = png ? len : 0;
  snprintf(r->figs[i].path, sizeof r->figs[i].path, "%s", path);
  snprintf(r->figs[i].kind, sizeof r->figs[i].kind, "%s", kind);
  r->figs[i].caption = cap;
}
