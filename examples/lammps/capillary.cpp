// Capillary bridges from capbridge in a LAMMPS granular simulation, through LAMMPS's C library
// interface (library.h) and `fix external` in callback mode.
//
// NEEDS Debian's LAMMPS library (`apt-get install -y lammps liblammps-dev`, LAMMPS 29 Sep 2021
// on Debian 12, built with the GRANULAR package) and capbridge (`cargo build --release -p
// capbridge`). Built and run by scripts/lammps/run.sh.
//
//   capillary pull VOLUME_TABLE     two grains pulled apart at constant velocity
//   capillary pack VOLUME_TABLE [N] [STEPS]   N grains (default 300) in a periodic box
//
// Model: one liquid bridge of constant volume per pair, created when two grains touch (the
// volume V = V* R2^3 with V* = 1e-3, R2 the larger radius), held through the volume table's
// prepared contact (`cb_volume_table_contact` once, `cb_volume_contact_bridge` each step) and
// dropped when the gap passes the contact's constant-volume rupture gap (status
// CB_STATUS_NO_BRIDGE). The capillary force F = F* 2 pi sigma R2 pulls the two centres together;
// the callback writes it into fix external's force array, LAMMPS adds it to the pair forces
// (pair gran/hertz/history) and integrates. Units SI.
//
// `pull` checks (exit 1 on failure): the force LAMMPS holds on the moving grain after each step
// against the one-shot table query `cb_volume_bridge` at the same gap, and against the exact
// solver (`cb_volume_contact_new`: the whole constant-volume family); the gap at which the
// bridge broke against the exact rupture gap (the pull moves 1e-8 m a step). `pack` checks that
// positions, velocities and forces stay finite and that bridges form and break, and prints
// steps per second.
#include "capbridge.h"
#include <lammps/library.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace {

const double kPi = 3.14159265358979323846;
const double kSigma = 0.0728;   // N/m, water
const double kTheta = 20.0;     // contact angle, degrees
const double kVstar = 1e-3;     // bridge volume over R2^3

[[noreturn]] void die(const std::string &what) {
    std::fprintf(stderr, "capillary: %s\n", what.c_str());
    std::exit(1);
}

void check(int rc, const char *call) {
    if (rc != CB_OK) die(std::string(call) + ": " + cb_last_error());
}

struct Bridge {
    cb_volume_contact *contact = nullptr;
    double r2 = 0.0;       // larger radius, m
    double rupture = 0.0;  // constant-volume rupture gap, m
};

struct Sim {
    void *lmp = nullptr;
    const cb_volume_table *table = nullptr;
    std::map<std::pair<int, int>, Bridge> bridges;  // by atom ids (i < j)
    long formed = 0, broken = 0;
    bool periodic = false;
    // pull: what the callback saw at the last step
    double last_gap = 0.0, last_force = 0.0;
    int last_status = -1;
};

double min_image(double d, double len, bool periodic) {
    if (periodic) d -= len * std::round(d / len);
    return d;
}

// fix external callback: ids and x of the nlocal atoms on this process; fext is written whole.
void capillary_forces(void *ptr, int64_t /*step*/, int nlocal, int *ids, double **x,
                      double **fext) {
    Sim &s = *static_cast<Sim *>(ptr);
    const double *radius = static_cast<const double *>(lammps_extract_atom(s.lmp, "radius"));
    const double *lo = static_cast<const double *>(lammps_extract_global(s.lmp, "boxlo"));
    const double *hi = static_cast<const double *>(lammps_extract_global(s.lmp, "boxhi"));
    double len[3] = {hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]};
    std::map<int, int> local;  // id -> local index
    for (int i = 0; i < nlocal; i++) {
        fext[i][0] = fext[i][1] = fext[i][2] = 0.0;
        local[ids[i]] = i;
    }
    auto sep = [&](int a, int b, double d[3]) {
        for (int k = 0; k < 3; k++) d[k] = min_image(x[b][k] - x[a][k], len[k], s.periodic);
        return std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    };
    // New bridges at contacts (all pairs: a few hundred grains; a host code uses its neighbour
    // list here, with the rupture gap as cut-off).
    for (int a = 0; a < nlocal; a++)
        for (int b = a + 1; b < nlocal; b++) {
            double d[3];
            double gap = sep(a, b, d) - radius[a] - radius[b];
            if (gap > 0.0) continue;
            auto key = std::make_pair(std::min(ids[a], ids[b]), std::max(ids[a], ids[b]));
            if (s.bridges.count(key)) continue;
            Bridge br;
            br.r2 = std::fmax(radius[a], radius[b]);
            double r = std::fmin(radius[a], radius[b]) / br.r2;
            check(cb_volume_table_contact(s.table, r, kTheta, kVstar, &br.contact),
                  "cb_volume_table_contact");
            check(cb_volume_contact_rupture_gap(br.contact, &br.rupture),
                  "cb_volume_contact_rupture_gap");
            br.rupture *= br.r2;
            s.bridges.emplace(key, br);
            s.formed++;
        }
    for (auto it = s.bridges.begin(); it != s.bridges.end();) {
        int a = local.at(it->first.first), b = local.at(it->first.second);
        Bridge &br = it->second;
        double d[3];
        double dist = sep(a, b, d);
        double gap = dist - radius[a] - radius[b];
        cb_bridge out;
        check(cb_volume_contact_bridge(br.contact, gap / br.r2, &out), "cb_volume_contact_bridge");
        s.last_gap = gap;
        s.last_status = out.status;
        if (out.status != CB_STATUS_BRIDGE) {  // beyond the constant-volume rupture
            s.last_force = 0.0;
            cb_volume_contact_free(br.contact);
            it = s.bridges.erase(it);
            s.broken++;
            continue;
        }
        double f = out.force * 2.0 * kPi * kSigma * br.r2;  // attractive, N
        s.last_force = f;
        for (int k = 0; k < 3; k++) {
            fext[a][k] += f * d[k] / dist;
            fext[b][k] -= f * d[k] / dist;
        }
        ++it;
    }
}

void cmd(void *lmp, const std::string &c) {
    lammps_command(lmp, c.c_str());
    if (lammps_has_error(lmp)) {
        char buf[2048];
        lammps_get_last_error_message(lmp, buf, sizeof buf);
        die("LAMMPS: " + c + ": " + buf);
    }
}

void *open_lammps() {
    const char *args[] = {"capillary", "-log", "none", "-screen", "none", "-nocite"};
    void *lmp = lammps_open_no_mpi(6, const_cast<char **>(args), nullptr);
    if (!lmp) die("lammps_open_no_mpi failed");
    return lmp;
}

int pull(const cb_volume_table *t) {
    const double r1 = 0.4e-3, r2 = 0.5e-3, v = 0.01, dt = 1e-6;  // 1e-8 m per step
    Sim s;
    s.table = t;
    s.lmp = open_lammps();
    void *L = s.lmp;
    cmd(L, "units si");
    cmd(L, "atom_style sphere");
    cmd(L, "boundary f f f");
    cmd(L, "newton off");
    cmd(L, "comm_modify vel yes");
    cmd(L, "region box block -2e-3 3e-3 -2e-3 2e-3 -2e-3 2e-3");
    cmd(L, "create_box 1 box");
    char line[256];
    std::snprintf(line, sizeof line, "create_atoms 1 single 0 0 0");
    cmd(L, line);
    std::snprintf(line, sizeof line, "create_atoms 1 single %.17g 0 0", r1 + r2);
    cmd(L, line);
    std::snprintf(line, sizeof line, "set atom 1 diameter %.17g", 2 * r1);
    cmd(L, line);
    std::snprintf(line, sizeof line, "set atom 2 diameter %.17g", 2 * r2);
    cmd(L, line);
    cmd(L, "set group all density 2650");
    cmd(L, "pair_style gran/hertz/history 1e7 NULL 0 NULL 0.5 0");
    cmd(L, "pair_coeff * *");
    cmd(L, "neighbor 1e-4 bin");
    cmd(L, "group mover id 2");
    std::snprintf(line, sizeof line, "fix pull mover move linear %.17g 0 0", v);
    cmd(L, line);
    cmd(L, "fix cap all external pf/callback 1 1");
    std::snprintf(line, sizeof line, "timestep %.17g", dt);
    cmd(L, line);
    lammps_set_fix_external_callback(L, "cap", capillary_forces, &s);
    cmd(L, "run 0");

    // References: the one-shot table query, and the exact solver's family.
    cb_volume_contact *exact = nullptr;
    check(cb_volume_contact_new(r1 / r2, kTheta, kVstar, &exact), "cb_volume_contact_new");
    double rupt_exact = 0.0;
    check(cb_volume_contact_rupture_gap(exact, &rupt_exact), "cb_volume_contact_rupture_gap");
    cb_volume_contact *tab = nullptr;
    check(cb_volume_table_contact(t, r1 / r2, kTheta, kVstar, &tab), "cb_volume_table_contact");
    double rupt_table = 0.0;
    check(cb_volume_contact_rupture_gap(tab, &rupt_table), "cb_volume_contact_rupture_gap");
    cb_volume_contact_free(tab);

    double err_table = 0.0, err_exact = 0.0, break_gap = -1.0, last_bridged = 0.0, worst_gap = 0.0;
    int steps = 0, compared = 0;
    auto t0 = std::chrono::steady_clock::now();
    while (steps < 20000) {
        cmd(L, "run 1 pre no post no");
        steps++;
        double **x = static_cast<double **>(lammps_extract_atom(L, "x"));
        double **f = static_cast<double **>(lammps_extract_atom(L, "f"));
        int *id = static_cast<int *>(lammps_extract_atom(L, "id"));
        int i1 = id[0] == 1 ? 0 : 1, i2 = 1 - i1;
        double gap = (x[i2][0] - x[i1][0] - r1 - r2) / r2;  // D* = D/R2
        double f_lammps = -f[i2][0] / (2.0 * kPi * kSigma * r2);  // F*, attractive positive
        if (!std::isfinite(f_lammps)) die("non-finite force in LAMMPS");
        cb_bridge bt, be;
        check(cb_volume_bridge(t, r1 / r2, gap, kTheta, kVstar, &bt), "cb_volume_bridge");
        check(cb_volume_contact_bridge(exact, gap, &be), "cb_volume_contact_bridge");
        if (s.bridges.empty()) {
            if (break_gap < 0.0) break_gap = gap;
            if (f_lammps != 0.0) die("force after rupture");
            if (gap > 1.2 * rupt_exact) break;
            continue;
        }
        last_bridged = gap;
        if (bt.status == CB_STATUS_BRIDGE && gap > 0.0) {
            err_table = std::fmax(err_table, std::fabs(f_lammps - bt.force) / bt.force);
            compared++;
        }
        if (be.status == CB_STATUS_BRIDGE && gap > 0.0 &&
            std::fabs(f_lammps - be.force) / be.force > err_exact) {
            err_exact = std::fabs(f_lammps - be.force) / be.force;
            worst_gap = gap;
        }
        if (steps % 1000 == 0)
            std::printf("pull step %d gap* %.6e F*_lammps %.8e F*_exact %.8e\n", steps, gap,
                        f_lammps, be.force);
    }
    double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cb_volume_contact_free(exact);
    lammps_close(L);
    if (break_gap < 0.0) die("the bridge never broke");
    double step_star = v * dt / r2;
    std::printf("pull r %.3g theta %g V* %g: %d steps compared (%.0f steps/s with the references)\n",
                r1 / r2, kTheta, kVstar, compared, steps / secs);
    std::printf("pull force max relative error: vs cb_volume_bridge %.3e, vs exact solver %.3e "
                "(at gap* %.6e = %.4f of the exact rupture gap)\n",
                err_table, err_exact, worst_gap, worst_gap / rupt_exact);
    std::printf("pull rupture gap*: exact %.8e, table %.8e (rel %.3e); LAMMPS broke between "
                "%.8e and %.8e (last bridged rel %.3e, step %.2e)\n",
                rupt_exact, rupt_table, (rupt_table - rupt_exact) / rupt_exact, last_bridged,
                break_gap, (last_bridged - rupt_exact) / rupt_exact, step_star);
    // The bridge must break within one step of the table's rupture gap, and the force must be
    // the table's answer (one stencil in s, the same interpolant: rounding) and within the
    // table's measured error of the exact one.
    bool ok = err_table < 1e-9 && err_exact < 3e-3 && last_bridged <= rupt_table &&
              break_gap > rupt_table && break_gap - rupt_table <= 1.0001 * step_star;
    std::printf("pull %s\n", ok ? "ok" : "FAILED");
    return ok ? 0 : 1;
}

int pack(const cb_volume_table *t, int n, int nsteps) {
    Sim s;
    s.table = t;
    s.periodic = true;
    s.lmp = open_lammps();
    void *L = s.lmp;
    // A jittered cubic lattice of grains, radii 0.4-0.6 mm, solid fraction ~0.2, random
    // velocities of 0.05 m/s: they collide, bridges form at contacts and break when stretched.
    int side = static_cast<int>(std::ceil(std::cbrt(static_cast<double>(n))));
    double a = 1.6e-3, box = side * a;
    char line[256];
    cmd(L, "units si");
    cmd(L, "atom_style sphere");
    cmd(L, "boundary p p p");
    cmd(L, "newton off");
    cmd(L, "comm_modify vel yes");
    std::snprintf(line, sizeof line, "region box block 0 %.17g 0 %.17g 0 %.17g", box, box, box);
    cmd(L, line);
    cmd(L, "create_box 1 box");
    std::mt19937_64 rng(14);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int k = 0; k < n; k++) {
        int ix = k % side, iy = (k / side) % side, iz = k / (side * side);
        std::snprintf(line, sizeof line, "create_atoms 1 single %.17g %.17g %.17g",
                      (ix + 0.5) * a + 0.1e-3 * (u(rng) - 0.5),
                      (iy + 0.5) * a + 0.1e-3 * (u(rng) - 0.5),
                      (iz + 0.5) * a + 0.1e-3 * (u(rng) - 0.5));
        cmd(L, line);
        std::snprintf(line, sizeof line, "set atom %d diameter %.17g", k + 1,
                      2e-3 * (0.4 + 0.2 * u(rng)));
        cmd(L, line);
    }
    cmd(L, "set group all density 2650");
    cmd(L, "velocity all create 1 14 dist gaussian");  // directions; speeds rescaled below
    {
        double **v = static_cast<double **>(lammps_extract_atom(L, "v"));
        double sum = 0.0;
        for (int i = 0; i < n; i++) sum += v[i][0] * v[i][0] + v[i][1] * v[i][1] + v[i][2] * v[i][2];
        double scale = 0.05 / std::sqrt(sum / n);
        for (int i = 0; i < n; i++)
            for (int k = 0; k < 3; k++) v[i][k] *= scale;
    }
    cmd(L, "pair_style gran/hertz/history 1e7 NULL 2e4 NULL 0.5 0");
    cmd(L, "pair_coeff * *");
    cmd(L, "neighbor 2e-4 bin");
    cmd(L, "neigh_modify delay 0");
    cmd(L, "fix integrate all nve/sphere");
    cmd(L, "fix cap all external pf/callback 1 1");
    cmd(L, "timestep 5e-6");
    lammps_set_fix_external_callback(L, "cap", capillary_forces, &s);
    cmd(L, "run 0");
    auto t0 = std::chrono::steady_clock::now();
    int chunk = 500;
    long max_bridges = 0;
    for (int done = 0; done < nsteps; done += chunk) {
        std::snprintf(line, sizeof line, "run %d pre no post no", chunk);
        cmd(L, line);
        int nl = static_cast<int>(lammps_get_natoms(L));
        for (const char *name : {"x", "v", "f"}) {
            double **q = static_cast<double **>(lammps_extract_atom(L, name));
            for (int i = 0; i < nl; i++)
                for (int k = 0; k < 3; k++)
                    if (!std::isfinite(q[i][k])) die(std::string("non-finite ") + name);
        }
        max_bridges = std::max<long>(max_bridges, static_cast<long>(s.bridges.size()));
        std::printf("pack step %d bridges %zu formed %ld broken %ld\n", done + chunk,
                    s.bridges.size(), s.formed, s.broken);
    }
    double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("pack %d grains, %d steps in %.2f s: %.0f steps/s; no NaN; bridges formed %ld, "
                "broken %ld, at most %ld at once\n",
                n, nsteps, secs, nsteps / secs, s.formed, s.broken, max_bridges);
    for (auto &kv : s.bridges) cb_volume_contact_free(kv.second.contact);
    lammps_close(L);
    bool ok = s.formed > 0 && s.broken > 0;
    std::printf("pack %s\n", ok ? "ok" : "FAILED (no bridge formed or none broke)");
    return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char **argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: capillary pull|pack VOLUME_TABLE [N] [STEPS]\n");
        return 2;
    }
    cb_volume_table *t = nullptr;
    check(cb_volume_table_open(argv[2], &t), "cb_volume_table_open");
    std::string mode = argv[1];
    int rc;
    if (mode == "pull") {
        rc = pull(t);
    } else if (mode == "pack") {
        int n = argc > 3 ? std::atoi(argv[3]) : 300;
        int steps = argc > 4 ? std::atoi(argv[4]) : 20000;
        if (n < 2 || n > 5000 || steps < 1) {
            std::fprintf(stderr, "capillary: N must lie in [2, 5000], STEPS >= 1\n");
            return 2;
        }
        rc = pack(t, n, steps);
    } else {
        std::fprintf(stderr, "capillary: unknown mode %s (pull or pack)\n", mode.c_str());
        rc = 2;
    }
    cb_volume_table_close(t);
    return rc;
}
