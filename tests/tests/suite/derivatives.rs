//! The derivatives of the dynamics (issue 14): `inverse_dynamics_derivatives`,
//! `forward_dynamics_derivatives` and `inverse_mass_matrix`, generated, against central finite
//! differences of the numeric Newton–Euler (never the symbolic path) on every bundled robot, and
//! the UR5 against Pinocchio's values.
//!
//! The differences are fourth-order central ones with step `h = 1e-3`: their truncation error is
//! about `h⁴/30 · |f⁽⁵⁾|`, below `1e-13` of the torques' scale for these trigonometric
//! polynomials, and their rounding about `ε |f| / h ≈ 2e-13` of it; each entry is held to
//! `1e-8` of its own size with a floor of `1e-3` of the matrix's largest entry ([`entry_err`]),
//! four orders above both.

use dynsym_core::codegen::{Arg, Functions, Options, select};
use dynsym_core::expr::{Pool, Tape};
use dynsym_core::kinematics::Mode;
use dynsym_core::rnea::Rnea;
use dynsym_core::robot::Robot;
use dynsym_tests::{Rng, bundled, entry_err};

const TOLERANCE: f64 = 1e-8;
const STEP: f64 = 1e-3;

/// The three functions of a robot, evaluated on tapes.
struct Derivatives {
    pool: Pool,
    functions: Functions,
}

impl Derivatives {
    fn new(robot: &Robot, mode: Mode) -> Derivatives {
        let mut pool = Pool::new();
        let options = Options {
            selection: select(
                "mass_matrix, inverse_dynamics_derivatives, inverse_mass_matrix, forward_dynamics_derivatives",
            )
            .unwrap(),
            ..Options::new(mode)
        };
        let functions = Functions::with(&mut pool, robot, &options).unwrap();
        Derivatives { pool, functions }
    }

    fn eval(&self, name: &str, args: &[(Arg, &[f64])]) -> Vec<f64> {
        let values = self.functions.inputs(&self.pool, args);
        let f = self.functions.get(name).unwrap();
        Tape::new(&self.pool, &f.roots).eval(&values)
    }
}

/// `∂f/∂x` by fourth-order central differences with [`STEP`], row-major.
fn jacobian(f: impl Fn(&[f64]) -> Vec<f64>, x: &[f64]) -> Vec<f64> {
    dynsym_core::rnea::differences(&f, x, STEP)
}

fn check(robot: &Robot, mode: Mode, states: usize, seed: u64) {
    let name = &robot.name;
    let n = robot.dof();
    let d = Derivatives::new(robot, mode);
    let rnea = Rnea::new(robot, &robot.parameter_values());
    let mut rng = Rng::new(seed);
    for _ in 0..states {
        let (q, qd, qdd) = (rng.vector(n, 2.0), rng.vector(n, 1.5), rng.vector(n, 2.0));
        let args = [(Arg::Q, &q[..]), (Arg::Qd, &qd[..]), (Arg::Qdd, &qdd[..])];
        let got = d.eval("inverse_dynamics_derivatives", &args);
        let dq = jacobian(|x| rnea.torques(x, &qd, &qdd), &q);
        let dqd = jacobian(|x| rnea.torques(&q, x, &qdd), &qd);
        let (gq, gqd) = got.split_at(n * n);
        let e = entry_err(gq, &dq);
        assert!(e <= TOLERANCE, "{name} {mode:?}: ∂tau/∂q off by {e:e}");
        let e = entry_err(gqd, &dqd);
        assert!(e <= TOLERANCE, "{name} {mode:?}: ∂tau/∂qd off by {e:e}");
        // Forward dynamics at tau = ID(q, qd, qdd): the same state.
        let tau = rnea.torques(&q, &qd, &qdd);
        let args = [(Arg::Q, &q[..]), (Arg::Qd, &qd[..]), (Arg::Tau, &tau[..])];
        let got = d.eval("forward_dynamics_derivatives", &args);
        let fd =
            |q: &[f64], qd: &[f64], tau: &[f64]| dynsym_tests::forward_dynamics(&rnea, q, qd, tau);
        let want = [
            jacobian(|x| fd(x, &qd, &tau), &q),
            jacobian(|x| fd(&q, x, &tau), &qd),
            jacobian(|x| fd(&q, &qd, x), &tau),
        ];
        for (k, (g, w)) in got.chunks(n * n).zip(&want).enumerate() {
            let e = entry_err(g, w);
            let what = ["∂qdd/∂q", "∂qdd/∂qd", "∂qdd/∂tau"][k];
            assert!(e <= TOLERANCE, "{name} {mode:?}: {what} off by {e:e}");
        }
        // D⁻¹ D = 1, and ∂qdd/∂tau is D⁻¹.
        let minv = d.eval("inverse_mass_matrix", &[(Arg::Q, &q[..])]);
        let dm = rnea.mass_matrix(&q);
        let dm = nalgebra::DMatrix::from_fn(n, n, |i, j| dm[i][j]);
        let product = nalgebra::DMatrix::from_row_slice(n, n, &minv) * dm;
        for i in 0..n {
            for j in 0..n {
                let p = product[(i, j)];
                let want = if i == j { 1.0 } else { 0.0 };
                assert!(
                    (p - want).abs() <= 1e-12,
                    "{name} {mode:?}: (D⁻¹ D)[{i}][{j}] = {p}"
                );
            }
        }
        assert!(
            entry_err(&got[2 * n * n..], &minv) <= 1e-12,
            "{name}: ∂qdd/∂tau ≠ D⁻¹"
        );
    }
}

#[test]
fn every_bundled_robot_agrees_with_differences_of_the_newton_euler() {
    for path in bundled() {
        let robot = dynsym_core::robot::load(&path).unwrap();
        check(&robot, Mode::Numeric, 3, 0xde41);
        if !robot.parameters.is_empty() {
            check(&robot, Mode::Symbolic, 2, 0xde42);
        }
    }
}

/// Every form of `inverse_dynamics_derivatives` and `forward_dynamics_derivatives`, not only
/// the one the generator picks, against the differences of the Newton–Euler (numeric mode, and
/// symbolic for descriptions with parameters; two random states each): a form that loses today
/// may win on another robot.
#[test]
fn every_form_of_the_derivatives_agrees_with_differences() {
    every_derivative_form_agrees_with_differences(&dynsym_tests::hard_cases());
}

/// [`every_form_of_the_derivatives_agrees_with_differences`] on `cases` (also the trees').
pub(crate) fn every_derivative_form_agrees_with_differences(
    cases: &[(dynsym_core::robot::Robot, Mode)],
) {
    use dynsym_core::codegen::catalogue::{Builder, spec};
    use dynsym_core::codegen::{ClosedForms, Frame};
    for (robot, mode) in cases {
        let name = &robot.name;
        let n = robot.dof();
        let rnea = Rnea::new(robot, &robot.parameter_values());
        let mut pool = Pool::new();
        let mut b = Builder::new(
            &mut pool,
            robot,
            *mode,
            ClosedForms::Never,
            Frame::tip(robot),
        );
        let symbols: Vec<_> = [Arg::Q, Arg::Qd, Arg::Qdd, Arg::Tau]
            .map(|a| b.symbols(a).to_vec())
            .into();
        let mut forms = Vec::new();
        for entry in [
            "inverse_dynamics_derivatives",
            "forward_dynamics_derivatives",
        ] {
            for form in spec(entry).unwrap().forms {
                if let Some(roots) = form.build_with(&mut b) {
                    forms.push((entry, form.name, roots));
                }
            }
        }
        drop(b);
        assert!(forms.len() >= 5, "{name}: {} forms", forms.len());
        let mut rng = Rng::new(0xf0f0);
        for _ in 0..2 {
            let (q, qd, qdd) = (rng.vector(n, 2.0), rng.vector(n, 1.5), rng.vector(n, 2.0));
            let tau = rnea.torques(&q, &qd, &qdd);
            let mut values = vec![0.0; pool.symbol_count()];
            for p in &robot.parameters {
                if let Some(s) = pool.find_symbol(&p.name) {
                    values[s.index()] = p.value;
                }
            }
            for (syms, x) in symbols.iter().zip([&q, &qd, &qdd, &tau]) {
                for (s, v) in syms.iter().zip(x) {
                    values[s.index()] = *v;
                }
            }
            let fd = |q: &[f64], qd: &[f64], tau: &[f64]| {
                dynsym_tests::forward_dynamics(&rnea, q, qd, tau)
            };
            let want_id = [
                jacobian(|x| rnea.torques(x, &qd, &qdd), &q),
                jacobian(|x| rnea.torques(&q, x, &qdd), &qd),
            ];
            let want_fd = [
                jacobian(|x| fd(x, &qd, &tau), &q),
                jacobian(|x| fd(&q, x, &tau), &qd),
            ];
            for (entry, form, roots) in &forms {
                let got = Tape::new(&pool, roots).eval(&values);
                let want = if *entry == "inverse_dynamics_derivatives" {
                    &want_id
                } else {
                    &want_fd
                };
                for (k, w) in want.iter().enumerate() {
                    let e = entry_err(&got[k * n * n..(k + 1) * n * n], w);
                    assert!(
                        e <= TOLERANCE,
                        "{name}: {entry} by `{form}`, block {k}: {e:e}"
                    );
                }
            }
        }
    }
}

/// At rest with no acceleration the torques are gravity's: `∂tau/∂q = ∂g/∂q`, and `∂tau/∂qd`
/// is the viscous friction's diagonal (zero for a rigid body).
#[test]
fn at_rest_the_derivatives_are_gravitys() {
    for name in ["puma560", "panda", "puma560_drives", "planar_rr"] {
        let robot = dynsym_tests::load(name);
        let n = robot.dof();
        let d = Derivatives::new(&robot, Mode::Numeric);
        let rnea = Rnea::new(&robot, &robot.parameter_values());
        let mut rng = Rng::new(3);
        let zero = vec![0.0; n];
        for _ in 0..5 {
            let q = rng.vector(n, 2.0);
            let got = d.eval(
                "inverse_dynamics_derivatives",
                &[
                    (Arg::Q, &q[..]),
                    (Arg::Qd, &zero[..]),
                    (Arg::Qdd, &zero[..]),
                ],
            );
            let dg = jacobian(|x| rnea.gravity_torque(x), &q);
            assert!(
                entry_err(&got[..n * n], &dg) <= TOLERANCE,
                "{name}: ∂tau/∂q ≠ ∂g/∂q"
            );
            let viscous: Vec<f64> = (0..n * n)
                .map(|k| {
                    let (i, j) = (k / n, k % n);
                    let fv = robot.links[i].joint.dynamics.viscous.as_ref();
                    if i == j {
                        fv.map_or(0.0, |x| robot.value(x))
                    } else {
                        0.0
                    }
                })
                .collect();
            for (g, w) in got[n * n..].iter().zip(&viscous) {
                assert!(
                    (g - w).abs() <= 1e-12,
                    "{name}: ∂tau/∂qd at rest {g} vs {w}"
                );
            }
        }
    }
}

/// The UR5 URDF against Pinocchio 4.1's `computeRNEADerivatives`, `computeABADerivatives` and
/// `Minv` at its 12 recorded states (`tests/data/reference`), to 1e-9 of each matrix's largest
/// entry.
#[test]
fn ur5_derivatives_agree_with_pinocchio() {
    let data = dynsym_tests::data_json("reference/ur5_pinocchio_ext.json");
    let robot = dynsym_core::robot::load(&dynsym_tests::robots_dir().join("ur5.urdf")).unwrap();
    let n = robot.dof();
    let d = Derivatives::new(&robot, Mode::Numeric);
    let vector = |v: &serde_json::Value| -> Vec<f64> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    };
    let matrix = |v: &serde_json::Value| -> Vec<f64> {
        v.as_array().unwrap().iter().flat_map(&vector).collect()
    };
    let close = |got: &[f64], want: &[f64], what: &str, k: usize| {
        let top = want.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let e = got
            .iter()
            .zip(want)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()))
            / top;
        assert!(e <= 1e-9, "state {k}: {what} off Pinocchio's by {e:e}");
    };
    let states = data["states"].as_array().unwrap();
    assert_eq!(states.len(), 12);
    for (k, s) in states.iter().enumerate() {
        let (q, qd, qdd, tau) = (
            vector(&s["q"]),
            vector(&s["qd"]),
            vector(&s["qdd"]),
            vector(&s["tau"]),
        );
        let id = d.eval(
            "inverse_dynamics_derivatives",
            &[(Arg::Q, &q[..]), (Arg::Qd, &qd[..]), (Arg::Qdd, &qdd[..])],
        );
        close(&id[..n * n], &matrix(&s["dtau_dq"]), "dtau_dq", k);
        // Blind: the two halves are not interchangeable.
        let swapped = entry_err(&id[n * n..], &matrix(&s["dtau_dq"]));
        assert!(swapped > 1e-3, "state {k}: blind");
        close(&id[n * n..], &matrix(&s["dtau_dqd"]), "dtau_dqd", k);
        let fd = d.eval(
            "forward_dynamics_derivatives",
            &[(Arg::Q, &q[..]), (Arg::Qd, &qd[..]), (Arg::Tau, &tau[..])],
        );
        close(&fd[..n * n], &matrix(&s["dqdd_dq"]), "dqdd_dq", k);
        close(
            &fd[n * n..2 * n * n],
            &matrix(&s["dqdd_dqd"]),
            "dqdd_dqd",
            k,
        );
        close(&fd[2 * n * n..], &matrix(&s["Minv"]), "Minv (∂qdd/∂tau)", k);
        let minv = d.eval("inverse_mass_matrix", &[(Arg::Q, &q[..])]);
        close(&minv, &matrix(&s["Minv"]), "inverse_mass_matrix", k);
    }
}

/// Structure shows: the first joint of a fixed-base arm with a vertical axis moves nothing the
/// torques depend on, so the column `∂tau/∂q1` is zero and not computed.
#[test]
fn structural_zeros_are_not_computed() {
    let robot = dynsym_tests::load("puma560");
    let d = Derivatives::new(&robot, Mode::Numeric);
    let f = d.functions.get("inverse_dynamics_derivatives").unwrap();
    let n = robot.dof();
    for i in 0..n {
        assert!(
            d.pool.is_zero(f.roots[i * n]),
            "∂tau_{}/∂q1 is computed",
            i + 1
        );
    }
}

#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "../robots/panda.yaml",
    numeric,
    functions = "inverse_dynamics_derivatives, inverse_mass_matrix, forward_dynamics_derivatives, forward_dynamics"
)]
struct Panda;

#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "../robots/puma560_drives.yaml",
    functions = "inverse_dynamics_derivatives, inverse_mass_matrix, forward_dynamics_derivatives"
)]
struct PumaDrives;

/// The planar RR with its parameters kept (`Params`, prepared slots) and its drives' terms as
/// parameters too.
#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "data/synthetic/planar_rr_drives.yaml",
    functions = "inverse_dynamics_derivatives, inverse_mass_matrix, forward_dynamics_derivatives"
)]
struct PlanarDrives;

/// The derive's compiled code (scheduling, fused multiply–adds, split bodies) against the same
/// finite differences, through the traits.
#[test]
fn derived_code_agrees_with_differences() {
    use dynsym::{ForwardDynamicsDerivatives, InverseDynamicsDerivatives, InverseMassMatrix};
    fn run<R, const N: usize>(name: &str, p: &R::Params)
    where
        R: InverseDynamicsDerivatives<N> + InverseMassMatrix<N> + ForwardDynamicsDerivatives<N>,
    {
        run_at::<R, N>(&dynsym_tests::load(name), p);
    }
    fn run_at<R, const N: usize>(robot: &Robot, p: &R::Params)
    where
        R: InverseDynamicsDerivatives<N> + InverseMassMatrix<N> + ForwardDynamicsDerivatives<N>,
    {
        let name = &robot.name;
        let rnea = Rnea::new(robot, &robot.parameter_values());
        let mut rng = Rng::new(0x77);
        for _ in 0..5 {
            let q: [f64; N] = rng.vector(N, 2.0).try_into().unwrap();
            let qd: [f64; N] = rng.vector(N, 1.5).try_into().unwrap();
            let qdd: [f64; N] = rng.vector(N, 2.0).try_into().unwrap();
            let (dq, dqd) = R::inverse_dynamics_derivatives(&q, &qd, &qdd, p);
            let flat = |m: [[f64; N]; N]| m.concat();
            assert!(
                entry_err(&flat(dq), &jacobian(|x| rnea.torques(x, &qd, &qdd), &q)) <= TOLERANCE,
                "{name}"
            );
            assert!(
                entry_err(&flat(dqd), &jacobian(|x| rnea.torques(&q, x, &qdd), &qd)) <= TOLERANCE,
                "{name}"
            );
            let tau: [f64; N] = rnea.torques(&q, &qd, &qdd).try_into().unwrap();
            let (aq, aqd, at) = R::forward_dynamics_derivatives(&q, &qd, &tau, p);
            let fd = |q: &[f64], qd: &[f64], tau: &[f64]| {
                dynsym_tests::forward_dynamics(&rnea, q, qd, tau)
            };
            assert!(
                entry_err(&flat(aq), &jacobian(|x| fd(x, &qd, &tau), &q)) <= TOLERANCE,
                "{name}"
            );
            assert!(
                entry_err(&flat(aqd), &jacobian(|x| fd(&q, x, &tau), &qd)) <= TOLERANCE,
                "{name}"
            );
            assert!(
                entry_err(&flat(at), &flat(R::inverse_mass_matrix(&q, p))) <= 1e-12,
                "{name}"
            );
        }
    }
    run::<Panda, 7>("panda", &PandaParams::default());
    run_at::<PlanarDrives, 2>(
        &dynsym_core::robot::load(
            &std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("data/synthetic/planar_rr_drives.yaml"),
        )
        .unwrap(),
        &PlanarDrivesParams::default(),
    );
    run::<PumaDrives, 6>("puma560_drives", &PumaDrivesParams::default());
}
