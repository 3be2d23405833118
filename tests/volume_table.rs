//! Volume tables: the shipped table against the exact constant-volume solver at points it was
//! not built or checked on, round trips, refused files, and the wall at r = 0.

use std::path::Path;
use tablegen::table::volume::{exact_bridge, volume_preset, VolumeTable, VolumeTableOutcome};
use tablegen::table::Provenance;

fn shipped() -> VolumeTable {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tables/volume.h5");
    VolumeTable::load(&p)
        .unwrap_or_else(|e| panic!("{e} (build it with scripts/build-volume-table)"))
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn the_shipped_table_holds_its_stored_error_at_fresh_points() {
    let t = shipped();
    let stored = |q: &str| t.check.iter().find(|s| s.quantity == q).unwrap().clone();
    let (sf, sd) = (stored("force"), stored("rupture_gap"));
    assert!(sf.points >= 1900, "the stored check must cover most of its points: {sf:?}");
    // Fresh points (another seed than the stored check), same recipe.
    let pts = t.check_points(300, 77);
    let mut ef = Vec::new();
    let mut ed = Vec::new();
    for p in &pts {
        let Ok(VolumeTableOutcome::NoBridge { rupture_gap: d }) =
            exact_bridge(p[0], p[1], p[2], 1e9)
        else {
            continue;
        };
        let gap = p[3] * d;
        let (Ok(VolumeTableOutcome::Bridge(e)), Ok(VolumeTableOutcome::Bridge(b))) =
            (exact_bridge(p[0], p[1], p[2], gap), t.query(p[0], p[1], p[2], gap))
        else {
            continue;
        };
        ef.push(rel(b.force, e.force));
        ed.push(rel(b.rupture_gap, d));
    }
    assert!(ef.len() >= 280, "only {} of 300 fresh points answered", ef.len());
    ef.sort_by(f64::total_cmp);
    ed.sort_by(f64::total_cmp);
    let med = |v: &[f64]| v[v.len() / 2];
    eprintln!(
        "force: median {:e} max {:e}; rupture: median {:e} max {:e}",
        med(&ef),
        ef[ef.len() - 1],
        med(&ed),
        ed[ed.len() - 1]
    );
    // The stored figures describe the table: fresh medians below the stored p99, fresh maxima
    // within three times the stored maxima.
    assert!(med(&ef) < sf.p99 && ef[ef.len() - 1] < 3.0 * sf.max, "force {sf:?}");
    assert!(med(&ed) < sd.p99 && ed[ed.len() - 1] < 3.0 * sd.max, "rupture {sd:?}");
}

#[test]
fn nodes_are_reproduced_and_walls_are_the_r_zero_edge() {
    let t = shipped();
    let sp = t.spec;
    for &(ir, it, iv) in &[(0, 0, 0), (sp.r.n - 1, 3, 7), (5, 8, 12)] {
        let (r, th, v1) = sp.physical(ir, it, iv);
        let Ok(VolumeTableOutcome::NoBridge { rupture_gap: d }) = exact_bridge(r, th, v1, 1e9)
        else {
            panic!("no exact family at node ({ir}, {it}, {iv})")
        };
        let Ok(VolumeTableOutcome::NoBridge { rupture_gap: dt }) = t.query(r, th, v1, 1e9) else {
            panic!()
        };
        // Exact hits on r, theta and V take the node's value (up to the axes' rounding).
        assert!(rel(dt, d) < 1e-9, "node ({ir}, {it}, {iv}): {dt} vs {d}");
    }
    // r = 0 is a sphere at a wall: its answer is the exact wall bridge.
    let (th, v1) = (20.0, 1e-3);
    let Ok(VolumeTableOutcome::NoBridge { rupture_gap: d }) = exact_bridge(0.0, th, v1, 1e9) else {
        panic!()
    };
    let Ok(VolumeTableOutcome::Bridge(b)) = t.query(0.0, th, v1, 0.5 * d) else { panic!() };
    let Ok(VolumeTableOutcome::Bridge(e)) = exact_bridge(0.0, th, v1, 0.5 * d) else { panic!() };
    assert!(rel(b.force, e.force) < 1e-4, "{} vs {}", b.force, e.force);
    assert!(b.contact_radius2 > 0.0);
    // Beyond the rupture gap: no bridge; overlap: the bridge at contact.
    assert!(matches!(t.query(0.5, th, v1, 2.0 * d), Ok(VolumeTableOutcome::NoBridge { .. })));
    assert_eq!(t.query(0.5, th, v1, -0.1), t.query(0.5, th, v1, 0.0));
}

#[test]
fn a_small_table_round_trips_and_bad_files_and_inputs_are_refused() {
    let spec = volume_preset("small").unwrap();
    let mut spec = spec;
    // A corner of the small grid is enough for the file round trip.
    spec.r.n = 4;
    spec.theta.n = 4;
    spec.v.n = 4;
    spec.order = 4;
    spec.s.n = 6;
    let prov = Provenance { generator: "test".into(), command: "test".into(), solver: "x".into() };
    let t = VolumeTable::build(spec, prov, 20, None).unwrap();
    let dir = std::env::temp_dir().join(format!("cb-vol-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join("v.h5");
    t.save(&p).unwrap();
    let u = VolumeTable::load(&p).unwrap();
    assert_eq!(u.data.len(), t.data.len());
    assert!(u.data.iter().zip(&t.data).all(|(a, b)| a == b || (a.is_nan() && b.is_nan())));
    assert_eq!(u.check, t.check);
    // Every flipped bit is refused (checksums, bounds) or changes nothing: never a silent
    // change, a panic or a hang (variable-length strings, whose heap has no checksum, are not
    // written and not read).
    let same = |a: &VolumeTable| {
        a.spec == t.spec
            && a.mask == t.mask
            && a.check == t.check
            && a.data.iter().zip(&t.data).all(|(x, y)| x == y || (x.is_nan() && y.is_nan()))
            && a.rupture.iter().zip(&t.rupture).all(|(x, y)| x == y || (x.is_nan() && y.is_nan()))
    };
    let bytes = std::fs::read(&p).unwrap();
    let flipped = dir.join("flipped.h5");
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let (mut refused, mut harmless) = (0, 0);
    for _ in 0..300 {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        let bit = (seed % (bytes.len() as u64 * 8)) as usize;
        let mut b = bytes.clone();
        b[bit / 8] ^= 1 << (bit % 8);
        std::fs::write(&flipped, &b).unwrap();
        match VolumeTable::load(&flipped) {
            Err(e) => {
                assert!(e.to_string().contains("flipped.h5"), "{e}");
                refused += 1;
            }
            Ok(u) => {
                assert!(
                    same(&u),
                    "bit {bit} changed the volume table silently: spec {} mask {} check {:?} vs {:?}",
                    u.spec == t.spec,
                    u.mask == t.mask,
                    u.check,
                    t.check
                );
                harmless += 1;
            }
        }
    }
    eprintln!("300 flips of {} bytes: {refused} refused, {harmless} harmless", bytes.len());
    assert!(refused > 200, "{refused}");
    // An attribute the schema does not write is refused (a damaged name must not pass).
    let extra = dir.join("extra.h5");
    std::fs::copy(&p, &extra).unwrap();
    {
        let f = hdf5::File::open_rw(&extra).unwrap();
        f.new_attr::<f64>()
            .shape(())
            .create("check_force_bogus")
            .unwrap()
            .write_scalar(&1.0)
            .unwrap();
    }
    let e = VolumeTable::load(&extra).unwrap_err();
    assert!(e.to_string().contains("unexpected attribute"), "{e}");
    // A suction table is not a volume table; a directory is not a file.
    let e = VolumeTable::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../tables/default.h5"))
        .unwrap_err();
    assert!(e.to_string().contains("schema"), "{e}");
    let e = VolumeTable::load(&dir).unwrap_err();
    assert!(e.to_string().contains("regular"), "{e}");
    // Bad inputs name their field.
    let e = u.query(1.5, 10.0, 1e-3, 0.01).unwrap_err();
    assert!(e.to_string().contains("r = 1.5"), "{e}");
    let e = u.query(0.5, 10.0, -1.0, 0.01).unwrap_err();
    assert!(e.to_string().contains("volume"), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}
