//! Every form of every catalogue entry, chosen or not, against the numeric Newton–Euler (never
//! the symbolic path): a form that loses on today's robots may win on tomorrow's, and then it
//! must already be right. The derivative entries' forms are held to finite differences by
//! `derivatives::every_form_of_the_derivatives_agrees_with_differences`.
//!
//! Robots: the bundled ones (numeric, symbolic where the description has parameters, and with
//! symbolic inertia for one small arm), the synthetic hard cases (prismatic joints on oblique
//! axes, modified DH, offsets, gravity off the z axis, locked joints, friction) and a 13-joint
//! spatial chain past the cubic forms' limit. Closed forms are tried where code generation tries
//! them. Each form is evaluated on a tape at two random states.

use dynsym_core::codegen::catalogue::{Builder, CATALOGUE};
use dynsym_core::codegen::{Arg, ClosedForms, Frame};
use dynsym_core::expr::{ExprId, Pool, Symbol, Tape};
use dynsym_core::kinematics::Mode;
use dynsym_core::rnea::Rnea;
use dynsym_core::robot::Robot;
use dynsym_tests::{Rng, entry_err};
use std::collections::BTreeSet;

/// The entries whose forms another test holds to the oracle (finite differences).
const COVERED_ELSEWHERE: &[&str] = &[
    "inverse_dynamics_derivatives",
    "forward_dynamics_derivatives",
];

/// Every entry's tolerance: relative to the result's size (per entry for the matrices), as the
/// generated code's own checks.
const TOLERANCE: f64 = 1e-9;

/// The robots and modes of the census of forms.
fn cases() -> Vec<(Robot, Mode)> {
    let mut cases = dynsym_tests::hard_cases();
    cases.push((
        dynsym_tests::load("scara").with_symbolic_inertia(),
        Mode::Symbolic,
    ));
    let chain = dynsym_tests::random_chain(13, 23);
    cases.push((
        dynsym_core::robot::yaml::parse(&chain, "chain13.yaml").unwrap(),
        Mode::Numeric,
    ));
    cases
}

/// One random state and what the Newton–Euler says there.
pub(crate) struct Want {
    pub(crate) q: Vec<f64>,
    pub(crate) qd: Vec<f64>,
    pub(crate) qdd: Vec<f64>,
    pub(crate) tau: Vec<f64>,
    pub(crate) beta: Vec<f64>,
    d: Vec<f64>,
    /// The Christoffel `C` by its definition over differences of `D` (good to about 1e-11).
    christoffel: Vec<f64>,
    coriolis: Vec<f64>,
    gravity: Vec<f64>,
    friction: Vec<f64>,
    /// The largest torque at this state (of tau, C qd, g and D qdd).
    scale: f64,
}

impl Want {
    /// The Newton–Euler's values at `(q, qd, qdd)`, with the base parameters `beta`.
    pub(crate) fn at(
        rnea: &Rnea,
        q: Vec<f64>,
        qd: Vec<f64>,
        qdd: Vec<f64>,
        beta: Vec<f64>,
    ) -> Want {
        let d: Vec<f64> = rnea.mass_matrix(&q).into_iter().flatten().collect();
        let tau = rnea.torques(&q, &qd, &qdd);
        let coriolis = rnea.coriolis_torque(&q, &qd);
        let gravity = rnea.gravity_torque(&q);
        let norm = |v: &[f64]| v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let scale = norm(&tau)
            .max(norm(&coriolis))
            .max(norm(&gravity))
            .max(norm(&mat_vec(&d, &qdd)));
        let christoffel = rnea
            .christoffel_matrix(&q, &qd)
            .into_iter()
            .flatten()
            .collect();
        Want {
            friction: rnea.friction(&qd),
            christoffel,
            q,
            qd,
            qdd,
            tau,
            beta,
            d,
            coriolis,
            gravity,
            scale,
        }
    }
}

impl Want {
    /// The pool's symbols at this state: the description's parameters at their values, then
    /// `symbols` (of `q`, `qd`, `qdd`, `tau`, `beta`, in that order) at the state's.
    pub(crate) fn values(&self, pool: &Pool, robot: &Robot, symbols: &[Vec<Symbol>]) -> Vec<f64> {
        let mut values = vec![0.0; pool.symbol_count()];
        for p in &robot.parameters {
            if let Some(s) = pool.find_symbol(&p.name) {
                values[s.index()] = p.value;
            }
        }
        for (syms, x) in symbols
            .iter()
            .zip([&self.q, &self.qd, &self.qdd, &self.tau, &self.beta])
        {
            for (s, v) in syms.iter().zip(x) {
                values[s.index()] = *v;
            }
        }
        values
    }
}

/// `max |a − b| / max(max |b|, scale)`.
fn rel_err(a: &[f64], b: &[f64], scale: f64) -> f64 {
    let scale = b.iter().fold(scale.max(1e-300), |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

fn mat_vec(m: &[f64], v: &[f64]) -> Vec<f64> {
    m.chunks(v.len())
        .map(|r| r.iter().zip(v).map(|(a, b)| a * b).sum())
        .collect()
}

fn add(a: &[f64], b: &[f64]) -> Vec<f64> {
    a.iter().zip(b).map(|(x, y)| x + y).collect()
}

/// The error of one entry's values `got` at a state, against the Newton–Euler.
pub(crate) fn error(
    entry: &str,
    got: &[f64],
    w: &Want,
    rnea: &Rnea,
    frame: &Frame,
    standard: &[f64],
) -> f64 {
    let n = w.q.len();
    let bias = add(&add(&w.coriolis, &w.gravity), &w.friction);
    let s = w.scale;
    match entry {
        "mass_matrix" => entry_err(got, &w.d),
        // The whole matrix against the differences, and its product.
        "coriolis_matrix" => (entry_err(got, &w.christoffel) / 10.0).max(rel_err(
            &mat_vec(got, &w.qd),
            &w.coriolis,
            s,
        )),
        "coriolis_torque" => rel_err(got, &w.coriolis, s),
        "gravity" => rel_err(got, &w.gravity, s),
        "friction" => rel_err(got, &w.friction, s),
        "nonlinear_effects" => rel_err(got, &bias, s),
        "dynamics_terms" => entry_err(&got[..n * n], &w.d).max(rel_err(&got[n * n..], &bias, s)),
        "inverse_dynamics" => rel_err(got, &w.tau, s),
        // The backward error: D qdd + h against the torques it was given.
        "forward_dynamics" => rel_err(&add(&mat_vec(&w.d, got), &bias), &w.tau, s),
        "kinetic_energy" => {
            let t: f64 = mat_vec(&w.d, &w.qd)
                .iter()
                .zip(&w.qd)
                .map(|(a, b)| a * b)
                .sum();
            rel_err(got, &[t / 2.0], 0.0)
        }
        "potential_energy" => {
            let terms = rnea.potential_energy_terms(&w.q);
            let scale: f64 = terms.iter().map(|t| t.abs()).sum();
            rel_err(got, &[terms.iter().sum()], scale)
        }
        "regressor" => rel_err(&mat_vec(got, standard), &w.tau, s),
        "standard_parameters" => rel_err(got, standard, 0.0),
        "base_regressor" => rel_err(&mat_vec(got, &w.beta), &w.tau, s),
        "base_parameters" => rel_err(got, &w.beta, 0.0),
        "base_inverse_dynamics" => rel_err(got, &w.tau, s),
        // D D⁻¹ against the identity.
        "inverse_mass_matrix" => {
            let mut e: f64 = 0.0;
            for i in 0..n {
                for j in 0..n {
                    let x: f64 = (0..n).map(|k| w.d[i * n + k] * got[k * n + j]).sum();
                    e = e.max((x - f64::from(u8::from(i == j))).abs());
                }
            }
            e
        }
        "link_poses" => {
            let want: Vec<f64> = rnea
                .link_poses(&w.q)
                .iter()
                .flatten()
                .flatten()
                .copied()
                .collect();
            rel_err(got, &want, 0.0)
        }
        "link_origin_jacobians" => {
            let want: Vec<f64> = rnea
                .link_origin_jacobians(&w.q)
                .into_iter()
                .flatten()
                .flatten()
                .collect();
            rel_err(got, &want, 0.0)
        }
        "frame_pose" => {
            let poses = rnea.link_poses(&w.q);
            let want: Vec<f64> = frame
                .pose_from_link(&poses[frame.link])
                .into_iter()
                .flatten()
                .collect();
            rel_err(got, &want, 0.0)
        }
        "jacobian" => {
            let want: Vec<f64> = rnea
                .jacobian(&w.q, frame.link, &frame.point)
                .into_iter()
                .flatten()
                .collect();
            rel_err(got, &want, 0.0)
        }
        "jacobian_dot_qd" => rel_err(
            got,
            &rnea.jacobian_dot_qd(&w.q, &w.qd, frame.link, &frame.point),
            0.0,
        ),
        other => panic!("no oracle for the catalogue entry `{other}`: add one to this test"),
    }
}

#[test]
fn every_form_of_every_entry_agrees_with_the_newton_euler() {
    let mut seen: BTreeSet<(&str, &str)> = BTreeSet::new();
    let mut worst: std::collections::BTreeMap<&str, (f64, usize)> = Default::default();
    for (robot, mode) in cases() {
        let name = format!("{} ({mode:?})", robot.name);
        let n = robot.dof();
        let rnea = Rnea::new(&robot, &robot.parameter_values());
        let standard = dynsym_core::codegen::krate::standard_parameters(&robot);
        let frame = Frame::tip(&robot);
        let mut pool = Pool::new();
        let closed = if n <= 6 {
            ClosedForms::WithinBudget
        } else {
            ClosedForms::Never
        };
        let mut b = Builder::new(&mut pool, &robot, mode, closed, frame.clone());
        let mut forms: Vec<(&str, &str, Vec<ExprId>)> = Vec::new();
        for spec in CATALOGUE {
            if COVERED_ELSEWHERE.contains(&spec.name) {
                continue;
            }
            for form in spec.forms {
                if let Some(roots) = form.build_with(&mut b) {
                    forms.push((spec.name, form.name, roots));
                }
            }
        }
        let base = b.base().clone();
        let symbols: Vec<_> = [Arg::Q, Arg::Qd, Arg::Qdd, Arg::Tau, Arg::Beta]
            .map(|a| b.symbols(a).to_vec())
            .into();
        drop(b);
        let beta = base.values(&standard);
        let mut rng = Rng::new(0x5eed ^ n as u64);
        for _ in 0..2 {
            let (q, qd, qdd) = (rng.vector(n, 2.0), rng.vector(n, 1.5), rng.vector(n, 2.0));
            let w = Want::at(&rnea, q, qd, qdd, beta.clone());
            let values = w.values(&pool, &robot, &symbols);
            for (entry, form, roots) in &forms {
                let got = Tape::new(&pool, roots).eval(&values);
                assert!(
                    got.iter().all(|x| x.is_finite()),
                    "{name}: {entry} by `{form}` is not finite"
                );
                let e = error(entry, &got, &w, &rnea, &frame, &standard);
                assert!(
                    e <= TOLERANCE,
                    "{name}: {entry} by `{form}`: error {e:e} against the Newton–Euler"
                );
                seen.insert((entry, form));
                let w = worst.entry(entry).or_default();
                *w = (w.0.max(e), w.1 + 1);
            }
        }
    }
    for (entry, (e, checks)) in &worst {
        println!("{entry:>28}: {checks:>4} checks, worst error {e:.1e}");
    }
    // Every form was built somewhere, so none escapes the oracle.
    let missing: Vec<String> = CATALOGUE
        .iter()
        .filter(|s| !COVERED_ELSEWHERE.contains(&s.name))
        .flat_map(|s| s.forms.iter().map(move |f| (s.name, f.name)))
        .filter(|k| !seen.contains(k))
        .map(|(e, f)| format!("{e} by `{f}`"))
        .collect();
    assert!(
        missing.is_empty(),
        "forms never built on these robots, so never checked: {missing:?}"
    );
}
