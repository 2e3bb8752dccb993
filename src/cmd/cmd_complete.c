/* Completion candidates from each command's own table (cmd_def.syntax, see
 * cmd.h), or from its argument kind for the commands without one.  The
 * readline prompt (src/cli/cli_repl.c) filters them by what is typed. */
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "cmd_results.h"
#include "stickslip/branch.h"
#include "stickslip/orbit.h"

typedef void (*add_fn)(void *ctx, const char *word);

static const cmd_session *cur;

void cmd_complete_session(const cmd_session *s) { cur = s; }

/* The parameters: the loaded description's and the solver's, or the
 * paper's table. */
static void add_params(add_fn add, void *ctx) {
  int drive = cur && cmd_drive_param_names(cur, add, ctx);
  for (size_t i = 0; i < ss_param_count(); i++)
    if (!drive || strcmp(ss_param_at(i)->group, "solver") == 0 ||
        strcmp(ss_param_at(i)->name, "friction") == 0 || strcmp(ss_param_at(i)->name, "eps") == 0)
      add(ctx, ss_param_at(i)->name);
}
/* The parameters steady states can be continued in (branch). */
static void add_branch_params(add_fn add, void *ctx) {
  for (size_t i = 0; i < ss_param_count(); i++)
    if (ss_branch_param_ok(ss_param_at(i), NULL) == SS_OK) add(ctx, ss_param_at(i)->name);
}
static void add_series(add_fn add, void *ctx, int torque_only) {
  if (cur && cmd_drive_series_names(cur, torque_only, add, ctx)) return;
  for (size_t i = 0; i < ss_series_count(); i++) {
    const ss_series_info *si = ss_series_at(i);
    if (!torque_only || strcmp(si->unit, "Nm") == 0) add(ctx, si->name);
  }
}
/* A basin's start coordinates: a description's inertias' rates and its
 * elastic links' twists (the names basin takes there), else the paper's. */
static void add_coords(add_fn add, void *ctx, const char *const *choices) {
  ss_quantity *q = cur && cur->drv ? calloc(SS_ORBIT_QTY_MAX, sizeof *q) : NULL;
  if (!q) {
    for (const char *const *c = choices; c && *c; c++) add(ctx, *c);
    return;
  }
  int n = cmd_drive_quantities(cur, q, SS_ORBIT_QTY_MAX);
  for (int k = 0; k < n; k++)
    if (q[k].kind == SS_QTY_RATE || q[k].kind == SS_QTY_TWIST) add(ctx, q[k].name);
  free(q);
}
/* The names of the results kept with `as NAME` (show results lists them). */
static void add_results(add_fn add, void *ctx) {
  const cmd_results *res = cur ? cur->res : NULL;
  for (int i = 0; res && i < res->n; i++)
    if (res->r[i].named) add(ctx, res->r[i].name);
}
static void add_commands(add_fn add, void *ctx) {
  const cmd_def *d;
  for (size_t i = 0; (d = cmd_at(i)); i++) add(ctx, d->name);
}

/* Word k (0-based) of a space-separated list into buf; 0 when past the end. */
static int word_at(const char *list, int k, char *buf, size_t size) {
  const char *p = list ? list : "";
  for (;;) {
    while (*p == ' ') p++;
    if (!*p) return 0;
    size_t n = strcspn(p, " ");
    if (k-- == 0) {
      if (n >= size) n = size - 1;
      memcpy(buf, p, n);
      buf[n] = 0;
      return 1;
    }
    p += n;
  }
}

static int repeated(const char *kind) {
  size_t n = strlen(kind);
  return n > 3 && strcmp(kind + n - 3, "...") == 0;
}

/* Candidates of one kind of word; returns 1 for a file name. */
static int add_kind(const char *kind, const char *const *choices, add_fn add, void *ctx) {
  char k[32];
  snprintf(k, sizeof k, "%s", kind);
  if (repeated(k)) k[strlen(k) - 3] = 0;
  if (k[0] == '=') add(ctx, k + 1);
  else if (!strcmp(k, "param")) add_params(add, ctx);
  else if (!strcmp(k, "bparam")) add_branch_params(add, ctx);
  else if (!strcmp(k, "series")) add_series(add, ctx, 0);
  else if (!strcmp(k, "torque")) add_series(add, ctx, 1);
  else if (!strcmp(k, "coord")) add_coords(add, ctx, choices);
  else if (!strcmp(k, "result")) add_results(add, ctx);
  else if (!strcmp(k, "choice") && choices)
    for (const char *const *c = choices; *c; c++) add(ctx, *c);
  else if (!strcmp(k, "file")) return 1;
  return 0; /* num, text: nothing to offer */
}

static const cmd_opt *find_opt(const cmd_opt *opts, const char *w) {
  for (const cmd_opt *o = opts; o && o->name; o++)
    if (!strcmp(o->name, w)) return o;
  return NULL;
}

#define MAX_OPTS 32

/* Follows syntax sy over words argv[first..argc-1] and offers what may come
 * at argv[argc]. */
static int complete_syntax(const cmd_syntax *sy, int first, int argc, char **argv, add_fn add,
                           void *ctx) {
  char kind[32];
  int pi = 0;         /* index of the next positional kind in sy->pos */
  int optional = 0;   /* past "[" */
  int used[MAX_OPTS] = {0};
  int nopt = 0;
  while (sy->opts && sy->opts[nopt].name && nopt < MAX_OPTS) nopt++;
  for (int i = first; i < argc; i++) {
    const char *w = argv[i];
    int have = word_at(sy->pos, pi, kind, sizeof kind);
    if (have && !strcmp(kind, "[")) {
      optional = 1;
      pi++;
      have = word_at(sy->pos, pi, kind, sizeof kind);
    }
    /* An option word, where options may come. */
    const cmd_opt *o = (!have || optional || repeated(kind)) ? find_opt(sy->opts, w) : NULL;
    if (o) {
      used[o - sy->opts] = 1;
      char a[32];
      int na = 0;
      while (word_at(o->args, na, a, sizeof a)) na++;
      for (int k = 0; k < na; k++) {
        word_at(o->args, k, a, sizeof a);
        if (repeated(a)) {
          /* several values, up to the next option word */
          int j = i + 1;
          while (j < argc && !find_opt(sy->opts, argv[j])) j++;
          if (j == argc) { /* completing inside the list */
            int f = add_kind(a, o->choices, add, ctx);
            if (j > i + 1)
              for (int q = 0; q < nopt; q++)
                if (!used[q]) add(ctx, sy->opts[q].name);
            return f;
          }
          i = j - 1;
        } else if (++i == argc) {
          return add_kind(a, o->choices, add, ctx);
        }
      }
      continue;
    }
    if (!have) continue; /* a stray word: the command will say so */
    if (repeated(kind)) {
      /* the word after a repeated kind may be the next positional literal */
      char next[32];
      if (word_at(sy->pos, pi + 1, next, sizeof next) && next[0] == '=' && !strcmp(next + 1, w))
        pi += 2;
      continue;
    }
    pi++;
  }
  /* The word at argc. */
  int files = 0, offered_opts = 0;
  for (;;) {
    if (!word_at(sy->pos, pi, kind, sizeof kind)) {
      if (!offered_opts)
        for (int q = 0; q < nopt; q++)
          if (!used[q]) add(ctx, sy->opts[q].name);
      return files;
    }
    if (!strcmp(kind, "[")) {
      optional = 1;
      pi++;
      continue;
    }
    if (optional && !offered_opts) {
      for (int q = 0; q < nopt; q++)
        if (!used[q]) add(ctx, sy->opts[q].name);
      offered_opts = 1;
    }
    files |= add_kind(kind, sy->choices, add, ctx);
    if (!repeated(kind)) return files;
    pi++; /* after a repeated kind, what follows it may come too */
  }
}

int cmd_complete(int argc, char **argv, add_fn add, void *ctx) {
  if (argc == 0) {
    add_commands(add, ctx);
    return 0;
  }
  int amb;
  const cmd_def *d = cmd_lookup(argv[0], &amb, NULL, 0);
  if (!d) return 0;
  /* `... of NAME...` (plot, export): the named results, then `to` */
  for (int i = argc - 1; i >= 1 && strcmp(argv[i], "to") != 0; i--)
    if (strcmp(argv[i], "of") == 0) {
      add_results(add, ctx);
      if (i < argc - 1) add(ctx, "to");
      return 0;
    }
  if (d->syntax) {
    const cmd_syntax *sy = d->syntax;
    if (sy->sub) {
      if (argc == 1) {
        for (; sy->pos; sy++) add(ctx, sy->sub);
        return 0;
      }
      /* the exact name, else a unique prefix (as the command takes it) */
      const cmd_syntax *hit = NULL;
      int nhit = 0;
      size_t l = strlen(argv[1]);
      for (; sy->pos; sy++) {
        if (!strcmp(sy->sub, argv[1])) {
          hit = sy, nhit = 1;
          break;
        }
        if (l && !strncmp(sy->sub, argv[1], l)) hit = sy, nhit++;
      }
      if (nhit != 1) return 0;
      return complete_syntax(hit, 2, argc, argv, add, ctx);
    }
    return complete_syntax(sy, 1, argc, argv, add, ctx);
  }
  int argi = argc;
  if (argi == 1 && d->subcommands)
    for (const char *const *sc = d->subcommands; *sc; sc++) add(ctx, *sc);
  switch (d->arg_kind) {
  case CMD_ARG_PARAM:
    /* show series NAME, show params GROUP; otherwise parameter names */
    if (argi >= 2 && strcmp(argv[1], "series") == 0) {
      add_series(add, ctx, 0);
    } else if (argi == 2 && strcmp(argv[1], "params") == 0) {
      for (size_t i = 0; i < ss_param_count(); i++) add(ctx, ss_param_at(i)->group);
    } else if (!(argi >= 2 && (strcmp(argv[1], "params") == 0 || strcmp(argv[1], "run") == 0))) {
      add_params(add, ctx);
    }
    return 0;
  case CMD_ARG_PARAM_VALUE:
    /* set friction LAW: a table's file, a law's presets (cmd_friction.c) */
    if (argi >= 3 && strcmp(argv[argi - 2], "friction") == 0 && ss_law_find(argv[argi - 1])) {
      const ss_law *law = ss_law_find(argv[argi - 1]);
      if (strcmp(law->name, "table") == 0) return 1;
      for (const ss_law_preset *q = law->presets; q && q->name; q++) add(ctx, q->name);
      add_params(add, ctx);
      return 0;
    }
    if (argi % 2 == 1) {
      add_params(add, ctx);
      for (size_t i = 0; cmd_setting_at(i); i++) add(ctx, cmd_setting_at(i)->name);
    } else {
      const cmd_setting *st = cmd_setting_find(argv[argi - 1]);
      for (const char *const *ch = st ? st->choices : NULL; ch && *ch; ch++) add(ctx, *ch);
      const ss_param_info *pi = ss_param_find(argv[argi - 1]);
      if (pi && (pi->flags & SS_PF_ENUM))
        for (const char *const *ch = pi->choices; *ch; ch++) add(ctx, *ch);
      if (pi && strcmp(pi->name, "friction") == 0)
        for (unsigned long i = 0; ss_law_at(i); i++) add(ctx, ss_law_at(i)->name);
      if (pi && (pi->flags & SS_PF_ROLLING)) add(ctx, "rolling");
    }
    return 0;
  case CMD_ARG_SERIES:
    add_series(add, ctx, 0);
    return 0;
  case CMD_ARG_FILE:
    return 1;
  case CMD_ARG_FILE_SERIES:
    if (argi == 1) return 1;
    add_series(add, ctx, 0);
    return 0;
  case CMD_ARG_COMMAND:
    if (argi == 1) {
      add_commands(add, ctx);
      add_params(add, ctx);
      add_series(add, ctx, 0);
    }
    return 0;
  default:
    return 0;
  }
}
