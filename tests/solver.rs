//! Accuracy of the exact solver against independent checks: the arc-length ODE (a second
//! formulation), the force invariant, self-convergence of the quadrature, symmetry and limits.

use tablegen::sample::{cases, Case};
use tablegen::shooting::shoot;
use tablegen::{rupture, solve, Bridge, BridgeSpec, Outcome, SolveError, SolveOptions};

fn bridge(spec: &BridgeSpec, gap: f64, opts: &SolveOptions) -> Bridge {
    match solve(spec, gap, opts).unwrap_or_else(|e| panic!("{spec:?} gap {gap}: {e}")) {
        Outcome::Bridge(b) => b,
        Outcome::NoBridge(b) => panic!("{spec:?} gap {gap}: no bridge (rupture {})", b.rupture_gap),
    }
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs().max(1e-300)
}

fn case_bridge(c: &Case) -> (BridgeSpec, Bridge) {
    let spec = BridgeSpec::new(c.r, c.theta, c.h).unwrap();
    let fold = rupture(&spec, &SolveOptions::default()).unwrap();
    let gap = c.frac * fold.rupture_gap;
    (spec, bridge(&spec, gap, &SolveOptions::default()))
}

#[test]
fn ode_second_formulation_agrees() {
    // RK4 with 1e5 steps over the profile's length: global error ~ (L/4000)^4, far below 1e-9.
    let mut worst = [0.0f64; 4];
    for c in cases(120, 11) {
        let (spec, b) = case_bridge(&c);
        let len_est = (b.gap + b.delta1.to_radians() * c.r + b.delta2.to_radians()) * 2.0;
        let ds = len_est / 100000.0;
        let shot = shoot(&spec, b.gap, b.delta1.to_radians(), ds, 10.0 * len_est)
            .unwrap_or_else(|| panic!("{c:?}: the ODE never reached sphere 2"));
        let e = [
            (shot.delta2.to_degrees() - b.delta2).abs() / b.delta2,
            shot.distance_residual.abs(),
            rel(shot.volume, b.volume),
            // At the far end of the integrated profile, not the start: the start's force is the
            // solver's own formula on the solver's own start point, and could not disagree.
            rel(shot.force_end, b.force),
        ];
        for k in 0..4 {
            worst[k] = worst[k].max(e[k]);
        }
        assert!(e[0] < 1e-9, "{c:?}: delta2 {} vs ODE {}", b.delta2, shot.delta2.to_degrees());
        assert!(e[1] < 1e-9, "{c:?}: contact point off sphere 2 by {:e}", shot.distance_residual);
        assert!(e[2] < 1e-9, "{c:?}: V {} vs ODE {}", b.volume, shot.volume);
        assert!(e[3] < 1e-9, "{c:?}: F {} vs ODE end {}", b.force, shot.force_end);
        assert!(shot.invariant_drift < 1e-10 * b.force, "{c:?}: drift {:e}", shot.invariant_drift);
    }
    eprintln!(
        "worst vs ODE: ddelta2 {:e}, distance {:e}, V {:e}, F {:e}",
        worst[0], worst[1], worst[2], worst[3]
    );
}

#[test]
fn quadrature_self_convergence() {
    // The same solves with a quadrature bound 1e16 times tighter (more nodes and panels).
    let fine = SolveOptions { quadrature_eps: 1e-32, ..SolveOptions::default() };
    let mut worst = [0.0f64; 4];
    for c in cases(80, 23) {
        let (spec, b) = case_bridge(&c);
        let f = bridge(&spec, b.gap, &fine);
        let e = [
            rel(b.volume, f.volume),
            rel(b.force, f.force),
            rel(b.delta1, f.delta1),
            rel(b.rupture_gap, f.rupture_gap),
        ];
        for k in 0..4 {
            worst[k] = worst[k].max(e[k]);
        }
        assert!(e.iter().all(|&x| x < 1e-11), "{c:?}: {e:?}");
        assert!(f.diagnostics.quadrature_nodes >= b.diagnostics.quadrature_nodes);
    }
    eprintln!(
        "self-convergence worst rel: V {:e} F {:e} delta1 {:e} Drupt {:e}",
        worst[0], worst[1], worst[2], worst[3]
    );
}

#[test]
fn equal_spheres_are_symmetric() {
    for c in cases(60, 5) {
        let (_, b) = case_bridge(&Case { r: 1.0, ..c });
        assert!(rel(b.delta1, b.delta2) < 1e-10, "{c:?}: {} vs {}", b.delta1, b.delta2);
        // The neck is then at mid-gap: phi2 = -phi1.
        assert!((b.phi.0 + b.phi.1).abs() < 1e-10, "{c:?}: {:?}", b.phi);
    }
}

#[test]
fn small_bridges_at_contact_pull_with_cos_theta() {
    // F* -> cos(theta) as the bridge volume -> 0 at contact (equal spheres).
    for theta in [0.0, 20.0, 40.0, 60.0] {
        let mut prev = f64::INFINITY;
        for h in [1e2, 1e3, 1e4, 1e5] {
            let spec = BridgeSpec::new(1.0, theta, h).unwrap();
            let b = bridge(&spec, 0.0, &SolveOptions::default());
            let err = (b.force - theta.to_radians().cos()).abs();
            assert!(err < prev, "theta {theta} H {h}: error {err} did not shrink from {prev}");
            prev = err;
        }
        assert!(prev < 5e-3, "theta {theta}: |F* - cos theta| = {prev} at H = 1e5");
    }
}

#[test]
fn family_has_one_fold_and_the_stable_root_is_unique() {
    // Sample D*(delta1) densely along the family: it rises to one maximum (the fold) and falls
    // through zero once; the solver's fold and contact bridge are those points.
    for c in cases(40, 77) {
        let spec = BridgeSpec::new(c.r, c.theta, c.h).unwrap();
        let fold = rupture(&spec, &SolveOptions::default()).unwrap();
        let at0 = bridge(&spec, 0.0, &SolveOptions::default());
        let d_end = at0.delta1.to_radians() * 1.2;
        let n = 400;
        let mut gaps = Vec::new();
        for i in 1..=n {
            let d1 = d_end * i as f64 / n as f64;
            if let Some(ct) = spec.contact(d1) {
                let (dx, ddx, _) = ct.profile.extent(ct.phi1, ct.phi2, 1e-16).unwrap();
                gaps.push((d1, ct.gap_and_slope(c.r, dx, ddx).0));
            }
        }
        let imax = (0..gaps.len()).max_by(|&a, &b| gaps[a].1.total_cmp(&gaps[b].1)).unwrap();
        for w in gaps[..=imax].windows(2) {
            assert!(w[1].1 >= w[0].1, "{c:?}: gap not rising before the fold at {:?}", w);
        }
        for w in gaps[imax..].windows(2) {
            assert!(w[1].1 <= w[0].1, "{c:?}: gap not falling after the fold at {:?}", w);
        }
        assert!(
            gaps[imax].1 <= fold.rupture_gap * (1.0 + 1e-12),
            "{c:?}: sampled max above D_rupt"
        );
        let step = d_end / n as f64;
        assert!((gaps[imax].0 - fold.delta1.to_radians()).abs() <= step, "{c:?}: fold location");
        let crossings = gaps.windows(2).filter(|w| w[0].1 > 0.0 && w[1].1 <= 0.0).count();
        assert!(crossings <= 1, "{c:?}: {crossings} zero crossings");
    }
}

#[test]
fn stable_branch_only_and_nothing_beyond_rupture() {
    for c in cases(40, 99) {
        let spec = BridgeSpec::new(c.r, c.theta, c.h).unwrap();
        let o = SolveOptions::default();
        let fold = rupture(&spec, &o).unwrap();
        let d = fold.rupture_gap;
        // Beyond the fold: no bridge, and the answer says where rupture is.
        match solve(&spec, d * (1.0 + 1e-9), &o).unwrap() {
            Outcome::NoBridge(b) => assert!(rel(b.rupture_gap, d) < 1e-12),
            Outcome::Bridge(b) => panic!("{c:?}: bridge beyond rupture: {b:?}"),
        }
        // Along the stable branch the filling angle falls as the gap opens, down to the fold's.
        // (The volume need not: at small H it first rises with the gap.)
        let mut prev_d1 = f64::INFINITY;
        for frac in [0.0, 0.25, 0.5, 0.75, 0.9, 0.99, 0.9999] {
            let b = bridge(&spec, frac * d, &o);
            assert!(b.delta1 < prev_d1, "{c:?}: delta1 rose with the gap at {frac}");
            assert!(b.volume >= fold.volume * (1.0 - 1e-12), "{c:?}: below the fold volume");
            assert!(b.delta1 >= fold.delta1 - 1e-9, "{c:?}: unstable side");
            prev_d1 = b.delta1;
        }
    }
}

#[test]
fn warm_solves_match_cold_solves() {
    for c in cases(60, 31) {
        let (spec, cold) = case_bridge(&c);
        // A neighbouring problem's solution as the guess.
        let near = BridgeSpec::new(c.r, c.theta, c.h * 1.01).unwrap();
        let g = match solve(&near, cold.gap, &SolveOptions::default()).unwrap() {
            Outcome::Bridge(b) | Outcome::NoBridge(b) => b.guess(),
        };
        let warm = bridge(&spec, cold.gap, &SolveOptions { guess: Some(g), ..Default::default() });
        assert!(rel(warm.volume, cold.volume) < 1e-12, "{c:?}: {} vs {}", warm.volume, cold.volume);
        assert!(rel(warm.rupture_gap, cold.rupture_gap) < 1e-13, "{c:?}");
    }
}

#[test]
fn bad_input_is_refused() {
    for (r, th, h) in [
        (0.0, 0.0, 1.0),
        (1.01, 0.0, 1.0),
        (f64::NAN, 0.0, 1.0),
        (0.5, -1.0, 1.0),
        (0.5, 90.0, 1.0),
        (0.5, 10.0, f64::INFINITY),
    ] {
        assert!(BridgeSpec::new(r, th, h).is_err(), "{r} {th} {h}");
    }
    let spec = BridgeSpec::new(0.5, 10.0, 10.0).unwrap();
    for gap in [-1e-9, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            solve(&spec, gap, &SolveOptions::default()),
            Err(tablegen::SolveError::Input(_))
        ));
    }
}

/// Checks a bridge against the ODE formulation (1e5 RK4 steps).
fn ode_check(spec: &BridgeSpec, b: &Bridge, what: &str) {
    let len_est = (b.gap + b.delta1.to_radians() * spec.r() + b.delta2.to_radians()) * 2.0;
    let shot = shoot(spec, b.gap, b.delta1.to_radians(), len_est / 1e5, 10.0 * len_est)
        .unwrap_or_else(|| panic!("{what}: the ODE never met sphere 2"));
    assert!(
        rel(shot.delta2.to_degrees(), b.delta2) < 1e-9,
        "{what}: delta2 {} vs {}",
        b.delta2,
        shot.delta2.to_degrees()
    );
    assert!(shot.distance_residual.abs() < 1e-10, "{what}: {:e}", shot.distance_residual);
    assert!(rel(shot.volume, b.volume) < 1e-9, "{what}: V {} vs ODE {}", b.volume, shot.volume);
}

#[test]
fn corners_of_the_domain() {
    // Small r, small and large H, large theta, at contact and just before rupture: each either
    // solves (and then agrees with the ODE) or it is a test failure.
    let mut no_neck = 0;
    for r in [0.05, 0.3, 1.0] {
        for theta in [0.0, 45.0, 80.0] {
            for h in [0.01, 1.0, 1e3, 1e5] {
                let spec = BridgeSpec::new(r, theta, h).unwrap();
                let fold = rupture(&spec, &SolveOptions::default()).unwrap();
                ode_check(&spec, &fold, &format!("fold r {r} theta {theta} H {h}"));
                for frac in [0.0, 0.5, 1.0 - 1e-8] {
                    let b = bridge(&spec, frac * fold.rupture_gap, &SolveOptions::default());
                    ode_check(&spec, &b, &format!("r {r} theta {theta} H {h} frac {frac}"));
                    if b.neck_radius.is_none() {
                        no_neck += 1;
                        assert!(b.delta1 + theta > 90.0 || b.phi.0 >= 0.0 || b.phi.1 <= 0.0);
                    }
                }
            }
        }
    }
    // Bridges without a neck occur in this set (small r, small H, large theta) and were solved.
    assert!(no_neck >= 5, "only {no_neck} neckless bridges in the corner set");
}

#[test]
fn engulfing_bridge_on_a_small_sphere() {
    // r = 0.05 at H = 0.01: the small sphere is wetted past its equator (delta1 > 90 deg).
    let spec = BridgeSpec::new(0.05, 0.0, 0.01).unwrap();
    let b = bridge(&spec, 0.0, &SolveOptions::default());
    assert!(b.delta1 > 90.0, "delta1 = {}", b.delta1);
    assert!(b.neck_radius.is_none());
    ode_check(&spec, &b, "engulfing");
}

#[test]
fn zero_and_negative_suction_solve_or_fail_explicitly() {
    let mut solved = 0;
    for h in [0.0, -0.1, -0.5, -1.0, -3.0] {
        for (r, theta) in [(1.0, 0.0), (0.5, 30.0), (0.2, 60.0)] {
            let spec = BridgeSpec::new(r, theta, h).unwrap();
            match rupture(&spec, &SolveOptions::default()) {
                Ok(fold) => {
                    for frac in [0.0, 0.5] {
                        if let Ok(Outcome::Bridge(b)) =
                            solve(&spec, frac * fold.rupture_gap, &SolveOptions::default())
                        {
                            ode_check(&spec, &b, &format!("r {r} theta {theta} H {h} frac {frac}"));
                            solved += 1;
                        }
                    }
                }
                // Valid input: only a solver failure may be reported, and it says which.
                Err(e) => {
                    assert!(!matches!(e, SolveError::Input(_)), "r {r} theta {theta} H {h}: {e}")
                }
            }
        }
    }
    assert!(solved >= 6, "H <= 0: only {solved} bridges solved");
}

#[test]
fn far_outside_the_domain_it_answers_or_says_why() {
    // Never a panic, a NaN, a non-positive volume or a bridge beyond rupture: either a finite,
    // checked answer or an explicit error.
    let (mut ok, mut failed) = (0, 0);
    for r in [1e-3, 0.01, 0.05, 1.0] {
        for theta in [0.0, 60.0, 85.0, 89.99] {
            for h in [1e-8, 1e-4, 0.01, 1e2, 1e6, 1e8] {
                let spec = BridgeSpec::new(r, theta, h).unwrap();
                let fold = match rupture(&spec, &SolveOptions::default()) {
                    Ok(f) => f,
                    Err(e) => {
                        assert!(!matches!(e, SolveError::Input(_)), "r {r} th {theta} H {h}: {e}");
                        failed += 1;
                        continue;
                    }
                };
                assert!(fold.rupture_gap.is_finite() && fold.rupture_gap > 0.0, "{fold:?}");
                for frac in [0.0, 0.5, 1.0 - 1e-9, 1.5] {
                    match solve(&spec, frac * fold.rupture_gap, &SolveOptions::default()) {
                        Ok(Outcome::Bridge(b)) => {
                            assert!(frac <= 1.0, "r {r} theta {theta} H {h}: bridge past rupture");
                            for v in [b.volume, b.force, b.delta1, b.delta2, b.area] {
                                assert!(v.is_finite() && v > 0.0, "r {r} th {theta} H {h}: {b:?}");
                            }
                            // Tiny bridges lose digits to V = V_profile - caps; the estimate
                            // must say so rather than claim full precision.
                            let cancel = b.diagnostics.volume_error_estimate / 1e-15;
                            assert!(cancel >= 1.0, "r {r} th {theta} H {h}: {:?}", b.diagnostics);
                            ok += 1;
                        }
                        Ok(Outcome::NoBridge(_)) => assert!(frac > 1.0),
                        Err(e) => {
                            assert!(
                                !matches!(e, SolveError::Input(_)),
                                "r {r} th {theta} H {h}: {e}"
                            );
                            failed += 1;
                        }
                    }
                }
            }
        }
    }
    eprintln!("outside the domain: {ok} solved, {failed} explicit failures");
    assert!(ok > 200);
    // Far outside the accuracy domain, but most cases must still be answered.
    assert!(failed * 4 < ok, "{failed} failures against {ok} answers");
}

#[test]
fn warm_start_from_the_fold_itself() {
    // The table builder starts each gap from the fold's solution: a guess at the fold must
    // still reach the stable root (it once stalled there, slope ~ 0).
    for c in cases(40, 5150) {
        let spec = BridgeSpec::new(c.r, c.theta, c.h).unwrap();
        let fold = rupture(&spec, &SolveOptions::default()).unwrap();
        let warm = SolveOptions { guess: Some(fold.guess()), ..SolveOptions::default() };
        for frac in [0.999, 0.9, 0.5, 0.0] {
            let g = frac * fold.rupture_gap;
            let a = bridge(&spec, g, &warm);
            let b = bridge(&spec, g, &SolveOptions::default());
            assert!(
                rel(a.volume, b.volume) < 1e-10,
                "{c:?} frac {frac}: {} vs {}",
                a.volume,
                b.volume
            );
        }
    }
}
