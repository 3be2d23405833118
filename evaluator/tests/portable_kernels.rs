//! The portable kernels of the Chebyshev retention path (what runs on CPUs without AVX2 and FMA,
//! and on aarch64) against the SIMD ones chosen at run time. Its own test binary: it sets the
//! process-wide `CAPBRIDGE_PORTABLE`.

use evaluator::retention::{self, Material, SampleVolume, Scene, Source, WaterPath};
use packing::{LoadOptions, Packing};
use tablegen::table::Table;

#[test]
fn portable_and_simd_kernels_agree() {
    let root = env!("CARGO_MANIFEST_DIR");
    let path = format!("{root}/../tables/default.h5");
    let t = Table::load_complete(std::path::Path::new(&path)).unwrap().slice_theta(0.0).unwrap();
    let m = Material {
        theta_deg: 0.0,
        surface_tension: 0.0728,
        grain_density: 2500.0,
        water_density: 1000.0,
    };
    let p = Packing::load(
        format!("{root}/../tests/data/packings/gsd-a-4000.spheres"),
        &LoadOptions::default(),
    )
    .unwrap();
    let s = clikit::suction::parse("1:1000:25kPa").unwrap();
    let sc = Scene::for_curve(&p, SampleVolume::FromFile, &m, Some(&t), s[0], WaterPath::Drying)
        .unwrap();
    let simd = evaluator::fast::curve(&sc, &m, WaterPath::Drying, &t, &s).unwrap();
    std::env::set_var("CAPBRIDGE_PORTABLE", "1");
    let portable = evaluator::fast::curve(&sc, &m, WaterPath::Drying, &t, &s).unwrap();
    let slab = retention::curve_slabs(&sc, &m, WaterPath::Drying, Source::Table(&t), &s).unwrap();
    for ((a, b), c) in simd.iter().zip(&portable).zip(&slab) {
        assert_eq!(a.bridges, b.bridges);
        assert_eq!(a.merged_fraction, b.merged_fraction);
        let rel = |x: f64, y: f64| (x / y - 1.0).abs();
        assert!(rel(a.saturation, b.saturation) < 1e-12, "{a:?} {b:?}");
        let (x, y) = (a.capillary_stress_mean.unwrap(), b.capillary_stress_mean.unwrap());
        assert!(rel(x, y) < 1e-12, "{x} {y}");
        assert!(rel(b.saturation, c.saturation) < 3e-6, "{b:?} {c:?}");
    }
}
