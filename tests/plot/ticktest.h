/* The tick tests' check of a tick set's labels (test_ticks.c, test_log.c);
 * after check.h. */
#ifndef STICKSLIP_TEST_TICKTEST_H
#define STICKSLIP_TEST_TICKTEST_H

#include <string.h>

#include "stickslip/plot.h"

/* The ticks fn makes for [lo, hi] with at most max of them, into *t; checks
 * that their labels, one blank apart, read want (what: the message's
 * prefix). */
static inline void tick_labels(void (*fn)(double, double, int, ss_ticks *), const char *what,
                               double lo, double hi, int max, const char *want, ss_ticks *t) {
  fn(lo, hi, max, t);
  char got[512] = "";
  for (int i = 0; i < t->n; i++) {
    if (i) strncat(got, " ", sizeof got - strlen(got) - 1);
    strncat(got, t->label[i], sizeof got - strlen(got) - 1);
  }
  CHECK(strcmp(got, want) == 0, "%s[%g, %g] max %d: labels '%s', want '%s'", what, lo, hi, max,
        got, want);
}

#endif
