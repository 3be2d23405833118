/* The C API from C: values, error paths and threads. Built and run by capi/tests/c_programs.rs
 * against both the shared and the static library.
 *
 * usage: test_capbridge TABLE MISSING_FILE [r gap theta H]...
 *
 * Prints one line per answer for the Rust test to compare with tablegen (%.17g, exact):
 *   q  i status volume force delta1 delta2 rupture_gap      (cb_bridge_at_suction)
 *   v  i status volume force delta1 delta2 rupture_gap H    (cb_bridge_at_volume at q's volume)
 *   si i status volume_m3 force_n delta1 delta2 rupture_gap_m suction_pa  (R2 = 2 mm, 0.072 N/m)
 *   range r_min r_max theta_min theta_max H_min H_max
 * checks everything else itself (the prepared constant-suction contact against q, bit for
 * bit), and ends with "ALL OK" (exit 0) or the failures (exit 1). */
#include "capbridge.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int failures = 0;

#define CHECK(cond, ...)                                                   \
    do {                                                                   \
        if (!(cond)) {                                                     \
            failures++;                                                    \
            fprintf(stderr, "FAIL %s:%d: %s: ", __FILE__, __LINE__, #cond); \
            fprintf(stderr, __VA_ARGS__);                                  \
            fprintf(stderr, "\n");                                         \
        }                                                                  \
    } while (0)

#define MAX_CASES 64
#define THREADS 4
#define SI_R2 2e-3
#define SI_SIGMA 0.072

static const cb_table *table;
static int ncases;
static double cr[MAX_CASES], cgap[MAX_CASES], ctheta[MAX_CASES], ch[MAX_CASES];
static cb_bridge expected[MAX_CASES];

static int same(const cb_bridge *a, const cb_bridge *b) {
    return a->status == b->status && a->volume == b->volume && a->force == b->force &&
           a->delta1 == b->delta1 && a->delta2 == b->delta2 &&
           a->rupture_gap == b->rupture_gap && a->suction == b->suction;
}

static int close_rel(double a, double b, double tol) {
    return fabs(a - b) <= tol * fabs(b);
}

static int zeroed(const cb_bridge *b) {
    return b->volume == 0.0 && b->force == 0.0 && b->delta1 == 0.0 && b->delta2 == 0.0;
}

static void print_bridge(const char *tag, int i, const cb_bridge *b) {
    printf("%s %d %d %.17g %.17g %.17g %.17g %.17g", tag, i, b->status, b->volume, b->force,
           b->delta1, b->delta2, b->rupture_gap);
}

/* A failing call: code, and a message containing `needle`. */
static void expect_error(int rc, int code, const char *needle, const char *what) {
    const char *msg = cb_last_error();
    CHECK(rc == code, "%s: returned %d, expected %d", what, rc, code);
    CHECK(msg != NULL && strstr(msg, needle) != NULL, "%s: message \"%s\" lacks \"%s\"", what,
          msg ? msg : "(null)", needle);
}

static void error_paths(const char *missing) {
    cb_bridge b;
    cb_bridge_si s;
    cb_table *t = (cb_table *)1;
    int rc = cb_table_open(missing, &t);
    expect_error(rc, CB_ERR_FILE, missing, "missing file");
    CHECK(t == NULL, "a failed open leaves *out NULL");
    expect_error(cb_table_open(NULL, &t), CB_ERR_NULL, "path", "NULL path");
    cb_table_close(NULL);

    expect_error(cb_bridge_at_suction(NULL, 0.5, 0.01, 30, 10, &b), CB_ERR_NULL, "table",
                 "NULL table");
    expect_error(cb_bridge_at_suction(table, 0.5, 0.01, 30, 10, NULL), CB_ERR_NULL, "out",
                 "NULL out");
    expect_error(cb_bridge_at_suction(table, NAN, 0.01, 30, 10, &b), CB_ERR_INVALID, "r",
                 "NaN r");
    CHECK(b.status == CB_STATUS_OUT_OF_RANGE && zeroed(&b), "a failed call zeroes *out");
    expect_error(cb_bridge_at_suction(table, 1.5, 0.01, 30, 10, &b), CB_ERR_INVALID, "r = 1.5",
                 "r = 1.5");
    expect_error(cb_bridge_at_suction(table, 0.5, -0.01, 30, 10, &b), CB_ERR_INVALID, "gap",
                 "negative gap");
    expect_error(cb_bridge_at_suction(table, 0.5, 0.01, 95, 10, &b), CB_ERR_INVALID, "theta",
                 "theta = 95");
    expect_error(cb_bridge_at_suction(table, 0.5, 0.01, 30, NAN, &b), CB_ERR_INVALID, "suction",
                 "NaN suction");
    expect_error(cb_bridge_at_volume(table, 0.5, 0.01, 30, 0.0, &b), CB_ERR_INVALID, "volume",
                 "zero volume");
    expect_error(cb_bridge_at_volume(table, 0.5, 0.01, 30, -1e-3, &b), CB_ERR_INVALID, "volume",
                 "negative volume");
    expect_error(cb_bridge_si_at_suction(table, 0.0, 1e-3, 0, 30, 0.072, 100, &s),
                 CB_ERR_INVALID, "r1_m", "zero radius");
    expect_error(cb_bridge_si_at_suction(table, 1e-3, 1e-3, -1e-6, 30, 0.072, 100, &s),
                 CB_ERR_INVALID, "gap_m", "negative SI gap");
    expect_error(cb_bridge_si_at_volume(table, 1e-3, 1e-3, 0, 30, -0.072, 1e-12, &s),
                 CB_ERR_INVALID, "sigma", "negative sigma");
    CHECK(s.status == CB_STATUS_OUT_OF_RANGE && s.force_n == 0.0, "a failed SI call zeroes *out");

    /* Answers, not errors: outside the table (r, theta, H) and beyond rupture. */
    const double out_of_range[][4] = {
        {0.05, 0.01, 30, 10}, {0.5, 0.01, 70, 10}, {0.5, 0.01, 30, 1e6},
        {0.5, 0.01, 30, 0.0}, {0.5, 0.01, 30, -1.0}};
    for (size_t k = 0; k < sizeof out_of_range / sizeof out_of_range[0]; k++) {
        const double *q = out_of_range[k];
        rc = cb_bridge_at_suction(table, q[0], q[1], q[2], q[3], &b);
        CHECK(rc == CB_OK && b.status == CB_STATUS_OUT_OF_RANGE && zeroed(&b) &&
                  b.rupture_gap == 0.0,
              "case %zu: rc %d status %d", k, rc, b.status);
    }
    rc = cb_bridge_at_suction(table, 0.5, 10.0, 30, 10, &b);
    CHECK(rc == CB_OK && b.status == CB_STATUS_NO_BRIDGE && zeroed(&b) && b.rupture_gap > 0 &&
              b.rupture_gap < 10.0,
          "beyond rupture: rc %d status %d rupture %g", rc, b.status, b.rupture_gap);
    rc = cb_bridge_at_volume(table, 0.5, 0.5, 30, 1e-6, &b);
    CHECK(rc == CB_OK && b.status == CB_STATUS_NO_BRIDGE && zeroed(&b),
          "a small volume at a wide gap has ruptured: rc %d status %d", rc, b.status);
    rc = cb_bridge_at_volume(table, 0.5, 0.01, 30, 1e3, &b);
    CHECK(rc == CB_OK && b.status == CB_STATUS_OUT_OF_RANGE && zeroed(&b),
          "a huge volume is out of range: rc %d status %d", rc, b.status);

    /* Batch: n = 0 with NULL arrays is fine; NULL arrays with n > 0 and bad elements are not. */
    CHECK(cb_bridges_at_suction(table, 0, NULL, NULL, 30, NULL, NULL) == CB_OK, "n = 0");
    double r2[2] = {0.5, 0.5}, g2[2] = {0.01, -1.0}, h2[2] = {10, 10};
    cb_bridge o2[2];
    expect_error(cb_bridges_at_suction(table, 2, NULL, g2, 30, h2, o2), CB_ERR_NULL, "r",
                 "batch NULL r");
    expect_error(cb_bridges_at_suction(table, 2, r2, g2, 30, h2, NULL), CB_ERR_NULL, "out",
                 "batch NULL out");
    expect_error(cb_bridges_at_suction(NULL, 2, r2, g2, 30, h2, o2), CB_ERR_NULL, "table",
                 "batch NULL table");
    expect_error(cb_bridges_at_suction(table, 2, r2, g2, 30, h2, o2), CB_ERR_INVALID,
                 "element 1", "batch bad element");
    CHECK(o2[0].status == CB_STATUS_BRIDGE, "elements before the bad one are answered");
}

/* Many threads on one handle: the same answers, and each its own last error. */
static void *worker(void *arg) {
    int k = (int)(size_t)arg;
    char needle[32];
    snprintf(needle, sizeof needle, "r = %d:", k + 2);
    for (int it = 0; it < 300; it++) {
        cb_bridge b;
        int rc = cb_bridge_at_suction(table, k + 2.0, 0.01, 30, 10, &b); /* fails: r > 1 */
        if (rc != CB_ERR_INVALID) return "no error for r > 1";
        for (int i = 0; i < ncases; i++) {
            rc = cb_bridge_at_suction(table, cr[i], cgap[i], ctheta[i], ch[i], &b);
            if (rc != CB_OK || !same(&b, &expected[i])) return "a different answer in a thread";
        }
        if (strstr(cb_last_error(), needle) == NULL) return "another thread's last error";
    }
    return NULL;
}

int main(int argc, char **argv) {
    if (argc < 3 || (argc - 3) % 4 != 0 || (argc - 3) / 4 > MAX_CASES) {
        fprintf(stderr, "usage: %s TABLE MISSING_FILE [r gap theta H]...\n", argv[0]);
        return 2;
    }
    char version[32];
    snprintf(version, sizeof version, "%d.%d.%d", CB_VERSION_MAJOR, CB_VERSION_MINOR,
             CB_VERSION_PATCH);
    CHECK(strcmp(cb_version(), version) == 0, "library %s, header %s", cb_version(), version);
    CHECK(cb_last_error() != NULL && cb_last_error()[0] == '\0', "no error yet");
    printf("version %s\n", cb_version());

    cb_table *t = NULL;
    if (cb_table_open(argv[1], &t) != CB_OK) {
        fprintf(stderr, "cannot open %s: %s\n", argv[1], cb_last_error());
        return 1;
    }
    table = t;
    cb_range range;
    CHECK(cb_table_range(table, &range) == CB_OK, "range");
    printf("range %.17g %.17g %.17g %.17g %.17g %.17g\n", range.r_min, range.r_max,
           range.theta_min, range.theta_max, range.suction_min, range.suction_max);

    ncases = (argc - 3) / 4;
    for (int i = 0; i < ncases; i++) {
        cr[i] = atof(argv[3 + 4 * i]);
        cgap[i] = atof(argv[4 + 4 * i]);
        ctheta[i] = atof(argv[5 + 4 * i]);
        ch[i] = atof(argv[6 + 4 * i]);
        cb_bridge *b = &expected[i];
        CHECK(cb_bridge_at_suction(table, cr[i], cgap[i], ctheta[i], ch[i], b) == CB_OK,
              "case %d: %s", i, cb_last_error());
        print_bridge("q", i, b);
        printf("\n");

        /* The prepared constant-suction contact: the same bits at the case's gap. */
        cb_suction_contact *pc = (cb_suction_contact *)1;
        int prc = cb_suction_contact_new(table, cr[i], ctheta[i], ch[i], &pc);
        if (b->status == CB_STATUS_OUT_OF_RANGE) {
            CHECK(prc == CB_ERR_INVALID && pc == NULL, "contact %d outside the table: %d", i, prc);
        } else {
            cb_bridge pb;
            double d = -1.0;
            CHECK(prc == CB_OK && pc != NULL, "contact %d: %s", i, cb_last_error());
            CHECK(cb_suction_contact_bridge(pc, cgap[i], &pb) == CB_OK && same(&pb, b),
                  "contact %d: status %d force %.17g, expected %d %.17g", i, pb.status, pb.force,
                  b->status, b->force);
            CHECK(cb_suction_contact_rupture_gap(pc, &d) == CB_OK && d == b->rupture_gap,
                  "contact %d: rupture gap %.17g", i, d);
            CHECK(cb_suction_contact_bridge(pc, NAN, &pb) == CB_ERR_INVALID, "contact %d: NaN", i);
            cb_suction_contact_free(pc);
        }

        /* Constant volume at this bridge's volume: its suction back. */
        if (b->status == CB_STATUS_BRIDGE) {
            cb_bridge v;
            CHECK(cb_bridge_at_volume(table, cr[i], cgap[i], ctheta[i], b->volume, &v) == CB_OK,
                  "volume %d: %s", i, cb_last_error());
            CHECK(v.status == CB_STATUS_BRIDGE && close_rel(v.suction, ch[i], 1e-9) &&
                      close_rel(v.force, b->force, 1e-8),
                  "volume %d: status %d H %.17g force %.17g", i, v.status, v.suction, v.force);
            print_bridge("v", i, &v);
            printf(" %.17g\n", v.suction);
        }

        /* SI, radii in both orders, against the dimensionless answer. */
        cb_bridge_si s, s2;
        double r1 = cr[i] * SI_R2, gap = cgap[i] * SI_R2, pa = ch[i] * SI_SIGMA / SI_R2;
        CHECK(cb_bridge_si_at_suction(table, r1, SI_R2, gap, ctheta[i], SI_SIGMA, pa, &s) ==
                      CB_OK &&
                  cb_bridge_si_at_suction(table, SI_R2, r1, gap, ctheta[i], SI_SIGMA, pa, &s2) ==
                      CB_OK,
              "SI %d: %s", i, cb_last_error());
        CHECK(s.status == b->status && s2.status == s.status && s2.force_n == s.force_n &&
                  s2.delta1_deg == s.delta1_deg,
              "SI %d: statuses %d %d %d", i, s.status, s2.status, b->status);
        if (s.status == CB_STATUS_BRIDGE) {
            CHECK(close_rel(s.force_n, b->force * 2 * 3.14159265358979323846 * SI_SIGMA * SI_R2, 1e-9) &&
                      close_rel(s.volume_m3, b->volume * SI_R2 * SI_R2 * SI_R2, 1e-9),
                  "SI %d: force %g", i, s.force_n);
            cb_bridge_si sv;
            CHECK(cb_bridge_si_at_volume(table, r1, SI_R2, gap, ctheta[i], SI_SIGMA, s.volume_m3,
                                         &sv) == CB_OK &&
                      sv.status == CB_STATUS_BRIDGE && close_rel(sv.suction_pa, pa, 1e-9) &&
                      close_rel(sv.force_n, s.force_n, 1e-8),
                  "SI volume %d: status %d suction %g Pa, expected %g", i, sv.status,
                  sv.suction_pa, pa);
        }
        printf("si %d %d %.17g %.17g %.17g %.17g %.17g %.17g\n", i, s.status, s.volume_m3,
               s.force_n, s.delta1_deg, s.delta2_deg, s.rupture_gap_m, s.suction_pa);
    }

    /* The batch (the cases at the first case's contact angle) answers as single calls. */
    double br[MAX_CASES], bg[MAX_CASES], bh[MAX_CASES];
    cb_bridge batch[MAX_CASES];
    int idx[MAX_CASES], nb = 0;
    for (int i = 0; i < ncases; i++) {
        if (ctheta[i] != ctheta[0]) continue;
        br[nb] = cr[i], bg[nb] = cgap[i], bh[nb] = ch[i], idx[nb++] = i;
    }
    CHECK(cb_bridges_at_suction(table, (size_t)nb, br, bg, ncases ? ctheta[0] : 0, bh, batch) ==
              CB_OK,
          "batch: %s", cb_last_error());
    for (int j = 0; j < nb; j++) CHECK(same(&batch[j], &expected[idx[j]]), "batch %d", idx[j]);
    printf("batch %d\n", nb);

    error_paths(argv[2]);

    pthread_t threads[THREADS];
    for (int k = 0; k < THREADS; k++)
        CHECK(pthread_create(&threads[k], NULL, worker, (void *)(size_t)k) == 0, "thread %d", k);
    for (int k = 0; k < THREADS; k++) {
        void *res = NULL;
        pthread_join(threads[k], &res);
        CHECK(res == NULL, "thread %d: %s", k, res ? (const char *)res : "");
    }
    printf("threads %d\n", THREADS);

    cb_table_close(t);
    if (failures) {
        fprintf(stderr, "%d check(s) failed\n", failures);
        return 1;
    }
    printf("ALL OK\n");
    return 0;
}
