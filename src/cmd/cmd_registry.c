/* The one list of command families, and name look-up over all of them.
 * Adding a family is one line in CMD_FAMILIES (see cmd.h). */
#include <string.h>

#include "cmd.h"

#define CMD_FAMILIES(X) \
  X(cmd_family_session) \
  X(cmd_family_params)  \
  X(cmd_family_friction) \
  X(cmd_family_drive)   \
  X(cmd_family_fit)     \
  X(cmd_family_run)     \
  X(cmd_family_analysis) \
  X(cmd_family_merge)   \
  X(cmd_family_branch)  \
  X(cmd_family_control) \
  X(cmd_family_basin)   \
  X(cmd_family_results) \
  X(cmd_family_plot)    \
  X(cmd_family_report)

/* Each line declares the family and lists it: nothing else to edit. */
#define CMD_DECL(f) extern const cmd_family f;
CMD_FAMILIES(CMD_DECL)
#define CMD_REF(f) &f,
static const cmd_family *const families[] = {CMD_FAMILIES(CMD_REF) NULL};

const cmd_family *const *cmd_families(void) { return families; }

const cmd_def *cmd_at(size_t i) {
  for (size_t f = 0; families[f]; f++) {
    const cmd_def *c = families[f]->cmds;
    for (; c->name; c++)
      if (i-- == 0) return c;
  }
  return NULL;
}

const cmd_def *cmd_find_exact(const char *name) {
  const cmd_def *c;
  for (size_t i = 0; (c = cmd_at(i)); i++)
    if (strcmp(c->name, name) == 0) return c;
  return NULL;
}


static void add_name(char *list, size_t size, const char *name) {
  if (!list || !size) return;
  if (*list) strncat(list, ", ", size - strlen(list) - 1);
  strncat(list, name, size - strlen(list) - 1);
}

/* Exact match wins; otherwise the prefix must match exactly one command. */
const cmd_def *cmd_lookup(const char *name, int *ambiguous, char *list, size_t size) {
  *ambiguous = 0;
  if (list && size) *list = '\0';
  if (!*name) return NULL;
  const cmd_def *c = cmd_find_exact(name);
  if (c) return c;
  size_t len = strlen(name);
  const cmd_def *hit = NULL;
  int n = 0;
  /* Collect in alphabetical order for a readable message. */
  const char *names[128];
  int nn = 0;
  for (size_t i = 0; (c = cmd_at(i)) && nn < 128; i++)
    if (strncmp(c->name, name, len) == 0) names[nn++] = c->name, hit = c, n++;
  if (n == 1) return hit;
  if (n > 1) {
    *ambiguous = 1;
    for (int i = 1; i < nn; i++)
      for (int j = i; j > 0 && strcmp(names[j - 1], names[j]) > 0; j--) {
        const char *t = names[j];
        names[j] = names[j - 1];
        names[j - 1] = t;
      }
    for (int i = 0; i < nn; i++) add_name(list, size, names[i]);
  }
  return NULL;
}
