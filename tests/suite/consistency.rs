//! (e) Consistency: every force equals minus the finite-difference derivative of its energy,
//! and a free-floating body conserves linear and angular momentum to round-off.
//!
//! # The tolerance of the derivatives: REL = 1e-6 of the force scale
//! A central difference (E(x + h) - E(x - h)) / 2h with step h differs from E'(x) by the
//! truncation h^2 E''' / 6 and by the round-off dE / h, where dE, the rounding of the energy, is
//! the force times the rounding of the coordinates the energy is computed from: dE ~ F eps |x|
//! (eps = 2.2e-16, |x| the size of the coordinates, not of the deformation: a gap is a
//! difference of positions, each rounded to its own ulp). The relative round-off of a force is
//! therefore eps |x| / h, and of a moment (scale F r, rotation step theta) eps |x| / (r theta).
//! The energies are smooth on the scale of the body (springs and penalties quadratic in the
//! gaps, the quartic Saint Venant-Kirchhoff energy, bond directions that turn on the scale of the
//! bond length L), so the truncation is tiny. Per check (worst relative error measured, printed
//! with `--nocapture`):
//!
//! | check | step | abs x | round-off | truncation | measured |
//! |---|---|---|---|---|---|
//! | hexahedron forces | 1e-9 m | 5e-4 m | 1.1e-10 | h^2 / (6 strain l^2) = 1.7e-13 | 5.6e-10 |
//! | bond forces | 1e-9 m | 1e-3 m | 2.2e-10 | h^2 / (6 L^2) = 1.7e-13 | 3.2e-10 |
//! | bond and link moments | 1e-7 rad | 1e-3 m, r = 5e-4 m | 4.4e-9 | theta^2 / 6 = 1.7e-15 | 1.3e-9 |
//! | link forces | 1e-9 m | 1e-3 m | 2.2e-10 | 0 (quadratic) | 1.7e-11 |
//! | flat impactor | 1e-10 m | 1e-2 m | 2.2e-8 | 0 (quadratic) | 4.0e-9 |
//! | supports | 1e-10 m | 1e-3 m | 2.2e-9 | 0 (quadratic) | 3.4e-10 |
//! | sphere impactor | 1e-10 m | 0.1 m | 2.2e-7 | h^2 / (6 R overlap) = 1e-14 | 1.9e-8 |
//!
//! (several roundings add up, so the measured errors reach a few times the one-rounding
//! estimate). REL = 1e-6 lies above the largest estimate (the sphere's, 2.2e-7: its points are
//! 0.1 m from the origin) and far below the error of a wrong force (a missing term, a factor or
//! a sign is an error of order 1 of the scale).

use lg_testkit as common;

use common::Rng;
use laminated_glass::contact::{ContactShape, RigidImpactor, SupportContacts};
use laminated_glass::coupling::face_point::FacePointLinks;
use laminated_glass::coupling::four_point::link_force;
use laminated_glass::de::bond::bond_forces;
use laminated_glass::fe::ElementType;
use laminated_glass::scene::{DeZone, Material, Scene};
use laminated_glass::solver::Model;
use laminated_glass::{Mat3, Vec3};
use nalgebra::{Rotation3, UnitQuaternion};

const REL: f64 = 1e-6;

fn rotated(r: &Mat3, axis: usize, angle: f64) -> Mat3 {
    let mut v = Vec3::zeros();
    v[axis] = angle;
    Rotation3::from_scaled_axis(v).into_inner() * r
}

fn check(name: &str, analytic: Vec3, fd: Vec3, scale: f64) {
    let err = (analytic - fd).norm();
    println!("{name}: error {:.2e} of the scale", err / scale);
    assert!(err <= REL * scale, "{name}: analytic {analytic:?} vs FD {fd:?} (error {err:e}, scale {scale:e})");
}

fn random_rotation(rng: &mut Rng, size: f64) -> Mat3 {
    UnitQuaternion::from_scaled_axis(Vec3::new(rng.next(), rng.next(), rng.next()) * size)
        .to_rotation_matrix()
        .into_inner()
}

#[test]
fn hexahedron_forces_are_the_gradient_of_its_energy() {
    let mut rng = Rng(7);
    for mat in [Material::GLASS, Material::PVB, Material::SUPPORT] {
        let l = 1e-3;
        let ty = ElementType::new([l, l, l], mat);
        let signs = laminated_glass::fe::incompatible_modes::NODE_SIGNS;
        // a large rigid rotation plus a 1e-3 random deformation; the step h below is 1e-3 of the
        // deformation (round-off eps |x| / h = 1.1e-10, module doc)
        let rot = random_rotation(&mut rng, 1.0);
        let x: [Vec3; 8] = std::array::from_fn(|a| {
            rot * (Vec3::new(signs[a][0], signs[a][1], signs[a][2]) * (0.5 * l)
                + Vec3::new(rng.next(), rng.next(), rng.next()) * (1e-3 * l))
        });
        let mut f = [Vec3::zeros(); 8];
        ty.forces::<true>(&x, &mut f);
        let scale = f.iter().map(|v| v.norm()).fold(0.0, f64::max);
        let h = 1e-6 * l;
        for a in 0..8 {
            let mut fd = Vec3::zeros();
            for d in 0..3 {
                let (mut xp, mut xm) = (x, x);
                xp[a][d] += h;
                xm[a][d] -= h;
                fd[d] = -(ty.energy(&xp) - ty.energy(&xm)) / (2.0 * h);
            }
            check(&format!("hex node {a}"), f[a], fd, scale);
        }
        // Objectivity: a rigid rotation of the deformed element leaves the energy unchanged, to
        // round-off. The rotated positions are rounded by eps |x| (|x| = 5e-4 m) against a
        // deformation of 1e-6 m, and the Green strain 1/2 (F^T F - I) is formed with an
        // absolute error ~eps against strains of 1e-3: either way a relative error of the energy
        // ~2 eps / 1e-3 = 4.4e-13 (measured 2.0e-13 to 4.6e-13). Tolerance 1e-11, 20x that; a
        // non-objective energy (a small-strain one, say) would change by a factor of order
        // (rotation / strain)^2 = 1e6 under this 2 rad rotation.
        let q = random_rotation(&mut rng, 2.0);
        let xr: [Vec3; 8] = std::array::from_fn(|a| q * x[a]);
        let (e0, e1) = (ty.energy(&x), ty.energy(&xr));
        println!("objectivity: relative energy change {:.2e}", (e0 - e1).abs() / e0);
        assert!((e0 - e1).abs() <= 1e-11 * e0, "energy not invariant: {e0} vs {e1}");
    }
}

#[test]
fn bond_forces_and_moments_are_the_gradient_of_its_energy() {
    let mut rng = Rng(11);
    let r = 0.5e-3;
    for half in [Vec3::new(r, 0.0, 0.0), Vec3::new(r, r, 0.0), Vec3::new(0.0, -r, r)] {
        let xi = Vec3::new(rng.next(), rng.next(), rng.next()) * 1e-5;
        let xj = xi + half * 2.0 + Vec3::new(rng.next(), rng.next(), rng.next()) * 1e-5;
        let ri = random_rotation(&mut rng, 0.02);
        let rj = random_rotation(&mut rng, 0.02);
        let (kn, ks) = (2.7e7, 0.7e7);
        let b = bond_forces(&xi, &xj, &ri, &rj, &half, kn, ks);
        let energy = |xi: &Vec3, xj: &Vec3, ri: &Mat3, rj: &Mat3| bond_forces(xi, xj, ri, rj, &half, kn, ks).energy;
        let scale = b.attached.norm();
        // Steps: 1e-9 m, 1e-4 of the 1e-5 m gaps (round-off eps |x| / h = 2.2e-10 with
        // |x| = 1e-3 m), and 1e-7 rad, 5e-6 of the 0.02 rad rotations: the moment's round-off is
        // eps |x| / (r theta) = 4.4e-9 and its truncation theta^2 / 6 = 1.7e-15 (module doc).
        let h = 1e-9;
        let (mut fi, mut fj) = (Vec3::zeros(), Vec3::zeros());
        let (mut mi, mut mj) = (Vec3::zeros(), Vec3::zeros());
        for d in 0..3 {
            let mut e = Vec3::zeros();
            e[d] = h;
            fi[d] = -(energy(&(xi + e), &xj, &ri, &rj) - energy(&(xi - e), &xj, &ri, &rj)) / (2.0 * h);
            fj[d] = -(energy(&xi, &(xj + e), &ri, &rj) - energy(&xi, &(xj - e), &ri, &rj)) / (2.0 * h);
            let th = 1e-7;
            mi[d] = -(energy(&xi, &xj, &rotated(&ri, d, th), &rj) - energy(&xi, &xj, &rotated(&ri, d, -th), &rj))
                / (2.0 * th);
            mj[d] = -(energy(&xi, &xj, &ri, &rotated(&rj, d, th)) - energy(&xi, &xj, &ri, &rotated(&rj, d, -th)))
                / (2.0 * th);
        }
        check("bond force on i", b.attached + b.center, fi, scale);
        check("bond force on j", -(b.attached + b.center), fj, scale);
        check("bond moment on i", b.moment_i, mi, scale * r);
        check("bond moment on j", b.moment_j, mj, scale * r);
    }
}

#[test]
fn link_forces_and_moments_are_the_gradient_of_their_energy() {
    let mut rng = Rng(5);
    let r = 0.5e-3;
    let k = 4.6e5;
    let offset = Vec3::new(r, r, -r);
    let xd = Vec3::new(rng.next(), rng.next(), rng.next()) * 1e-5;
    let rd = random_rotation(&mut rng, 0.05);
    let xn = xd + offset + Vec3::new(rng.next(), rng.next(), rng.next()) * 1e-5;
    let (f, arm, _) = link_force(&xd, &rd, &offset, &xn, k);
    let e = |xd: &Vec3, rd: &Mat3, xn: &Vec3| link_force(xd, rd, &offset, xn, k).2;
    // As for the bond: 1e-9 m against gaps of 1e-5 m (round-off 2.2e-10; the link energy is
    // quadratic in the positions, no truncation) and 1e-7 rad for the moment (round-off
    // eps |x| / (r theta) = 4.4e-9; truncation theta^2 / 6, as the third derivative in theta of
    // 1/2 k |x_n - x_d - R(theta) a|^2 is of the size of the moment).
    let h = 1e-9;
    let (mut fd_d, mut fd_n, mut md) = (Vec3::zeros(), Vec3::zeros(), Vec3::zeros());
    for d in 0..3 {
        let mut v = Vec3::zeros();
        v[d] = h;
        fd_d[d] = -(e(&(xd + v), &rd, &xn) - e(&(xd - v), &rd, &xn)) / (2.0 * h);
        fd_n[d] = -(e(&xd, &rd, &(xn + v)) - e(&xd, &rd, &(xn - v))) / (2.0 * h);
        md[d] = -(e(&xd, &rotated(&rd, d, 1e-7), &xn) - e(&xd, &rotated(&rd, d, -1e-7), &xn)) / 2e-7;
    }
    let scale = f.norm();
    check("four-point link force on the DE (Eq. 19)", f, fd_d, scale);
    check("four-point link force on the node (Eq. 21)", -f, fd_n, scale);
    check("four-point link moment (Eq. 20)", arm.cross(&f), md, scale * r);

    // face-point links: the force on the face spread by the bilinear shape functions at the
    // linked point; a surface-centre link (N_a = 1/4) and a point off the face's centre
    let nodes_x: Vec<Vec3> =
        (0..4).map(|_| xd + Vec3::new(0.0, r, 0.0) + Vec3::new(rng.next(), rng.next(), rng.next()) * 1e-5).collect();
    let (tu, tv) = (0.5 + 0.4 * rng.next(), 0.5 + 0.4 * rng.next());
    for (what, weights) in [
        ("surface-centre", [0.25; 4]),
        ("face-point", [(1.0 - tu) * (1.0 - tv), (1.0 - tu) * tv, tu * (1.0 - tv), tu * tv]),
    ] {
        let links = FacePointLinks {
            de: vec![0],
            nodes: vec![[0, 1, 2, 3]],
            weights: vec![weights],
            offset: vec![Vec3::new(0.3 * r, r, -0.2 * r)],
            stiffness: vec![k],
        };
        let (mut df, mut dm, mut nf) = (vec![Vec3::zeros()], vec![Vec3::zeros()], vec![Vec3::zeros(); 4]);
        links.accumulate::<true>(&[xd], &[rd], &nodes_x, &mut df, &mut dm, &mut nf);
        let energy = |x: &Vec3, rot: &Mat3, nodes: &[Vec3]| links.link_force(0, &[*x], &[*rot], nodes).2;
        let (mut fd_d, mut md) = (Vec3::zeros(), Vec3::zeros());
        for d in 0..3 {
            let v = Vec3::from_fn(|i, _| if i == d { h } else { 0.0 });
            fd_d[d] = -(energy(&(xd + v), &rd, &nodes_x) - energy(&(xd - v), &rd, &nodes_x)) / (2.0 * h);
            md[d] = -(energy(&xd, &rotated(&rd, d, 1e-7), &nodes_x) - energy(&xd, &rotated(&rd, d, -1e-7), &nodes_x))
                / 2e-7;
        }
        let scale = df[0].norm();
        check(&format!("{what} link force on the DE"), df[0], fd_d, scale);
        check(&format!("{what} link moment on the DE"), dm[0], md, scale * r);
        for a in 0..4 {
            let mut fd = Vec3::zeros();
            for d in 0..3 {
                let (mut p, mut m) = (nodes_x.clone(), nodes_x.clone());
                p[a][d] += h;
                m[a][d] -= h;
                fd[d] = -(energy(&xd, &rd, &p) - energy(&xd, &rd, &m)) / (2.0 * h);
            }
            check(&format!("{what} link force on a node"), nf[a], fd, scale);
        }
        // momentum: the forces sum to zero and so do their moments about the origin (the DE's
        // at its linked point: moment M_d about its centre plus x_d x f_d)
        let total = df[0] + nf.iter().sum::<Vec3>();
        let moment = dm[0] + xd.cross(&df[0]) + nodes_x.iter().zip(&nf).map(|(x, f)| x.cross(f)).sum::<Vec3>();
        assert!(total.norm() <= 1e-12 * scale, "{what}: net force {total:?}");
        assert!(moment.norm() <= 1e-12 * scale * xd.norm().max(r), "{what}: net moment {moment:?}");
    }
}

/// An impactor whose lowest point is at y = 1 cm, over node 0 and DE 0 (radius r).
fn one_node_one_de_impactor(shape: ContactShape, r: f64) -> RigidImpactor {
    RigidImpactor {
        shape,
        mass: 1.0,
        bottom: 1e-2,
        nodes: vec![0],
        node_stiffness: vec![3e7],
        des: vec![0],
        de_stiffness: vec![5e7],
        radius: r,
        ..Default::default()
    }
}

#[test]
fn contact_forces_are_the_gradient_of_their_energy() {
    let r = 0.5e-3;
    let mut imp = one_node_one_de_impactor(ContactShape::Flat, r);
    let nodes = vec![Vec3::new(0.0, 1e-2 + 2e-6, 0.0)];
    let des = vec![Vec3::new(1e-3, 1e-2 - r + 3e-6, 0.0)];
    let eval = |imp: &mut RigidImpactor, n: &[Vec3], d: &[Vec3]| {
        let (mut nf, mut df) = (vec![Vec3::zeros()], vec![Vec3::zeros()]);
        let e = imp.accumulate::<true>(n, &mut nf, d, &mut df);
        (e, nf[0], df[0], imp.force)
    };
    let (_, nf, df, force) = eval(&mut imp, &nodes, &des);
    // Step 1e-10 m, 1/20 to 1/30 of the 2-3 um overlaps, so both points stay in contact on both
    // sides of the difference (the penalty's kink at zero overlap is 2e4 steps away). The
    // penalty is quadratic in the overlap: no truncation; the round-off is eps |x| / h with the
    // points at y ~ 1e-2 m: 2.2e-8 (module doc). The same for the supports, at |x| <= 1e-3 m.
    let h = 1e-10;
    let fd = |imp: &mut RigidImpactor, which: usize| {
        let (mut np, mut nm, mut dp, mut dm) = (nodes.clone(), nodes.clone(), des.clone(), des.clone());
        if which == 0 {
            np[0].y += h;
            nm[0].y -= h;
        } else {
            dp[0].y += h;
            dm[0].y -= h;
        }
        -(eval(imp, &np, &dp).0 - eval(imp, &nm, &dm).0) / (2.0 * h)
    };
    check("impactor on a node", nf, Vec3::new(0.0, fd(&mut imp, 0), 0.0), force);
    check("impactor on a DE", df, Vec3::new(0.0, fd(&mut imp, 1), 0.0), force);
    // the impactor feels the reaction: -dW/d(bottom)
    let e_at = |imp: &mut RigidImpactor, b: f64| {
        imp.bottom = b;
        eval(imp, &nodes, &des).0
    };
    let fd_imp = -(e_at(&mut imp, 1e-2 + h) - e_at(&mut imp, 1e-2 - h)) / (2.0 * h);
    check("impactor reaction", Vec3::new(0.0, force, 0.0), Vec3::new(0.0, fd_imp, 0.0), force);

    // support pairs: node 0 (support top) under node 1 (beam), node 2 (support top) under DE 0;
    // and an edge-bead spring on node 1, displaced from its rest position in x, y and z
    let bead = laminated_glass::contact::EdgeBead { nodes: vec![1], stiffness: vec![Vec3::new(1e6, 5e6, 2e6)] };
    let sup = SupportContacts {
        lower: vec![0],
        upper: vec![1],
        stiffness: vec![2e7],
        de_node: vec![2],
        de: vec![0],
        de_side: vec![1.0],
        de_stiffness: vec![3e7],
        radius: r,
        gap_bias: 0.0,
        bead,
    };
    let x = vec![Vec3::new(0.0, 1e-6, 0.0), Vec3::new(0.0, 0.0, 0.0), Vec3::new(1e-3, 2e-6, 0.0)];
    // reference positions (only the bead reads them): node 1 rests off its current place
    let x0 = vec![Vec3::zeros(), Vec3::new(-2e-6, 1e-6, 3e-6), Vec3::zeros()];
    let xd = vec![Vec3::new(1e-3, r, 0.0)];
    let e = |x: &[Vec3], d: &[Vec3]| {
        let (mut f, mut g) = (vec![Vec3::zeros(); 3], vec![Vec3::zeros()]);
        let e = sup.accumulate::<true>(x, &x0, &mut f, d, &mut g);
        (e, f, g)
    };
    let (_, f, g) = e(&x, &xd);
    assert!(f[0].y < 0.0 && g[0].y > 0.0, "both pairs are closed");
    for n in 0..4 {
        let (mut xp, mut xm, mut dp, mut dm) = (x.clone(), x.clone(), xd.clone(), xd.clone());
        if n < 3 {
            xp[n].y += h;
            xm[n].y -= h;
        } else {
            dp[0].y += h;
            dm[0].y -= h;
        }
        let fdy = -(e(&xp, &dp).0 - e(&xm, &dm).0) / (2.0 * h);
        let got = if n < 3 { f[n] } else { g[0] };
        // along y (node 1's bead also pulls along x and z: checked below)
        check("support contact", Vec3::new(0.0, got.y, 0.0), Vec3::new(0.0, fdy, 0.0), f[0].norm().max(g[0].norm()));
    }
    // node 1's bead spring along x and z (no contact acts there)
    for d in [0, 2] {
        let (mut xp, mut xm) = (x.clone(), x.clone());
        xp[1][d] += h;
        xm[1][d] -= h;
        let fd = -(e(&xp, &xd).0 - e(&xm, &xd).0) / (2.0 * h);
        let mut want = Vec3::zeros();
        want[d] = fd;
        let mut got = Vec3::zeros();
        got[d] = f[1][d];
        assert!(f[1][d] != 0.0, "the bead pulls node 1 back along {d}");
        check("edge bead", got, want, f[1].norm());
    }
}

#[test]
fn sphere_impactor_forces_are_the_gradient_of_their_energy() {
    // a headform-sized sphere over a node and a DE, both slightly inside it, off its axis
    let r = 0.5e-3;
    let radius = 0.0825;
    let mut imp = one_node_one_de_impactor(ContactShape::Sphere { radius, x: 0.1, z: 0.005 }, r);
    // points at horizontal distance rho from the axis, 2-3 um inside the sphere's surface
    let surface = |rho: f64| 1e-2 + radius - (radius * radius - rho * rho).sqrt();
    let nodes = vec![Vec3::new(0.1 + 3e-3, surface(5e-3) + 2e-6, 0.005 + 4e-3)];
    let des = vec![Vec3::new(0.1 - 4e-3, surface(4e-3) - r + 3e-6, 0.005)];
    let eval = |imp: &mut RigidImpactor, n: &[Vec3], d: &[Vec3]| {
        let (mut nf, mut df) = (vec![Vec3::zeros()], vec![Vec3::zeros()]);
        let e = imp.accumulate::<true>(n, &mut nf, d, &mut df);
        (e, nf[0], df[0], imp.force)
    };
    let (_, nf, df, force) = eval(&mut imp, &nodes, &des);
    assert!(nf.norm() > 0.0 && df.norm() > 0.0 && nf.x > 0.0 && df.x < 0.0, "both touch, pushed outward");
    // Step 1e-10 m, within the 2-3 um overlaps as for the flat impactor. The points are 0.1 m
    // from the origin, so the round-off eps |x| / h = 2.2e-7 is the largest of this file (still
    // 4.5x under REL); the truncation comes from the curvature of the sphere, h^2 / (6 R
    // overlap) = 1e-14 with R = 82.5 mm.
    let h = 1e-10;
    for which in 0..2 {
        let mut fd = Vec3::zeros();
        for d in 0..3 {
            let (mut np, mut nm, mut dp, mut dm) = (nodes.clone(), nodes.clone(), des.clone(), des.clone());
            if which == 0 {
                np[0][d] += h;
                nm[0][d] -= h;
            } else {
                dp[0][d] += h;
                dm[0][d] -= h;
            }
            fd[d] = -(eval(&mut imp, &np, &dp).0 - eval(&mut imp, &nm, &dm).0) / (2.0 * h);
        }
        check(
            if which == 0 { "sphere on a node" } else { "sphere on a DE" },
            if which == 0 { nf } else { df },
            fd,
            force,
        );
    }
    let e_at = |imp: &mut RigidImpactor, b: f64| {
        imp.bottom = b;
        eval(imp, &nodes, &des).0
    };
    let fd_imp = -(e_at(&mut imp, 1e-2 + h) - e_at(&mut imp, 1e-2 - h)) / (2.0 * h);
    check("sphere reaction", Vec3::new(0.0, force, 0.0), Vec3::new(0.0, fd_imp, 0.0), force);
}

/// A free-floating combined DE/FE block (DE core, FE shell, links), no supports or loads.
/// A free glass block with a DE core; with `far_ratio` > 1 at a third of its stability limit
/// and its outer hexahedra (those not linked to the core) at `far_ratio` times the step.
fn floating_block(far_ratio: u32) -> Model {
    let mut s = Scene::glass_block("floating block", [12e-3, 8e-3, 8e-3], Material::GLASS);
    s.de_radius = 1e-3;
    s.de_zone = DeZone::Box { min: [4e-3, 2e-3, 2e-3], max: [8e-3, 6e-3, 6e-3] };
    s.penalty_scale = 0.5;
    if far_ratio > 1 {
        s.time_step_safety = 0.3;
        s.multi_rate.max_ratio = far_ratio;
    }
    Model::new(&s).unwrap()
}

/// Every force is an action-reaction pair, and the multi-rate scheme only changes when each
/// element's pair is applied (the impulse method, `solver::multi_rate`): momentum is conserved
/// to round-off with and without a far field at 3x the step.
#[test]
fn free_body_conserves_linear_and_angular_momentum() {
    for ratio in [1, 3] {
        let m = floating_block(ratio);
        assert_eq!(m.step_ratio(), ratio, "the far field's ratio");
        if ratio > 1 {
            let far = m.disc.far_field.as_ref().unwrap();
            assert!(far.coarse.len() >= 32, "{} far-field hexahedra", far.coarse.len());
        }
        momentum_check(m);
    }
}

fn momentum_check(mut m: Model) {
    assert!(m.disc.counts.de > 0 && m.disc.counts.links > 0 && m.disc.counts.glass_fe > 0);
    let mut rng = Rng(3);
    // a spin of 2000 rad/s about a skew axis through the centre, plus random velocities
    let spin = Vec3::new(0.3, 1.0, -0.5) * 2000.0;
    let c = Vec3::new(6e-3, 4e-3, 4e-3);
    for n in 0..m.state.node_v.len() {
        m.state.node_v[n] = spin.cross(&(m.state.node_x[n] - c)) + Vec3::new(rng.next(), rng.next(), rng.next());
    }
    for d in 0..m.state.de_v.len() {
        m.state.de_v[d] = spin.cross(&(m.state.de_x[d] - c)) + Vec3::new(rng.next(), rng.next(), rng.next());
        m.state.de_omega[d] = spin + Vec3::new(rng.next(), rng.next(), rng.next()) * 100.0;
    }
    let (p0, l0) = (m.linear_momentum(), m.angular_momentum());
    // The scales the round-off is relative to: the sums of the magnitudes of the terms of the
    // momenta, sum m |v| (kg m/s) and sum m |x x v| + I |omega| (kg m^2/s).
    let p_scale: f64 = (0..m.state.node_v.len()).map(|n| m.disc.node_mass[n] * m.state.node_v[n].norm()).sum::<f64>()
        + (0..m.state.de_v.len()).map(|d| m.disc.de_mass[d] * m.state.de_v[d].norm()).sum::<f64>();
    let l_scale: f64 = (0..m.state.node_v.len())
        .map(|n| m.disc.node_mass[n] * m.state.node_x[n].cross(&m.state.node_v[n]).norm())
        .sum::<f64>()
        + (0..m.state.de_v.len())
            .map(|d| {
                m.disc.de_mass[d] * m.state.de_x[d].cross(&m.state.de_v[d]).norm()
                    + m.disc.de_inertia[d] * m.state.de_omega[d].norm()
            })
            .sum::<f64>();
    for _ in 0..2000 {
        m.step();
    }
    let (p1, l1) = (m.linear_momentum(), m.angular_momentum());
    let (dp, dl) = ((p1 - p0).norm() / p_scale, (l1 - l0).norm() / l_scale);
    println!(
        "momentum drift over 2000 steps at ratio {}: linear {dp:.2e}, angular {dl:.2e} of the scale",
        m.step_ratio()
    );
    // Round-off only. Every internal force is applied as an exact pair +g on one body, -g on the
    // other (through the centres, or with the moments of its work), so in exact arithmetic the
    // momenta do not change at all; what remains is the rounding of the force sums and of the
    // velocity updates, eps / 2 of each term with a sign that varies from term to term and step
    // to step. Adding up in the same direction over all 2000 steps and ~30 roundings a term and
    // step would give 2000 x 30 x eps = 1.3e-11 of the scale; as a random walk, sqrt(2000 x 30) x
    // eps = 5e-14; measured: 3.9e-16 (linear) and 5.0e-16 (angular), as the signs cancel between
    // the ~550 terms (182 bodies x 3) too. Tolerance 1e-12: 20x the random walk and 2000x the
    // measurement, and far under the drift of forces that are not exact action-reaction pairs
    // (their unbalanced impulse adds up at every step).
    assert!(dp < 1e-12, "linear momentum drifted: {p0:?} -> {p1:?} ({dp:e} of {p_scale:e} kg m/s)");
    assert!(dl < 1e-12, "angular momentum drifted: {l0:?} -> {l1:?} ({dl:e} of {l_scale:e} kg m^2/s)");
    // the body did turn: the check is not vacuous
    let turned = m.state.de_q[0].angle();
    assert!(turned > 0.1, "the block turned only {turned} rad");
}
