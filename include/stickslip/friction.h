/* stickslip friction-law seam: one interface that every friction law
 * implements, and the functions the simulator, the tangent construction and
 * the equilibria ask instead of a law's formula or parameters.  A new law is
 * one file in src/model that fills an ss_law and one line in the registry
 * (src/model/model_friction.c).  Included by model.h; nothing here prints. */
#ifndef STICKSLIP_FRICTION_H
#define STICKSLIP_FRICTION_H

struct ss_params;

/* A named parameter set of a law ("dry", "wet"): up to 8 name = value
 * pairs of the parameter table, and where they come from. */
typedef struct ss_law_preset {
  const char *name;
  const char *source;
  struct {
    const char *param;
    double value;
  } set[8];
} ss_law_preset;

/* One friction law: its positive branch tau(s), s >= 0 the slip velocity in
 * m/s; the characteristic is its odd extension.  All functions read the
 * law's parameters from the ss_params they are given. */
typedef struct ss_law {
  const char *name;    /* what the user types after `set friction`: "paper" */
  const char *title;   /* one line for help and captions */
  const char *formula; /* pango markup for figure titles */
  /* tau(s) for s >= 0 with d1 = dtau/ds and d2 = d2tau/ds2 (either may be
   * NULL); for s < 0 it continues as the constant tau(0) (the forward mode of
   * a set-valued law uses that). */
  double (*tau)(const struct ss_params *p, double s, double *d1, double *d2);
  /* The width of the flat zone [0, b) in which tau = tau(0), 0 when the law
   * has none.  The stick/slip modes arm a wheel's stick root when its slip
   * leaves it. */
  double (*flat)(const struct ss_params *p);
  /* Where, counted from the end of the flat zone, a maximum can first lie
   * (the paper's law: the end of its C1 blend). */
  double (*smooth_from)(const struct ss_params *p);
  /* inf and sup of tau(s) over 0 < s <= range end (hi = INFINITY when it
   * has no bound). */
  void (*bounds)(const struct ss_params *p, double *lo, double *hi);
  /* A slip beyond which tau(s) < level for good (level > tau(0)): where a
   * level motor line can last meet the law; INFINITY when none is known. */
  double (*reach)(const struct ss_params *p, double level);
  /* The largest slip the law is defined for (INFINITY for a formula; the
   * last point of a table).  The analyses search no further. */
  double (*range)(const struct ss_params *p);
  /* One line of the law's parameters for captions ("tau0 = 0.1, a = ..."). */
  void (*describe)(const struct ss_params *p, char *buf, unsigned long size);
  /* The names of the law's entries in the parameter table, space separated
   * ("tau0 a b c alpha beta delta"); "" when it has none (a table). */
  const char *params;
  /* Named parameter sets, NULL-name terminated; NULL when none. */
  const ss_law_preset *presets;
  /* The derivatives of tau(s), s >= 0, in the law's parameters, in the
   * order of `params`, into g; NULL for a law without parameters (a table).
   * The calibration (fit law) solves with them. */
  void (*tau_par)(const struct ss_params *p, double s, double *g);
  /* The static bound, where it is not tau(0): a law with a jump at zero
   * slip (Coulomb's mu_s above the kinetic mu_k that tau gives at every
   * slip, 0 included, so that a contact that has broken away slides on mu_k
   * at once).  NULL: tau(0). */
  double (*static_bound)(const struct ss_params *p);
} ss_law;

/* The law of the parameters (the `law` choice), never NULL. */
const ss_law *ss_law_get(const struct ss_params *p);
/* The registered laws, in choice order; NULL past the end. */
const ss_law *ss_law_at(unsigned long i);

/* The law of that name; NULL if none. */
const ss_law *ss_law_find(const char *name);
/* The preset of that name of the law; NULL if none. */
const ss_law_preset *ss_law_preset_find(const ss_law *law, const char *name);

/* The positive branch of the law (see ss_law.tau). */
double ss_tau_pos(const struct ss_params *p, double s, double *d1, double *d2);
/* The static bound tau(0+) (the law's static_bound where it has one): a
 * stuck wheel's friction torque stays within [-1, 1] * r Q ss_tau_static(p). */
double ss_tau_static(const struct ss_params *p);
/* The law's flat zone width (see ss_law.flat). */
double ss_law_flat(const struct ss_params *p);
/* Whether the run uses stick/slip modes: the exact treatment of a law that
 * is set-valued at zero slip (a jump, tau(0+) > 0, or a flat zone).  A law
 * that passes through zero smoothly needs no stuck mode in either
 * treatment. */
int ss_friction_modes(const struct ss_params *p);
/* "exact", "regularised" or, for a law smooth at zero slip, "smooth". */
const char *ss_friction_label(const struct ss_params *p);
/* The positive branch in use for a steady slip sigma >= 0: the law, or
 * tanh(sigma/eps) times it when regularised. */
double ss_tau_use(const struct ss_params *p, double sigma, double *d1);
/* The whole characteristic in use at signed slip s: the odd extension
 * (0 at s == 0 where the law is set-valued), the regularised law, or the
 * smooth odd law (with its slope at 0). */
double ss_tau_law(const struct ss_params *p, double s, double *d1, double *d2);

#endif
