//! The derive on every bundled robot: each generated function against the numeric Newton–Euler
//! and oracles built on it alone (finite differences of its `D` for the Christoffel `C`, forward
//! kinematics for `P`), never against the derivation's own expressions, at random states.

use dynsym::Dynamics;
use dynsym_core::rnea::Rnea;
use dynsym_tests::{Rng, entry_err, entry_err_mat, load, rel_err};

#[derive(Dynamics)]
#[dynsym(path = "../robots/planar_rr.yaml")]
struct PlanarRr;

#[derive(Dynamics)]
#[dynsym(path = "../robots/double_pendulum.yaml")]
struct DoublePendulum;

#[derive(Dynamics)]
#[dynsym(path = "../robots/puma560.yaml")]
struct Puma560;

#[derive(Dynamics)]
#[dynsym(path = "../robots/stanford.yaml")]
struct Stanford;

#[derive(Dynamics)]
#[dynsym(path = "../robots/scara.yaml")]
struct Scara;

#[derive(Dynamics)]
#[dynsym(path = "../robots/panda.yaml")]
struct Panda;

#[derive(Dynamics)]
#[dynsym(path = "../robots/planar_rr.yaml", numeric)]
struct PlanarRrNumeric;

#[derive(Dynamics)]
#[dynsym(path = "../robots/ur5.urdf")]
struct Ur5;

#[derive(Dynamics)]
#[dynsym(path = "../robots/iiwa14.urdf")]
struct Iiwa14;

#[derive(Dynamics)]
#[dynsym(path = "../robots/gen3.urdf")]
struct Gen3;

#[derive(Dynamics)]
#[dynsym(
    path = "../robots/panda.urdf",
    tip = "panda_hand",
    lock = "panda_finger_joint1=0.02"
)]
struct PandaHand;

/// Synthetic robots with what the bundled ones lack (`tests/data/synthetic`).
#[derive(Dynamics)]
#[dynsym(path = "data/synthetic/hard.yaml")]
struct Hard;

#[derive(Dynamics)]
#[dynsym(path = "data/synthetic/hard.urdf", lock = "side_joint=0.7")]
struct HardUrdf;

/// Gravity compensation alone: one function, one trait.
#[derive(Dynamics)]
#[dynsym(path = "../robots/panda.yaml", functions = "gravity")]
struct PandaGravity;

/// Two functions, listed out of catalogue order and with spaces.
#[derive(Dynamics)]
#[dynsym(
    path = "../robots/ur5.urdf",
    functions = " nonlinear_effects ,mass_matrix"
)]
struct Ur5Control;

const TOLERANCE: f64 = 1e-9;
const STATES: usize = 100;

fn mat<const N: usize>(m: [[f64; N]; N]) -> Vec<Vec<f64>> {
    m.iter().map(|r| r.to_vec()).collect()
}

/// Every generated function of `R` against the numeric Newton–Euler and oracles built on it
/// alone (no expression of the derivation): `D` by columns of inverse dynamics, `C` by the
/// Christoffel definition over finite differences of that `D`, `K = ½ qdᵀ D qd`, `P` by forward
/// kinematics, and forward dynamics by solving with that `D`. Errors per entry, each relative to
/// its own size with a floor of `ENTRY_FLOOR` of the largest ([`entry_err`]).
fn check<R: Dynamics<N>, const N: usize>(name: &str, p: &R::Params) {
    check_robot::<R, N>(load(name), name, p);
}

/// The tolerance of `C` against the finite-difference Christoffel matrix (the differences are
/// good to about 1e-11).
const CORIOLIS_TOLERANCE: f64 = 1e-8;

/// [`check`] on a robot loaded by the caller (URDF files, tips and locks).
fn check_robot<R: Dynamics<N>, const N: usize>(
    robot: dynsym_core::robot::Robot,
    name: &str,
    p: &R::Params,
) {
    let rnea = Rnea::new(&robot, &robot.parameter_values());
    let mut rng = Rng::new(0xd1ce ^ N as u64);
    let what = [
        "mass_matrix",
        "coriolis_torque",
        "gravity",
        "inverse_dynamics",
        "coriolis_matrix · qd",
        "forward_dynamics",
        "kinetic_energy",
        "potential_energy",
        "nonlinear_effects",
        "coriolis_matrix",
    ];
    let mut worst = [0.0f64; 10];
    for state in 0..STATES {
        let q: [f64; N] = rng.vector(N, std::f64::consts::PI).try_into().unwrap();
        let qd: [f64; N] = rng.vector(N, 2.0).try_into().unwrap();
        let qdd: [f64; N] = rng.vector(N, 3.0).try_into().unwrap();
        let d = rnea.mass_matrix(&q);
        let tau_ref = rnea.torques(&q, &qd, &qdd);
        let tau = R::inverse_dynamics(&q, &qd, &qdd, p);
        let h = rnea.torques(&q, &qd, &[0.0; N]);
        // qdd from the numeric D: D qdd = tau − h.
        let qdd_ref = dynsym_tests::forward_dynamics(&rnea, &q, &qd, &tau_ref);
        let kinetic = dynsym_tests::kinetic_energy(&d, &qd);
        let terms = rnea.potential_energy_terms(&q);
        let potential: f64 = terms.iter().sum();
        let potential_scale: f64 = terms.iter().map(|t| t.abs()).sum();
        let c = R::coriolis_matrix(&q, &qd, p);
        let cqd: Vec<f64> = c
            .iter()
            .map(|row| row.iter().zip(&qd).map(|(a, b)| a * b).sum())
            .collect();
        let errs = [
            entry_err_mat(&mat(R::mass_matrix(&q, p)), &d),
            rel_err(
                &R::coriolis_torque(&q, &qd, p),
                &rnea.coriolis_torque(&q, &qd),
            ),
            entry_err(&R::gravity(&q, p), &rnea.gravity_torque(&q)),
            entry_err(&tau, &tau_ref),
            entry_err(&cqd, &rnea.coriolis_torque(&q, &qd)),
            rel_err(
                &R::forward_dynamics(&q, &qd, &tau_ref.clone().try_into().unwrap(), p),
                &qdd_ref,
            ),
            rel_err(&[R::kinetic_energy(&q, &qd, p)], &[kinetic]),
            (R::potential_energy(&q, p) - potential).abs() / potential_scale.max(1e-300),
            entry_err(&R::nonlinear_effects(&q, &qd, p), &h),
        ];
        for (w, e) in worst.iter_mut().zip(errs) {
            *w = w.max(e);
        }
        // The whole matrix C, not only C·qd (blind to any S with S·qd = 0), on a tenth of the
        // states: the differences cost 4n inverse dynamics per column.
        if state % 10 == 0 {
            let c_ref = rnea.christoffel_matrix(&q, &qd);
            worst[9] = worst[9].max(entry_err_mat(&mat(c), &c_ref));
        }
    }
    for (i, (w, f)) in worst.iter().zip(what).enumerate() {
        let tolerance = if i == 9 {
            CORIOLIS_TOLERANCE
        } else {
            TOLERANCE
        };
        assert!(
            *w <= tolerance,
            "{name}: generated {f} off by {w:e} (tolerance {tolerance:e})"
        );
    }
    assert_eq!(R::DOF, robot.dof());
}

#[test]
fn a_derive_of_some_functions_implements_their_traits() {
    fn compensate<R: dynsym::Gravity<N>, const N: usize>(q: &[f64; N]) -> [f64; N] {
        R::gravity(q, &R::Params::default())
    }
    fn computed_torque<R: dynsym::MassMatrix<N> + dynsym::NonlinearEffects<N>, const N: usize>(
        q: &[f64; N],
        qd: &[f64; N],
        qdd: &[f64; N],
    ) -> Vec<f64> {
        let p = R::Params::default();
        let d = R::mass_matrix(q, &p);
        let h = R::nonlinear_effects(q, qd, &p);
        (0..N)
            .map(|k| h[k] + (0..N).map(|j| d[k][j] * qdd[j]).sum::<f64>())
            .collect()
    }
    let mut rng = Rng::new(9);
    let panda = load("panda");
    let rnea = Rnea::new(&panda, &panda.parameter_values());
    let q: [f64; 7] = rng.vector(7, 2.0).try_into().unwrap();
    assert!(rel_err(&compensate::<PandaGravity, 7>(&q), &rnea.gravity_torque(&q)) <= TOLERANCE);
    assert_eq!(PandaGravity::DOF, 7);
    let ur5 = dynsym_core::robot::load(&dynsym_tests::robots_dir().join("ur5.urdf")).unwrap();
    let rnea = Rnea::new(&ur5, &ur5.parameter_values());
    let (q, qd, qdd): ([f64; 6], [f64; 6], [f64; 6]) = (
        rng.vector(6, 2.0).try_into().unwrap(),
        rng.vector(6, 2.0).try_into().unwrap(),
        rng.vector(6, 2.0).try_into().unwrap(),
    );
    let tau = computed_torque::<Ur5Control, 6>(&q, &qd, &qdd);
    assert!(rel_err(&tau, &rnea.torques(&q, &qd, &qdd)) <= TOLERANCE);
}

#[test]
fn planar_rr() {
    check::<PlanarRr, 2>("planar_rr", &PlanarRrParams::default());
    check::<PlanarRrNumeric, 2>("planar_rr", &PlanarRrNumericParams::default());
}

#[test]
fn double_pendulum() {
    check::<DoublePendulum, 2>("double_pendulum", &DoublePendulumParams::default());
}

#[test]
fn puma560() {
    check::<Puma560, 6>("puma560", &Puma560Params::default());
}

#[test]
fn stanford() {
    check::<Stanford, 6>("stanford", &StanfordParams::default());
}

#[test]
fn scara() {
    check::<Scara, 4>("scara", &ScaraParams::default());
}

#[test]
fn panda() {
    check::<Panda, 7>("panda", &PandaParams::default());
}

fn urdf(file: &str, options: &dynsym_core::robot::LoadOptions) -> dynsym_core::robot::Robot {
    let path = dynsym_tests::robots_dir().join(file);
    dynsym_core::robot::load_with(&path, options).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn urdf_robots() {
    let none = dynsym_core::robot::LoadOptions::default();
    check_robot::<Ur5, 6>(urdf("ur5.urdf", &none), "ur5", &Ur5Params::default());
    check_robot::<Iiwa14, 7>(
        urdf("iiwa14.urdf", &none),
        "iiwa14",
        &Iiwa14Params::default(),
    );
    check_robot::<Gen3, 7>(urdf("gen3.urdf", &none), "gen3", &Gen3Params::default());
    let hand = dynsym_core::robot::LoadOptions {
        tip: Some("panda_hand".into()),
        lock: vec![("panda_finger_joint1".into(), 0.02)],
        ..Default::default()
    };
    check_robot::<PandaHand, 7>(
        urdf("panda.urdf", &hand),
        "panda (hand, fingers at 0.02)",
        &PandaHandParams::default(),
    );
}

#[test]
fn synthetic_robots() {
    // Modified DH with a prismatic joint, offsets, oblique and negative axes, full products of
    // inertia, gravity off z; a URDF with non-unit axes and a side joint locked at 0.7.
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/synthetic");
    let none = dynsym_core::robot::LoadOptions::default();
    let hard = dynsym_core::robot::load_with(&dir.join("hard.yaml"), &none).unwrap();
    check_robot::<Hard, 6>(hard, "hard.yaml", &HardParams::default());
    let locked = dynsym_core::robot::LoadOptions {
        lock: vec![("side_joint".into(), 0.7)],
        ..Default::default()
    };
    let urdf = dynsym_core::robot::load_with(&dir.join("hard.urdf"), &locked).unwrap();
    check_robot::<HardUrdf, 4>(urdf, "hard.urdf", &HardUrdfParams::default());
}

#[test]
fn params_change_the_dynamics_at_run_time() {
    // A heavier second link: the generated function follows the field, and matches the closed
    // forms of MATH.md evaluated with the new mass.
    let p = PlanarRrParams {
        m2: 2.5,
        ..PlanarRrParams::default()
    };
    let q = [0.3, -0.7];
    let d = PlanarRr::mass_matrix(&q, &p);
    let c2 = q[1].cos();
    let d11 = p.m1 * p.ac1 * p.ac1
        + p.m2 * (p.a1 * p.a1 + p.ac2 * p.ac2 + 2.0 * p.a1 * p.ac2 * c2)
        + p.Izz1
        + p.Izz2;
    let d12 = p.m2 * (p.ac2 * p.ac2 + p.a1 * p.ac2 * c2) + p.Izz2;
    assert!((d[0][0] - d11).abs() < 1e-12 && (d[0][1] - d12).abs() < 1e-12 && d[0][1] == d[1][0]);
    let g = PlanarRr::gravity(&q, &p);
    let g2 = p.m2 * p.ac2 * p.g * (q[0] + q[1]).cos();
    assert!((g[1] - g2).abs() < 1e-12);
}

/// A simulator generic over any robot: RK4 on `qdd = forward_dynamics(q, qd, 0)`.
fn simulate<R: Dynamics<N>, const N: usize>(
    p: &R::Params,
    q0: [f64; N],
    steps: usize,
    dt: f64,
) -> ([f64; N], [f64; N]) {
    let f = |q: &[f64; N], qd: &[f64; N]| R::forward_dynamics(q, qd, &[0.0; N], p);
    let add = |a: &[f64; N], b: &[f64; N], h: f64| -> [f64; N] {
        std::array::from_fn(|i| a[i] + h * b[i])
    };
    let (mut q, mut qd) = (q0, [0.0; N]);
    for _ in 0..steps {
        let k1 = (qd, f(&q, &qd));
        let (q2, v2) = (add(&q, &k1.0, dt / 2.0), add(&qd, &k1.1, dt / 2.0));
        let k2 = (v2, f(&q2, &v2));
        let (q3, v3) = (add(&q, &k2.0, dt / 2.0), add(&qd, &k2.1, dt / 2.0));
        let k3 = (v3, f(&q3, &v3));
        let (q4, v4) = (add(&q, &k3.0, dt), add(&qd, &k3.1, dt));
        let k4 = (v4, f(&q4, &v4));
        q = std::array::from_fn(|i| {
            q[i] + dt / 6.0 * (k1.0[i] + 2.0 * k2.0[i] + 2.0 * k3.0[i] + k4.0[i])
        });
        qd = std::array::from_fn(|i| {
            qd[i] + dt / 6.0 * (k1.1[i] + 2.0 * k2.1[i] + 2.0 * k3.1[i] + k4.1[i])
        });
    }
    (q, qd)
}

fn energy<R: Dynamics<N>, const N: usize>(p: &R::Params, q: &[f64; N], qd: &[f64; N]) -> f64 {
    R::kinetic_energy(q, qd, p) + R::potential_energy(q, p)
}

#[test]
fn a_generic_simulator_conserves_energy_on_any_robot() {
    fn run<R: Dynamics<N>, const N: usize>(name: &str) {
        let p = R::Params::default();
        let q0: [f64; N] = std::array::from_fn(|i| 0.3 + 0.2 * i as f64);
        let e0 = energy::<R, N>(&p, &q0, &[0.0; N]);
        let (q, qd) = simulate::<R, N>(&p, q0, 1000, 1e-3);
        let e1 = energy::<R, N>(&p, &q, &qd);
        let scale = R::kinetic_energy(&q, &qd, &p).abs().max(1.0);
        assert!(
            (e1 - e0).abs() < 1e-6 * scale,
            "{name}: energy drifted from {e0} to {e1}"
        );
        assert!(
            qd.iter().any(|v| v.abs() > 1e-3),
            "{name}: the robot did not move"
        );
    }
    run::<DoublePendulum, 2>("double_pendulum");
    run::<Puma560, 6>("puma560");
    run::<Panda, 7>("panda");
}

#[test]
fn the_checks_catch_what_comparing_products_would_miss() {
    // Broken deliberately, the way a subtle bug would be: C + S with S qd = 0 leaves C·qd as it
    // was, and the Christoffel oracle still sees it; a wrist entry of D slightly off hides in a
    // relative error over the whole matrix, not in the per-entry one.
    let robot = load("panda");
    let rnea = Rnea::new(&robot, &robot.parameter_values());
    let mut rng = Rng::new(3);
    let q: [f64; 7] = rng.vector(7, 2.0).try_into().unwrap();
    let qd: [f64; 7] = rng.vector(7, 2.0).try_into().unwrap();
    let p = PandaParams::default();
    let c = mat(Panda::coriolis_matrix(&q, &qd, &p));
    let c_ref = rnea.christoffel_matrix(&q, &qd);
    assert!(entry_err_mat(&c, &c_ref) <= CORIOLIS_TOLERANCE);
    // S = u vᵀ with v ⟂ qd.
    let u = rng.vector(7, 1.0);
    let r = rng.vector(7, 1.0);
    let k =
        r.iter().zip(&qd).map(|(a, b)| a * b).sum::<f64>() / qd.iter().map(|x| x * x).sum::<f64>();
    let v: Vec<f64> = r.iter().zip(&qd).map(|(a, b)| a - k * b).collect();
    let scale = c.iter().flatten().fold(0.0f64, |m, x| m.max(x.abs())) * 1e-3;
    let broken: Vec<Vec<f64>> = (0..7)
        .map(|i| (0..7).map(|j| c[i][j] + scale * u[i] * v[j]).collect())
        .collect();
    let cqd = |m: &[Vec<f64>]| -> Vec<f64> {
        m.iter()
            .map(|row| row.iter().zip(&qd).map(|(a, b)| a * b).sum())
            .collect()
    };
    assert!(rel_err(&cqd(&broken), &cqd(&c)) < 1e-12, "S qd = 0");
    assert!(entry_err_mat(&broken, &c_ref) > 1e3 * CORIOLIS_TOLERANCE);
    // D with its (7, 7) entry off by 2e-8 of itself: within TOLERANCE of the largest entry, so
    // a relative error over the matrix passes it; the per-entry error does not.
    let d = rnea.mass_matrix(&q);
    let mut wrong = d.clone();
    wrong[6][6] *= 1.0 + 2e-8;
    assert!(rel_err(&wrong.concat(), &d.concat()) <= TOLERANCE);
    assert!(entry_err(&wrong.concat(), &d.concat()) > TOLERANCE);
}
