//! The generated kinematics functions beyond the Newton–Euler comparison of `generated.rs`: the
//! UR5 URDF's `frame_pose` and `jacobian` against Pinocchio (`tests/data/reference/
//! ur5_pinocchio_ext.json`), the structure every result must have (orthonormal rotations, exact
//! zeros and the homogeneous row, `J̇ q̇` quadratic in `q̇`), the origin Jacobians against the
//! Jacobians of each link's own frame, long chains through the catalogue on a tape, and a
//! snapshot of the planar RR's kinematics module (review with `cargo insta review`).

use dynsym::{FramePose, Jacobian, Kinematics};
use dynsym_core::codegen::{Arg, Frame, Functions, Options, rust, select};
use dynsym_core::expr::{Pool, Tape};
use dynsym_core::kinematics::Mode;
use dynsym_core::rnea::Rnea;
use dynsym_core::robot::{Robot, yaml};
use dynsym_tests::{Rng, entry_err, entry_err_mat, load, planar_chain, random_chain};

/// The kinematics functions, in catalogue order.
const KINEMATICS: &str = "link_poses, link_origin_jacobians, frame_pose, jacobian, jacobian_dot_qd";

#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "../robots/ur5.urdf",
    functions = "link_poses, link_origin_jacobians, frame_pose, jacobian, jacobian_dot_qd"
)]
struct Ur5;

#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "../robots/ur5.urdf",
    exact_angles,
    functions = "frame_pose, jacobian"
)]
struct Ur5Exact;

#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "../robots/panda.urdf",
    tip = "panda_hand",
    lock = "panda_finger_joint1=0.02",
    functions = "link_poses, link_origin_jacobians, frame_pose, jacobian, jacobian_dot_qd"
)]
struct PandaHand;

#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "../robots/puma560.yaml",
    functions = "link_poses, link_origin_jacobians, frame_pose, jacobian, jacobian_dot_qd",
    frame = "link3",
    frame_point = "0.1, 0.02, -0.15"
)]
struct Puma560Link3;

#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "../robots/stanford.yaml",
    numeric,
    functions = "link_poses, link_origin_jacobians, frame_pose, jacobian, jacobian_dot_qd"
)]
struct Stanford;

#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "data/synthetic/hard.yaml",
    functions = "link_poses, link_origin_jacobians, frame_pose, jacobian, jacobian_dot_qd",
    frame = "lift"
)]
struct HardLift;

/// The UR5's Jacobian of each link's frame origin, one derive per link.
macro_rules! ur5_frames {
    ($($name:ident = $link:literal),*) => {
        $(
            #[derive(dynsym::Dynamics)]
            #[dynsym(path = "../robots/ur5.urdf", functions = "jacobian", frame = $link)]
            struct $name;
        )*
    };
}

ur5_frames!(
    Ur5Shoulder = "shoulder_link",
    Ur5UpperArm = "upper_arm_link",
    Ur5Forearm = "forearm_link",
    Ur5Wrist1 = "wrist_1_link",
    Ur5Wrist2 = "wrist_2_link",
    Ur5Wrist3 = "wrist_3_link"
);

fn rows<const R: usize, const N: usize>(m: &[[f64; N]; R]) -> Vec<Vec<f64>> {
    m.iter().map(|r| r.to_vec()).collect()
}

// ---------------------------------------------------------------- Pinocchio's UR5

use dynsym_tests::{json_matrix as matrix, json_vector as vector};

/// The worst entry errors of the generated `frame_pose` and `jacobian` of `R` against
/// Pinocchio's `T_tip` and `J_tip` over the reference's 12 states.
fn against_pinocchio<R: FramePose<6> + Jacobian<6>>(tolerance: f64) -> [f64; 2] {
    let data = dynsym_tests::data_json("reference/ur5_pinocchio_ext.json");
    assert_eq!(data["tip_joint"], "wrist_3_joint");
    let states = data["states"].as_array().unwrap();
    assert_eq!(states.len(), 12);
    let p = R::Params::default();
    let mut worst = [0.0f64; 2];
    for (k, s) in states.iter().enumerate() {
        let q: [f64; 6] = vector(&s["q"]).try_into().unwrap();
        let (t_ref, j_ref) = (matrix(&s["T_tip"]), matrix(&s["J_tip"]));
        let t = rows(&R::frame_pose(&q, &p));
        let j = rows(&R::jacobian(&q, &p));
        let e = [entry_err_mat(&t, &t_ref), entry_err_mat(&j, &j_ref)];
        assert!(
            e[0] <= tolerance && e[1] <= tolerance,
            "state {k}: (T_tip, J_tip) off by {e:?} (tolerance {tolerance:e})\n T {t:?}\n J {j:?}"
        );
        // Blind check: one column's sign flipped is far off.
        let mut flipped = j.clone();
        for row in &mut flipped {
            row[1] = -row[1];
        }
        assert!(entry_err_mat(&flipped, &j_ref) > 1.0, "state {k}: blind");
        worst = [worst[0].max(e[0]), worst[1].max(e[1])];
    }
    worst
}

#[test]
fn ur5_frame_pose_and_jacobian_agree_with_pinocchio() {
    // Default load: the URDF's 1.57079632679 snapped to π/2 (5e-12 apart; Pinocchio reads it
    // as written), a few 1e-10; with `exact_angles`, rounding.
    let snapped = against_pinocchio::<Ur5>(1e-9);
    let exact = against_pinocchio::<Ur5Exact>(1e-12);
    println!(
        "UR5 generated vs Pinocchio, worst entry errors (T_tip, J_tip) over 12 states: \
         snapped angles {:.1e}, {:.1e}; exact angles {:.1e}, {:.1e}",
        snapped[0], snapped[1], exact[0], exact[1]
    );
    // The default frame is the tip's: link_poses' last entry is frame_pose (to rounding: the
    // two sum their terms in different orders).
    let q = [0.1, -0.2, 0.3, -0.4, 0.5, -0.6];
    let p = Ur5Params::default();
    let e = entry_err_mat(
        &rows(&Ur5::link_poses(&q, &p)[5]),
        &rows(&Ur5::frame_pose(&q, &p)),
    );
    assert!(e < 1e-15, "{e:e}");
}

// ---------------------------------------------------------------- structure

/// Random states per robot in the structural checks.
const STATES: usize = 50;

/// What every generated result of `R` (frame link `k`) must be at any state: each rotation of
/// `link_poses` and `frame_pose` orthonormal with determinant +1 (to 1e-12), the bottom row
/// exactly `[0, 0, 0, 1]`; the columns of joints after link `i` exactly zero in
/// `link_origin_jacobians[i]`, after `k` in `jacobian`; `J̇ q̇` exactly zero at `q̇ = 0`, and
/// quadratic in `q̇`: exactly 4 times at `2 q̇` and the same at `−q̇` (scaling by a power of two
/// is exact in floating point), 9 times at `3 q̇` to 1e-12. Returns the worst orthonormality
/// and determinant errors.
fn structure<R: Kinematics<N>, const N: usize>(name: &str, k: usize) -> f64 {
    let p = R::Params::default();
    let mut rng = Rng::new(0x57 ^ N as u64);
    let mut worst = 0.0f64;
    for _ in 0..STATES {
        let q: [f64; N] = rng.vector(N, std::f64::consts::PI).try_into().unwrap();
        let qd: [f64; N] = rng.vector(N, 2.0).try_into().unwrap();
        let mut poses = R::link_poses(&q, &p).to_vec();
        poses.push(R::frame_pose(&q, &p));
        for (i, t) in poses.iter().enumerate() {
            assert_eq!(t[3], [0.0, 0.0, 0.0, 1.0], "{name}: pose {i}'s bottom row");
            let mut e = 0.0f64;
            for a in 0..3 {
                for b in 0..3 {
                    let dot: f64 = (0..3).map(|c| t[a][c] * t[b][c]).sum();
                    e = e.max((dot - if a == b { 1.0 } else { 0.0 }).abs());
                }
            }
            let det = t[0][0] * (t[1][1] * t[2][2] - t[1][2] * t[2][1])
                - t[0][1] * (t[1][0] * t[2][2] - t[1][2] * t[2][0])
                + t[0][2] * (t[1][0] * t[2][1] - t[1][1] * t[2][0]);
            e = e.max((det - 1.0).abs());
            assert!(
                e <= 1e-12,
                "{name}: pose {i} not a rotation by {e:e}: {t:?}"
            );
            worst = worst.max(e);
        }
        for (i, jv) in R::link_origin_jacobians(&q, &p).iter().enumerate() {
            for row in jv {
                assert!(
                    row[i + 1..].iter().all(|x| *x == 0.0),
                    "{name}: origin Jacobian {i} has a column after its link: {jv:?}"
                );
            }
        }
        let j = R::jacobian(&q, &p);
        for row in &j {
            assert!(
                row[k + 1..].iter().all(|x| *x == 0.0),
                "{name}: the Jacobian of link {k} has a column after it: {j:?}"
            );
        }
        assert_eq!(R::jacobian_dot_qd(&q, &[0.0; N], &p), [0.0; 6], "{name}");
        let jd = R::jacobian_dot_qd(&q, &qd, &p);
        assert!(jd.iter().any(|x| x.abs() > 1e-6), "{name}: J̇ q̇ {jd:?}");
        let scaled = |s: f64| R::jacobian_dot_qd(&q, &qd.map(|v| s * v), &p);
        assert_eq!(scaled(2.0), jd.map(|x| 4.0 * x), "{name}: J̇ q̇ at 2 q̇");
        assert_eq!(scaled(-1.0), jd, "{name}: J̇ q̇ at −q̇");
        assert_eq!(scaled(0.5), jd.map(|x| 0.25 * x), "{name}: J̇ q̇ at q̇ / 2");
        let e = entry_err(&scaled(3.0), &jd.map(|x| 9.0 * x));
        assert!(e <= 1e-12, "{name}: J̇ q̇ at 3 q̇ off 9 J̇ q̇ by {e:e}");
    }
    worst
}

#[test]
fn generated_kinematics_have_the_structure_of_poses_and_jacobians() {
    let worst = [
        structure::<Ur5, 6>("ur5.urdf", 5),
        structure::<PandaHand, 7>("panda.urdf (hand)", 6),
        structure::<Puma560Link3, 6>("puma560.yaml (link3)", 2),
        structure::<Stanford, 6>("stanford.yaml (numeric)", 5),
        structure::<HardLift, 6>("hard.yaml (lift)", 1),
    ];
    println!(
        "worst |R Rᵀ − I|, |det R − 1| over the poses: {:.1e}",
        worst.iter().fold(0.0f64, |m, x| m.max(*x))
    );
}

/// `link_origin_jacobians[i]` is rows 0–2 of the Jacobian of link `i`'s frame origin (a derive
/// with `frame` = that link), and that Jacobian has no column after link `i`.
#[test]
fn origin_jacobians_are_the_linear_rows_of_each_links_jacobian() {
    let p = Ur5Params::default();
    type Of = fn(&[f64; 6]) -> [[f64; 6]; 6];
    let by_link: [Of; 6] = [
        |q| Ur5Shoulder::jacobian(q, &Default::default()),
        |q| Ur5UpperArm::jacobian(q, &Default::default()),
        |q| Ur5Forearm::jacobian(q, &Default::default()),
        |q| Ur5Wrist1::jacobian(q, &Default::default()),
        |q| Ur5Wrist2::jacobian(q, &Default::default()),
        |q| Ur5Wrist3::jacobian(q, &Default::default()),
    ];
    let mut rng = Rng::new(0x0a1);
    let mut worst = 0.0f64;
    let mut identical = true;
    for _ in 0..STATES {
        let q: [f64; 6] = rng.vector(6, std::f64::consts::PI).try_into().unwrap();
        let origins = Ur5::link_origin_jacobians(&q, &p);
        for (i, jacobian) in by_link.iter().enumerate() {
            let j = jacobian(&q);
            for row in &j {
                assert!(row[i + 1..].iter().all(|x| *x == 0.0), "link {i}: {j:?}");
            }
            let e = entry_err_mat(&rows(&origins[i]), &rows(&j)[..3]);
            assert!(e <= 1e-12, "link {i}: origin Jacobian off by {e:e}");
            identical &= origins[i][..] == j[..3];
            worst = worst.max(e);
        }
    }
    println!(
        "UR5 origin Jacobians vs each link's Jacobian: worst {worst:.1e}, identical {identical}"
    );
}

// ---------------------------------------------------------------- long chains

/// The kinematics of a chain through the catalogue (numeric, compact forms) on a tape, at the
/// frame `link` and `point`, against the Newton–Euler at a few random states, per entry.
fn long_chain(robot: &Robot, link: usize, point: [f64; 3], seed: u64) -> f64 {
    let n = robot.dof();
    let frame = Frame::named(robot, &robot.links[link].name, point).unwrap();
    let mut pool = Pool::new();
    let options = Options {
        selection: select(KINEMATICS).unwrap(),
        frame: Some(frame),
        ..Options::new(Mode::Numeric)
    };
    let f = Functions::with(&mut pool, robot, &options).unwrap_or_else(|e| panic!("{e}"));
    let rnea = Rnea::new(robot, &robot.parameter_values());
    let tapes: Vec<(&str, Tape)> = f
        .functions
        .iter()
        .map(|g| (g.name, Tape::new(&pool, &g.roots)))
        .collect();
    assert_eq!(tapes.len(), 5);
    let mut rng = Rng::new(seed);
    let mut worst = 0.0f64;
    for _ in 0..3 {
        let (q, qd) = (rng.vector(n, 2.0), rng.vector(n, 1.5));
        let values = f.inputs(&pool, &[(Arg::Q, &q), (Arg::Qd, &qd)]);
        let get = |name: &str| tapes.iter().find(|t| t.0 == name).unwrap().1.eval(&values);
        let poses = rnea.link_poses(&q);
        let mut pose = poses[link];
        for row in pose.iter_mut().take(3) {
            row[3] += (0..3).map(|c| row[c] * point[c]).sum::<f64>();
        }
        let origins: Vec<f64> = rnea
            .link_origin_jacobians(&q)
            .iter()
            .flat_map(|m| m.concat())
            .collect();
        let checks = [
            (
                "link_poses",
                entry_err(
                    &get("link_poses"),
                    &poses.iter().flat_map(|t| t.concat()).collect::<Vec<_>>(),
                ),
            ),
            (
                "link_origin_jacobians",
                entry_err(&get("link_origin_jacobians"), &origins),
            ),
            ("frame_pose", entry_err(&get("frame_pose"), &pose.concat())),
            (
                "jacobian",
                entry_err(&get("jacobian"), &rnea.jacobian(&q, link, &point).concat()),
            ),
            (
                "jacobian_dot_qd",
                entry_err(
                    &get("jacobian_dot_qd"),
                    &rnea.jacobian_dot_qd(&q, &qd, link, &point),
                ),
            ),
        ];
        for (name, e) in checks {
            assert!(
                e <= 1e-9,
                "{} ({n} joints, frame link {link}): {name} off by {e:e}",
                robot.name
            );
            worst = worst.max(e);
        }
    }
    worst
}

fn parse(text: &str) -> Robot {
    yaml::parse(text, "chain.yaml").unwrap_or_else(|e| panic!("{e}\n{text}"))
}

#[test]
fn long_chains_kinematics_agree_with_newton_euler() {
    let mut worst = 0.0f64;
    for n in [20, 30, 40] {
        let planar = parse(&planar_chain(n));
        worst = worst.max(long_chain(&planar, n - 1, [0.0; 3], n as u64));
        worst = worst.max(long_chain(&planar, n / 2, [0.1, -0.2, 0.05], n as u64 + 1));
        let random = parse(&random_chain(n, 5000 + n as u64));
        worst = worst.max(long_chain(&random, n - 1, [0.0; 3], n as u64 + 2));
        worst = worst.max(long_chain(&random, n / 3, [0.2, 0.1, -0.3], n as u64 + 3));
    }
    println!("chains of 20–40 joints: worst entry error {worst:.1e}");
}

// ---------------------------------------------------------------- snapshot

/// The numeric Rust module of the planar RR's kinematics functions alone, one platform
/// `sin_cos` per angle (`dynsym rust --numeric --functions … --trig std`): the batched kernel of
/// the default has its own tests and would bury the kinematics.
fn kinematics_module() -> String {
    let mut pool = Pool::new();
    let options = Options {
        selection: select(KINEMATICS).unwrap(),
        ..Options::new(Mode::Numeric)
    };
    let f = Functions::with(&mut pool, &load("planar_rr"), &options).expect("generates");
    let options = rust::Options {
        source: Some("`planar_rr.yaml`".into()),
    };
    let emit = rust::Emit {
        math: rust::Math::Std,
        trig: rust::Trig::Platform,
    };
    rust::module_source_with(&pool, &f, &options, emit).expect("finite")
}

#[test]
fn planar_rr_kinematics_module() {
    insta::assert_snapshot!(kinematics_module());
}

#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "../robots/ur5.urdf",
    numeric,
    functions = "frame_pose, jacobian, jacobian_dot_qd",
    frame = "tool0"
)]
struct Ur5Tool0;

#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "../robots/panda.urdf",
    tip = "panda_hand",
    functions = "frame_pose, jacobian, jacobian_dot_qd",
    frame = "panda_hand_tcp",
    frame_point = "0.01, -0.02, 0.03"
)]
struct PandaTcp;

/// A frame that a fixed joint attaches (the URDF's `tool0`, `panda_hand_tcp` with a point of
/// it): the generated pose, Jacobian and `J̇ q̇` against the Newton–Euler's pose of the link it
/// is fixed to composed with the loader's fixed transform, and its Jacobian at that point.
#[test]
fn frames_fixed_to_a_link_agree_with_newton_euler() {
    fn check<const N: usize, R: FramePose<N> + Jacobian<N> + dynsym::JacobianDotQd<N>>(
        robot: &Robot,
        frame: &str,
        point: [f64; 3],
        p: &R::Params,
    ) -> f64 {
        let rnea = Rnea::new(robot, &robot.parameter_values());
        let fixed = robot.frame(frame).expect("a fixed frame");
        let link = fixed.link.expect("fixed to a link");
        // The frame's point in the link's frame: xyz + R point.
        let at: [f64; 3] = std::array::from_fn(|i| {
            fixed.xyz[i] + (0..3).map(|j| fixed.rotation[i][j] * point[j]).sum::<f64>()
        });
        let mut rng = Rng::new(0xf1ed);
        let mut worst = 0.0f64;
        for _ in 0..50 {
            let q: [f64; N] = std::array::from_fn(|_| rng.uniform(-3.0, 3.0));
            let qd: [f64; N] = std::array::from_fn(|_| rng.uniform(-2.0, 2.0));
            let l = rnea.link_poses(&q)[link];
            let t = fixed.transform();
            let mut expected = [[0.0; 4]; 4];
            for i in 0..4 {
                for j in 0..4 {
                    expected[i][j] = (0..4).map(|k| l[i][k] * t[k][j]).sum();
                }
            }
            for row in expected.iter_mut().take(3) {
                row[3] += (0..3).map(|k| row[k] * point[k]).sum::<f64>();
            }
            let pose = R::frame_pose(&q, p);
            worst = worst.max(entry_err(
                &pose.iter().flatten().copied().collect::<Vec<_>>(),
                &expected.iter().flatten().copied().collect::<Vec<_>>(),
            ));
            let j = R::jacobian(&q, p);
            let j: Vec<Vec<f64>> = j.iter().map(|r| r.to_vec()).collect();
            worst = worst.max(entry_err_mat(&j, &rnea.jacobian(&q, link, &at)));
            worst = worst.max(entry_err(
                &R::jacobian_dot_qd(&q, &qd, p),
                &rnea.jacobian_dot_qd(&q, &qd, link, &at),
            ));
        }
        worst
    }
    let ur5 =
        dynsym_core::robot::load(&dynsym_tests::robots_dir().join("ur5.urdf")).expect("loads");
    let e = check::<6, Ur5Tool0>(&ur5, "tool0", [0.0; 3], &Default::default());
    assert!(e < 1e-9, "UR5 tool0: {e:e}");
    let panda = dynsym_core::robot::load_with(
        &dynsym_tests::robots_dir().join("panda.urdf"),
        &dynsym_core::robot::LoadOptions {
            tip: Some("panda_hand".into()),
            ..Default::default()
        },
    )
    .expect("loads");
    let e = check::<7, PandaTcp>(
        &panda,
        "panda_hand_tcp",
        [0.01, -0.02, 0.03],
        &Default::default(),
    );
    assert!(e < 1e-9, "Panda TCP: {e:e}");
}
