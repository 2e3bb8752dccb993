/* The results journal and the replay script that `save` writes (cmd_journal.h). */
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cmd.h"
#include "cmd_journal.h"
#include "cmd_drive.h"
#include "cmd_results.h"

typedef struct jentry {
  long id;         /* 1, 2, ... in the order the commands ran */
  ss_params p;     /* the parameters it ran with */
  char *line;      /* the command, quoted back (cmd_quote_args); owned */
  char note[240];  /* non-empty: not replayable, and why */
  long *deps;      /* ids of the entries whose results it used; owned */
  int ndeps;
} jentry;

typedef struct jslot {
  char *name; /* "run", "cycle M0=15300", "figure a.png"; owned */
  long id;    /* the entry holding it */
  int weak;   /* 1: kept for the commands that use it (a report lists every
                 figure), not replayed for itself */
} jslot;

/* A named result dropped while the entry that made it is still needed (by
 * the entries made from it): save replays it, then `drop NAME` after the
 * last of them, so that the replayed session holds what this one does. */
typedef struct jdrop {
  long id;       /* the entry that made it */
  char name[64];
} jdrop;

struct cmd_journal {
  jentry *e; /* in id order */
  int n, cap;
  jslot *slot;
  int nslot, slotcap;
  long last_id;
  jdrop *drop;
  int ndrop, dropcap;
};

/* Families of slots with a bound on their number: beyond `max` the least
 * recently made becomes weak, beyond `max + weak` it goes. */
static const struct {
  const char *prefix;
  int max, weak;
} bounded[] = {{"figure ", CMD_JOURNAL_FIGURES, CMD_RES_FIGS - CMD_JOURNAL_FIGURES},
               {"file ", CMD_JOURNAL_FILES, 0},
               {"cycle ", CMD_RES_CYCLES, 0}};

static struct cmd_journal *journal(cmd_session *s) {
  if (!s->journal) s->journal = calloc(1, sizeof *s->journal);
  return s->journal;
}

static void entry_free(jentry *e) {
  free(e->line);
  free(e->deps);
}

void cmd_journal_free(struct cmd_journal *j) {
  if (!j) return;
  for (int i = 0; i < j->n; i++) entry_free(&j->e[i]);
  for (int i = 0; i < j->nslot; i++) free(j->slot[i].name);
  free(j->e);
  free(j->slot);
  free(j->drop);
  free(j);
}

static int entry_index(const struct cmd_journal *j, long id) {
  int lo = 0, hi = j->n - 1;
  while (lo <= hi) {
    int mid = (lo + hi) / 2;
    if (j->e[mid].id == id) return mid;
    if (j->e[mid].id < id) lo = mid + 1;
    else hi = mid - 1;
  }
  return -1;
}

static void drop_slot(struct cmd_journal *j, int k) {
  free(j->slot[k].name);
  memmove(&j->slot[k], &j->slot[k + 1], sizeof j->slot[0] * (size_t)(j->nslot - k - 1));
  j->nslot--;
}

/* The slot of the family (prefix) with the given strength made least
 * recently, -1 when there are fewer than `max`. */
static int oldest_beyond(const struct cmd_journal *j, const char *prefix, int weak, int max) {
  size_t l = strlen(prefix);
  int count = 0, oldest = -1;
  for (int k = 0; k < j->nslot; k++)
    if (j->slot[k].weak == weak && strncmp(j->slot[k].name, prefix, l) == 0) {
      count++;
      if (oldest < 0 || j->slot[k].id < j->slot[oldest].id) oldest = k;
    }
  return count >= max ? oldest : -1;
}

/* Gives slot `name` to entry id; beyond a family's bound the slot of that
 * family made least recently becomes weak or goes. */
static void take_slot(struct cmd_journal *j, const char *name, long id) {
  for (int k = 0; k < j->nslot; k++)
    if (strcmp(j->slot[k].name, name) == 0) {
      j->slot[k].id = id;
      j->slot[k].weak = 0;
      return;
    }
  for (size_t f = 0; f < sizeof bounded / sizeof bounded[0]; f++) {
    if (strncmp(name, bounded[f].prefix, strlen(bounded[f].prefix)) != 0) continue;
    int k = oldest_beyond(j, bounded[f].prefix, 0, bounded[f].max);
    if (k < 0) break;
    j->slot[k].weak = 1;
    k = oldest_beyond(j, bounded[f].prefix, 1, bounded[f].weak + 1);
    if (k >= 0) drop_slot(j, k);
  }
  if (j->nslot == j->slotcap) {
    int cap = j->slotcap ? 2 * j->slotcap : 16;
    jslot *ns = realloc(j->slot, sizeof *ns * (size_t)cap);
    if (!ns) return;
    j->slot = ns, j->slotcap = cap;
  }
  char *c = strdup(name);
  if (!c) return;
  j->slot[j->nslot].name = c;
  j->slot[j->nslot].id = id;
  j->slot[j->nslot].weak = 0;
  j->nslot++;
}

/* need[i] = 1 for the entries save writes: the live ones (holding a slot;
 * a weak one too when `weak`) and, transitively, the ones they were made
 * from.  Deps have smaller ids, so one pass from the newest entry down finds
 * them all. */
static void mark_needed(const struct cmd_journal *j, char *need, int weak) {
  memset(need, 0, (size_t)j->n);
  for (int k = 0; k < j->nslot; k++) {
    int i = weak || !j->slot[k].weak ? entry_index(j, j->slot[k].id) : -1;
    if (i >= 0) need[i] = 1;
  }
  for (int i = j->n - 1; i >= 0; i--) {
    if (!need[i]) continue;
    for (int d = 0; d < j->e[i].ndeps; d++) {
      int k = entry_index(j, j->e[i].deps[d]);
      if (k >= 0) need[k] = 1;
    }
  }
}

/* Forgets the entries that neither save nor a later command can need. */
static void collect(struct cmd_journal *j) {
  if (j->n == 0) return;
  char *need = malloc((size_t)j->n);
  if (!need) return;
  mark_needed(j, need, 1);
  int m = 0;
  for (int i = 0; i < j->n; i++) {
    if (need[i]) j->e[m++] = j->e[i];
    else entry_free(&j->e[i]);
  }
  j->n = m;
  free(need);
  m = 0; /* the drops of entries forgotten go with them */
  for (int k = 0; k < j->ndrop; k++)
    if (entry_index(j, j->drop[k].id) >= 0) j->drop[m++] = j->drop[k];
  j->ndrop = m;
}

/* Appends to deps (without repeats) the holders of the slots in `from`. */
static int add_deps(const struct cmd_journal *j, const char *const *from, long *deps, int n) {
  for (; from && *from; from++) {
    const char *f = *from;
    size_t l = strlen(f);
    int all = l > 0 && f[l - 1] == '*';
    for (int k = 0; k < j->nslot; k++) {
      const char *name = j->slot[k].name;
      if (all ? strncmp(name, f, l - 1) != 0 : strcmp(name, f) != 0) continue;
      int dup = 0;
      for (int d = 0; d < n; d++) dup |= deps[d] == j->slot[k].id;
      if (!dup) deps[n++] = j->slot[k].id;
    }
  }
  return n;
}

/* The FILE.csv / FILE.json of a `to FILE` clause in argv, or NULL. */
static const char *to_file(int argc, char **argv) {
  for (int i = argc - 2; i >= 1; i--) {
    if (strcmp(argv[i], "to") != 0) continue;
    const char *dot = strrchr(argv[i + 1], '.');
    if (dot && (strcasecmp(dot, ".csv") == 0 || strcasecmp(dot, ".json") == 0)) return argv[i + 1];
  }
  return NULL;
}

static int is_figure(const char *path) {
  const char *dot = strrchr(path, '.');
  return dot && (strcasecmp(dot, ".png") == 0 || strcasecmp(dot, ".svg") == 0 ||
                 strcasecmp(dot, ".pdf") == 0);
}

long cmd_journal_record(cmd_session *s, const char *slot, const char *file, int argc, char **argv,
                        const char *const *from) {
  struct cmd_journal *j = journal(s);
  if (!j) return 0;
  if (j->n == j->cap) {
    int cap = j->cap ? 2 * j->cap : 16;
    jentry *ne = realloc(j->e, sizeof *ne * (size_t)cap);
    if (!ne) return 0;
    j->e = ne, j->cap = cap;
  }
  jentry *e = &j->e[j->n];
  memset(e, 0, sizeof *e);
  e->line = cmd_quote_args(argc, argv);
  e->deps = malloc(sizeof *e->deps * (size_t)(j->nslot ? j->nslot : 1));
  if (!e->line || !e->deps) {
    entry_free(e);
    return 0;
  }
  e->ndeps = add_deps(j, from, e->deps, 0);
  e->id = ++j->last_id;
  e->p = s->p;
  long id = e->id;
  j->n++;
  if (slot) take_slot(j, slot, id);
  if (!file) file = to_file(argc, argv);
  if (file) {
    size_t l = strlen(file) + 8;
    char *name = malloc(l);
    if (name) {
      snprintf(name, l, "%s %s", is_figure(file) ? "figure" : "file", file);
      take_slot(j, name, id);
      free(name);
    }
  }
  collect(j);
  return id;
}

void cmd_journal_take(cmd_session *s, const char *slot, long id) {
  struct cmd_journal *j = s->journal;
  if (j && id > 0) take_slot(j, slot, id);
}

void cmd_journal_release(cmd_session *s, const char *slot) {
  struct cmd_journal *j = s->journal;
  for (int k = 0; j && k < j->nslot; k++)
    if (strcmp(j->slot[k].name, slot) == 0) {
      const char *colon = strchr(slot, ':'); /* a named result's slot, "run:soft" */
      if (colon && j->ndrop == j->dropcap) {
        int cap = j->dropcap ? 2 * j->dropcap : 8;
        jdrop *nd = realloc(j->drop, sizeof *nd * (size_t)cap);
        if (nd) j->drop = nd, j->dropcap = cap;
      }
      if (colon && j->ndrop < j->dropcap) {
        j->drop[j->ndrop].id = j->slot[k].id;
        snprintf(j->drop[j->ndrop].name, sizeof j->drop[j->ndrop].name, "%s", colon + 1);
        j->ndrop++;
      }
      drop_slot(j, k);
      collect(j);
      return;
    }
}

void cmd_journal_note(cmd_session *s, long id, const char *fmt, ...) {
  int i = s->journal ? entry_index(s->journal, id) : -1;
  if (i < 0) return;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(s->journal->e[i].note, sizeof s->journal->e[i].note, fmt, ap);
  va_end(ap);
}

/* The command families' own calls (cmd.h): a result of the slot's name, the
 * file of `to FILE`.  A report is written from every result of the session,
 * so it is made from all that are live. */
void cmd_remember(cmd_session *s, const char *slot, int argc, char **argv) {
  static const char *const all[] = {"*", NULL};
  cmd_journal_record(s, slot, NULL, argc, argv, strcmp(slot, "report") == 0 ? all : NULL);
}

/* ---- The replay script -------------------------------------------------------- */

static void write_drive_results(FILE *f, const cmd_session *s);

enum { SEL_TREATMENT, SEL_SOLVER, SEL_OTHER, SEL_ALL };

static int selected(const ss_param_info *pi, int sel) {
  int treat = strcmp(pi->name, "friction") == 0, solver = strcmp(pi->group, "solver") == 0;
  switch (sel) {
  case SEL_TREATMENT: return treat;
  case SEL_SOLVER: return solver;
  case SEL_OTHER: return !treat && !solver;
  default: return 1;
  }
}

/* Writes `set` lines (four pairs a line) for the selected parameters whose
 * value in p differs from `from` (every selected one when from is NULL). */
static void write_sets(FILE *f, const ss_params *p, const ss_params *from, int sel) {
  char line[CMD_LINE_MAX], v[64];
  int n = 0;
  line[0] = '\0';
  for (size_t i = 0; i < ss_param_count(); i++) {
    const ss_param_info *pi = ss_param_at(i);
    if (!selected(pi, sel)) continue;
    double x = ss_param_get(p, pi);
    int table = strcmp(pi->name, "law") == 0 && (int)x == SS_LAW_TABLE;
    if (from) {
      double y = ss_param_get(from, pi);
      int same = (isnan(x) && isnan(y)) || (x == y && signbit(x) == signbit(y));
      if (same && table) same = memcmp(&p->table, &from->table, sizeof p->table) == 0;
      if (same) continue;
    }
    if (table) { /* the curve is read again from its file, checked (cmd_friction.c) */
      char tl[CMD_LINE_MAX];
      cmd_friction_table_line(&p->table, tl, sizeof tl);
      fprintf(f, "%s\n", tl);
      continue;
    }
    ss_param_format(pi, x, v, sizeof v);
    if (n == 0) strcpy(line, "set");
    strcat(line, " ");
    strcat(line, pi->name);
    strcat(line, " ");
    cmd_quote(v, line, sizeof line);
    if (++n == 4) {
      fprintf(f, "%s\n", line);
      n = 0;
    }
  }
  if (n) fprintf(f, "%s\n", line);
}

/* The settings before entry k (k == n: the session's current parameters). */
static void write_params(FILE *f, const ss_params *p, ss_params *cur, int first, int last) {
  if (first) {
    ss_params def;
    ss_params_default(&def);
    fprintf(f, "# friction treatment and solver settings\n");
    write_sets(f, p, NULL, SEL_TREATMENT);
    write_sets(f, p, NULL, SEL_SOLVER);
    fprintf(f, "# parameters changed from their defaults\n");
    write_sets(f, p, &def, SEL_OTHER);
  } else {
    if (last && memcmp(p, cur, sizeof *cur) != 0) fprintf(f, "# parameters changed after that\n");
    write_sets(f, p, cur, SEL_ALL);
  }
  *cur = *p;
}

/* Why entry i is not replayed ("" when it is): its own note, or an entry it
 * was made from that is not replayed.  why[] holds the answers of the
 * entries before it. */
static const char *why_not(const struct cmd_journal *j, int i, const char **why, char *buf,
                           size_t size) {
  const jentry *e = &j->e[i];
  if (e->note[0]) return e->note;
  for (int d = 0; d < e->ndeps; d++) {
    int k = entry_index(j, e->deps[d]);
    if (k >= 0 && why[k][0]) {
      snprintf(buf, size, "it uses the result of '%s', which is not replayed", j->e[k].line);
      return buf;
    }
  }
  return "";
}

/* After entry i: `drop NAME` for each named result dropped whose maker was
 * replayed and of which entry i is the last replayed use (or the maker). */
static void write_drops(FILE *f, const struct cmd_journal *j, const char *need, const char **why,
                        int i) {
  for (int k = 0; k < j->ndrop; k++) {
    int h = entry_index(j, j->drop[k].id), last = h;
    if (h < 0 || h > i || !need[h] || why[h][0]) continue;
    for (int m = h + 1; m < j->n; m++)
      for (int d = 0; need[m] && d < j->e[m].ndeps; d++)
        if (j->e[m].deps[d] == j->drop[k].id) last = m;
    if (last == i) fprintf(f, "drop %s\n", j->drop[k].name);
  }
}

int cmd_journal_write(FILE *f, void *session) {
  cmd_session *s = session;
  struct cmd_journal *j = s->journal;
  int n = j ? j->n : 0;
  char *need = n ? malloc((size_t)n) : NULL;
  const char **why = n ? calloc((size_t)n, sizeof *why) : NULL;
  char (*buf)[320] = n ? malloc(sizeof *buf * (size_t)n) : NULL;
  if (n && (!need || !why || !buf)) {
    free(need), free(why), free(buf);
    return -1;
  }
  if (n) mark_needed(j, need, 0);
  fprintf(f, "# stickslip %s session written by save; replay: stickslip FILE, or load FILE\n",
          SS_VERSION);
  fprintf(f, "reset\n");
  if (cmd_drive_results_named(s)) {
    write_drive_results(f, s);
    fprintf(f, "drive load paper\n");
  }
  ss_params cur;
  int first = 1;
  for (int i = 0; i <= n; i++) {
    if (i < n && !need[i]) {
      why[i] = "";
      continue;
    }
    write_params(f, i < n ? &j->e[i].p : &s->p, &cur, first, i == n);
    first = 0;
    if (i == n) break;
    const jentry *e = &j->e[i];
    why[i] = why_not(j, i, why, buf[i], sizeof buf[i]);
    if (why[i][0]) {
      fprintf(f, "# %s   (not replayed: %s)\n", e->line, why[i]);
      continue;
    }
    fprintf(f, "%s\n", e->line);
    write_drops(f, j, need, why, i);
  }
  free(need), free(why), free(buf);
  return ferror(f) ? -1 : 0;
}

/* ---- save on a drive description ------------------------------------------------ */

/* `set A X B Y ...` lines (at most four pairs each) of the parameters of `to`
 * that differ from `from`. */
static void write_drive_sets(FILE *f, const ss_drive *from, const ss_drive *to) {
  ss_sbuf sb = SS_SBUF_INIT;
  cmd_drive_diff(from, to, &sb, "\n", " ");
  const char *t = ss_sb_str(&sb);
  int n = 0;
  while (*t) {
    const char *e = strchr(t, '\n');
    size_t len = e ? (size_t)(e - t) : strlen(t);
    fprintf(f, "%s%.*s", n == 0 ? "set " : " ", (int)len, t);
    if (++n == 4) fputc('\n', f), n = 0;
    t += len + (e != NULL);
  }
  if (n) fputc('\n', f);
  ss_sb_free(&sb);
}

void cmd_journal_settings(FILE *f, const ss_params *p) {
  write_sets(f, p, NULL, SEL_TREATMENT);
  write_sets(f, p, NULL, SEL_SOLVER);
}

void cmd_journal_drive_sets(FILE *f, const ss_drive *from, const ss_drive *to) {
  write_drive_sets(f, from, to);
}

/* The named results of drive descriptions, each after the lines that load
 * its drive and set what it was computed with (cmd_drive_named.c). */
static void write_drive_results(FILE *f, const cmd_session *s) {
  int first = 1;
  for (int i = 0; s->res && i < s->res->n; i++) {
    const cmd_result *r = &s->res->r[i];
    const char *text = r->named ? cmd_drive_result_replay(r) : NULL;
    if (!text) continue;
    if (first)
      fprintf(f, "# the results named on drive descriptions, each with the drive it was "
                 "computed on\n");
    first = 0;
    fputs(text, f);
  }
}

int cmd_journal_write_drive(FILE *f, void *session) {
  cmd_session *s = session;
  const ss_run *r = cmd_drive_last_run(s);
  const ss_drive *d = cmd_drive_desc(s), *loaded = cmd_drive_loaded(s);
  fprintf(f, "# stickslip %s session written by save; replay: stickslip FILE, or load FILE\n",
          SS_VERSION);
  fprintf(f, "# the session's drive is the description %s: its parameters and its last run "
          "are\n# replayed (the figures and the results on the paper's drive are not)\n",
          d->name);
  fprintf(f, "reset\n");
  write_drive_results(f, s);
  ss_params cur;
  write_params(f, r ? &r->p : &s->p, &cur, 1, 0);
  char q[CMD_LINE_MAX] = "drive load ";
  cmd_quote(cmd_drive_replay(s), q, sizeof q);
  fprintf(f, "%s\n", q);
  if (r) {
    write_drive_sets(f, loaded, cmd_drive_run_desc(s));
    char a[32];
    fprintf(f, "run %s\n", ss_format_double(r->t_req, a, sizeof a));
    if (memcmp(cmd_drive_run_desc(s), d, sizeof *d) != 0 || memcmp(&s->p, &cur, sizeof cur) != 0)
      fprintf(f, "# parameters changed after that\n");
    write_drive_sets(f, cmd_drive_run_desc(s), d);
  } else {
    write_drive_sets(f, loaded, d);
  }
  write_sets(f, &s->p, &cur, SEL_ALL);
  return ferror(f) ? -1 : 0;
}
