/* The tick tests' view of a tick set (test_ticks.c, test_log.c). */
#ifndef STICKSLIP_TEST_TICKTEST_H
#define STICKSLIP_TEST_TICKTEST_H

#include <string.h>

#include "stickslip/plot.h"

/* The labels of t, one blank apart, into got (n bytes). */
static inline void tick_labels(const ss_ticks *t, char *got, size_t n) {
  got[0] = 0;
  for (int i = 0; i < t->n; i++) {
    if (i) strncat(got, " ", n - strlen(got) - 1);
    strncat(got, t->label[i], n - strlen(got) - 1);
  }
}

#endif
