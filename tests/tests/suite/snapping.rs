//! Angles near multiples of π/2: the loaders (`robot::snap`) keep the file's values (`1.5708`,
//! `3.1416`) and list those within `SNAP_TOLERANCE`; they take only decimals of π/2 within
//! `ROUNDING_TOLERANCE` (`1.57079632679`) as exact, and snap farther only with `snap_angles`;
//! the numeric Newton–Euler reads the same robot either way.
#![allow(clippy::approx_constant)] // published approximations of π/2 and π are the point

use dynsym_core::expr::{Node, Number, Pool};
use dynsym_core::kinematics::Mode;
use dynsym_core::lagrange::{self, Options};
use dynsym_core::rnea::Rnea;
use dynsym_core::robot::{
    self, JointFrame, LoadOptions, Quantity, ROUNDING_TOLERANCE, Robot, SNAP_TOLERANCE, urdf,
};
use dynsym_tests::{Rng, derive, robots_dir};
use std::f64::consts::FRAC_PI_2;

/// A two-link arm whose second joint's origin is rolled by `roll` (written as given).
fn arm(roll: &str) -> String {
    format!(
        r#"<robot name="arm">
  <link name="base"/>
  <link name="l1"><inertial><mass value="2"/><origin xyz="0.1 0 0.05"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial></link>
  <link name="l2"><inertial><mass value="1.5"/><origin xyz="0.2 0.01 0"/>
    <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.4 0 0" rpy="{roll} 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>"#
    )
}

/// The arm loaded as written (`None`) or with `snap_angles = Some(tolerance)`.
fn import(roll: &str, snap_angles: Option<f64>) -> urdf::Import {
    let options = LoadOptions {
        snap_angles,
        ..LoadOptions::default()
    };
    urdf::import(&arm(roll), "arm.urdf", &options).unwrap_or_else(|e| panic!("{e}"))
}

fn roll_of(robot: &Robot) -> f64 {
    match &robot.links[1].joint.frame {
        JointFrame::Origin { rpy, .. } => rpy[0].eval(&[]),
        other => panic!("an origin frame, not {other:?}"),
    }
}

/// The closed-form D's text and the number of float numbers (constants and coefficients) in D,
/// C and g.
fn closed_forms(robot: &Robot) -> (Vec<String>, usize) {
    let mut pool = Pool::new();
    let dy = lagrange::derive(
        &mut pool,
        robot,
        Options {
            mode: Mode::Numeric,
        },
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let d: Vec<String> = dy
        .mass_matrix
        .iter()
        .flatten()
        .map(|&e| pool.display(e).to_string())
        .collect();
    (d, floats(&pool, &dy))
}

fn floats(pool: &Pool, dy: &lagrange::Dynamics) -> usize {
    let roots: Vec<_> = dy
        .mass_matrix
        .iter()
        .flatten()
        .chain(dy.coriolis.iter().flatten())
        .chain(&dy.gravity)
        .copied()
        .collect();
    let float =
        |n: &dynsym_core::expr::NumId| usize::from(matches!(pool.number(*n), Number::Float(_)));
    pool.reachable(&roots)
        .into_iter()
        .map(|id| match pool.node(id) {
            Node::Num(n) => float(n),
            Node::Add(k, terms) => float(k) + terms.iter().map(|(_, c)| float(c)).sum::<usize>(),
            _ => 0,
        })
        .sum()
}

const SNAP: Option<f64> = Some(SNAP_TOLERANCE);

#[test]
fn a_four_digit_right_angle_is_kept_as_written_and_listed() {
    let kept = import("1.5708", None);
    assert_eq!(roll_of(&kept.robot), 1.5708, "the file's value by default");
    assert!(kept.angles.snapped.is_empty() && kept.angles.rounded.is_empty());
    assert_eq!(kept.angles.kept.len(), 1, "{:?}", kept.angles);
    let near = &kept.angles.kept[0];
    assert_eq!(
        (near.link.as_str(), near.field.as_str(), near.written),
        ("l2", "rpy[0]", 1.5708)
    );
    assert_eq!(
        near.describe_kept(),
        "link `l2` rpy[0] = 1.5708 (3.7e-6 rad from π/2)"
    );
    // Its closed forms carry the angle's floats; the robot is the file's.
    assert!(
        closed_forms(&kept.robot).1 > 0,
        "the kept angle gives floats"
    );
    // ROS's 11 digits are a decimal of π/2: exact, silently (listed as rounded).
    let ros = import("1.57079632679", None);
    assert_eq!(roll_of(&ros.robot).to_bits(), FRAC_PI_2.to_bits());
    assert_eq!(ros.angles.rounded.len(), 1, "{:?}", ros.angles);
    assert!(ros.angles.snapped.is_empty() && ros.angles.kept.is_empty());
    let full = import("1.5707963267948966", None);
    assert_eq!(
        full.angles,
        Default::default(),
        "the f64 of π/2 is not listed"
    );
    assert_eq!(closed_forms(&ros.robot), closed_forms(&full.robot));
    assert_eq!(closed_forms(&full.robot).1, 0);
}

#[test]
fn the_rounding_tolerance_is_a_nanoradian() {
    // 7.9e-10 off: a decimal of π/2; 1.8e-9 off: the file's value.
    let inside = import("1.570796326", None);
    assert_eq!(roll_of(&inside.robot).to_bits(), FRAC_PI_2.to_bits());
    assert_eq!(inside.angles.rounded.len(), 1);
    let outside = import("1.570796325", None);
    assert_eq!(roll_of(&outside.robot), 1.570796325);
    assert_eq!(outside.angles.kept.len(), 1);
    assert!(outside.angles.kept[0].off() > ROUNDING_TOLERANCE);
    // Near π and -π too.
    assert_eq!(
        roll_of(&import("-3.14159265359", None).robot),
        -std::f64::consts::PI
    );
    assert_eq!(roll_of(&import("-3.1416", None).robot), -3.1416);
}

#[test]
fn snap_angles_takes_a_four_digit_right_angle_as_exact_pi_over_2_and_lists_it() {
    let four = import("1.5708", SNAP);
    assert_eq!(roll_of(&four.robot).to_bits(), FRAC_PI_2.to_bits());
    assert_eq!(four.angles.snapped.len(), 1, "{:?}", four.angles);
    assert!(four.angles.kept.is_empty(), "nothing is kept near");
    let snap = &four.angles.snapped[0];
    assert_eq!(
        (snap.link.as_str(), snap.field.as_str(), snap.written),
        ("l2", "rpy[0]", 1.5708)
    );
    assert_eq!(
        snap.to_string(),
        "link `l2` rpy[0] = 1.5708 taken as π/2 (3.7e-6 rad off)"
    );
    // The same closed forms as the full-precision file, exactly, and no float from the angle.
    let full = import("1.5707963267948966", SNAP);
    assert_eq!(
        full.angles,
        Default::default(),
        "the f64 of π/2 is not listed"
    );
    let (d_four, floats_four) = closed_forms(&four.robot);
    let (d_full, floats_full) = closed_forms(&full.robot);
    assert_eq!(d_four, d_full);
    assert_eq!(floats_four, 0);
    assert_eq!(floats_full, 0);
    // ROS's 11 digits are rounding, not a snap; Kinova's π is a snap.
    let ros = import("1.57079632679", SNAP);
    assert_eq!((ros.angles.rounded.len(), ros.angles.snapped.len()), (1, 0));
    let pi = import("-3.1416", SNAP);
    assert_eq!(roll_of(&pi.robot), -std::f64::consts::PI);
    assert_eq!(pi.angles.snapped[0].used_text(), "-π");
}

#[test]
fn the_written_angle_and_the_snapped_one_are_different_robots() {
    let kept = import("1.5708", None);
    let snapped = import("1.5708", SNAP);
    // The robots differ at the 1e-6 level: D's entries through cos(1.5708) = -3.7e-6.
    let (a, b) = (
        derive(&kept.robot, Mode::Numeric),
        derive(&snapped.robot, Mode::Numeric),
    );
    let q = [0.3, -0.7];
    let (da, db) = (
        a.evaluator.eval(&q, &[0.0; 2], &[0.0; 2]).mass_matrix,
        b.evaluator.eval(&q, &[0.0; 2], &[0.0; 2]).mass_matrix,
    );
    let worst = da
        .iter()
        .flatten()
        .zip(db.iter().flatten())
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(worst > 1e-8 && worst < 1e-5, "difference {worst:e}");
    // Each agrees with the numeric Newton–Euler of its own robot.
    for (robot, derived) in [(&kept.robot, &a), (&snapped.robot, &b)] {
        let rnea = Rnea::new(robot, &robot.parameter_values());
        let d = derived.evaluator.eval(&q, &[0.0; 2], &[0.0; 2]).mass_matrix;
        let reference = rnea.mass_matrix(&q);
        for i in 0..2 {
            for j in 0..2 {
                assert!((d[i][j] - reference[i][j]).abs() <= 1e-12, "d{i}{j}");
            }
        }
    }
}

#[test]
fn an_angle_a_milliradian_off_is_never_snapped() {
    for roll in ["1.5718", "1.5698", "1.571", "3.1426", "0.001"] {
        let import = import(roll, SNAP);
        assert!(
            import.angles.snapped.is_empty(),
            "{roll}: {:?}",
            import.angles
        );
        assert_eq!(
            roll_of(&import.robot),
            roll.parse::<f64>().unwrap(),
            "{roll}"
        );
    }
    // Just inside and just outside the tolerance.
    assert_eq!(import("1.570805", SNAP).angles.snapped.len(), 1);
    assert!(import("1.570815", SNAP).angles.snapped.is_empty());
    assert!(
        import("1.570815", None).angles.kept.is_empty(),
        "not near either"
    );
    // A tolerance of the user's: 1e-3 rad takes the three-digit `1.571` (2.0e-4 off).
    let wide = import("1.571", Some(1e-3));
    assert_eq!(roll_of(&wide.robot).to_bits(), FRAC_PI_2.to_bits());
}

#[test]
fn a_tolerance_that_is_not_a_small_positive_angle_is_refused() {
    for tolerance in [0.0, -1e-5, 0.5, f64::NAN, f64::INFINITY] {
        let options = LoadOptions {
            snap_angles: Some(tolerance),
            ..LoadOptions::default()
        };
        let e = urdf::import(&arm("1.5708"), "arm.urdf", &options)
            .err()
            .unwrap_or_else(|| panic!("{tolerance} accepted"))
            .to_string();
        assert!(
            e.contains("arm.urdf")
                && e.contains("snapping tolerance")
                && e.contains("--snap-angles=1e-5"),
            "{e}"
        );
    }
}

#[test]
fn yaml_dh_angles_and_offsets_snap_but_lengths_and_parameters_do_not() {
    let text = r#"name: dh
parameters: { t: 1.5708 }
gravity: [0, 0, -9.81]
links:
  - name: l1
    joint: revolute
    dh: { a: 1.5708, alpha: 1.5708, d: 0 }
    offset: 3.1416
    mass: 1
    com: [0.1, 0, 0]
    inertia: { ixx: 0.01, iyy: 0.01, izz: 0.01 }
  - name: l2
    joint: prismatic
    dh: { a: 0.5, alpha: t, theta: -1.5708 }
    offset: 1.5708
    mass: 1
    com: [0.1, 0, 0]
    inertia: { ixx: 0.01, iyy: 0.01, izz: 0.01 }
"#;
    let dir = dynsym_tests::scratch("snap");
    let path = dir.join("dh.yaml");
    std::fs::write(&path, text).unwrap();
    let fields = |snaps: &[robot::Snap]| -> Vec<(String, String)> {
        snaps
            .iter()
            .map(|s| (s.link.clone(), s.field.clone()))
            .collect()
    };
    let expected = [("l1", "alpha"), ("l1", "offset"), ("l2", "theta")]
        .map(|(l, f)| (l.to_owned(), f.to_owned()))
        .to_vec();
    // As written by default, the same fields listed as near.
    let written = robot::load_reporting(&path, &LoadOptions::default(), false)
        .unwrap_or_else(|e| panic!("{e}"));
    assert!(written.angles.snapped.is_empty());
    assert_eq!(fields(&written.angles.kept), expected);
    let JointFrame::Dh(dh) = &written.robot.links[0].joint.frame else {
        panic!("dh")
    };
    assert_eq!(dh.alpha, Quantity::Number(1.5708));
    let snap = LoadOptions {
        snap_angles: SNAP,
        ..LoadOptions::default()
    };
    let loaded = robot::load_reporting(&path, &snap, false).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(fields(&loaded.angles.snapped), expected);
    let JointFrame::Dh(dh) = &loaded.robot.links[0].joint.frame else {
        panic!("dh")
    };
    assert_eq!(dh.a, Quantity::Number(1.5708), "a length is never snapped");
    assert_eq!(dh.alpha, Quantity::Number(FRAC_PI_2));
    let JointFrame::Dh(dh) = &loaded.robot.links[1].joint.frame else {
        panic!("dh")
    };
    assert_eq!(dh.alpha, Quantity::Param(0), "a parameter is never snapped");
    assert_eq!(
        loaded.robot.links[1].joint.offset,
        Quantity::Number(1.5708),
        "a prismatic offset is a length"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// The Gen3 (Kinova's `1.5708`, `3.1416`) as written and snapped, and the iiwa (ROS's
/// `1.57079632679`), each against the numeric Newton–Euler of the same robot, per entry; the
/// closed forms of the snapped and the rounded ones free of the angles' floats.
#[test]
fn gen3_and_iiwa_agree_with_newton_euler_as_written_and_snapped() {
    let cases = [
        ("gen3.urdf", None, 7, 0),
        ("gen3.urdf", SNAP, 0, 7),
        ("iiwa14.urdf", None, 0, 0),
    ];
    for (name, snap_angles, kept, snapped) in cases {
        let options = LoadOptions {
            snap_angles,
            ..LoadOptions::default()
        };
        let loaded = robot::load_reporting(&robots_dir().join(name), &options, false)
            .unwrap_or_else(|e| panic!("{e}"));
        let angles = &loaded.angles;
        assert_eq!(
            (angles.kept.len(), angles.snapped.len()),
            (kept, snapped),
            "{name} {snap_angles:?}: {angles:?}"
        );
        if name == "iiwa14.urdf" {
            // Six 1.57079632679 and four 3.14159265359, exact.
            assert_eq!(angles.rounded.len(), 10, "{angles:?}");
        }
        let robot = &loaded.robot;
        let derived = derive(robot, Mode::Numeric);
        let floats = floats(&derived.pool, &derived.dynamics);
        println!("{name} {snap_angles:?}: {floats} float numbers in D, C, g");
        if kept == 0 {
            assert_eq!(floats, 0, "{name}: floats in the closed forms");
        } else {
            assert!(floats > 0, "{name}: the written angles give floats");
        }
        let rnea = Rnea::new(robot, &robot.parameter_values());
        let mut rng = Rng::new(10);
        let mut worst = 0.0f64;
        for _ in 0..20 {
            let q = rng.vector(robot.dof(), 3.0);
            let e = derived.evaluator.eval(&q, &[0.0; 7], &[0.0; 7]);
            for (a, b) in e.gravity.iter().zip(rnea.gravity_torque(&q)) {
                worst = worst.max((a - b).abs() / b.abs().max(1.0));
            }
        }
        println!("{name}: gravity vs Newton–Euler, worst per entry {worst:.1e}");
        assert!(worst <= 1e-10, "{name}: {worst:e}");
    }
}

/// The note on kept angles says what snapping would save in the mass matrix, measured.
#[test]
fn the_note_on_kept_angles_names_the_farthest_and_the_saving() {
    use dynsym_core::codegen::angles::{kept_angles_note, mass_matrix_muls};
    let path = robots_dir().join("gen3.urdf");
    let loaded = robot::load_reporting(&path, &LoadOptions::default(), false).unwrap();
    let snapped = robot::load_with(
        &path,
        &LoadOptions {
            snap_angles: SNAP,
            ..LoadOptions::default()
        },
    )
    .unwrap();
    let (written, exact) = (
        mass_matrix_muls(&loaded.robot, Mode::Numeric).unwrap(),
        mass_matrix_muls(&snapped, Mode::Numeric).unwrap(),
    );
    assert!(exact < written, "{exact} < {written}");
    let note = kept_angles_note(
        &loaded.robot,
        &loaded.angles.kept,
        Mode::Numeric,
        "--snap-angles",
    )
    .unwrap();
    assert!(
        note.starts_with("7 angles within 1e-5 rad of a multiple of π/2 kept as written (the farthest: link `Shoulder_Link` rpy[0] = 3.1416 (7.3e-6 rad from π)); --snap-angles takes them as exact"),
        "{note}"
    );
    assert!(
        note.ends_with(&format!(
            "(mass_matrix: {written} mul as written, {exact} snapped)"
        )),
        "{note}"
    );
    assert_eq!(
        kept_angles_note(&snapped, &[], Mode::Numeric, "--snap-angles"),
        None
    );
}

#[test]
fn a_pool_counts_fallbacks_from_exact_rationals() {
    let pool = Pool::new();
    assert_eq!(pool.rational_fallbacks(), 0);
    let big = Number::rational(i128::MAX, 7);
    assert!(matches!(big * big, Number::Float(_)));
    let sum = big + Number::rational(1, 11);
    assert!(matches!(sum, Number::Float(_)), "{sum:?} {big:?}");
    assert_eq!(pool.rational_fallbacks(), 2);
    // Exact arithmetic and floats already are not fallbacks.
    let _ = Number::rational(1, 3) * Number::rational(3, 7) + Number::float(0.5) * big;
    assert_eq!(pool.rational_fallbacks(), 2);
}

#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "../robots/gen3.urdf",
    numeric,
    functions = "gravity",
    snap_angles
)]
struct Gen3Snapped;

#[derive(dynsym::Dynamics)]
#[dynsym(path = "../robots/gen3.urdf", numeric, functions = "gravity")]
struct Gen3Written;

#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "../robots/gen3.urdf",
    numeric,
    functions = "gravity",
    exact_angles
)]
struct Gen3Exact;

#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "../robots/gen3.urdf",
    numeric,
    functions = "gravity",
    snap_angles = 1e-6
)]
struct Gen3TightSnap;

/// The derive keeps Kinova's `1.5708` by default (and with `exact_angles`, bit for bit): its
/// gravity is the written robot's (by the numeric Newton–Euler), 1e-6-level away from the
/// snapped one (`snap_angles`); a tolerance below the angles' 3.7e-6 snaps none.
#[test]
fn the_derive_keeps_the_file_values_unless_snap_angles() {
    let path = robots_dir().join("gen3.urdf");
    let snap = LoadOptions {
        snap_angles: SNAP,
        ..LoadOptions::default()
    };
    let kept = robot::load_with(&path, &LoadOptions::default()).unwrap();
    let snapped = robot::load_with(&path, &snap).unwrap();
    let (rk, rs) = (Rnea::new(&kept, &[]), Rnea::new(&snapped, &[]));
    let mut rng = Rng::new(3);
    let mut apart = 0.0f64;
    for _ in 0..10 {
        let v = rng.vector(7, 3.0);
        let q: [f64; 7] = std::array::from_fn(|i| v[i]);
        let (gk, gs) = (
            Gen3Written::gravity(&q, &Default::default()),
            Gen3Snapped::gravity(&q, &Default::default()),
        );
        // `exact_angles` keeps the file's 1e-17-level rounding of 0 too: the same to rounding.
        let ge = Gen3Exact::gravity(&q, &Default::default());
        assert!((0..7).all(|i| (ge[i] - gk[i]).abs() <= 1e-12 * gk[i].abs().max(1.0)));
        assert_eq!(
            gk,
            Gen3TightSnap::gravity(&q, &Default::default()),
            "1e-6 snaps nothing"
        );
        for i in 0..7 {
            let (tk, ts) = (rk.gravity_torque(&q)[i], rs.gravity_torque(&q)[i]);
            assert!((gk[i] - tk).abs() <= 1e-9 * tk.abs().max(1.0), "kept {i}");
            assert!(
                (gs[i] - ts).abs() <= 1e-9 * ts.abs().max(1.0),
                "snapped {i}"
            );
            apart = apart.max((gk[i] - gs[i]).abs());
        }
    }
    assert!(apart > 1e-7 && apart < 1e-3, "{apart:e}");
}

/// The derive says in the generated docs which angles `snap_angles` would snap, and what it
/// would save; with `snap_angles` it says nothing of them.
#[test]
fn the_derive_documents_the_angles_it_keeps() {
    let manifest = robots_dir().parent().unwrap().join("tests");
    let expand = |attr: &str| {
        let input: proc_macro2::TokenStream =
            format!("#[dynsym(path = \"../robots/gen3.urdf\", numeric, functions = \"gravity\"{attr})] struct G;")
                .parse()
                .unwrap();
        dynsym_core::codegen::derive::expand(input, &manifest).to_string()
    };
    let written = expand("");
    assert!(!written.contains("compile_error"), "{written}");
    assert!(
        written.contains("7 angles within 1e-5 rad of a multiple of π/2 kept as written")
            && written.contains("the option `snap_angles` takes them as exact")
            && written.contains("mul as written,"),
        "{written}"
    );
    let snapped = expand(", snap_angles");
    assert!(!snapped.contains("kept as written"), "{snapped}");
    let both = expand(", snap_angles, exact_angles");
    assert!(
        both.contains("compile_error") && both.contains("choose one"),
        "{both}"
    );
    let wide = expand(", snap_angles = 0.5");
    assert!(
        wide.contains("compile_error") && wide.contains("between 0 and 0.01"),
        "{wide}"
    );
}
