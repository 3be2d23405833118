//! Compares two tables dataset by dataset: `cargo run --release -p tablegen --example table_diff
//! -- A.h5 B.h5` prints, per quantity, the nodes that differ and the largest absolute and
//! relative difference, and whether the masks agree.

use std::path::Path;
use tablegen::table::{Table, QUANTITIES};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [a, b] = &args[..] else {
        eprintln!("usage: table_diff A.h5 B.h5");
        std::process::exit(2);
    };
    let (a, b) = (Table::load(Path::new(a)).unwrap(), Table::load(Path::new(b)).unwrap());
    assert_eq!(a.spec, b.spec, "different grids");
    let stat = |name: &str, x: &mut dyn Iterator<Item = (f64, f64)>| {
        let (mut n, mut abs, mut rel) = (0usize, 0f64, 0f64);
        for (p, q) in x {
            if p.to_bits() != q.to_bits() {
                n += 1;
                abs = abs.max((p - q).abs());
                rel = rel.max((p - q).abs() / q.abs().max(f64::MIN_POSITIVE));
            }
        }
        println!("{name:>16}: {n:>8} nodes differ, max |diff| {abs:.3e}, max rel {rel:.3e}");
    };
    for (k, q) in QUANTITIES.iter().enumerate() {
        stat(q, &mut a.data.iter().zip(&b.data).skip(k).step_by(4).map(|(p, q)| (*p, *q)));
    }
    stat("ln_rupture_gap", &mut a.rupture.iter().zip(&b.rupture).map(|(p, q)| (*p, *q)));
    println!(
        "masks equal: {} / rupture masks equal: {}",
        a.mask == b.mask,
        a.rupture_mask == b.rupture_mask
    );
}
