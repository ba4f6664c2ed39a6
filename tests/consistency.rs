//! (e) Consistency: every force equals minus the finite-difference derivative of its energy
//! (relative 1e-6: central differences with steps 1e-4..1e-3 of the deformation have
//! truncation error ~1e-8 and round-off ~1e-10 relative to these forces); a free-floating body
//! conserves linear and angular momentum to round-off.

mod common;

use common::Rng;
use laminated_glass::contact::{ContactShape, RigidImpactor, SupportContacts};
use laminated_glass::coupling::four_point::link_force;
use laminated_glass::coupling::surface_center::SurfaceCenterLinks;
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
        // a large rigid rotation plus a 1e-3 random deformation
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
        // objectivity: a rigid rotation of the deformed element leaves the energy unchanged
        let q = random_rotation(&mut rng, 2.0);
        let xr: [Vec3; 8] = std::array::from_fn(|a| q * x[a]);
        let (e0, e1) = (ty.energy(&x), ty.energy(&xr));
        assert!((e0 - e1).abs() <= 1e-9 * e0, "energy not invariant: {e0} vs {e1}");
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

    // surface-centre link: a quarter of the force on each of the four nodes
    let nodes_x: Vec<Vec3> =
        (0..4).map(|_| xd + Vec3::new(0.0, r, 0.0) + Vec3::new(rng.next(), rng.next(), rng.next()) * 1e-5).collect();
    let links = SurfaceCenterLinks {
        de: vec![0],
        nodes: vec![[0, 1, 2, 3]],
        offset: vec![Vec3::new(0.0, r, 0.0)],
        stiffness: vec![k],
    };
    let (mut df, mut dm, mut nf) = (vec![Vec3::zeros()], vec![Vec3::zeros()], vec![Vec3::zeros(); 4]);
    links.accumulate::<true>(&[xd], &[rd], &nodes_x, &mut df, &mut dm, &mut nf);
    for a in 0..4 {
        let mut fd = Vec3::zeros();
        for d in 0..3 {
            let (mut p, mut m) = (nodes_x.clone(), nodes_x.clone());
            p[a][d] += h;
            m[a][d] -= h;
            let ep = links.link_force(0, &[xd], &[rd], &p).2;
            let em = links.link_force(0, &[xd], &[rd], &m).2;
            fd[d] = -(ep - em) / (2.0 * h);
        }
        check("surface-centre link force on a node", nf[a], fd, df[0].norm());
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

    // support pairs: node 0 (support top) under node 1 (beam), node 2 (support top) under DE 0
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
    };
    let x = vec![Vec3::new(0.0, 1e-6, 0.0), Vec3::new(0.0, 0.0, 0.0), Vec3::new(1e-3, 2e-6, 0.0)];
    let xd = vec![Vec3::new(1e-3, r, 0.0)];
    let e = |x: &[Vec3], d: &[Vec3]| {
        let (mut f, mut g) = (vec![Vec3::zeros(); 3], vec![Vec3::zeros()]);
        let e = sup.accumulate::<true>(x, &mut f, d, &mut g);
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
        check("support contact", got, Vec3::new(0.0, fdy, 0.0), f[0].norm().max(g[0].norm()));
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
fn floating_block() -> Model {
    let mut s = Scene::glass_block("floating block", [12e-3, 8e-3, 8e-3], Material::GLASS);
    s.de_radius = 1e-3;
    s.de_zone = DeZone::Box { min: [4e-3, 2e-3, 2e-3], max: [8e-3, 6e-3, 6e-3] };
    s.penalty_scale = 0.5;
    Model::new(&s).unwrap()
}

#[test]
fn free_body_conserves_linear_and_angular_momentum() {
    let mut m = floating_block();
    assert!(m.counts.de > 0 && m.counts.links > 0 && m.counts.glass_fe > 0);
    let mut rng = Rng(3);
    // a spin of 2000 rad/s about a skew axis through the centre, plus random velocities
    let spin = Vec3::new(0.3, 1.0, -0.5) * 2000.0;
    let c = Vec3::new(6e-3, 4e-3, 4e-3);
    for n in 0..m.node_v.len() {
        m.node_v[n] = spin.cross(&(m.node_x[n] - c)) + Vec3::new(rng.next(), rng.next(), rng.next());
    }
    for d in 0..m.de_v.len() {
        m.de_v[d] = spin.cross(&(m.de_x[d] - c)) + Vec3::new(rng.next(), rng.next(), rng.next());
        m.de_omega[d] = spin + Vec3::new(rng.next(), rng.next(), rng.next()) * 100.0;
    }
    let (p0, l0) = (m.linear_momentum(), m.angular_momentum());
    let p_scale: f64 = m.node_mass.iter().sum::<f64>() + m.de_mass.iter().sum::<f64>();
    let l_scale = p_scale * 1e-2 * 10.0;
    for _ in 0..2000 {
        m.step();
    }
    let (p1, l1) = (m.linear_momentum(), m.angular_momentum());
    // round-off: 2000 steps x ~1e4 terms x 1e-16 relative
    assert!((p1 - p0).norm() < 1e-11 * p_scale, "linear momentum drifted: {p0:?} -> {p1:?}");
    assert!((l1 - l0).norm() < 1e-11 * l_scale, "angular momentum drifted: {l0:?} -> {l1:?}");
    // the body did turn: the check is not vacuous
    let turned = m.de_q[0].angle();
    assert!(turned > 0.1, "the block turned only {turned} rad");
}
