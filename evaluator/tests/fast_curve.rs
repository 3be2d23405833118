//! The scene-level Chebyshev path of the retention curve (`evaluator::fast`) against the exact
//! solver (`--direct`), against the slab path it replaced, and the facts it rests on: rupture
//! gaps and filling angles fall with suction.

use evaluator::retention::{self, Material, Point, SampleVolume, Scene, Source, WaterPath};
use packing::{LoadOptions, Packing};
use tablegen::table::Table;
use tablegen::{BridgeSpec, Outcome, SolveOptions};

fn data(p: &str) -> String {
    format!("{}/../tests/data/{p}", env!("CARGO_MANIFEST_DIR"))
}

fn table(theta: f64) -> Table {
    let path = format!("{}/../tables/default.h5", env!("CARGO_MANIFEST_DIR"));
    let t = Table::load_complete(std::path::Path::new(&path)).unwrap();
    t.slice_theta(theta).unwrap()
}

fn material(theta: f64) -> Material {
    Material {
        theta_deg: theta,
        surface_tension: 0.0728,
        grain_density: 2500.0,
        water_density: 1000.0,
    }
}

fn scene(packing: &str, m: &Material, t: &Table, s_min: f64, path: WaterPath) -> Scene {
    let p = Packing::load(data(packing), &LoadOptions::default()).unwrap();
    Scene::for_curve(&p, SampleVolume::FromFile, m, Some(t), s_min, path).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a / b - 1.0).abs()
    }
}

/// Sr within 1e-5 and the mean capillary stress within 1e-4 of the exact solver, bridge counts
/// identical, the merged fraction within two grains.
fn check_against_direct(packing: &str, theta: f64, suctions: &str) {
    let (t, m) = (table(theta), material(theta));
    let s = clikit::suction::parse(suctions).unwrap();
    let s_min = s.iter().copied().fold(f64::INFINITY, f64::min);
    let sc = scene(packing, &m, &t, s_min, WaterPath::Drying);
    let fast = evaluator::fast::curve(&sc, &m, WaterPath::Drying, &t, &s)
        .unwrap_or_else(|e| panic!("the fast path must cover {packing}: {}", e.0));
    let exact = retention::curve(&sc, &m, WaterPath::Drying, Source::Exact, &s).unwrap();
    let grains = sc.grains as f64;
    for (a, b) in fast.iter().zip(&exact) {
        assert_eq!(a.suction_pa, b.suction_pa);
        assert_eq!(a.bridges, b.bridges, "{packing} bridges at {} Pa", a.suction_pa);
        assert!(b.bridges > 0);
        let e = rel(a.saturation, b.saturation);
        assert!(
            e <= 1e-5,
            "{packing} Sr {} vs exact {} at {} Pa",
            a.saturation,
            b.saturation,
            a.suction_pa
        );
        let (sa, sb) = (a.capillary_stress_mean.unwrap(), b.capillary_stress_mean.unwrap());
        assert!(rel(sa, sb) <= 1e-4, "{packing} stress {sa} vs {sb} at {} Pa", a.suction_pa);
        let (ma, mb) = (a.merged_fraction.unwrap(), b.merged_fraction.unwrap());
        assert!((ma - mb).abs() * grains <= 2.0 + 1e-9, "{packing} merged {ma} vs {mb}");
        for i in 0..3 {
            for j in 0..3 {
                let (x, y) = (a.stress.unwrap()[i][j], b.stress.unwrap()[i][j]);
                assert!((x - y).abs() <= 1e-4 * sb.abs(), "stress[{i}][{j}] {x} vs {y}");
            }
        }
    }
}

#[test]
fn hostun_main_job_agrees_with_direct() {
    check_against_direct("packings/yade-hostun-hn31-4000.spheres", 0.0, "1:1000:12kPa");
}

#[test]
fn polydisperse_at_twenty_degrees_agrees_with_direct() {
    check_against_direct("packings/gsd-b-4000.spheres", 20.0, "0.5:500:12kPa");
}

fn same(a: &[Point], b: &[Point]) {
    assert_eq!(a.len(), b.len());
    for (p, q) in a.iter().zip(b) {
        assert_eq!(format!("{p:?}"), format!("{q:?}"));
    }
}

#[test]
fn same_bits_for_any_thread_count_and_suction_order() {
    let (t, m) = (table(0.0), material(0.0));
    let s = clikit::suction::parse("1:1000:40kPa").unwrap();
    let sc = scene("packings/gsd-a-4000.spheres", &m, &t, s[0], WaterPath::Drying);
    let run = |n: usize, s: &[f64]| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(n)
            .build()
            .unwrap()
            .install(|| evaluator::fast::curve(&sc, &m, WaterPath::Drying, &t, s).unwrap())
    };
    let one = run(1, &s);
    same(&one, &run(2, &s));
    same(&one, &run(3, &s));
    // Suctions in another order: the same points in that order.
    let mut rev = s.clone();
    rev.reverse();
    let mut back = run(2, &rev);
    back.reverse();
    same(&one, &back);
}

#[test]
fn agrees_with_the_slab_path_and_is_what_curve_uses() {
    let (t, m) = (table(0.0), material(0.0));
    let s = clikit::suction::parse("1:1000:30kPa").unwrap();
    for path in [WaterPath::Drying, WaterPath::Wetting { tolerance: 1e-9 }] {
        let sc = scene("packings/yade-uniform-0.3-0.4mm-3000.spheres", &m, &t, s[0], path);
        let fast = evaluator::fast::curve(&sc, &m, path, &t, &s).unwrap();
        same(&fast, &retention::curve(&sc, &m, path, Source::Table(&t), &s).unwrap());
        let slab = retention::curve_slabs(&sc, &m, path, Source::Table(&t), &s).unwrap();
        for (a, b) in fast.iter().zip(&slab) {
            assert!(rel(a.saturation, b.saturation) < 3e-6, "{path:?}: {a:?} vs {b:?}");
            let (x, y) = (a.capillary_stress_mean.unwrap(), b.capillary_stress_mean.unwrap());
            assert!(rel(x, y) < 3e-6, "{path:?}: stress {x} vs {y}");
            assert!(a.bridges.abs_diff(b.bridges) <= 1, "{path:?}: {a:?} vs {b:?}");
            assert!(
                (a.merged_fraction.unwrap() - b.merged_fraction.unwrap()).abs() * sc.grains as f64
                    <= 2.0 + 1e-9
            );
        }
        if let WaterPath::Wetting { .. } = path {
            assert!(fast.windows(2).all(|w| w[0].bridges == w[1].bridges && w[0].bridges > 0));
        }
    }
}

/// The fast path's two premises, checked with the exact solver: at fixed (r, theta, D*) the
/// rupture gap falls as the suction grows (so a pair is bridged on a prefix of the sorted
/// suctions) and so do both filling angles (so two menisci overlap on a prefix).
#[test]
fn rupture_gap_and_filling_angles_fall_with_suction() {
    let opts = SolveOptions::default();
    let hs: Vec<f64> = (0..=40).map(|k| 0.3 * 10f64.powf(k as f64 * 0.1)).collect(); // 0.3..3e3
    for r in [0.15, 0.4, 0.7, 1.0] {
        for theta in [0.0, 20.0, 45.0] {
            let ruptures: Vec<f64> = hs
                .iter()
                .map(|&h| {
                    tablegen::rupture(&BridgeSpec::new(r, theta, h).unwrap(), &opts)
                        .unwrap()
                        .rupture_gap
                })
                .collect();
            assert!(ruptures.windows(2).all(|w| w[1] < w[0]), "r {r} theta {theta}: {ruptures:?}");
            for frac in [0.0, 0.05, 0.3, 0.9] {
                let gap = frac * ruptures[20];
                let mut last: Option<(f64, f64)> = None;
                for (i, &h) in hs.iter().enumerate() {
                    let spec = BridgeSpec::new(r, theta, h).unwrap();
                    match tablegen::solve(&spec, gap, &opts).unwrap() {
                        Outcome::Bridge(b) => {
                            assert!(gap <= ruptures[i] * (1.0 + 1e-9));
                            if let Some((d1, d2)) = last {
                                assert!(
                                    b.delta1 < d1 && b.delta2 < d2,
                                    "r {r} theta {theta} D* {gap} H {h}: {} {} after {d1} {d2}",
                                    b.delta1,
                                    b.delta2
                                );
                            }
                            last = Some((b.delta1, b.delta2));
                        }
                        Outcome::NoBridge(_) => {
                            assert!(gap > ruptures[i] * (1.0 - 1e-9));
                            // Never bridged again at a higher suction.
                            last = Some((-1.0, -1.0));
                        }
                    }
                }
            }
        }
    }
}

/// The same premise on the shipped table's rupture interpolant, which decides away from the
/// fold: ln D*_rupt falls with H along every r of a fine sweep at the scene angles used above.
#[test]
fn table_rupture_gap_falls_with_suction() {
    for theta in [0.0, 20.0] {
        let t = table(theta);
        let (lo, hi) = (t.spec.h.lo.ln(), t.spec.h.hi.ln());
        for i in 0..=60 {
            let r = 0.1f64 * 10f64.powf(i as f64 / 60.0);
            let mut prev = f64::INFINITY;
            for k in 0..=2000 {
                let h = (lo + (hi - lo) * k as f64 / 2000.0).exp().clamp(t.spec.h.lo, t.spec.h.hi);
                let d = t.rupture_gap(r.min(1.0), theta, h).unwrap();
                assert!(d < prev, "theta {theta} r {r} H {h}: {d} after {prev}");
                prev = d;
            }
        }
    }
}
