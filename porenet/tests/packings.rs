//! The network of the shipped Yade packings: the void it finds is the packing's void to
//! rounding (grains' overlaps included), for each cut axis, and the breakthrough is reported.

use packing::{pairs, LoadOptions, Packing};
use porenet::geometry::lens_volume;
use porenet::{drainage, DrainOptions, EntryModel, Network};

fn load(name: &str) -> Packing {
    let p = format!("{}/../tests/data/packings/{name}", env!("CARGO_MANIFEST_DIR"));
    Packing::load(p, &LoadOptions::default()).unwrap()
}

#[test]
fn void_of_the_network_is_the_packings_void_and_entry_is_reported() {
    for name in ["mono-2000.spheres", "gsd-a-4000.spheres", "yade-hostun-hn31-4000.spheres"] {
        let p = load(name);
        // True void: cell minus the union of the grains (grains minus their pairwise lenses;
        // no three grains share a point in these packings).
        let lenses: f64 = pairs(&p, |_, _| 0.0, 0.0)
            .unwrap()
            .iter()
            .map(|q| lens_volume(q.r1, q.r2, q.distance))
            .sum();
        let void = p.volume().unwrap() - p.grains_volume() + lenses;
        let axes = if name.starts_with("mono") { 0..3 } else { 2..3 };
        for axis in axes {
            let net = Network::build(&p, axis).unwrap();
            let rel = (net.void_volume / void - 1.0).abs();
            assert!(
                rel < 1e-9,
                "{name} axis {axis}: network void {} vs {void} ({rel:.1e})",
                net.void_volume
            );
            assert_eq!(net.clamped_pores, 0);
            let d = drainage(
                &net,
                &DrainOptions {
                    theta_deg: 0.0,
                    surface_tension: 0.0728,
                    trapping: false,
                    entry: EntryModel::Msp,
                },
            )
            .unwrap();
            let bt = d.breakthrough.unwrap();
            if axis == 2 {
                println!(
                    "{name}: {} pores, {} throats, {} hidden grains, void error {rel:.1e}, overlap lenses {:.1e} of the void, breakthrough {bt:.0} Pa",
                    net.pores.len(),
                    net.throats.len(),
                    net.hidden_grains,
                    lenses / void
                );
            }
            assert!(bt > 100.0 && bt < 1e5);
        }
    }
}
