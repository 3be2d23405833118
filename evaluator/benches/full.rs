//! The whole retention curve (`evaluator curve --model full`): network, both branches, at
//! 100 suctions, on the shipped HN31-like packing tiled to about 10k and 100k grains.
//! Wall-clock times of each phase (load excluded), median of 3 runs (1 at 100k).

use evaluator::full::{self, FullOptions};
use evaluator::retention::Material;
use packing::{Domain, LoadOptions, Packing, Sphere};
use porenet::Network;
use std::time::Instant;
use tablegen::table::Table;

fn tiled(n: [usize; 3]) -> Packing {
    let src = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/data/packings/yade-hostun-hn31-4000.spheres"
    );
    let p = Packing::load(src, &LoadOptions::default()).unwrap();
    let l = p.cell().unwrap();
    let mut s = Vec::new();
    for i in 0..n[0] {
        for j in 0..n[1] {
            for k in 0..n[2] {
                let sh = [i as f64 * l[0], j as f64 * l[1], k as f64 * l[2]];
                for g in p.spheres() {
                    s.push(Sphere {
                        pos: std::array::from_fn(|a| g.pos[a] + sh[a]),
                        radius: g.radius,
                    });
                }
            }
        }
    }
    Packing::new(s, Domain::Periodic(std::array::from_fn(|a| n[a] as f64 * l[a]))).unwrap()
}

fn main() {
    let table = Table::load_complete(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tables/default.h5"
    )))
    .unwrap();
    let m = Material {
        theta_deg: 0.0,
        surface_tension: 0.0728,
        grain_density: 2650.0,
        water_density: 1000.0,
    };
    let s: Vec<f64> = (0..100).map(|k| 500.0 * 2000f64.powf(k as f64 / 99.0)).collect();
    println!("| grains | pores | throats | network | both branches (100 suctions) | total |");
    println!("|---|---|---|---|---|---|");
    for (n, runs) in [([1, 1, 3], 3), ([2, 3, 4], 1)] {
        let p = tiled(n);
        let mut times = Vec::new();
        let mut np = (0, 0);
        for _ in 0..runs {
            let t0 = Instant::now();
            let net = Network::build(&p, 2).unwrap();
            let t1 = Instant::now();
            let (d, w) =
                full::both(&p, &net, &m, 0.0, &table, &s, &FullOptions::default()).unwrap();
            let t2 = Instant::now();
            assert_eq!((d.points.len(), w.points.len()), (100, 100));
            np = (net.pores.len(), net.throats.len());
            times.push(((t1 - t0).as_secs_f64(), (t2 - t1).as_secs_f64()));
        }
        times.sort_by(|a, b| (a.0 + a.1).total_cmp(&(b.0 + b.1)));
        let (tn, tb) = times[times.len() / 2];
        println!(
            "| {} | {} | {} | {:.2} s | {:.2} s | {:.2} s |",
            p.spheres().len(),
            np.0,
            np.1,
            tn,
            tb,
            tn + tb
        );
    }
}
