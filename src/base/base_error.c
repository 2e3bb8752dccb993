/* Errors as values, strict number parsing and round-trip formatting. */
#include "stickslip/base.h"

#include <ctype.h>
#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int ss_error_set(ss_error *err, int code, const char *fmt, ...) {
  if (err) {
    va_list ap;
    va_start(ap, fmt);
    err->code = code;
    vsnprintf(err->msg, sizeof err->msg, fmt, ap);
    va_end(ap);
  }
  return code;
}

int ss_parse_double(const char *text, double *out, ss_error *err) {
  if (!text || !*text)
    return ss_error_set(err, SS_EINVAL, "empty value: expected a number such as 15300 or 1.5e-3");
  /* Only decimal notation: digits, one sign, one point, an exponent.  This
   * refuses hex ("0x"), "nan", "inf" and locale commas before strtod sees them. */
  const char *c = text;
  if (*c == '+' || *c == '-') c++;
  int digits = 0, point = 0;
  while (isdigit((unsigned char)*c) || *c == '.') {
    if (*c == '.') {
      if (point++) break;
    } else {
      digits++;
    }
    c++;
  }
  int ok = digits > 0;
  if (ok && (*c == 'e' || *c == 'E')) {
    c++;
    if (*c == '+' || *c == '-') c++;
    int ed = 0;
    while (isdigit((unsigned char)*c)) c++, ed++;
    ok = ed > 0;
  }
  if (!ok || *c != '\0') {
    if (strchr(text, ','))
      return ss_error_set(err, SS_EINVAL,
                          "'%s' is not a number: use a decimal point, not a comma", text);
    return ss_error_set(err, SS_EINVAL,
                        "'%s' is not a number: expected decimal notation such as 15300, -1e4 or 0.5",
                        text);
  }
  errno = 0;
  char *end = NULL;
  double x = strtod(text, &end);
  if (!isfinite(x) || (errno == ERANGE && fabs(x) > 1.0))
    return ss_error_set(err, SS_EINVAL, "'%s' is out of the range of a double (about 1e308)", text);
  /* Underflow (1e-400 would silently become 0 or lose its digits). */
  if (errno == ERANGE || (x != 0 && fabs(x) < DBL_MIN))
    return ss_error_set(err, SS_EINVAL,
                        "'%s' is too small for a double (the smallest is about 2.2e-308): give 0 "
                        "or a larger magnitude",
                        text);
  *out = x == 0 ? 0.0 : x; /* -0 is 0 */
  return SS_OK;
}

char *ss_format_double(double x, char *buf, size_t size) {
  if (x == 0) x = 0.0; /* -0 prints as 0 */
  if (isnan(x)) {
    snprintf(buf, size, "nan");
    return buf;
  }
  for (int prec = 6; prec <= 17; prec++) {
    snprintf(buf, size, "%.*g", prec, x);
    if (strtod(buf, NULL) == x) break;
  }
  return buf;
}
