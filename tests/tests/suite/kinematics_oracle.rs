//! The numeric kinematics oracle (`Rnea::link_poses`, `jacobian`, `jacobian_dot_qd`,
//! `link_origin_jacobians`, built on the Newton–Euler's own joint transforms) against
//! computations that share nothing with it but the poses: central finite differences of the
//! poses (fourth order), finite differences of `J q̇` along the motion, the mass matrix,
//! Coriolis and gravity torques of the Newton–Euler rebuilt from the Jacobians at the centres of
//! mass, and Pinocchio's UR5 (`tests/data/reference/ur5_pinocchio_ext.json`). On every bundled
//! robot (YAML and URDF), the synthetic ones, the Panda cut at its hand and random chains with
//! prismatic joints, at seeded random states. Each check is also shown to fail on a Jacobian
//! with one column's sign flipped.

use dynsym_core::rnea::Rnea;
use dynsym_core::robot::{self, LoadOptions, Robot, yaml};
use dynsym_tests::{
    Rng, bundled, data_dir, derivative, entry_err, entry_err_mat, fd_err, random_chain, robots_dir,
};
use nalgebra::{Matrix3, Vector3};
use serde_json::Value;

/// Against fourth-order central differences (step `H`), by [`fd_err`]: truncation `~H⁴` and
/// rounding `~ε/H` leave at most 6e-10 (measured: see the tests' output); along the motion
/// `q + t q̇` the step in `t` is `H / ‖q̇‖∞`.
const FD_TOLERANCE: f64 = 5e-9;
/// Step of the finite differences (rad or m).
const H: f64 = 1e-3;
/// Identities between exact computations (D, C q̇, g from the Jacobians; J q̇ along the motion
/// uses differences and is held to `FD_TOLERANCE`).
const EXACT_TOLERANCE: f64 = 1e-10;
/// Pinocchio's UR5, per entry ([`entry_err`]), loaded as by default (angles snapped to π/2).
const PINOCCHIO_TOLERANCE: f64 = 1e-9;
/// The same, loaded with `exact_angles`.
const EXACT_PINOCCHIO_TOLERANCE: f64 = 1e-12;
/// Random states per robot.
const STATES: usize = 8;
/// An offset point, in the link's frame (m).
const OFFSET: [f64; 3] = [0.12, -0.07, 0.09];

/// Every robot: the bundled files, the synthetic ones, the Panda cut at its hand, random chains
/// (general origins and axes, prismatic joints) of 3, 6 and 9 joints.
fn robots() -> Vec<(String, Robot)> {
    let none = LoadOptions::default();
    let mut out: Vec<(String, Robot)> = bundled()
        .into_iter()
        .map(|path| {
            let name = path.file_name().unwrap().to_string_lossy().into_owned();
            let robot = robot::load_with(&path, &none).unwrap_or_else(|e| panic!("{e}"));
            (name, robot)
        })
        .collect();
    let synthetic = data_dir().join("synthetic");
    let side = LoadOptions {
        lock: vec![("side_joint".into(), 0.7)],
        ..Default::default()
    };
    let hand = LoadOptions {
        tip: Some("panda_hand".into()),
        lock: vec![("panda_finger_joint1".into(), 0.02)],
        ..Default::default()
    };
    for (path, options, name) in [
        (synthetic.join("hard.yaml"), &none, "hard.yaml"),
        (synthetic.join("hard.urdf"), &side, "hard.urdf"),
        (robots_dir().join("panda.urdf"), &hand, "panda.urdf (hand)"),
    ] {
        let robot = robot::load_with(&path, options).unwrap_or_else(|e| panic!("{e}"));
        out.push((name.into(), robot));
    }
    for n in [3, 6, 9] {
        let text = random_chain(n, 700 + n as u64);
        let robot = yaml::parse(&text, "random.yaml").unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert!(
            robot
                .links
                .iter()
                .any(|l| l.joint.kind == robot::JointKind::Prismatic)
        );
        out.push((format!("random chain of {n}"), robot));
    }
    assert!(out.len() >= 14, "robots: {}", out.len());
    out
}

fn fd_err_mat(a: &[Vec<f64>], fd: &[Vec<f64>]) -> f64 {
    fd_err(&a.concat(), &fd.concat())
}

fn rnea(robot: &Robot) -> Rnea {
    Rnea::new(robot, &robot.parameter_values())
}

/// `R` and `p` of a 4×4 pose.
fn split(t: &[[f64; 4]; 4]) -> (Matrix3<f64>, Vector3<f64>) {
    (
        Matrix3::from_fn(|r, c| t[r][c]),
        Vector3::new(t[0][3], t[1][3], t[2][3]),
    )
}

/// The base coordinates of `point` (frame coordinates) under the pose `t`.
fn at(t: &[[f64; 4]; 4], point: &[f64; 3]) -> Vector3<f64> {
    let (rot, pos) = split(t);
    rot * Vector3::from(*point) + pos
}

/// The step in `t` along the motion `q + t q̇`: no joint moves by more than `H`.
fn step_along(qd: &[f64]) -> f64 {
    H / qd.iter().fold(1e-3f64, |m, v| m.max(v.abs()))
}

/// A point's velocity and its link's angular velocity from the derivative of the pose
/// (position and rotation, flattened by [`pose_and_point`]) and the pose itself: `ṗ`, and `ω`
/// from the skew part of `Ṙ Rᵀ`.
fn twist(d: &[f64], t: &[[f64; 4]; 4]) -> [f64; 6] {
    let (rot, _) = split(t);
    let rot_dot = Matrix3::from_fn(|r, c| d[3 + 3 * r + c]);
    let w = rot_dot * rot.transpose();
    [
        d[0],
        d[1],
        d[2],
        (w[(2, 1)] - w[(1, 2)]) / 2.0,
        (w[(0, 2)] - w[(2, 0)]) / 2.0,
        (w[(1, 0)] - w[(0, 1)]) / 2.0,
    ]
}

/// The point's base coordinates followed by the link's rotation, row-major: what [`twist`]
/// differentiates.
fn pose_and_point(t: &[[f64; 4]; 4], point: &[f64; 3]) -> Vec<f64> {
    let p = at(t, point);
    let mut v = vec![p.x, p.y, p.z];
    v.extend(t[..3].iter().flat_map(|row| row[..3].to_vec()));
    v
}

fn mat_vec(m: &[Vec<f64>], x: &[f64]) -> Vec<f64> {
    m.iter()
        .map(|row| row.iter().zip(x).map(|(a, b)| a * b).sum())
        .collect()
}

/// `m` with column `j` negated.
fn flip_column(m: &[Vec<f64>], j: usize) -> Vec<Vec<f64>> {
    let mut m = m.to_vec();
    for row in &mut m {
        row[j] = -row[j];
    }
    m
}

/// A column of `m` with a non-negligible entry.
fn live_column(m: &[Vec<f64>]) -> usize {
    let norm = |j: usize| m.iter().map(|row| row[j].abs()).fold(0.0, f64::max);
    (0..m[0].len())
        .max_by(|&a, &b| norm(a).total_cmp(&norm(b)))
        .unwrap()
}

/// The Jacobian of link `link` at `point` by central differences of [`Rnea::link_poses`] in
/// each joint, columns assembled into rows like [`Rnea::jacobian`].
fn jacobian_by_differences(rnea: &Rnea, q: &[f64], link: usize, point: &[f64; 3]) -> Vec<Vec<f64>> {
    let n = rnea.dof();
    let t = rnea.link_poses(q)[link];
    let mut rows = vec![vec![0.0; n]; 6];
    for j in 0..n {
        let d = derivative(H, |s| {
            let mut x = q.to_vec();
            x[j] += s;
            pose_and_point(&rnea.link_poses(&x)[link], point)
        });
        for (r, v) in twist(&d, &t).into_iter().enumerate() {
            rows[r][j] = v;
        }
    }
    rows
}

#[test]
fn jacobian_matches_differences_of_link_poses() {
    for (name, robot) in robots() {
        let rnea = rnea(&robot);
        let n = rnea.dof();
        let mut rng = Rng::new(0x1ac0 ^ n as u64);
        let mut worst = 0.0f64;
        for state in 0..STATES {
            let q = rng.vector(n, std::f64::consts::PI);
            for link in 0..n {
                for point in [[0.0; 3], OFFSET] {
                    let j = rnea.jacobian(&q, link, &point);
                    let fd = jacobian_by_differences(&rnea, &q, link, &point);
                    let e = fd_err_mat(&j, &fd);
                    assert!(
                        e <= FD_TOLERANCE,
                        "{name}, link {link}, point {point:?}, q {q:?}: error {e:e}\n J {j:?}\nfd {fd:?}"
                    );
                    worst = worst.max(e);
                    if state == 0 {
                        let flipped = flip_column(&j, live_column(&j));
                        assert!(fd_err_mat(&flipped, &fd) > 1.0, "{name}: blind check");
                    }
                }
            }
        }
        println!("{name}: J vs differences of the poses, worst entry error {worst:.1e}");
    }
}

#[test]
fn origin_jacobians_match_differences_of_link_poses() {
    for (name, robot) in robots() {
        let rnea = rnea(&robot);
        let n = rnea.dof();
        let mut rng = Rng::new(0x0a1c ^ n as u64);
        let mut worst = 0.0f64;
        for _ in 0..STATES {
            let q = rng.vector(n, std::f64::consts::PI);
            let origins = rnea.link_origin_jacobians(&q);
            assert_eq!(origins.len(), n, "{name}");
            for (link, jv) in origins.iter().enumerate() {
                assert_eq!((jv.len(), jv[0].len()), (3, n), "{name}");
                let fd = jacobian_by_differences(&rnea, &q, link, &[0.0; 3]);
                let e = fd_err_mat(jv, &fd[..3]);
                assert!(e <= FD_TOLERANCE, "{name}, link {link}: error {e:e}");
                worst = worst.max(e);
            }
        }
        println!("{name}: origin Jacobians vs differences, worst entry error {worst:.1e}");
    }
}

/// `J̇ q̇` against `d/dt J(q + t q̇) q̇` at `t = 0`, fourth-order differences.
#[test]
fn jacobian_dot_qd_matches_differences_of_j_qd() {
    for (name, robot) in robots() {
        let rnea = rnea(&robot);
        let n = rnea.dof();
        let mut rng = Rng::new(0xd07 ^ n as u64);
        let mut worst = 0.0f64;
        for state in 0..STATES {
            let q = rng.vector(n, std::f64::consts::PI);
            let qd = rng.vector(n, 2.0);
            for link in 0..n {
                for point in [[0.0; 3], OFFSET] {
                    let fd = derivative(step_along(&qd), |t| {
                        let x: Vec<f64> = q.iter().zip(&qd).map(|(q, v)| q + t * v).collect();
                        mat_vec(&rnea.jacobian(&x, link, &point), &qd)
                    });
                    let got = rnea.jacobian_dot_qd(&q, &qd, link, &point);
                    let e = fd_err(&got, &fd);
                    assert!(
                        e <= FD_TOLERANCE,
                        "{name}, link {link}, point {point:?}: {got:?} vs {fd:?}: {e:e}"
                    );
                    worst = worst.max(e);
                    if state == 0 && link == n - 1 {
                        // A wrong sign of one joint's velocity in the bias must show.
                        let mut wrong = qd.clone();
                        wrong[0] = -wrong[0];
                        let bad = rnea.jacobian_dot_qd(&q, &wrong, link, &point);
                        assert!(fd_err(&bad, &fd) > 1e-3, "{name}: blind check");
                    }
                }
            }
        }
        println!("{name}: J̇ q̇ vs differences of J q̇, worst entry error {worst:.1e}");
    }
}

/// `J q̇` of the tip (last link; its origin and an offset point) is the derivative of the tip's
/// pose along the motion `q + t q̇`: the point's velocity, and `ω` from `Ṙ Rᵀ`.
#[test]
fn tip_velocity_is_the_derivative_of_the_pose_along_the_motion() {
    for (name, robot) in robots() {
        let rnea = rnea(&robot);
        let n = rnea.dof();
        let tip = n - 1;
        let mut rng = Rng::new(0x7e1 ^ n as u64);
        let mut worst = 0.0f64;
        for state in 0..4 * STATES {
            let q = rng.vector(n, std::f64::consts::PI);
            let qd = rng.vector(n, 2.0);
            let t = rnea.link_poses(&q)[tip];
            for point in [[0.0; 3], OFFSET] {
                let d = derivative(step_along(&qd), |s| {
                    let x: Vec<f64> = q.iter().zip(&qd).map(|(q, v)| q + s * v).collect();
                    pose_and_point(&rnea.link_poses(&x)[tip], &point)
                });
                let want = twist(&d, &t);
                let j = rnea.jacobian(&q, tip, &point);
                let e = fd_err(&mat_vec(&j, &qd), &want);
                assert!(e <= FD_TOLERANCE, "{name}, point {point:?}: error {e:e}");
                worst = worst.max(e);
                if state == 0 {
                    let flipped = flip_column(&j, live_column(&j));
                    let bad = mat_vec(&flipped, &qd);
                    assert!(fd_err(&bad, &want) > 1e-3, "{name}: blind check");
                }
            }
        }
        println!("{name}: tip J q̇ vs the pose's derivative, worst entry error {worst:.1e}");
    }
}

/// Link `i`'s mass, centre of mass (frame `i`) and inertia about it (frame `i`).
fn inertial(robot: &Robot, i: usize) -> (f64, [f64; 3], Matrix3<f64>) {
    let params = robot.parameter_values();
    let link = &robot.links[i];
    let inertia = link.inertia.matrix();
    (
        link.mass.eval(&params),
        link.com.each_ref().map(|c| c.eval(&params)),
        Matrix3::from_fn(|r, c| inertia[r][c].eval(&params)),
    )
}

/// `(Jv, Jω, R I Rᵀ)` of link `i` at its centre of mass, `I` its inertia in base axes.
fn com_jacobians(
    rnea: &Rnea,
    robot: &Robot,
    q: &[f64],
    i: usize,
) -> (Vec<Vec<f64>>, Vec<Vec<f64>>, Matrix3<f64>) {
    let (_, com, inertia) = inertial(robot, i);
    let mut j = rnea.jacobian(q, i, &com);
    let angular = j.split_off(3);
    let (rot, _) = split(&rnea.link_poses(q)[i]);
    (j, angular, rot * inertia * rot.transpose())
}

/// `D = Σ_i m_i Jv_ciᵀ Jv_ci + Jω_iᵀ R_i I_ci R_iᵀ Jω_i` from the Jacobians at the centres of
/// mass, with column `flip` of every Jacobian negated if given.
fn mass_matrix_from_jacobians(
    rnea: &Rnea,
    robot: &Robot,
    q: &[f64],
    flip: Option<usize>,
) -> Vec<Vec<f64>> {
    let n = rnea.dof();
    let mut d = vec![vec![0.0; n]; n];
    // The joints' rotors, Ia qd² / 2 each, on the diagonal (a flipped column keeps them).
    for (i, link) in robot.links.iter().enumerate() {
        if let Some(ia) = &link.joint.dynamics.armature {
            d[i][i] = robot.value(ia);
        }
    }
    for i in 0..n {
        let (mass, _, _) = inertial(robot, i);
        let (mut jv, mut jw, inertia) = com_jacobians(rnea, robot, q, i);
        if let Some(j) = flip {
            (jv, jw) = (flip_column(&jv, j), flip_column(&jw, j));
        }
        for (a, row) in d.iter_mut().enumerate() {
            for (b, x) in row.iter_mut().enumerate() {
                let va = Vector3::from_fn(|r, _| jv[r][a]);
                let vb = Vector3::from_fn(|r, _| jv[r][b]);
                let wa = Vector3::from_fn(|r, _| jw[r][a]);
                let wb = Vector3::from_fn(|r, _| jw[r][b]);
                *x += mass * va.dot(&vb) + wa.dot(&(inertia * wb));
            }
        }
    }
    d
}

/// It equals the Newton–Euler's `D` (columns of the inverse dynamics), per entry.
#[test]
fn mass_matrix_is_the_sum_over_the_jacobians_at_the_centres_of_mass() {
    for (name, robot) in robots() {
        let rnea = rnea(&robot);
        let n = rnea.dof();
        let mut rng = Rng::new(0xd ^ n as u64);
        let mut worst = 0.0f64;
        for state in 0..4 * STATES {
            let q = rng.vector(n, std::f64::consts::PI);
            let d = rnea.mass_matrix(&q);
            let e = entry_err_mat(&mass_matrix_from_jacobians(&rnea, &robot, &q, None), &d);
            assert!(e <= EXACT_TOLERANCE, "{name}, q {q:?}: D off by {e:e}");
            worst = worst.max(e);
            if state == 0 {
                // With one column flipped, row and column j of D change sign off the
                // diagonal: j the joint most coupled to the others.
                let coupling = |j: usize| {
                    (0..n)
                        .filter(|&b| b != j)
                        .map(|b| d[j][b].abs())
                        .sum::<f64>()
                };
                let j = (0..n)
                    .max_by(|&a, &b| coupling(a).total_cmp(&coupling(b)))
                    .unwrap();
                let bad = mass_matrix_from_jacobians(&rnea, &robot, &q, Some(j));
                assert!(entry_err_mat(&bad, &d) > 1e-3, "{name}: blind check");
            }
        }
        println!("{name}: D from the Jacobians vs columns of ID, worst entry error {worst:.1e}");
    }
}

/// `C q̇ = Σ_i m_i Jv_ciᵀ a_ci + Jω_iᵀ (I_i ω̇_i + ω_i × I_i ω_i)` with the accelerations of
/// `jacobian_dot_qd` (at `q̈ = 0`) and `ω_i = Jω_i q̇`, and `g = −Σ_i m_i Jv_ciᵀ g⃗`: the
/// Newton–Euler's backward pass replaced by the Jacobians' transposes.
#[test]
fn coriolis_and_gravity_torques_through_the_jacobians() {
    for (name, robot) in robots() {
        let rnea = rnea(&robot);
        let n = rnea.dof();
        let gravity = Vector3::from(rnea.gravity());
        let mut rng = Rng::new(0xc0 ^ n as u64);
        let mut worst = [0.0f64; 2];
        for _ in 0..STATES {
            let q = rng.vector(n, std::f64::consts::PI);
            let qd = rng.vector(n, 2.0);
            let mut cqd = vec![0.0; n];
            let mut g = vec![0.0; n];
            for i in 0..n {
                let (mass, com, _) = inertial(&robot, i);
                let (jv, jw, inertia) = com_jacobians(&rnea, &robot, &q, i);
                let bias = rnea.jacobian_dot_qd(&q, &qd, i, &com);
                let a = Vector3::new(bias[0], bias[1], bias[2]);
                let wd = Vector3::new(bias[3], bias[4], bias[5]);
                let w = Vector3::from_vec(mat_vec(&jw, &qd));
                let force = a * mass;
                let moment = inertia * wd + w.cross(&(inertia * w));
                for k in 0..n {
                    let v = Vector3::from_fn(|r, _| jv[r][k]);
                    let u = Vector3::from_fn(|r, _| jw[r][k]);
                    cqd[k] += v.dot(&force) + u.dot(&moment);
                    g[k] -= mass * v.dot(&gravity);
                }
            }
            let e = [
                entry_err(&cqd, &rnea.coriolis_torque(&q, &qd)),
                entry_err(&g, &rnea.gravity_torque(&q)),
            ];
            assert!(
                e[0] <= EXACT_TOLERANCE && e[1] <= EXACT_TOLERANCE,
                "{name}: (C qd, g) off by {e:?}"
            );
            worst = [worst[0].max(e[0]), worst[1].max(e[1])];
        }
        println!(
            "{name}: C q̇ and g through the Jacobians, worst entry errors {:.1e}, {:.1e}",
            worst[0], worst[1]
        );
    }
}

// ---------------------------------------------------------------- Pinocchio's UR5

use dynsym_tests::{json_matrix as matrix, json_vector as vector};

fn reference() -> Value {
    dynsym_tests::data_json("reference/ur5_pinocchio_ext.json")
}

/// The worst entry errors of `T_tip` and `J_tip` over the reference's states, for the UR5
/// loaded with `options`; asserts the joints and the tip link.
fn ur5_errors(options: &LoadOptions, tolerance: f64) -> [f64; 2] {
    let data = reference();
    assert_eq!(data["pinocchio_version"], "4.1.0");
    assert_eq!(data["tip_joint"], "wrist_3_joint");
    let import = robot::import_urdf(&robots_dir().join("ur5.urdf"), options)
        .unwrap_or_else(|e| panic!("{e}"));
    let names: Vec<String> = data["joint_names"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n.as_str().unwrap().to_owned())
        .collect();
    assert_eq!(import.joints, names, "joint names and order");
    let robot = &import.robot;
    assert_eq!(robot.links.last().unwrap().name, "wrist_3_link");
    let rnea = rnea(robot);
    let tip = rnea.dof() - 1;
    let states = data["states"].as_array().unwrap();
    assert_eq!(states.len(), 12);
    let mut worst = [0.0f64; 2];
    for (k, s) in states.iter().enumerate() {
        let q = vector(&s["q"]);
        let (t_ref, j_ref) = (matrix(&s["T_tip"]), matrix(&s["J_tip"]));
        let t: Vec<Vec<f64>> = rnea.link_poses(&q)[tip]
            .iter()
            .map(|r| r.to_vec())
            .collect();
        let j = rnea.jacobian(&q, tip, &[0.0; 3]);
        let e = [entry_err_mat(&t, &t_ref), entry_err_mat(&j, &j_ref)];
        assert!(
            e[0] <= tolerance && e[1] <= tolerance,
            "state {k}: (T_tip, J_tip) off by {e:?}\n T {t:?}\n J {j:?}"
        );
        assert!(
            entry_err_mat(&flip_column(&j, live_column(&j)), &j_ref) > 1.0,
            "blind check"
        );
        worst = [worst[0].max(e[0]), worst[1].max(e[1])];
    }
    worst
}

#[test]
fn ur5_tip_pose_and_jacobian_agree_with_pinocchio() {
    // Snapping takes the URDF's 1.57079632679 as π/2 (5e-12 apart), which Pinocchio does not:
    // a few 1e-10 in the default load, near rounding with `exact_angles`.
    let snapped = ur5_errors(&LoadOptions::default(), PINOCCHIO_TOLERANCE);
    let exact = ur5_errors(
        &LoadOptions {
            exact_angles: true,
            ..Default::default()
        },
        EXACT_PINOCCHIO_TOLERANCE,
    );
    println!(
        "UR5 vs Pinocchio, worst entry errors (T_tip, J_tip): snapped angles {:.1e}, {:.1e}; \
         exact angles {:.1e}, {:.1e}",
        snapped[0], snapped[1], exact[0], exact[1]
    );
}
