/* Nanoseconds per bridge through the C API, from C: single calls in a loop, the batch call, the
 * SI call, prepared constant-suction contacts (made once per contact, then one call per gap:
 * each contact once, and 200 contacts stepped through 100 gaps each) and constant-volume calls, on a fixed pseudo-random set of contacts (r in [0.1, 1],
 * D* in [0, 0.05], H in [1, 1000] log-uniform, theta 30 deg). Prints a Markdown table of the
 * median (and fastest) of REPS repetitions. Built and run by capi/bench.sh.
 *
 * usage: bench_capbridge TABLE */
#define _POSIX_C_SOURCE 199309L
#include "capbridge.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#define N 20000
#define NV 2000
#define REPS 21

static double r[N], gap[N], h[N], vr[NV], vg[NV], vol[NV];
static cb_bridge out[N];

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int cmp(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static unsigned long long state = 42;
static double uniform(void) { /* xorshift64* */
    state ^= state >> 12, state ^= state << 25, state ^= state >> 27;
    return (double)((state * 2685821657736338717ULL) >> 11) / 9007199254740992.0;
}

static const cb_table *t;
static double sink;
static int nvol;
static cb_suction_contact *pc[N];

static void prepare(void) {
    for (int i = 0; i < N; i++) {
        cb_suction_contact_free(pc[i]);
        cb_suction_contact_new(t, r[i], 30.0, h[i], &pc[i]);
    }
}

static void prepared(void) {
    for (int i = 0; i < N; i++) cb_suction_contact_bridge(pc[i], gap[i], &out[i]);
}

static void stepped(void) {
    for (int i = 0; i < N; i++) cb_suction_contact_bridge(pc[i / 100], gap[i], &out[i]);
}

static void single(void) {
    for (int i = 0; i < N; i++) cb_bridge_at_suction(t, r[i], gap[i], 30.0, h[i], &out[i]);
}

static void batch(void) { cb_bridges_at_suction(t, N, r, gap, 30.0, h, out); }

static void si(void) {
    cb_bridge_si b;
    for (int i = 0; i < N; i++) {
        cb_bridge_si_at_suction(t, r[i] * 1e-3, 1e-3, gap[i] * 1e-3, 30.0, 0.072,
                                h[i] * 72.0, &b);
        sink += b.force_n;
    }
}

static void volume(void) {
    cb_bridge b;
    for (int i = 0; i < nvol; i++) {
        cb_bridge_at_volume(t, vr[i], vg[i], 30.0, vol[i], &b);
        sink += b.force;
    }
}

static void bench(const char *name, void (*f)(void), int n) {
    double ns[REPS];
    f(); /* warm up */
    for (int k = 0; k < REPS; k++) {
        double t0 = now();
        f();
        ns[k] = (now() - t0) * 1e9 / n;
    }
    qsort(ns, REPS, sizeof ns[0], cmp);
    printf("| %s | %.0f | %.0f |\n", name, ns[REPS / 2], ns[0]);
}

int main(int argc, char **argv) {
    if (argc != 2) {
        fprintf(stderr, "usage: %s TABLE\n", argv[0]);
        return 2;
    }
    cb_table *table;
    if (cb_table_open(argv[1], &table) != CB_OK) {
        fprintf(stderr, "%s\n", cb_last_error());
        return 1;
    }
    t = table;
    for (int i = 0; i < N; i++) {
        r[i] = 0.1 + 0.9 * uniform();
        gap[i] = 0.05 * uniform();
        h[i] = exp(log(1000.0) * uniform());
    }
    single();
    int bridges = 0;
    for (int i = 0; i < N; i++) bridges += out[i].status == CB_STATUS_BRIDGE;
    /* Constant volume at the volumes of the first NV contacts that have a bridge. */
    for (int i = 0; i < N && nvol < NV; i++) {
        if (out[i].status != CB_STATUS_BRIDGE) continue;
        vr[nvol] = r[i], vg[nvol] = gap[i], vol[nvol++] = out[i].volume;
    }
    printf("%d contacts (%d with a bridge), theta 30 deg, median (fastest) of %d runs\n\n", N,
           bridges, REPS);
    printf("| call | ns per bridge, median | fastest |\n|---|---|---|\n");
    bench("cb_bridge_at_suction, one call per contact", single, N);
    bench("cb_bridges_at_suction, one batch call", batch, N);
    bench("cb_bridge_si_at_suction, one call per contact", si, N);
    bench("cb_suction_contact_new, once per contact (and its free)", prepare, N);
    bench("cb_suction_contact_bridge, each contact once", prepared, N);
    bench("cb_suction_contact_bridge, 200 contacts x 100 gaps", stepped, N);
    bench("cb_bridge_at_volume, one call per contact", volume, nvol);
    for (int i = 0; i < N; i++) cb_suction_contact_free(pc[i]);
    cb_table_close(table);
    return sink == 12345.0; /* keeps the results alive */
}
