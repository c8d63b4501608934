//! The derive on every bundled robot: each generated function against the numeric Newton–Euler
//! and oracles built on it alone (finite differences of its `D` for the Christoffel `C`, forward
//! kinematics for `P`), never against the derivation's own expressions, at random states.
//! The kinematics functions likewise: against the Newton–Euler's own transforms
//! (`Rnea::link_poses`, `jacobian`, `jacobian_dot_qd`, `link_origin_jacobians`), and the
//! Jacobians against central differences of the generated poses, `J̇ q̇` against differences of
//! the generated `J q̇` along the motion.

use dynsym::{Dynamics, Kinematics};
use dynsym_core::rnea::Rnea;
use dynsym_tests::{Rng, derivative, entry_err, entry_err_mat, fd_err, load, rel_err};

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

/// The PUMA 560 with its drives' armature, viscous and Coulomb friction, symbolic and numeric.
#[derive(Dynamics)]
#[dynsym(path = "../robots/puma560_drives.yaml")]
struct Puma560Drives;

#[derive(Dynamics)]
#[dynsym(path = "../robots/puma560_drives.yaml", numeric)]
struct Puma560DrivesNumeric;

/// The planar RR with its joint terms as parameters, and the PUMA's drives made parameters
/// by `symbolic_inertia` (with every inertial field).
#[derive(Dynamics)]
#[dynsym(path = "data/synthetic/planar_rr_drives.yaml")]
struct PlanarRrDrives;

#[derive(Dynamics)]
#[dynsym(path = "../robots/puma560_drives.yaml", symbolic_inertia)]
struct Puma560DrivesSymbolic;

/// The iiwa's URDF with its `<dynamics damping>` read as viscous friction (`urdf_friction`).
#[derive(Dynamics)]
#[dynsym(
    path = "../robots/iiwa14.urdf",
    numeric,
    urdf_friction,
    functions = "friction, inverse_dynamics"
)]
struct Iiwa14Friction;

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

/// The kinematics of other frames than the tip: a middle link, with and without an offset
/// point, of a URDF and of DH descriptions, symbolic and numeric.
#[derive(Dynamics)]
#[dynsym(
    path = "../robots/ur5.urdf",
    functions = "link_poses, link_origin_jacobians, frame_pose, jacobian, jacobian_dot_qd",
    frame = "forearm_link",
    frame_point = "0.05, -0.03, 0.2"
)]
struct Ur5Forearm;

#[derive(Dynamics)]
#[dynsym(
    path = "../robots/ur5.urdf",
    numeric,
    functions = "link_poses, link_origin_jacobians, frame_pose, jacobian, jacobian_dot_qd",
    frame = "upper_arm_link"
)]
struct Ur5UpperArmNumeric;

#[derive(Dynamics)]
#[dynsym(
    path = "../robots/puma560.yaml",
    functions = "link_poses, link_origin_jacobians, frame_pose, jacobian, jacobian_dot_qd",
    frame = "link3",
    frame_point = "0.1, 0.02, -0.15"
)]
struct Puma560Link3;

#[derive(Dynamics)]
#[dynsym(
    path = "../robots/puma560.yaml",
    numeric,
    functions = "link_poses, link_origin_jacobians, frame_pose, jacobian, jacobian_dot_qd",
    frame = "link4",
    frame_point = "-0.02, 0.03, 0.05"
)]
struct Puma560Link4Numeric;

#[derive(Dynamics)]
#[dynsym(
    path = "data/synthetic/hard.yaml",
    functions = "link_poses, link_origin_jacobians, frame_pose, jacobian, jacobian_dot_qd",
    frame = "shoulder",
    frame_point = "0.3, -0.2, 0.1"
)]
struct HardLink3;

/// Numeric derives of the kinematics alone, beside the symbolic ones above.
#[derive(Dynamics)]
#[dynsym(
    path = "../robots/ur5.urdf",
    numeric,
    functions = "link_poses, link_origin_jacobians, frame_pose, jacobian, jacobian_dot_qd"
)]
struct Ur5Numeric;

#[derive(Dynamics)]
#[dynsym(
    path = "../robots/panda.yaml",
    numeric,
    functions = "link_poses, link_origin_jacobians, frame_pose, jacobian, jacobian_dot_qd"
)]
struct PandaNumeric;

#[derive(Dynamics)]
#[dynsym(
    path = "../robots/stanford.yaml",
    numeric,
    functions = "link_poses, link_origin_jacobians, frame_pose, jacobian, jacobian_dot_qd"
)]
struct StanfordNumeric;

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
        "dynamics_terms: D",
        "dynamics_terms: h",
        "coriolis_matrix",
    ];
    let mut worst = [0.0f64; 12];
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
            entry_err_mat(&mat(R::dynamics_terms(&q, &qd, p).0), &d),
            entry_err(&R::dynamics_terms(&q, &qd, p).1, &h),
        ];
        for (w, e) in worst.iter_mut().zip(errs) {
            *w = w.max(e);
        }
        // The whole matrix C, not only C·qd (blind to any S with S·qd = 0), on a tenth of the
        // states: the differences cost 4n inverse dynamics per column.
        if state % 10 == 0 {
            let c_ref = rnea.christoffel_matrix(&q, &qd);
            worst[11] = worst[11].max(entry_err_mat(&mat(c), &c_ref));
        }
    }
    for (i, (w, f)) in worst.iter().zip(what).enumerate() {
        let tolerance = if i == 11 {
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
fn puma560_drives() {
    check::<Puma560Drives, 6>("puma560_drives", &Puma560DrivesParams::default());
    check::<Puma560DrivesNumeric, 6>("puma560_drives", &Puma560DrivesNumericParams::default());
    // The friction alone, at random velocities and at rest (sgn(0) = 0).
    let robot = load("puma560_drives");
    let rnea = Rnea::new(&robot, &robot.parameter_values());
    let mut rng = Rng::new(31);
    for k in 0..50 {
        let mut qd: [f64; 6] = rng.vector(6, 2.0).try_into().unwrap();
        if k % 5 == 0 {
            qd[k % 6] = 0.0;
        }
        let f =
            <Puma560Drives as dynsym::Friction<6>>::friction(&qd, &Puma560DrivesParams::default());
        let g = <Puma560DrivesNumeric as dynsym::Friction<6>>::friction(
            &qd,
            &Puma560DrivesNumericParams::default(),
        );
        let want = rnea.friction(&qd);
        assert!(rel_err(&f, &want) <= TOLERANCE, "{f:?} {want:?}");
        assert!(rel_err(&g, &want) <= TOLERANCE, "{g:?} {want:?}");
        if k % 5 == 0 {
            let j = k % 6;
            assert_eq!(f[j], 0.0, "no Coulomb friction at rest");
        }
    }
}

/// Joint terms that are parameters: checked at the defaults and after a change at run time
/// against the Newton–Euler of the changed description (and blind against the old one).
#[test]
fn symbolic_joint_terms_follow_their_parameters() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("data/synthetic/planar_rr_drives.yaml");
    let robot = dynsym_core::robot::load(&path).unwrap();
    check_robot::<PlanarRrDrives, 2>(
        robot.clone(),
        "planar_rr_drives",
        &PlanarRrDrivesParams::default(),
    );
    let mut p = PlanarRrDrivesParams::default();
    p.update(|v| {
        v.Fc2 = 1.7;
        v.Ia1 = 0.4;
        v.Fv1 = 0.9;
    });
    let mut changed = robot.clone();
    for q in &mut changed.parameters {
        match q.name.as_str() {
            "Fc2" => q.value = 1.7,
            "Ia1" => q.value = 0.4,
            "Fv1" => q.value = 0.9,
            _ => {}
        }
    }
    check_robot::<PlanarRrDrives, 2>(changed.clone(), "planar_rr_drives, changed", &p);
    let old = Rnea::new(&robot, &robot.parameter_values());
    let (q, qd, qdd) = ([0.3, -0.2], [0.5, -0.7], [0.1, 0.4]);
    assert!(
        rel_err(
            &PlanarRrDrives::inverse_dynamics(&q, &qd, &qdd, &p),
            &old.torques(&q, &qd, &qdd)
        ) > 1e-3
    );
    // All of the PUMA's inertia and drive terms as parameters: a changed wrist friction.
    let puma = load("puma560_drives").with_symbolic_inertia();
    assert!(puma.parameters.iter().any(|p| p.name == "fc6"));
    check_robot::<Puma560DrivesSymbolic, 6>(
        puma.clone(),
        "puma560_drives symbolic",
        &Puma560DrivesSymbolicParams::default(),
    );
    let mut p = Puma560DrivesSymbolicParams::default();
    p.update(|v| v.fc6 = 2.5);
    let mut changed = puma;
    changed
        .parameters
        .iter_mut()
        .filter(|q| q.name == "fc6")
        .for_each(|q| q.value = 2.5);
    check_robot::<Puma560DrivesSymbolic, 6>(changed, "puma560_drives symbolic, changed", &p);
}

#[test]
fn the_derive_reads_urdf_friction_when_asked() {
    let path = dynsym_tests::robots_dir().join("iiwa14.urdf");
    let options = dynsym_core::robot::LoadOptions {
        joint_friction: true,
        ..Default::default()
    };
    let robot = dynsym_core::robot::load_with(&path, &options).unwrap();
    let rnea = Rnea::new(&robot, &robot.parameter_values());
    let rigid = dynsym_core::robot::load(&path).unwrap();
    let rigid = Rnea::new(&rigid, &rigid.parameter_values());
    let p = Iiwa14FrictionParams::default();
    let mut rng = Rng::new(5);
    for _ in 0..20 {
        let q: [f64; 7] = rng.vector(7, 2.0).try_into().unwrap();
        let qd: [f64; 7] = rng.vector(7, 2.0).try_into().unwrap();
        let qdd: [f64; 7] = rng.vector(7, 2.0).try_into().unwrap();
        let f = <Iiwa14Friction as dynsym::Friction<7>>::friction(&qd, &p);
        let want: Vec<f64> = qd.iter().map(|v| 0.5 * v).collect();
        assert!(rel_err(&f, &want) <= TOLERANCE, "{f:?}");
        let tau = Iiwa14Friction::inverse_dynamics(&q, &qd, &qdd, &p);
        assert!(rel_err(&tau, &rnea.torques(&q, &qd, &qdd)) <= TOLERANCE);
        // Blind: the rigid-body torques differ by the friction.
        assert!(rel_err(&tau, &rigid.torques(&q, &qd, &qdd)) > 1e-3);
    }
}

/// The power balance of the generated functions with friction as a loss: along the motion of
/// `forward_dynamics` at torques `tau`, `d(K + P)/dt = qd · (tau − friction(qd))`, the time
/// derivative by a central difference of the generated energies (step 1e-5 s: the
/// truncation, about h² times the third derivative, stays below 1e-8 of the power); the
/// friction by the numeric oracle. With `tau = 0` the energy only falls.
#[test]
fn puma560_drives_lose_the_friction_power() {
    type R = Puma560DrivesNumeric;
    let p = Puma560DrivesNumericParams::default();
    let robot = load("puma560_drives");
    let rnea = Rnea::new(&robot, &robot.parameter_values());
    let mut rng = Rng::new(77);
    let energy =
        |q: &[f64; 6], qd: &[f64; 6]| R::kinetic_energy(q, qd, &p) + R::potential_energy(q, &p);
    for k in 0..40 {
        let q: [f64; 6] = rng.vector(6, 3.0).try_into().unwrap();
        let qd: [f64; 6] = rng.vector(6, 2.0).try_into().unwrap();
        let tau: [f64; 6] = if k % 2 == 0 {
            [0.0; 6]
        } else {
            rng.vector(6, 20.0).try_into().unwrap()
        };
        let qdd = R::forward_dynamics(&q, &qd, &tau, &p);
        let h = 1e-5;
        let at = |s: f64| {
            let q: [f64; 6] =
                std::array::from_fn(|i| q[i] + s * h * qd[i] + 0.5 * (s * h).powi(2) * qdd[i]);
            let v: [f64; 6] = std::array::from_fn(|i| qd[i] + s * h * qdd[i]);
            energy(&q, &v)
        };
        let de_dt = (at(1.0) - at(-1.0)) / (2.0 * h);
        let friction = rnea.friction(&qd);
        let loss: f64 = qd.iter().zip(&friction).map(|(v, f)| v * f).sum();
        let power: f64 = qd.iter().zip(&tau).map(|(v, t)| v * t).sum::<f64>() - loss;
        let scale = loss.abs() + qd.iter().zip(&tau).map(|(v, t)| (v * t).abs()).sum::<f64>();
        assert!(loss > 0.0);
        assert!(
            (de_dt - power).abs() <= 1e-6 * scale,
            "state {k}: dE/dt = {de_dt}, qd · (tau − friction) = {power}"
        );
        if k % 2 == 0 {
            assert!(
                de_dt < 0.0,
                "state {k}: unforced, the energy rises ({de_dt})"
            );
        }
    }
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

#[derive(Dynamics)]
#[dynsym(path = "../robots/ur5.urdf", symbolic_inertia)]
struct Ur5Inertial;

#[derive(Dynamics)]
#[dynsym(path = "../robots/panda.yaml", symbolic_inertia)]
struct PandaInertial;

#[derive(Dynamics)]
#[dynsym(path = "../robots/puma560.yaml", symbolic_inertia)]
struct PumaInertial;

#[derive(Dynamics)]
#[dynsym(path = "../robots/ur5.urdf", symbolic_inertia = "wrist_3_link")]
struct Ur5Payload;

/// The last link's inertial fields parameters (`symbolic_inertia = "wrist_3_link"`), the rest
/// folded: a payload set at run time.
#[test]
fn symbolic_inertia_of_one_link() {
    let none = dynsym_core::robot::LoadOptions::default();
    let base = urdf("ur5.urdf", &none);
    let ur5 = base.with_symbolic_inertia_of(&["wrist_3_link"]).unwrap();
    let names: Vec<&str> = ur5.parameters.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "m6", "cx6", "cy6", "cz6", "ixx6", "iyy6", "izz6", "ixy6", "ixz6", "iyz6"
        ]
    );
    check_robot::<Ur5Payload, 6>(
        ur5.clone(),
        "ur5 (payload symbolic)",
        &Ur5PayloadParams::default(),
    );
    let mut p = Ur5PayloadParams::default();
    p.update(|v| {
        v.m6 += 1.0;
        v.cx6 = 0.02;
    });
    let mut values = ur5.parameter_values();
    values[0] += 1.0;
    values[1] = 0.02;
    let rnea = Rnea::new(&ur5, &values);
    let q = [0.3, -1.1, 0.8, 0.2, -0.5, 1.4];
    let e = entry_err(&Ur5Payload::gravity(&q, &p), &rnea.gravity_torque(&q));
    assert!(e <= TOLERANCE, "payload gravity off by {e:e}");
    let err = base.with_symbolic_inertia_of(&["tool0"]).unwrap_err();
    assert!(
        err.contains("no link `tool0`") && err.contains("`wrist_3_link`"),
        "{err}"
    );
}

/// Every inertial field a parameter (`symbolic_inertia`): what depends on the parameters alone
/// is computed once by `Params::new`, and the functions still agree with the Newton–Euler, at
/// the defaults and after a change at run time.
#[test]
fn symbolic_inertia_robots() {
    let none = dynsym_core::robot::LoadOptions::default();
    let ur5 = urdf("ur5.urdf", &none).with_symbolic_inertia();
    assert_eq!(ur5.parameters.len(), 60);
    check_robot::<Ur5Inertial, 6>(
        ur5.clone(),
        "ur5 (inertia symbolic)",
        &Ur5InertialParams::default(),
    );
    let panda = load("panda").with_symbolic_inertia();
    check_robot::<PandaInertial, 7>(
        panda,
        "panda (inertia symbolic)",
        &PandaInertialParams::default(),
    );
    let puma = load("puma560").with_symbolic_inertia();
    check_robot::<PumaInertial, 6>(
        puma,
        "puma560 (inertia symbolic)",
        &PumaInertialParams::default(),
    );
    // A payload on the UR5's last link, set at run time: the prepared values follow.
    let mut p = Ur5InertialParams::default();
    p.update(|v| {
        v.m6 += 2.0;
        v.cz6 = 0.05;
        v.ixx6 += 0.01;
    });
    assert_eq!(p.values().m6, ur5.parameters[50].value + 2.0);
    let mut values = ur5.parameter_values();
    let index = |name: &str| ur5.parameters.iter().position(|q| q.name == name).unwrap();
    values[index("m6")] += 2.0;
    values[index("cz6")] = 0.05;
    values[index("ixx6")] += 0.01;
    let rnea = Rnea::new(&ur5, &values);
    let mut rng = Rng::new(0x10ad);
    for _ in 0..20 {
        let q: [f64; 6] = rng.vector(6, 3.0).try_into().unwrap();
        let qd: [f64; 6] = rng.vector(6, 2.0).try_into().unwrap();
        let qdd: [f64; 6] = rng.vector(6, 3.0).try_into().unwrap();
        let tau = Ur5Inertial::inverse_dynamics(&q, &qd, &qdd, &p);
        let e = entry_err(&tau, &rnea.torques(&q, &qd, &qdd));
        assert!(e <= TOLERANCE, "payload: inverse dynamics off by {e:e}");
        let d = Ur5Inertial::mass_matrix(&q, &p);
        let e = entry_err_mat(&mat(d), &rnea.mass_matrix(&q));
        assert!(e <= TOLERANCE, "payload: mass matrix off by {e:e}");
        let before = Ur5Inertial::gravity(&q, &Ur5InertialParams::default());
        assert!(entry_err(&before, &rnea.gravity_torque(&q)) > 1e-3, "blind");
    }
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
    let v = PlanarRrParamValues {
        m2: 2.5,
        ..PlanarRrParamValues::default()
    };
    let params = PlanarRrParams::new(v);
    let q = [0.3, -0.7];
    let d = PlanarRr::mass_matrix(&q, &params);
    let p = params.values();
    let c2 = q[1].cos();
    let d11 = p.m1 * p.ac1 * p.ac1
        + p.m2 * (p.a1 * p.a1 + p.ac2 * p.ac2 + 2.0 * p.a1 * p.ac2 * c2)
        + p.Izz1
        + p.Izz2;
    let d12 = p.m2 * (p.ac2 * p.ac2 + p.a1 * p.ac2 * c2) + p.Izz2;
    assert!((d[0][0] - d11).abs() < 1e-12 && (d[0][1] - d12).abs() < 1e-12 && d[0][1] == d[1][0]);
    let g = PlanarRr::gravity(&q, &params);
    let g2 = p.m2 * p.ac2 * p.g * (q[0] + q[1]).cos();
    assert!((g[1] - g2).abs() < 1e-12);
    // `update` computes again what depends on the values: the same as a fresh `new`.
    let mut changed = PlanarRrParams::default();
    changed.update(|v| v.m2 = 2.5);
    assert_eq!(changed, params);
    assert_eq!(PlanarRr::gravity(&q, &changed), g);
    assert_ne!(PlanarRr::gravity(&q, &PlanarRrParams::default()), g);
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

// ------------------------------------------------------------------------------- kinematics

/// The frame of a derive: link `link` (by name; `None` the chain's last) at `point`.
fn frame_of(
    robot: &dynsym_core::robot::Robot,
    link: Option<&str>,
    point: [f64; 3],
) -> dynsym_core::codegen::Frame {
    match link {
        Some(name) => {
            dynsym_core::codegen::Frame::named(robot, name, point).unwrap_or_else(|e| panic!("{e}"))
        }
        None => dynsym_core::codegen::Frame {
            point,
            ..dynsym_core::codegen::Frame::tip(robot)
        },
    }
}

fn flat_pose(t: &[[f64; 4]; 4]) -> Vec<f64> {
    t.concat()
}

/// The pose of `point` of link `link`'s frame (the link's axes, the point as origin), from the
/// Newton–Euler's transforms.
fn point_pose(rnea: &Rnea, q: &[f64], link: usize, point: &[f64; 3]) -> [[f64; 4]; 4] {
    let mut t = rnea.link_poses(q)[link];
    for row in t.iter_mut().take(3) {
        row[3] += (0..3).map(|c| row[c] * point[c]).sum::<f64>();
    }
    t
}

fn rows<const R: usize, const N: usize>(m: &[[f64; N]; R]) -> Vec<Vec<f64>> {
    m.iter().map(|r| r.to_vec()).collect()
}

/// Every generated kinematics function of `R` (derived with `frame`: link name and point; `None`
/// the tip's origin) against the Newton–Euler's transforms at [`STATES`] random states, per
/// entry ([`entry_err`]; for the origin Jacobians over all links at once, so that a link origin
/// on the first joint's axis, an all-zero matrix, is held to the chain's scale). Returns the
/// worst error of each function.
fn check_kinematics<R: Kinematics<N>, const N: usize>(
    robot: &dynsym_core::robot::Robot,
    name: &str,
    frame: Option<&str>,
    point: [f64; 3],
) -> [f64; 5] {
    let frame = frame_of(robot, frame, point);
    let (k, point) = (frame.link, frame.point);
    let rnea = Rnea::new(robot, &robot.parameter_values());
    assert_eq!(rnea.dof(), N, "{name}");
    let p = R::Params::default();
    let mut rng = Rng::new(0x41e ^ N as u64);
    let what = [
        "link_poses",
        "link_origin_jacobians",
        "frame_pose",
        "jacobian",
        "jacobian_dot_qd",
    ];
    let mut worst = [0.0f64; 5];
    for _ in 0..STATES {
        let q: [f64; N] = rng.vector(N, std::f64::consts::PI).try_into().unwrap();
        let qd: [f64; N] = rng.vector(N, 2.0).try_into().unwrap();
        let poses = R::link_poses(&q, &p);
        let poses_ref = rnea.link_poses(&q);
        let pose_err = (0..N)
            .map(|i| entry_err(&flat_pose(&poses[i]), &flat_pose(&poses_ref[i])))
            .fold(0.0, f64::max);
        let origins: Vec<f64> = R::link_origin_jacobians(&q, &p)
            .iter()
            .flat_map(|m| m.concat())
            .collect();
        let origins_ref: Vec<f64> = rnea
            .link_origin_jacobians(&q)
            .iter()
            .flat_map(|m| m.concat())
            .collect();
        let errs = [
            pose_err,
            entry_err(&origins, &origins_ref),
            entry_err(
                &flat_pose(&R::frame_pose(&q, &p)),
                &flat_pose(&point_pose(&rnea, &q, k, &point)),
            ),
            entry_err_mat(&rows(&R::jacobian(&q, &p)), &rnea.jacobian(&q, k, &point)),
            entry_err(
                &R::jacobian_dot_qd(&q, &qd, &p),
                &rnea.jacobian_dot_qd(&q, &qd, k, &point),
            ),
        ];
        for (w, e) in worst.iter_mut().zip(errs) {
            *w = w.max(e);
        }
    }
    for (w, f) in worst.iter().zip(what) {
        assert!(
            *w <= TOLERANCE,
            "{name} (frame {}): generated {f} off by {w:e} (tolerance {TOLERANCE:e})",
            frame.name
        );
    }
    println!(
        "{name}, {}: worst entry errors (link_poses, link_origin_jacobians, frame_pose, jacobian, \
         jacobian_dot_qd) {:.1e} {:.1e} {:.1e} {:.1e} {:.1e}",
        frame.name, worst[0], worst[1], worst[2], worst[3], worst[4]
    );
    worst
}

#[test]
fn kinematics_of_the_yaml_robots_agree_with_newton_euler() {
    let none = [0.0; 3];
    check_kinematics::<PlanarRr, 2>(&load("planar_rr"), "planar_rr", None, none);
    check_kinematics::<PlanarRrNumeric, 2>(&load("planar_rr"), "planar_rr (numeric)", None, none);
    check_kinematics::<DoublePendulum, 2>(&load("double_pendulum"), "double_pendulum", None, none);
    check_kinematics::<Puma560, 6>(&load("puma560"), "puma560", None, none);
    check_kinematics::<Stanford, 6>(&load("stanford"), "stanford", None, none);
    check_kinematics::<StanfordNumeric, 6>(&load("stanford"), "stanford (numeric)", None, none);
    check_kinematics::<Scara, 4>(&load("scara"), "scara", None, none);
    check_kinematics::<Panda, 7>(&load("panda"), "panda", None, none);
    check_kinematics::<PandaNumeric, 7>(&load("panda"), "panda (numeric)", None, none);
}

#[test]
fn kinematics_of_the_urdf_robots_agree_with_newton_euler() {
    let none = dynsym_core::robot::LoadOptions::default();
    let zero = [0.0; 3];
    let ur5 = urdf("ur5.urdf", &none);
    check_kinematics::<Ur5, 6>(&ur5, "ur5", None, zero);
    check_kinematics::<Ur5Numeric, 6>(&ur5, "ur5 (numeric)", None, zero);
    check_kinematics::<Iiwa14, 7>(&urdf("iiwa14.urdf", &none), "iiwa14", None, zero);
    check_kinematics::<Gen3, 7>(&urdf("gen3.urdf", &none), "gen3", None, zero);
    let hand = dynsym_core::robot::LoadOptions {
        tip: Some("panda_hand".into()),
        lock: vec![("panda_finger_joint1".into(), 0.02)],
        ..Default::default()
    };
    let panda = urdf("panda.urdf", &hand);
    // Cut at the hand, behind fixed joints: the default frame is the last moving link's.
    assert_eq!(panda.links.last().unwrap().name, "panda_link7");
    check_kinematics::<PandaHand, 7>(&panda, "panda (hand)", None, zero);
}

#[test]
fn kinematics_of_the_synthetic_robots_agree_with_newton_euler() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/synthetic");
    let none = dynsym_core::robot::LoadOptions::default();
    let hard = dynsym_core::robot::load_with(&dir.join("hard.yaml"), &none).unwrap();
    check_kinematics::<Hard, 6>(&hard, "hard.yaml", None, [0.0; 3]);
    check_kinematics::<HardLink3, 6>(&hard, "hard.yaml", Some("shoulder"), [0.3, -0.2, 0.1]);
    let locked = dynsym_core::robot::LoadOptions {
        lock: vec![("side_joint".into(), 0.7)],
        ..Default::default()
    };
    let urdf = dynsym_core::robot::load_with(&dir.join("hard.urdf"), &locked).unwrap();
    check_kinematics::<HardUrdf, 4>(&urdf, "hard.urdf", None, [0.0; 3]);
}

#[test]
fn kinematics_of_a_middle_frame_agree_with_newton_euler() {
    let none = dynsym_core::robot::LoadOptions::default();
    let ur5 = urdf("ur5.urdf", &none);
    check_kinematics::<Ur5Forearm, 6>(&ur5, "ur5", Some("forearm_link"), [0.05, -0.03, 0.2]);
    check_kinematics::<Ur5UpperArmNumeric, 6>(
        &ur5,
        "ur5 (numeric)",
        Some("upper_arm_link"),
        [0.0; 3],
    );
    let puma = load("puma560");
    check_kinematics::<Puma560Link3, 6>(&puma, "puma560", Some("link3"), [0.1, 0.02, -0.15]);
    check_kinematics::<Puma560Link4Numeric, 6>(
        &puma,
        "puma560 (numeric)",
        Some("link4"),
        [-0.02, 0.03, 0.05],
    );
    // The frame's Jacobian has no column after its link.
    let q = [0.3, -0.4, 0.5, 0.6, -0.7, 0.8];
    let j = Ur5Forearm::jacobian(&q, &Ur5ForearmParams::default());
    assert!(j.iter().all(|r| r[3..] == [0.0; 3]), "{j:?}");
    assert!(j.iter().any(|r| r[2] != 0.0), "{j:?}");
}

// The differences of the generated functions themselves (no oracle).

/// Step of the finite differences (rad or m).
const H: f64 = 1e-3;
/// Against fourth-order central differences (step [`H`]) by [`fd_err`], as in
/// `kinematics_oracle.rs`: truncation `~H⁴` and rounding `~ε/H`.
const FD_TOLERANCE: f64 = 5e-9;

/// The base coordinates of `point` (in the pose's frame) and the rotation, row-major.
fn pose_and_point(t: &[[f64; 4]; 4], point: &[f64; 3]) -> Vec<f64> {
    let mut v: Vec<f64> = (0..3)
        .map(|r| t[r][3] + (0..3).map(|c| t[r][c] * point[c]).sum::<f64>())
        .collect();
    v.extend(t[..3].iter().flat_map(|row| row[..3].to_vec()));
    v
}

/// `[ṗ; ω]` from the derivative `d` of [`pose_and_point`] and the pose: `ω` from the skew part
/// of `Ṙ Rᵀ`.
fn twist(d: &[f64], t: &[[f64; 4]; 4]) -> [f64; 6] {
    let w = |r: usize, c: usize| (0..3).map(|k| d[3 + 3 * r + k] * t[c][k]).sum::<f64>();
    [
        d[0],
        d[1],
        d[2],
        (w(2, 1) - w(1, 2)) / 2.0,
        (w(0, 2) - w(2, 0)) / 2.0,
        (w(1, 0) - w(0, 1)) / 2.0,
    ]
}

/// The Jacobian (rows) of `point` of the pose `pose(q)` by differences in each joint.
fn jacobian_of<const N: usize>(
    q: &[f64; N],
    point: &[f64; 3],
    pose: impl Fn(&[f64; N]) -> [[f64; 4]; 4],
) -> Vec<Vec<f64>> {
    let t = pose(q);
    let mut out = vec![vec![0.0; N]; 6];
    for j in 0..N {
        let d = derivative(H, |s| {
            let mut x = *q;
            x[j] += s;
            pose_and_point(&pose(&x), point)
        });
        for (r, v) in twist(&d, &t).into_iter().enumerate() {
            out[r][j] = v;
        }
    }
    out
}

fn mat_vec<const N: usize>(m: &[[f64; N]], x: &[f64; N]) -> Vec<f64> {
    m.iter()
        .map(|row| row.iter().zip(x).map(|(a, b)| a * b).sum())
        .collect()
}

/// The generated Jacobian against differences of the generated `frame_pose` (its point is the
/// pose's origin) and of the generated `link_poses` (the frame's link, at the point); the origin
/// Jacobians against differences of `link_poses`; `J̇ q̇` against differences of the generated
/// `J(q + t q̇) q̇` in `t`. A column's sign flipped must fail each. Returns the worst errors.
fn check_kinematics_differences<R: Kinematics<N>, const N: usize>(
    robot: &dynsym_core::robot::Robot,
    name: &str,
    frame: Option<&str>,
    point: [f64; 3],
) -> [f64; 4] {
    let frame = frame_of(robot, frame, point);
    let (k, point) = (frame.link, frame.point);
    let p = R::Params::default();
    let mut rng = Rng::new(0xfd ^ N as u64);
    let mut worst = [0.0f64; 4];
    for state in 0..8 {
        let q: [f64; N] = rng.vector(N, std::f64::consts::PI).try_into().unwrap();
        let qd: [f64; N] = rng.vector(N, 2.0).try_into().unwrap();
        let j = rows(&R::jacobian(&q, &p));
        let by_frame = jacobian_of(&q, &[0.0; 3], |x| R::frame_pose(x, &p));
        let by_link = jacobian_of(&q, &point, |x| R::link_poses(x, &p)[k]);
        let mut origin_err = 0.0f64;
        let origins = R::link_origin_jacobians(&q, &p);
        for (i, jv) in origins.iter().enumerate() {
            let fd = jacobian_of(&q, &[0.0; 3], |x| R::link_poses(x, &p)[i]);
            origin_err = origin_err.max(fd_err(&rows(jv).concat(), &fd[..3].concat()));
        }
        let step = H / qd.iter().fold(1e-3f64, |m, v| m.max(v.abs()));
        let jdot_fd = derivative(step, |t| {
            let x: [f64; N] = std::array::from_fn(|i| q[i] + t * qd[i]);
            mat_vec(&R::jacobian(&x, &p), &qd)
        });
        let jdot = R::jacobian_dot_qd(&q, &qd, &p);
        let errs = [
            fd_err(&j.concat(), &by_frame.concat()),
            fd_err(&j.concat(), &by_link.concat()),
            origin_err,
            fd_err(&jdot, &jdot_fd),
        ];
        for (w, e) in worst.iter_mut().zip(errs) {
            *w = w.max(e);
        }
        if state == 0 {
            // The checks see a wrong sign of one column, and of one joint's velocity in J̇ q̇.
            let live = (0..N)
                .max_by(|&a, &b| {
                    let norm = |c: usize| j.iter().map(|r| r[c].abs()).fold(0.0, f64::max);
                    norm(a).total_cmp(&norm(b))
                })
                .unwrap();
            let mut flipped = j.clone();
            for row in &mut flipped {
                row[live] = -row[live];
            }
            assert!(
                fd_err(&flipped.concat(), &by_frame.concat()) > 1.0,
                "{name}: blind"
            );
            let mut wrong = qd;
            wrong[0] = -wrong[0];
            let bad = R::jacobian_dot_qd(&q, &wrong, &p);
            assert!(fd_err(&bad, &jdot_fd) > 1e-3, "{name}: blind J̇ q̇ check");
        }
    }
    let what = [
        "jacobian vs differences of frame_pose",
        "jacobian vs differences of link_poses",
        "link_origin_jacobians vs differences of link_poses",
        "jacobian_dot_qd vs differences of jacobian · qd",
    ];
    for (w, f) in worst.iter().zip(what) {
        assert!(
            *w <= FD_TOLERANCE,
            "{name} ({}): {f}: {w:e} (tolerance {FD_TOLERANCE:e})",
            frame.name
        );
    }
    println!(
        "{name}, {}: worst errors against differences (J by frame_pose, J by link_poses, origin \
         Jacobians, J̇ q̇) {:.1e} {:.1e} {:.1e} {:.1e}",
        frame.name, worst[0], worst[1], worst[2], worst[3]
    );
    worst
}

#[test]
fn generated_jacobians_match_differences_of_the_generated_poses() {
    let none = dynsym_core::robot::LoadOptions::default();
    let zero = [0.0; 3];
    check_kinematics_differences::<PlanarRr, 2>(&load("planar_rr"), "planar_rr", None, zero);
    check_kinematics_differences::<Puma560, 6>(&load("puma560"), "puma560", None, zero);
    check_kinematics_differences::<Stanford, 6>(&load("stanford"), "stanford", None, zero);
    check_kinematics_differences::<Scara, 4>(&load("scara"), "scara", None, zero);
    check_kinematics_differences::<Panda, 7>(&load("panda"), "panda", None, zero);
    let ur5 = urdf("ur5.urdf", &none);
    check_kinematics_differences::<Ur5, 6>(&ur5, "ur5", None, zero);
    check_kinematics_differences::<Ur5Forearm, 6>(
        &ur5,
        "ur5",
        Some("forearm_link"),
        [0.05, -0.03, 0.2],
    );
    check_kinematics_differences::<Ur5UpperArmNumeric, 6>(
        &ur5,
        "ur5 (numeric)",
        Some("upper_arm_link"),
        zero,
    );
    check_kinematics_differences::<Iiwa14, 7>(&urdf("iiwa14.urdf", &none), "iiwa14", None, zero);
    check_kinematics_differences::<Gen3, 7>(&urdf("gen3.urdf", &none), "gen3", None, zero);
    let hand = dynsym_core::robot::LoadOptions {
        tip: Some("panda_hand".into()),
        lock: vec![("panda_finger_joint1".into(), 0.02)],
        ..Default::default()
    };
    let panda = urdf("panda.urdf", &hand);
    check_kinematics_differences::<PandaHand, 7>(&panda, "panda (hand)", None, zero);
    let puma = load("puma560");
    check_kinematics_differences::<Puma560Link3, 6>(
        &puma,
        "puma560",
        Some("link3"),
        [0.1, 0.02, -0.15],
    );
    check_kinematics_differences::<Puma560Link4Numeric, 6>(
        &puma,
        "puma560 (numeric)",
        Some("link4"),
        [-0.02, 0.03, 0.05],
    );
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/synthetic");
    let hard = dynsym_core::robot::load_with(&dir.join("hard.yaml"), &none).unwrap();
    check_kinematics_differences::<Hard, 6>(&hard, "hard.yaml", None, zero);
    check_kinematics_differences::<HardLink3, 6>(
        &hard,
        "hard.yaml",
        Some("shoulder"),
        [0.3, -0.2, 0.1],
    );
    let locked = dynsym_core::robot::LoadOptions {
        lock: vec![("side_joint".into(), 0.7)],
        ..Default::default()
    };
    let urdf = dynsym_core::robot::load_with(&dir.join("hard.urdf"), &locked).unwrap();
    check_kinematics_differences::<HardUrdf, 4>(&urdf, "hard.urdf", None, zero);
}
