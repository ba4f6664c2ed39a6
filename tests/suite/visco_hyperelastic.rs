//! The finite-strain viscoelastic interlayer law (`fe::visco_hyperelastic`) against closed forms:
//! uniaxial stretch to 200% against the principal-stretch solution, stress relaxation against the
//! Prony series, a closed loop's dissipation against the loss modulus, the stress against the
//! energy's finite-difference gradient, objectivity, and refusal of bad parameters by name.
use laminated_glass::material::visco_hyperelastic::{PronyTerm, ViscoHyperelastic, ViscoState};
use laminated_glass::Mat3;

/// A test law of PVB's order of magnitude (not a characterisation: the closed forms hold for any
/// parameters): mu_0 = 2 (c10 + c01) = 1 MPa split 0.7 / 0.3, K = 2 GPa (K / mu_0 = 2000), two
/// Prony terms that leave g_inf = 0.2.
fn law() -> ViscoHyperelastic {
    let prony = [PronyTerm { g: 0.5, tau: 1e-4 }, PronyTerm { g: 0.3, tau: 1e-3 }];
    ViscoHyperelastic::new(0.35e6, 0.15e6, 2e9, &prony).unwrap()
}

fn elastic(law: &ViscoHyperelastic) -> ViscoHyperelastic {
    ViscoHyperelastic::new(law.c10, law.c01, law.bulk_modulus, &[]).unwrap()
}

/// Principal Kirchhoff stresses of the decoupled Mooney-Rivlin law at principal stretches l,
/// written from the stretch form of the energy (Holzapfel 2000 Eq. 6.145), independently of the
/// tensor code: tau_a = J U'(J) + lb_a dPsi/dlb_a - (1/3) sum_b lb_b dPsi/dlb_b.
fn principal_kirchhoff(law: &ViscoHyperelastic, l: [f64; 3]) -> [f64; 3] {
    let j = l[0] * l[1] * l[2];
    let lb = l.map(|x| x * j.powf(-1.0 / 3.0));
    let w = lb.map(|x| 2.0 * law.c10 * x * x - 2.0 * law.c01 / (x * x));
    let mean = (w[0] + w[1] + w[2]) / 3.0;
    let p = 0.5 * law.bulk_modulus * (j - 1.0 / j);
    [0, 1, 2].map(|a| j * p + w[a] - mean)
}

/// Uniaxial stress at stretch lambda: the lateral stretch where tau_2 = 0 (bisection on the
/// principal form), and the nominal stress P_11 = tau_1 / lambda.
fn uniaxial(law: &ViscoHyperelastic, lambda: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (0.1, 1.5);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if principal_kirchhoff(law, [lambda, mid, mid])[1] > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let lt = 0.5 * (lo + hi);
    (lt, principal_kirchhoff(law, [lambda, lt, lt])[0] / lambda)
}

#[test]
fn uniaxial_stretch_to_200_percent_against_the_principal_stretch_solution() {
    // the tensor code at F = diag(lambda, lt, lt) against the stretch form (round-off: 1e-9 of
    // the stress scale), and against the incompressible closed form
    // P = 2 (lambda - lambda^-2) (c10 + c01 / lambda), which the law approaches as K / mu -> inf
    // (the lateral stress's share: mu / K = 5e-4, so 1e-2 relative covers it)
    let law = elastic(&law());
    for lambda in [1.01, 1.5, 2.0, 2.5, 3.0] {
        let (lt, p11) = uniaxial(&law, lambda);
        let f = Mat3::from_diagonal(&nalgebra::Vector3::new(lambda, lt, lt));
        let st = law.stress(&f, &ViscoState::default(), 0.0);
        let scale = law.instantaneous_shear_modulus() * lambda;
        assert!((st.p[(0, 0)] - p11).abs() < 1e-9 * scale, "lambda {lambda}: P11 {} vs {p11}", st.p[(0, 0)]);
        assert!(st.p[(1, 1)].abs() < 1e-9 * scale && st.p[(2, 2)].abs() < 1e-9 * scale, "{:?}", st.p);
        assert!(st.p.abs().max() <= st.p[(0, 0)].abs() * (1.0 + 1e-12));
        let incompressible = 2.0 * (lambda - lambda.powi(-2)) * (law.c10 + law.c01 / lambda);
        let rel = p11 / incompressible - 1.0;
        println!("lambda {lambda}: P11 {p11:.6e} Pa, lateral stretch {lt:.6} (J = {:.6}), incompressible {incompressible:.6e} ({rel:+.2e})", lambda * lt * lt);
        assert!(rel.abs() < 1e-2, "lambda {lambda}: {rel}");
    }
}

#[test]
fn stress_is_the_gradient_of_the_energy() {
    // P = dPsi/dF by central differences at a general F (step 1e-6: truncation ~1e-12, round-off
    // ~1e-10 of the stress; bound 1e-6 relative)
    let law = elastic(&law());
    let f = Mat3::new(1.8, 0.3, -0.1, 0.2, 0.7, 0.15, -0.05, 0.1, 0.85);
    let p = law.stress(&f, &ViscoState::default(), 0.0).p;
    let h = 1e-6;
    for i in 0..3 {
        for k in 0..3 {
            let (mut fp, mut fm) = (f, f);
            fp[(i, k)] += h;
            fm[(i, k)] -= h;
            let fd = (law.instantaneous_energy(&fp) - law.instantaneous_energy(&fm)) / (2.0 * h);
            assert!((fd - p[(i, k)]).abs() < 1e-6 * p.abs().max(), "P[{i}{k}] {} vs {fd}", p[(i, k)]);
        }
    }
}

#[test]
fn stress_relaxation_follows_the_prony_series() {
    // a stretch to lambda = 2 in one step of dt0, then held: S_iso,0 is constant from then on, so
    // H_i(t) = gamma_i(dt0) S_iso,0 exp(-(t - dt0) / tau_i) exactly (gamma = (tau/dt)(1 - e^-dt/tau),
    // the recurrence's weight of a change linear in time over the step), and
    // S(t) = S_vol + S_iso,0 [g_inf + sum g_i gamma_i e^-(t - dt0)/tau_i] (round-off: 1e-12)
    let law = law();
    let f = Mat3::from_diagonal(&nalgebra::Vector3::new(2.0, 0.72, 0.72));
    let mut state = ViscoState::default();
    let dt0 = 1e-7;
    let st = law.stress(&f, &state, dt0);
    law.update(&st, &mut state, dt0);
    let eq = elastic(&law).stress(&f, &ViscoState::default(), 0.0);
    let s_vol = eq.s - eq.s_iso0;
    let mut t = dt0;
    for dt in [1e-6, 1e-5, 3e-5, 1e-4, 3e-4, 1e-3, 3e-3, 1e-2] {
        let st = law.stress(&f, &state, dt);
        law.update(&st, &mut state, dt);
        t += dt;
        let weight: f64 = law.long_term_fraction()
            + law
                .terms()
                .iter()
                .map(|p| p.g * p.tau / dt0 * (1.0 - (-dt0 / p.tau).exp()) * (-(t - dt0) / p.tau).exp())
                .sum::<f64>();
        let want = s_vol + eq.s_iso0 * weight;
        let err = (st.s - want).abs().max() / eq.s_iso0.abs().max();
        println!("t = {t:.3e} s: S11 {:.6e} Pa, relaxation weight {weight:.6}, error {err:.1e}", st.s[(0, 0)]);
        assert!(err < 1e-12, "t {t}: {err}");
    }
    // the small-strain shear relaxation modulus is mu_0 g(t): a shear of 1e-7 applied in one step
    // of 1e-12 s, held (the shear's share of the nonlinearity is gamma^2 ~ 1e-14)
    let mut state = ViscoState::default();
    let mut f = Mat3::identity();
    f[(0, 1)] = 1e-7;
    let st = law.stress(&f, &state, 1e-12);
    law.update(&st, &mut state, 1e-12);
    let mut t = 1e-12;
    for dt in [1e-5, 1e-4, 1e-3, 1e-2] {
        let st = law.stress(&f, &state, dt);
        law.update(&st, &mut state, dt);
        t += dt;
        let closed = 1e6 * (0.2 + 0.5 * (-t / 1e-4).exp() + 0.3 * (-t / 1e-3).exp());
        assert!((st.s[(0, 1)] / 1e-7 / closed - 1.0).abs() < 1e-6, "t {t}: {} vs {closed}", st.s[(0, 1)] / 1e-7);
        assert!((law.relaxation_modulus(t) / closed - 1.0).abs() < 1e-12);
    }
}

#[test]
fn a_closed_loops_dissipation_is_the_loss_modulus_work() {
    // steady simple shear gamma0 sin(w t): the work per cycle of a linear viscoelastic solid is
    // pi gamma0^2 G''(w), G'' = mu_0 sum g_i w tau_i / (1 + (w tau_i)^2) (its steady state; run
    // 40 tau_max of transient first). Small amplitude 1e-4 (nonlinearity ~1e-8), 4000 steps per
    // cycle (the recurrence is exact for a stress linear within a step; the trapezoidal work
    // errs by ~(2 pi / 4000)^2 = 2.5e-6): bound 1e-4. The elastic law's loop does no work.
    let law = law();
    let g0 = 1e-4;
    for w in [2e3, 1e4, 5e4] {
        let period = 2.0 * std::f64::consts::PI / w;
        let n = 4000;
        let dt = period / n as f64;
        let transient = (40.0 * 1e-3 / period).ceil() as usize;
        for (law, loss) in [
            (
                law,
                law.instantaneous_shear_modulus()
                    * law.terms().iter().map(|p| p.g * w * p.tau / (1.0 + (w * p.tau).powi(2))).sum::<f64>(),
            ),
            (elastic(&law), 0.0),
        ] {
            let mut state = ViscoState::default();
            let (mut work, mut prev) = (0.0, (0.0, 0.0));
            for k in 1..=(transient + 1) * n {
                let g = g0 * (w * k as f64 * dt).sin();
                let mut f = Mat3::identity();
                f[(0, 1)] = g;
                let st = law.stress(&f, &state, dt);
                law.update(&st, &mut state, dt);
                if k > transient * n {
                    work += 0.5 * (st.p[(0, 1)] + prev.1) * (g - prev.0);
                }
                prev = (g, st.p[(0, 1)]);
            }
            let want = std::f64::consts::PI * g0 * g0 * loss;
            let scale = std::f64::consts::PI * g0 * g0 * law.instantaneous_shear_modulus();
            println!("w = {w:.0e} rad/s: work per cycle {work:.6e} J/m^3, pi gamma0^2 G'' = {want:.6e}");
            assert!((work - want).abs() < 1e-4 * scale, "w {w}: {work} vs {want}");
        }
    }
}

#[test]
fn the_law_is_objective() {
    // a stretch-and-shear history with a rotation Q(t) superposed: S and the internal variables are
    // the same at every step (1e-12 of the stress), the Cauchy stress is rotated
    let law = law();
    let (mut a, mut b) = (ViscoState::default(), ViscoState::default());
    let dt = 2e-5;
    for k in 1..=200 {
        let t = k as f64 * dt;
        let s = t / 4e-3;
        let f = Mat3::new(1.0 + 2.0 * s, 0.5 * s, 0.0, 0.1 * s, 1.0 - 0.3 * s, 0.0, 0.0, 0.05 * s, 1.0 - 0.2 * s);
        let axis = nalgebra::Unit::new_normalize(nalgebra::Vector3::new(1.0, 2.0, 3.0));
        let q = *nalgebra::Rotation3::from_axis_angle(&axis, 40.0 * t).matrix();
        let (sa, sb) = (law.stress(&f, &a, dt), law.stress(&(q * f), &b, dt));
        law.update(&sa, &mut a, dt);
        law.update(&sb, &mut b, dt);
        let scale = sa.s.abs().max();
        assert!((sa.s - sb.s).abs().max() < 1e-12 * scale, "step {k}");
        let cauchy = |p: &Mat3, f: &Mat3| p * f.transpose() / f.determinant();
        let (ca, cb) = (cauchy(&sa.p, &f), cauchy(&sb.p, &(q * f)));
        assert!((q * ca * q.transpose() - cb).abs().max() < 1e-11 * ca.abs().max(), "step {k}");
    }
    for i in 0..law.terms {
        assert!((a.h[i] - b.h[i]).abs().max() < 1e-12 * a.h[i].abs().max().max(1.0));
    }
}

#[test]
fn bad_parameters_are_refused_by_name() {
    let ok = PronyTerm { g: 0.5, tau: 1e-3 };
    let cases: [(f64, f64, f64, Vec<PronyTerm>, &str); 8] = [
        (0.0, 0.0, 1e9, vec![], "c10"),
        (f64::NAN, 0.0, 1e9, vec![], "c10"),
        (1e5, -1.0, 1e9, vec![], "c01"),
        (1e5, 0.0, 0.0, vec![], "bulk_modulus"),
        (1e5, 0.0, 1e9, vec![PronyTerm { g: 1.2, tau: 1e-3 }], "prony[0].g"),
        (1e5, 0.0, 1e9, vec![ok, PronyTerm { g: 0.2, tau: -1.0 }], "prony[1].tau"),
        (1e5, 0.0, 1e9, vec![ok, ok], "prony"),
        (1e5, 0.0, 1e9, vec![ok; 9], "prony"),
    ];
    for (c10, c01, k, prony, name) in cases {
        let err = ViscoHyperelastic::new(c10, c01, k, &prony).unwrap_err();
        assert_eq!(err.name, name, "{err}");
        println!("{err}");
    }
}
