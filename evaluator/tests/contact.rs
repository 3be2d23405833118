//! The prepared contact at one suction (`Table::prepare_contact`, the per-contact form for DEM
//! hosts) against the table query it collapses, on the shipped table: the same bits.

use tablegen::table::{Table, TableOutcome};

fn table() -> Table {
    let path = format!("{}/../tables/default.h5", env!("CARGO_MANIFEST_DIR"));
    Table::load_complete(std::path::Path::new(&path)).unwrap()
}

#[test]
fn prepared_contact_follows_the_table_query() {
    let t = table();
    for r in [0.1, 0.23, 0.5, 0.77, 1.0] {
        for theta in [0.0, 12.5, 40.0] {
            for h in [0.2, 3.0, 47.0, 900.0, 3e4] {
                let c = t.prepare_contact(r, theta, h).unwrap();
                let d = c.rupture_gap();
                assert_eq!(d, t.rupture_gap(r, theta, h).unwrap());
                // Gaps from contact to rupture, the last per mille included.
                for k in 0..=200 {
                    let s = k as f64 / 200.0;
                    let gap = d * (1.0 - s * s);
                    let (TableOutcome::Bridge(a), TableOutcome::Bridge(b)) =
                        (c.at(gap), t.query(r, gap, theta, h).unwrap())
                    else {
                        panic!("no bridge at r {r} theta {theta} H {h} D* {gap}");
                    };
                    // The query sums in the prepared contact's order: the same bits.
                    assert_eq!(a, b, "r {r} theta {theta} H {h} D* {gap}");
                    assert_eq!(c.force(gap), Some(a.force));
                }
                // Beyond rupture, and overlap as contact.
                assert!(matches!(c.at(d * 1.000001), TableOutcome::NoBridge { .. }));
                assert_eq!(c.force(d * 1.000001), None);
                assert_eq!(c.at(-1e-3), c.at(0.0));
            }
        }
    }
}

#[test]
fn prepared_contact_rejects_what_the_table_rejects() {
    let t = table();
    assert!(t.prepare_contact(0.05, 0.0, 10.0).is_err()); // r outside
    assert!(t.prepare_contact(0.5, 0.0, 1e7).is_err()); // H outside
    assert!(t.prepare_contact(0.5, f64::NAN, 10.0).is_err());
}
