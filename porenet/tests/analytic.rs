//! Throat entry radii and drainage of regular packings against closed forms derived here,
//! independently of the general three-circle code.

use packing::{Domain, Packing, Sphere};
use porenet::geometry::{inscribed_sphere, tet_geometry, Triangle};
use porenet::{drainage, DrainOptions, EntryModel, Network};
use std::f64::consts::PI;

/// MS-P radius (theta = 0) of `n` equal touching circles of radius 1 at the corners of a
/// regular polygon (n = 3: triangle, n = 4: square), from the symmetric closed form: each
/// corner's meniscus centre lies on the edge's bisector at height sqrt((1 + r)^2 - 1), and the
/// corner is the triangle (x_i, x_j, c) minus two disc sectors of angle beta = acos(1/(1 + r))
/// and the meniscus sector of angle pi - 2 beta.
fn msp_regular(n: usize) -> f64 {
    let nf = n as f64;
    let interior = PI - 2.0 * PI / nf; // polygon interior angle
    let area = nf / (4.0 * (PI / nf).tan()) * 4.0; // side 2
    let balance = |r: f64| {
        let beta = (1.0 / (1.0 + r)).acos();
        let gamma = PI - 2.0 * beta;
        let h = ((1.0 + r) * (1.0 + r) - 1.0).sqrt();
        let corner = h - beta - 0.5 * r * r * gamma;
        let a_eff = area - nf * 0.5 * interior - nf * corner;
        let l = nf * (interior - 2.0 * beta) + nf * r * gamma;
        a_eff - r * l
    };
    let (mut lo, mut hi) = (1e-6, 0.5);
    assert!(balance(lo) > 0.0 && balance(hi) < 0.0);
    for _ in 0..200 {
        let m = 0.5 * (lo + hi);
        if balance(m) > 0.0 {
            lo = m
        } else {
            hi = m
        }
    }
    lo
}

fn equilateral() -> Triangle {
    let x = [[0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [1.0, 3f64.sqrt(), 0.0]];
    Triangle::from_spheres(x, [1.0; 3])
}

#[test]
fn three_touching_equal_spheres() {
    let t = equilateral();
    let incircle = 2.0 / 3f64.sqrt() - 1.0;
    let e = (t.inscribed_radius() - incircle).abs();
    println!("inscribed circle {:.15} (exact {incircle:.15}), error {e:.1e}", t.inscribed_radius());
    assert!(e < 1e-12);
    let r = t.msp_radius(0.0).unwrap();
    let exact = msp_regular(3);
    println!("MS-P radius {r:.12} R, closed form {exact:.12} R, error {:.1e}", (r - exact).abs());
    assert!((r - exact).abs() < 1e-10, "{r} vs {exact}");
    // The MS-P meniscus is wider than the inscribed circle's tube model: 1 / r_MSP lies
    // between 1 / r_t and 2 / r_t.
    assert!(r < incircle && r > 0.5 * incircle);
}

#[test]
fn entry_radius_grows_with_contact_angle_and_is_rotation_invariant() {
    let t = equilateral();
    let mut last = 0.0;
    for th in [0.0, 10.0, 20.0, 30.0, 45.0, 60.0, 75.0] {
        let r = t.msp_radius(f64::to_radians(th)).unwrap();
        // The entry suction sigma / r falls with the contact angle.
        assert!(r > last, "theta {th}: {r} <= {last}");
        last = r;
        // Same throat moved and turned in 3-D, vertices in another order.
        let x = [[5.0, 1.0, 2.0], [5.0, 1.0 + 2.0, 2.0], [5.0 + 3f64.sqrt(), 2.0, 2.0]];
        let t2 = Triangle::from_spheres([x[2], x[0], x[1]], [1.0; 3]);
        let r2 = t2.msp_radius(f64::to_radians(th)).unwrap();
        assert!((r - r2).abs() < 1e-10 * r, "{r} vs {r2}");
    }
}

#[test]
fn pore_of_a_regular_tetrahedron_of_touching_spheres() {
    // Four touching unit spheres: inscribed sphere sqrt(6)/2 - 1, void = tetrahedron minus
    // four sectors of solid angle 3 acos(1/3) - pi.
    let s = 2.0;
    let x = [
        [0.0, 0.0, 0.0],
        [s, 0.0, 0.0],
        [s / 2.0, s * 3f64.sqrt() / 2.0, 0.0],
        [s / 2.0, s * 3f64.sqrt() / 6.0, s * (2.0f64 / 3.0).sqrt()],
    ];
    let r = inscribed_sphere(x, [1.0; 4]);
    assert!((r - (6f64.sqrt() / 2.0 - 1.0)).abs() < 1e-12, "{r}");
    let g = tet_geometry(x, [1.0; 4]);
    let vt = s * s * s / (6.0 * 2f64.sqrt());
    let omega = 3.0 * (1.0f64 / 3.0).acos() - PI;
    let void = vt - 4.0 * omega / 3.0;
    assert!((g.void_volume - void).abs() < 1e-12, "{} vs {void}", g.void_volume);
    // Overlapping spheres: the lens parts are added back, so shrinking the tetrahedron by 1 %
    // changes the void smoothly, and the void stays below the non-overlapping estimate.
    let xs: [[f64; 3]; 4] = x.map(|p| p.map(|v| v * 0.99));
    let g2 = tet_geometry(xs, [1.0; 4]);
    let naive = vt * 0.99f64.powi(3) - 4.0 * omega / 3.0;
    assert!(g2.void_volume > naive && g2.void_volume < g.void_volume, "{} {naive}", g2.void_volume);
}

/// Spheres of radius `r` on a lattice (unit cell `basis`, edge `a`), `n` cells a side, shifted
/// off the cut plane.
fn lattice(basis: &[[f64; 3]], a: f64, n: usize, r: f64) -> Packing {
    let mut s = Vec::new();
    let off = [0.1 * a, 0.2 * a, 0.3 * a];
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                for b in basis {
                    let p = [
                        (i as f64 + b[0]) * a + off[0],
                        (j as f64 + b[1]) * a + off[1],
                        (k as f64 + b[2]) * a + off[2],
                    ];
                    s.push(Sphere { pos: p, radius: r });
                }
            }
        }
    }
    let l = n as f64 * a;
    Packing::new(s, Domain::Periodic([l; 3])).unwrap()
}

/// `inlet_radius`: the MS-P radius of throats inside a hole that the cut plane opens to the
/// air (the octahedral hole's square section in FCC), which drain before the breakthrough.
fn check_drainage(p: &Packing, expected_radius: f64, inlet_radius: Option<f64>, r: f64) {
    let net = Network::build(p, 0).unwrap();
    let sigma = 0.0728;
    let phi = 1.0 - p.grains_volume() / net.cell_volume;
    println!(
        "{} pores, {} throats, void {:.6e} (cell - grains {:.6e}), porosity {phi:.4}",
        net.pores.len(),
        net.throats.len(),
        net.void_volume,
        net.cell_volume - p.grains_volume()
    );
    assert!(
        (net.void_volume - (net.cell_volume - p.grains_volume())).abs() < 1e-9 * net.cell_volume
    );
    let expected = sigma / (expected_radius * r);
    for trapping in [false, true] {
        let d = drainage(
            &net,
            &DrainOptions {
                theta_deg: 0.0,
                surface_tension: sigma,
                trapping,
                entry: EntryModel::Msp,
            },
        )
        .unwrap();
        let bt = d.breakthrough.unwrap();
        println!(
            "trapping {trapping}: breakthrough {bt:.6} Pa, expected {expected:.6} Pa, trapped {}",
            d.trapped
        );
        assert!((bt - expected).abs() < 1e-8 * expected, "{bt} vs {expected}");
        // Every pore that drains does so at the entry suction, except holes opened by the cut
        // (at their own section's entry suction, a few per cent of the pores).
        let early = inlet_radius.map(|x| sigma / (x * r));
        let mut n_early = 0;
        for s in &d.drain_suction {
            let at = |e: f64| (s - e).abs() < 1e-8 * e;
            if early.is_some_and(at) {
                n_early += 1;
            } else {
                assert!(!s.is_finite() || at(expected), "{s} vs {expected}");
            }
        }
        println!("{n_early} pores drained before the breakthrough, at {early:?} Pa");
        assert!(n_early * 20 < net.pores.len());
        let drained = d.drain_suction.iter().filter(|s| s.is_finite()).count();
        if !trapping {
            assert_eq!(drained, net.pores.len());
        } else {
            assert!(drained + d.trapped == net.pores.len() && drained > 0);
        }
    }
}

#[test]
fn drainage_of_fcc_enters_at_the_triangle_throat() {
    let r = 1e-4;
    let a = 2.0 * 2f64.sqrt() * r;
    let fcc = [[0.0, 0.0, 0.0], [0.5, 0.5, 0.0], [0.5, 0.0, 0.5], [0.0, 0.5, 0.5]];
    check_drainage(&lattice(&fcc, a, 5, r), msp_regular(3), Some(msp_regular(4)), r);
}

#[test]
fn drainage_of_simple_cubic_enters_at_the_square_throat() {
    // Each square face is split into two triangles by the triangulation; the MS-P balance of
    // each half (two touching edges, one open diagonal) is that of the square.
    let r = 1e-4;
    check_drainage(&lattice(&[[0.0; 3]], 2.0 * r, 6, r), msp_regular(4), None, r);
}

#[test]
fn imbibition_of_fcc_fills_tetrahedral_then_octahedral_holes() {
    // Inscribed spheres: sqrt(6)/2 - 1 in the tetrahedral holes, sqrt(2) - 1 in the octahedral
    // ones (each split into four tetrahedra sharing its centre); two tetrahedral holes and one
    // octahedral hole per sphere. The tetrahedral holes fill at 2 sigma / r_ins (below their
    // triangle throats' entry); the octahedral ones at the entry suction of their square
    // sections (MS-P of four touching circles), which is below 2 sigma / r_ins there: the fill
    // suction is bounded by the pore's throats.
    let r = 1e-4;
    let a = 2.0 * 2f64.sqrt() * r;
    let fcc = [[0.0, 0.0, 0.0], [0.5, 0.5, 0.0], [0.5, 0.0, 0.5], [0.0, 0.5, 0.5]];
    let p = lattice(&fcc, a, 5, r);
    let net = Network::build(&p, 0).unwrap();
    let sigma = 0.0728;
    let st = 2.0 * sigma / ((6f64.sqrt() / 2.0 - 1.0) * r);
    let so_own = 2.0 * sigma / ((2f64.sqrt() - 1.0) * r);
    let so = sigma / (msp_regular(4) * r);
    assert!(so < so_own && st < sigma / (msp_regular(3) * r));
    let o = porenet::ImbibeOptions {
        theta_deg: 0.0,
        surface_tension: sigma,
        air_trapping: false,
        snap_off: false,
        entry: EntryModel::Msp,
    };
    let w = porenet::imbibition(&net, &o).unwrap();
    let n = p.spheres().len();
    let near = |s: f64, e: f64| (s - e).abs() < 1e-9 * e;
    let nt = w.fill_suction.iter().filter(|s| near(**s, st)).count();
    let no = w.fill_suction.iter().filter(|s| near(**s, so)).count();
    println!("{nt} tetrahedral pores fill at {st:.1} Pa, {no} octahedral ones at {so:.1} Pa");
    assert_eq!((nt, no), (2 * n, 4 * n));
    // With trapped air and snap-off: some air stays, never more pores fill.
    let o2 = porenet::ImbibeOptions { air_trapping: true, snap_off: true, ..o };
    let w2 = porenet::imbibition(&net, &o2).unwrap();
    println!("trapped {} snapped {}", w2.trapped, w2.snapped);
    assert!(w2.trapped > 0 && w2.trapped < net.pores.len());
    for (a, b) in w.fill_suction.iter().zip(&w2.fill_suction) {
        assert!(b == a || *b == 0.0);
    }
}
