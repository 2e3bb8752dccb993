/* The files of a sweep (src/io/io_sweepfile*.c): a real sweep of M0 with a
 * short transient (3 points, computed by the library) written to CSV and
 * JSON, the JSON read back as a shard field by field, two shards merged into
 * the whole grid that writes the unsharded JSON byte for byte (with the
 * boundary that lies across the shards' edge found again), and shards that
 * are malformed or do not belong together refused with the value named. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "stickslip/sweepfile.h"

static char dir[64];

static const char *in_dir(const char *name) {
  static char buf[8][256];
  static int k;
  k = (k + 1) % 8;
  snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
  return buf[k];
}

static char *slurp(const char *path) {
  size_t len;
  ss_error e;
  char *t = ss_read_file(path, &len, &e);
  CHECK(t != NULL, "%s", e.msg);
  return t;
}

static void spit(const char *path, const char *text) {
  FILE *f = fopen(path, "w");
  CHECK(f != NULL, "open %s", path);
  if (f) fputs(text, f), fclose(f);
}

/* The file src with the first `old` replaced by `new`, as dst. */
static void rewrite(const char *src, const char *dst, const char *old, const char *new) {
  char *t = slurp(src);
  char *hit = t ? strstr(t, old) : NULL;
  CHECK(hit != NULL, "'%s' in %s", old, src);
  if (!hit) {
    free(t);
    return;
  }
  FILE *f = fopen(dst, "w");
  fprintf(f, "%.*s%s%s", (int)(hit - t), t, new, hit + strlen(old));
  fclose(f);
  free(t);
}

static void spec_of(ss_sweep_spec *sp, int shard_k, int shard_n) {
  ss_sweep_spec_default(sp);
  sp->p1 = ss_param_find("M0");
  sp->from1 = 14000, sp->to1 = 17000, sp->n1 = 3;
  sp->transient = 1, sp->t_end = 0.3, sp->t_settle = 0.1;
  sp->threads = 1;
  sp->shard_k = shard_k, sp->shard_n = shard_n;
}

#define TOL 3e-4 /* the boundary search's, in Nm */
#define COMMAND "sweep M0 14000 17000 3 transient 0.3 settle 0.1"

/* Writes a computed sweep with its boundaries (searched within it) to path. */
static void write_file(const char *path, int csv, const ss_sweep_spec *sp,
                       const ss_sweep_result *r, const ss_sweep_found *t) {
  ss_sweep_file x = {sp, r, COMMAND, "test build", 1, TOL, t->b, t->nb, t->f, t->nf};
  FILE *f = fopen(path, "w");
  CHECK(f != NULL, "open %s", path);
  if (!f) return;
  CHECK((csv ? ss_sweep_write_csv(f, &x) : ss_sweep_write_json(f, &x)) == SS_OK, "write %s", path);
  fclose(f);
}

static void run(const ss_sweep_spec *sp, ss_sweep_result *r, ss_sweep_found *t) {
  ss_error e = {0, ""};
  CHECK(ss_sweep_run(sp, r, &e) == SS_OK, "%s", e.msg);
  CHECK(ss_sweep_find_transitions(sp, r, TOL, 256, t, &e) == SS_OK, "%s", e.msg);
}

static int same_num(double a, double b) { return a == b || (isnan(a) && isnan(b)); }

/* Every field of the file of a point, against the point computed. */
static int same_point(const ss_sweep_point *a, const ss_sweep_point *b, int nseries) {
  int ok = a->index == b->index && a->i1 == b->i1 && a->i2 == b->i2 && a->x1 == b->x1 &&
           a->x2 == b->x2 && a->done == b->done && a->eq_status == b->eq_status &&
           a->n_eq == b->n_eq && a->tracked == b->tracked && same_num(a->sigma, b->sigma) &&
           same_num(a->sigma_freq, b->sigma_freq) && a->sim_status == b->sim_status &&
           a->cycle_found == b->cycle_found && a->cycle_converged == b->cycle_converged &&
           same_num(a->period, b->period) && strcmp(a->msg, b->msg) == 0;
  for (int k = 0; ok && k < a->n_eq; k++)
    ok = a->eq[k].kind == b->eq[k].kind && a->eq[k].branch == b->eq[k].branch &&
         a->eq[k].stable == b->eq[k].stable && a->eq[k].s == b->eq[k].s &&
         a->eq[k].max_re == b->eq[k].max_re && same_num(a->eq[k].freq, b->eq[k].freq);
  for (int j = 0; ok && j < nseries; j++)
    ok = same_num(a->smin[j], b->smin[j]) && same_num(a->smax[j], b->smax[j]);
  for (int w = 0; ok && w < 2; w++) ok = same_num(a->stick_frac[w], b->stick_frac[w]);
  return ok;
}

static void test_names(void) {
  for (int k = SS_EQ_FORWARD; k <= SS_EQ_STUCK; k++)
    CHECK(ss_eq_kind_of(ss_eq_kind_name(k)) == k, "kind %d: %s", k, ss_eq_kind_name(k));
  for (int b = SS_BRANCH_NONE; b <= SS_BRANCH_DESCENDING; b++)
    CHECK(ss_eq_branch_of(ss_eq_branch_name(b)) == b, "branch %d: %s", b, ss_eq_branch_name(b));
  CHECK(strcmp(ss_eq_kind_name(SS_EQ_BACKWARD), "backward") == 0, "backward");
  CHECK(strcmp(ss_eq_branch_name(SS_BRANCH_ASCENDING), "ascending") == 0, "ascending");
  CHECK(strcmp(ss_eq_kind_name(0), "?") == 0 && strcmp(ss_eq_branch_name(9), "?") == 0, "unknown");
  CHECK(ss_eq_kind_of("sideways") == -1 && ss_eq_branch_of("") == -1, "unknown names");
  CHECK(strcmp(ss_sweep_track_names[SS_TRACK_LEAST_STABLE], "least") == 0 &&
            ss_sweep_track_names[3] == NULL, "track names");
  size_t first, count, want[4][2] = {{0, 1}, {1, 2}, {3, 2}, {5, 2}};
  for (int k = 0; k < 4; k++) {
    ss_sweep_shard_range(7, k, 4, &first, &count);
    CHECK(first == want[k][0] && count == want[k][1], "7 points, shard %d/4: %zu +%zu", k + 1,
          first, count);
  }
  ss_sweep_shard sh = {.path = "runs2/m-2.json", .k = 2};
  char *n = ss_sweep_shard_sibling(&sh, 14);
  CHECK(n && strcmp(n, "runs2/m-14.json") == 0, "sibling %s", n ? n : "(null)");
  free(n);
  sh.path = "p12.json"; /* 12 is not 2 */
  CHECK(ss_sweep_shard_sibling(&sh, 3) == NULL, "K not in the name");
}

/* The CSV of the whole sweep: the header with units, a row a point. */
static void test_csv(const ss_sweep_result *r) {
  char *t = slurp(in_dir("all.csv"));
  if (!t) return;
  const char *head = "index,M0 [Nm],done,n_eq,n_stable,kind,branch,s [m/s],sigma [1/s],freq [Hz],"
                     "verdict,w1_min [rad/s],w1_max [rad/s],Mshaft_min [Nm],Mshaft_max [Nm],"
                     "stick1,stick2,cycle_found,cycle_converged,period [s],message\n";
  CHECK(strncmp(t, head, strlen(head)) == 0, "header: %.300s", t);
  int lines = 0;
  for (const char *c = t; *c; c++) lines += *c == '\n';
  CHECK(lines == 4, "header and 3 rows: %d lines", lines);
  /* 14000 Nm is stable on the ascending branch, 15500 Nm unstable on the descending one */
  CHECK(strstr(t, "\n0,14000,1,1,1,forward,ascending,") != NULL, "row 0: %s", t);
  CHECK(strstr(t, "\n1,15500,1,1,0,forward,descending,") != NULL, "row 1: %s", t);
  CHECK(strstr(t, "\n2,17000,1,1,0,forward,descending,") != NULL, "row 2: %s", t);
  char s0[40];
  CHECK(strstr(t, ss_format_double(r->pts[0].eq[0].s, s0, sizeof s0)) != NULL,
        "the slip %s of point 0 round trip", s0);
  free(t);
}

/* The JSON read back as a shard: its metadata and every point. */
static void test_read_back(const ss_sweep_spec *sp, const ss_sweep_result *r) {
  ss_sweep_shard sh;
  ss_error e = {0, ""};
  CHECK(ss_sweep_shard_load(in_dir("all.json"), &sh, &e) == SS_OK, "%s", e.msg);
  if (e.code) return;
  CHECK(sh.k == 1 && sh.n == 1 && sh.total == 3 && sh.first == 0 && sh.count == 3,
        "shard %d/%d %zu +%zu of %zu", sh.k, sh.n, sh.first, sh.count, sh.total);
  CHECK(strcmp(sh.command, COMMAND) == 0 && strcmp(sh.build, "test build") == 0, "%s / %s",
        sh.command, sh.build);
  CHECK(!ss_sweep_shard_incomplete(&sh), "complete");
  CHECK_NEAR(ss_json_num(&sh.doc, "boundary_tol"), TOL, 0);
  ss_sweep_spec back;
  CHECK(ss_sweep_shard_spec(&sh, &back, &e) == SS_OK, "%s", e.msg);
  CHECK(back.p1 == sp->p1 && back.from1 == 14000 && back.to1 == 17000 && back.n1 == 3 &&
            back.p2 == NULL && back.track == SS_TRACK_LARGEST_SLIP,
        "grid %s %g %g %d", back.p1 ? back.p1->name : "-", back.from1, back.to1, back.n1);
  CHECK(back.transient && back.t_end == 0.3 && back.t_settle == 0.1 && back.nseries == 2 &&
            strcmp(back.series[0]->name, "w1") == 0 && strcmp(back.series[1]->name, "Mshaft") == 0,
        "transient %g %g, %d series", back.t_end, back.t_settle, back.nseries);
  for (size_t k = 0; k < ss_param_count(); k++) {
    const ss_param_info *pi = ss_param_at(k);
    double a = ss_param_get(&sp->base, pi), b = ss_param_get(&back.base, pi);
    CHECK(same_num(a, b), "parameter %s: %.17g read back as %.17g", pi->name, a, b);
  }
  const ss_json *pts = ss_json_get(&sh.doc, "points");
  for (size_t i = 0; i < 3; i++) {
    ss_sweep_point pt;
    CHECK(ss_sweep_shard_point(&sh, &back, &pts->items[i], i, &pt, &e) == SS_OK, "%s", e.msg);
    CHECK(same_point(&pt, &r->pts[i], 2), "point %zu read back differs (sigma %g, %g)", i,
          pt.sigma, r->pts[i].sigma);
  }
  ss_sweep_point pt;
  CHECK(ss_sweep_shard_point(&sh, &back, &pts->items[1], 2, &pt, &e) == SS_EINVAL &&
            strstr(e.msg, "point 2 is not the grid's point 2") != NULL,
        "a point out of place: %s", e.msg);
  ss_sweep_shard_free(&sh);
}

/* The shards of the sweep merged: the whole grid's points, its boundary
 * found again across the edge, the unsharded JSON byte for byte. */
static void test_merge(const ss_sweep_result *whole, const ss_sweep_found *tw) {
  ss_sweep_merge m;
  ss_error e = {0, ""};
  CHECK(ss_sweep_merge_init(&m, 2, &e) == SS_OK, "%s", e.msg);
  CHECK(ss_sweep_merge_add(&m, in_dir("p2.json"), &e) == SS_OK, "%s", e.msg);
  CHECK(m.N == 2 && ss_sweep_merge_lacks(&m, 0) == 1 && ss_sweep_merge_lacks(&m, 1) == 0,
        "after shard 2: N %d, lacks %d %d", m.N, ss_sweep_merge_lacks(&m, 0),
        ss_sweep_merge_lacks(&m, 1));
  CHECK(ss_sweep_merge_add(&m, in_dir("p1.json"), &e) == SS_OK, "%s", e.msg);
  CHECK(ss_sweep_merge_lacks(&m, 0) == 0, "shard 1 is there");
  CHECK(m.r.count == 3 && m.r.total == 3 && m.r.first == 0, "%zu points", m.r.count);
  for (size_t i = 0; i < 3 && m.r.count == 3; i++)
    CHECK(same_point(&m.r.pts[i], &whole->pts[i], 2), "merged point %zu differs", i);
  double tol;
  ss_sweep_found t;
  CHECK(ss_sweep_merge_transitions(&m, &tol, &t, &e) == SS_OK, "%s", e.msg);
  CHECK(tol == TOL, "the shards' tolerance %g", tol);
  CHECK(t.nb == 1 && tw->nb == 1 && t.nf == 0, "boundaries %d (unsharded %d), folds %d", t.nb,
        tw->nb, t.nf);
  if (t.nb == 1 && tw->nb == 1) {
    CHECK(t.b[0].x == tw->b[0].x, "boundary %.17g, unsharded %.17g", t.b[0].x, tw->b[0].x);
    CHECK_NEAR(t.b[0].x, 15138.61, 0.01);
  }
  ss_sweep_file x = {&m.sp, &m.r, COMMAND, "test build", 1, tol, t.b, t.nb, t.f, t.nf};
  FILE *f = fopen(in_dir("merged.json"), "w");
  CHECK(f && ss_sweep_write_json(f, &x) == SS_OK, "write merged.json");
  if (f) fclose(f);
  char *a = slurp(in_dir("merged.json")), *b = slurp(in_dir("all.json"));
  CHECK(a && b && strcmp(a, b) == 0, "the merged JSON is the unsharded one");
  free(a), free(b);
  ss_sweep_found_free(&t);
  ss_sweep_merge_free(&m);
}

/* Shard b merged after shard a: the error's code, a phrase of its message,
 * and whether it is of the file itself. */
static void refused(const char *a, const char *b, int code, const char *phrase, int named) {
  ss_sweep_merge m;
  ss_error e = {0, ""};
  CHECK(ss_sweep_merge_init(&m, 2, &e) == SS_OK, "%s", e.msg);
  int rc = a ? ss_sweep_merge_add(&m, in_dir(a), &e) : SS_OK;
  CHECK(rc == SS_OK, "%s: %s", a, e.msg);
  rc = ss_sweep_merge_add(&m, in_dir(b), &e);
  CHECK(rc == code && strstr(e.msg, phrase) != NULL && m.named == named,
        "%s after %s: rc %d, named %d, '%s' (want '%s')", b, a ? a : "none", rc, m.named, e.msg,
        phrase);
  ss_sweep_merge_free(&m);
}

static void test_refused(void) {
  rewrite(in_dir("p2.json"), in_dir("q.json"), "\"Q\": 82000", "\"Q\": 80000");
  refused("p1.json", "q.json", SS_EINVAL, "q.json has a different parameter set: Q = 80000 "
                                          "against 82000 in", 1);
  rewrite(in_dir("p2.json"), in_dir("c.json"), COMMAND, "sweep M0 1 2 3");
  refused("p1.json", "c.json", SS_EINVAL, "is a shard of another command: 'sweep M0 1 2 3' against", 1);
  rewrite(in_dir("p2.json"), in_dir("b.json"), "test build", "other build");
  refused("p1.json", "b.json", SS_EINVAL, "was computed by another build: 'other build'", 1);
  rewrite(in_dir("p2.json"), in_dir("n.json"), "\"shard\": [2, 2]", "\"shard\": [2, 3]");
  refused(NULL, "n.json", SS_EINVAL, "n.json: shard 2/3 with points 1 .. +2 of 3 does not fit "
                                     "the grid", 1);
  refused("p1.json", "p1.json", SS_EINVAL, "shard 1/2 given twice", 1);
  rewrite(in_dir("p2.json"), in_dir("k.json"), "\"kind\": \"forward\"", "\"kind\": \"sideways\"");
  refused("p1.json", "k.json", SS_EINVAL, "k.json: point 1: unknown kind or branch of a state", 0);
  rewrite(in_dir("p2.json"), in_dir("s.json"), "\"Mshaft\": [", "\"Mshift\": [");
  refused("p1.json", "s.json", SS_EINVAL, "s.json: point 1: no series Mshaft", 0);
  rewrite(in_dir("p1.json"), in_dir("g.json"), "\"n\": 3}", "\"n\": 4}");
  refused(NULL, "g.json", SS_EINVAL, "g.json: 3 points, but the grid has 4 x 1", 0);
  rewrite(in_dir("p1.json"), in_dir("t.json"), "\"track\": \"largest\"", "\"track\": \"fastest\"");
  refused(NULL, "t.json", SS_EINVAL, "t.json: unknown track", 0);
  spit(in_dir("trunc.json"), "{\"command\": \"sweep\",\n");
  refused(NULL, "trunc.json", SS_EINVAL, "trunc.json is not valid JSON (line 2", 1);
  spit(in_dir("other.json"), "{\"command\": \"sweep\", \"points\": []}\n");
  refused(NULL, "other.json", SS_EINVAL, "other.json is not the JSON of a sweep", 1);
  refused(NULL, "all.csv", SS_EINVAL, "all.csv: a CSV shard does not carry the command", 1);
  refused(NULL, "absent.json", SS_EIO, "cannot read '", 1);
  /* an interrupted shard is taken but lacking */
  ss_sweep_merge m;
  ss_error e = {0, ""};
  rewrite(in_dir("p2.json"), in_dir("i.json"), "\"partial\": false", "\"partial\": true");
  CHECK(ss_sweep_merge_init(&m, 1, &e) == SS_OK && ss_sweep_merge_add(&m, in_dir("i.json"), &e) == SS_OK,
        "%s", e.msg);
  CHECK(ss_sweep_merge_lacks(&m, 1) == 2 && ss_sweep_merge_lacks(&m, 0) == 1, "incomplete, missing");
  CHECK(ss_sweep_merge_add(&m, in_dir("p1.json"), &e) == SS_EINVAL && strstr(e.msg, "more shards"),
        "room for one shard: %s", e.msg);
  ss_sweep_merge_free(&m);
}

int main(void) {
  snprintf(dir, sizeof dir, "/tmp/ss-sweepfile-XXXXXX");
  if (!mkdtemp(dir)) return perror("mkdtemp"), 1;
  test_names();
  ss_sweep_spec sp, s1, s2;
  ss_sweep_result r, r1, r2;
  ss_sweep_found t, t1, t2;
  spec_of(&sp, 0, 1), spec_of(&s1, 0, 2), spec_of(&s2, 1, 2);
  run(&sp, &r, &t);
  run(&s1, &r1, &t1);
  run(&s2, &r2, &t2);
  CHECK(r.count == 3 && r1.count == 1 && r2.count == 2, "%zu = %zu + %zu points", r.count,
        r1.count, r2.count);
  CHECK(t1.nb == 0 && t2.nb == 0, "neither shard alone finds the boundary: %d, %d", t1.nb, t2.nb);
  write_file(in_dir("all.json"), 0, &sp, &r, &t);
  write_file(in_dir("all.csv"), 1, &sp, &r, &t);
  write_file(in_dir("p1.json"), 0, &s1, &r1, &t1);
  write_file(in_dir("p2.json"), 0, &s2, &r2, &t2);
  test_csv(&r);
  test_read_back(&sp, &r);
  test_merge(&r, &t);
  test_refused();
  ss_sweep_result_free(&r), ss_sweep_result_free(&r1), ss_sweep_result_free(&r2);
  ss_sweep_found_free(&t), ss_sweep_found_free(&t1), ss_sweep_found_free(&t2);
  char cmd[128];
  snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
  if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", dir);
  return check_result("io_sweepfile");
}
