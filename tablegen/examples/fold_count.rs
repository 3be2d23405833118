//! Gap evaluations per fold search on a sample of the default table's D*_rupt grid: cold
//! searches against chains along H (`Suction::near`, as the table build does) at several delta1
//! tolerances, with the largest difference in ln D*_rupt: `cargo run --release -p tablegen
//! --example fold_count`.

use tablegen::table::preset;
use tablegen::{BridgeSpec, SolveOptions, Suction};
fn main() {
    let spec = preset("default").unwrap();
    let [ra, ta, ha] = spec.rupture_axes();
    for rtol in [4e-15, 1e-12, 1e-10, 1e-8] {
        let (mut cold, mut warm, mut n, mut maxdiff) = (0usize, 0usize, 0usize, 0f64);
        for ir in (0..ra.n).step_by(7) {
            for it in (0..ta.n).step_by(6) {
                let mut prev: Vec<f64> = vec![];
                let mut step = 0.02;
                for ih in 0..ha.n {
                    let bs = BridgeSpec::new(ra.node(ir), ta.node(it), ha.node(ih)).unwrap();
                    let c = Suction::new(&bs, &SolveOptions::default()).unwrap();
                    cold += c.fold_evaluations();
                    let g = match prev.len() {
                        0 => 0.0,
                        1 => prev[0],
                        2 => 2.0 * prev[1] - prev[0],
                        k => 3.0 * prev[k - 1] - 3.0 * prev[k - 2] + prev[k - 3],
                    };
                    let o = SolveOptions { delta_rtol: rtol, ..Default::default() };
                    let w = Suction::near(&bs, &o, g, step).unwrap();
                    warm += w.fold_evaluations();
                    n += 1;
                    maxdiff = maxdiff.max((w.rupture_gap().ln() - c.rupture_gap().ln()).abs());
                    let e = ((g - w.fold_delta1()) / w.fold_delta1()).abs();
                    step = (4.0 * e).clamp(1e-10, 0.02);
                    prev.push(w.fold_delta1());
                }
            }
        }
        println!(
            "rtol {rtol:e}: {n} nodes, cold {:.2}, warm {:.2} evals/node, max |d ln D| {maxdiff:e}",
            cold as f64 / n as f64,
            warm as f64 / n as f64
        );
    }
}
