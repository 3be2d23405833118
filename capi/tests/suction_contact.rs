//! Prepared constant-suction contacts (cb_suction_contact_*): the same bits as `Table::query`
//! and cb_bridge_at_suction at every gap, and errors, not crashes, for bad arguments.

use capbridge::*;
use std::ffi::CString;
use tablegen::table::{Table, TableOutcome};

fn path() -> String {
    format!("{}/../tables/default.h5", env!("CARGO_MANIFEST_DIR"))
}

fn open() -> *mut cb_table {
    let p = CString::new(path()).unwrap();
    let mut t = std::ptr::null_mut();
    assert_eq!(unsafe { cb_table_open(p.as_ptr(), &mut t) }, CB_OK);
    t
}

fn contact(t: *const cb_table, r: f64, theta: f64, h: f64) -> *mut cb_suction_contact {
    let mut c = std::ptr::null_mut();
    assert_eq!(unsafe { cb_suction_contact_new(t, r, theta, h, &mut c) }, CB_OK);
    assert!(!c.is_null());
    c
}

#[test]
fn a_prepared_contact_answers_what_the_table_query_answers() {
    let t = open();
    let table = Table::load_complete(std::path::Path::new(&path())).unwrap();
    // Seeded contacts over the table's range, between and on angle nodes.
    let mut seed = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut bridges, mut beyond) = (0, 0);
    for k in 0..300 {
        let r = (0.1f64.ln() * (1.0 - next())).exp();
        let theta = if k % 3 == 0 { 5.0 * (next() * 12.0).floor() } else { 60.0 * next() };
        let h = (0.1f64.ln() + next() * 1e6f64.ln()).exp();
        let c = contact(t, r, theta, h);
        let d = table.rupture_gap(r, theta, h).unwrap();
        let mut rg = 0.0;
        assert_eq!(unsafe { cb_suction_contact_rupture_gap(c, &mut rg) }, CB_OK);
        assert_eq!(rg, d);
        for j in 0..=40 {
            // From contact to 5 % beyond rupture, the fold itself included.
            let gap = match j {
                40 => d,
                _ => d * 1.05 * j as f64 / 39.0,
            };
            let mut a = cb_bridge::empty_for_tests();
            let mut b = cb_bridge::empty_for_tests();
            assert_eq!(unsafe { cb_suction_contact_bridge(c, gap, &mut a) }, CB_OK);
            assert_eq!(unsafe { cb_bridge_at_suction(t, r, gap, theta, h, &mut b) }, CB_OK);
            assert_eq!(a, b, "r {r} theta {theta} H {h} gap {gap}");
            match table.query(r, gap, theta, h).unwrap() {
                TableOutcome::Bridge(q) => {
                    bridges += 1;
                    assert_eq!(a.status, CB_STATUS_BRIDGE);
                    let got = [a.volume, a.force, a.delta1, a.delta2, a.rupture_gap];
                    assert_eq!(got, [q.volume, q.force, q.delta1, q.delta2, q.rupture_gap]);
                    assert_eq!(a.suction, h);
                }
                TableOutcome::NoBridge { rupture_gap } => {
                    beyond += 1;
                    assert_eq!((a.status, a.rupture_gap), (CB_STATUS_NO_BRIDGE, rupture_gap));
                }
            }
        }
        // Overlap is contact.
        let (mut a, mut b) = (cb_bridge::empty_for_tests(), cb_bridge::empty_for_tests());
        assert_eq!(unsafe { cb_suction_contact_bridge(c, -1e-3, &mut a) }, CB_OK);
        assert_eq!(unsafe { cb_bridge_at_suction(t, r, 0.0, theta, h, &mut b) }, CB_OK);
        assert_eq!(a, b);
        unsafe { cb_suction_contact_free(c) };
    }
    assert!(bridges > 1000 && beyond > 100, "{bridges} bridges, {beyond} beyond rupture");
    unsafe { cb_table_close(t) };
}

#[test]
fn bad_arguments_and_null_pointers_are_errors_not_crashes() {
    let t = open();
    let mut c = std::ptr::null_mut();
    for (r, theta, h) in [
        (1.5, 0.0, 10.0),      // r outside (0, 1]
        (0.05, 0.0, 10.0),     // r outside the table
        (0.5, 70.0, 10.0),     // theta outside the table
        (0.5, 0.0, 1e7),       // H outside the table
        (0.5, f64::NAN, 10.0), // NaN
        (0.5, 0.0, f64::INFINITY),
    ] {
        assert_eq!(unsafe { cb_suction_contact_new(t, r, theta, h, &mut c) }, CB_ERR_INVALID);
        assert!(c.is_null());
        assert!(!unsafe { std::ffi::CStr::from_ptr(cb_last_error()) }.is_empty());
    }
    let null = std::ptr::null_mut();
    assert_eq!(unsafe { cb_suction_contact_new(t, 0.5, 0.0, 10.0, null) }, CB_ERR_NULL);
    let nt = std::ptr::null();
    assert_eq!(unsafe { cb_suction_contact_new(nt, 0.5, 0.0, 10.0, &mut c) }, CB_ERR_NULL);
    assert!(c.is_null());
    let mut b = cb_bridge::empty_for_tests();
    let none = std::ptr::null();
    assert_eq!(unsafe { cb_suction_contact_bridge(none, 0.0, &mut b) }, CB_ERR_NULL);
    let c = contact(t, 0.5, 20.0, 10.0);
    // The contact outlives its table.
    unsafe { cb_table_close(t) };
    for gap in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(unsafe { cb_suction_contact_bridge(c, gap, &mut b) }, CB_ERR_INVALID);
        assert_eq!(b.status, CB_STATUS_OUT_OF_RANGE);
    }
    assert_eq!(unsafe { cb_suction_contact_bridge(c, 1e-3, std::ptr::null_mut()) }, CB_ERR_NULL);
    assert_eq!(unsafe { cb_suction_contact_bridge(c, 1e-3, &mut b) }, CB_OK);
    assert_eq!(b.status, CB_STATUS_BRIDGE);
    assert!(b.force > 0.0 && b.volume > 0.0);
    let mut d = 0.0;
    assert_eq!(unsafe { cb_suction_contact_rupture_gap(none, &mut d) }, CB_ERR_NULL);
    assert_eq!(unsafe { cb_suction_contact_rupture_gap(c, std::ptr::null_mut()) }, CB_ERR_NULL);
    unsafe { cb_suction_contact_free(c) };
    unsafe { cb_suction_contact_free(std::ptr::null_mut()) };
}
