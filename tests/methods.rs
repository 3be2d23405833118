//! The seed's methods and the closed forms: the behaviour the comparison found, pinned.

use tablegen::methods::closed_forms as cf;
use tablegen::methods::{Method, MethodError, MethodOutcome};
use tablegen::{rupture, solve, BridgeSpec, Outcome, SolveOptions};

fn exact(spec: &BridgeSpec, gap: f64) -> tablegen::Bridge {
    match solve(spec, gap, &SolveOptions::default()).unwrap() {
        Outcome::Bridge(b) => b,
        Outcome::NoBridge(_) => panic!("no exact bridge"),
    }
}

fn method_bridge(
    m: Method,
    spec: &BridgeSpec,
    gap: f64,
) -> Result<tablegen::methods::MethodBridge, String> {
    match m.solve(spec, gap) {
        Ok(MethodOutcome::Bridge(b)) => Ok(b),
        Ok(MethodOutcome::NoBridge { .. }) => Err("no bridge".into()),
        Err(e) => Err(e.to_string()),
    }
}

#[test]
fn toroidal_error_shrinks_as_bridges_get_small() {
    for theta in [0.0, 30.0] {
        let mut prev = f64::INFINITY;
        for h in [10.0, 100.0, 1e3, 1e4] {
            let spec = BridgeSpec::new(1.0, theta, h).unwrap();
            let e = exact(&spec, 0.0);
            let t = method_bridge(Method::Toroidal, &spec, 0.0).unwrap();
            let err = (t.volume - e.volume).abs() / e.volume;
            assert!(err < prev, "theta {theta} H {h}: {err} not below {prev}");
            prev = err;
        }
        assert!(prev < 0.01, "theta {theta}: toroidal volume error {prev} at H = 1e4");
    }
}

#[test]
fn soulie_fit_outside_its_range_says_so() {
    // r = 0.1 is outside the fitted range: the gorge method must not answer.
    let spec = BridgeSpec::new(0.1, 0.0, 100.0).unwrap();
    match Method::Gorge.solve(&spec, 0.0) {
        Err(MethodError::OutOfRange(m)) => assert!(m.contains("r = 0.1")),
        o => panic!("{o:?}"),
    }
    assert!(matches!(
        cf::soulie_force(0.5, 0.0, 70f64.to_radians(), 1e-3),
        Err(MethodError::OutOfRange(_))
    ));
}

#[test]
fn polynomial_fails_where_the_map_says() {
    // Steep contact lines at high suction (theta = 0, H = 1e3): refused, not wrong.
    let spec = BridgeSpec::new(1.0, 0.0, 1e3).unwrap();
    assert!(Method::Polynomial(8).solve(&spec, 0.0).is_err());
    // No neck (small sphere, low suction): refused.
    let spec = BridgeSpec::new(0.05, 0.0, 0.01).unwrap();
    assert!(Method::Polynomial(8).solve(&spec, 0.0).is_err());
    // Moderate suction and contact angle: within 1e-3 of the exact volume.
    let spec = BridgeSpec::new(0.5, 30.0, 10.0).unwrap();
    let d = rupture(&spec, &SolveOptions::default()).unwrap().rupture_gap;
    for frac in [0.0, 0.5] {
        let e = exact(&spec, frac * d);
        let p = method_bridge(Method::Polynomial(8), &spec, frac * d).unwrap();
        assert!(
            (p.volume / e.volume - 1.0).abs() < 1e-3,
            "frac {frac}: {} vs {}",
            p.volume,
            e.volume
        );
    }
}

#[test]
fn no_method_returns_the_unstable_branch() {
    // Well inside the stable branch every answer must have delta1 beyond the exact fold's
    // (the unstable bridge has a smaller filling angle than the fold). A method that refused
    // every case would pass that vacuously: each must answer a stated number of the 12 cases.
    let methods = [Method::Toroidal, Method::Gorge, Method::Polynomial(8), Method::Exact];
    let mut answered = [0usize; 4];
    for (r, th, h) in [(1.0, 0.0, 10.0), (0.5, 30.0, 100.0), (0.8, 40.0, 1e3), (1.0, 20.0, 1.0)] {
        let spec = BridgeSpec::new(r, th, h).unwrap();
        let fold = rupture(&spec, &SolveOptions::default()).unwrap();
        for frac in [0.0, 0.4, 0.8] {
            for (k, &m) in methods.iter().enumerate() {
                if let Ok(b) = method_bridge(m, &spec, frac * fold.rupture_gap) {
                    answered[k] += 1;
                    assert!(
                        b.delta1 > fold.delta1,
                        "{} at r {r} theta {th} H {h} frac {frac}: delta1 {} below the fold's {}",
                        m.name(),
                        b.delta1,
                        fold.delta1
                    );
                }
            }
        }
    }
    eprintln!("answered of 12: toroidal, gorge, polynomial, exact = {answered:?}");
    assert_eq!(answered[3], 12, "the exact solver answers every case");
    assert!(answered[0] >= 9 && answered[1] >= 6 && answered[2] >= 6, "{answered:?}");
}

#[test]
fn lian_rupture_matches_the_exact_constant_volume_rupture_for_small_wetting_bridges() {
    for v in [1e-4, 1e-3] {
        let (d, _) = tablegen::volume::rupture_at_volume(1.0, 0.0, v).unwrap();
        let lian = cf::lian_rupture(1.0, 0.0, v).unwrap();
        assert!((lian / d - 1.0).abs() < 0.02, "V {v}: Lian {lian} exact {d}");
        // ... and it is a different, much longer distance than the constant-suction fold.
        let e = tablegen::BridgeSpec::new(1.0, 0.0, 60.0).unwrap();
        let fold = rupture(&e, &SolveOptions::default()).unwrap();
        assert!(fold.rupture_gap < 0.5 * d || fold.volume > v);
    }
}

#[test]
fn every_method_refuses_bad_input() {
    let spec = BridgeSpec::new(0.5, 10.0, 10.0).unwrap();
    for m in [Method::Toroidal, Method::Gorge, Method::Polynomial(8), Method::Exact] {
        assert!(matches!(m.solve(&spec, -1.0), Err(MethodError::Input(_))), "{}", m.name());
        assert!(matches!(m.solve(&spec, f64::NAN), Err(MethodError::Input(_))), "{}", m.name());
    }
}
