use tablegen::table::preset;
use tablegen::{BridgeSpec, SolveOptions, Suction};
fn main() {
    let spec = preset("default").unwrap();
    let [ra, ta, ha] = spec.rupture_axes();
    for mult in [2.0, 4.0, 10.0] {
        let (mut cold, mut warm, mut n, mut maxdiff, mut maxe) =
            (0usize, 0usize, 0usize, 0f64, 0f64);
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
                    let w = Suction::near(&bs, &SolveOptions::default(), g, step).unwrap();
                    warm += w.fold_evaluations();
                    n += 1;
                    maxdiff = maxdiff.max((w.rupture_gap().ln() - c.rupture_gap().ln()).abs());
                    let e = ((g - w.fold_delta1()) / w.fold_delta1()).abs();
                    if prev.len() > 2 {
                        maxe = maxe.max(e);
                    }
                    step = (mult * e).clamp(1e-10, 0.02);
                    prev.push(w.fold_delta1());
                }
            }
        }
        println!("mult {mult} nodes {n} cold {:.2} warm {:.2} evals/node, max |d ln D| {maxdiff:e}, max extrap err {maxe:e}", cold as f64 / n as f64, warm as f64 / n as f64);
    }
}
