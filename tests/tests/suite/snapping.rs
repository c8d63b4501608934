//! Angles written to a few digits (`1.5708`, `3.1416`, `1.57079632679`) are taken as the exact
//! multiple of π/2 by the loaders (`robot::snap`), listed, and kept as written with
//! `exact_angles`; the numeric Newton–Euler reads the same snapped robot.
#![allow(clippy::approx_constant)] // published approximations of π/2 and π are the point

use dynsym_core::expr::{Node, Number, Pool};
use dynsym_core::kinematics::Mode;
use dynsym_core::lagrange::{self, Options};
use dynsym_core::rnea::Rnea;
use dynsym_core::robot::{self, JointFrame, LoadOptions, Quantity, Robot, urdf};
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

fn import(roll: &str, exact_angles: bool) -> urdf::Import {
    let options = LoadOptions {
        exact_angles,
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
    let float = |n: &Number| usize::from(matches!(n, Number::Float(_)));
    pool.reachable(&roots)
        .into_iter()
        .map(|id| match pool.node(id) {
            Node::Num(n) => float(n),
            Node::Add(k, terms) => float(k) + terms.iter().map(|(_, c)| float(c)).sum::<usize>(),
            _ => 0,
        })
        .sum()
}

#[test]
fn a_four_digit_right_angle_is_exact_pi_over_2_and_listed() {
    let four = import("1.5708", false);
    assert_eq!(roll_of(&four.robot).to_bits(), FRAC_PI_2.to_bits());
    assert_eq!(four.snaps.len(), 1, "{:?}", four.snaps);
    let snap = &four.snaps[0];
    assert_eq!(
        (snap.link.as_str(), snap.field.as_str(), snap.written),
        ("l2", "rpy[0]", 1.5708)
    );
    assert_eq!(
        snap.to_string(),
        "link `l2` rpy[0] = 1.5708 taken as π/2 (3.7e-6 rad off)"
    );
    // The same closed forms as the full-precision file, exactly, and no float from the angle.
    let full = import("1.5707963267948966", false);
    assert!(full.snaps.is_empty(), "rounding is not reported");
    let (d_four, floats_four) = closed_forms(&four.robot);
    let (d_full, floats_full) = closed_forms(&full.robot);
    assert_eq!(d_four, d_full);
    assert_eq!(floats_four, 0);
    assert_eq!(floats_full, 0);
    // ROS's 11 digits and Kinova's π as well.
    assert_eq!(import("1.57079632679", false).snaps.len(), 1);
    let pi = import("-3.1416", false);
    assert_eq!(roll_of(&pi.robot), -std::f64::consts::PI);
    assert_eq!(pi.snaps[0].used_text(), "-π");
}

#[test]
fn exact_angles_keeps_the_file_value() {
    let kept = import("1.5708", true);
    assert!(kept.snaps.is_empty());
    assert_eq!(roll_of(&kept.robot), 1.5708);
    let snapped = import("1.5708", false);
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
    assert!(
        closed_forms(&kept.robot).1 > 0,
        "the kept angle gives floats"
    );
}

#[test]
fn an_angle_a_milliradian_off_is_never_snapped() {
    for roll in ["1.5718", "1.5698", "1.571", "3.1426", "0.001"] {
        let import = import(roll, false);
        assert!(import.snaps.is_empty(), "{roll}: {:?}", import.snaps);
        assert_eq!(
            roll_of(&import.robot),
            roll.parse::<f64>().unwrap(),
            "{roll}"
        );
    }
    // Just inside and just outside the tolerance.
    assert_eq!(import("1.570805", false).snaps.len(), 1);
    assert!(import("1.570815", false).snaps.is_empty());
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
    let loaded = robot::load_reporting(&path, &LoadOptions::default(), false)
        .unwrap_or_else(|e| panic!("{e}"));
    let fields: Vec<(String, String)> = loaded
        .snaps
        .iter()
        .map(|s| (s.link.clone(), s.field.clone()))
        .collect();
    let expected = [("l1", "alpha"), ("l1", "offset"), ("l2", "theta")];
    assert_eq!(
        fields,
        expected.map(|(l, f)| (l.to_owned(), f.to_owned())).to_vec()
    );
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
    let exact = LoadOptions {
        exact_angles: true,
        ..LoadOptions::default()
    };
    let kept = robot::load_reporting(&path, &exact, false).unwrap();
    assert!(kept.snaps.is_empty());
    let _ = std::fs::remove_dir_all(&dir);
}

/// The snapped Gen3 (Kinova's `1.5708`, `3.1416`) against the numeric Newton–Euler of the same
/// robot, per entry, and its closed forms free of the angles' floats.
#[test]
fn snapped_gen3_and_iiwa_agree_with_newton_euler() {
    for name in ["gen3.urdf", "gen3.yaml", "iiwa14.urdf"] {
        let loaded =
            robot::load_reporting(&robots_dir().join(name), &LoadOptions::default(), false)
                .unwrap_or_else(|e| panic!("{e}"));
        // The URDFs snap on load; the bundled YAML was converted from the URDF, so its angles
        // are written `pi/2` already and its comments record the conversion's snaps.
        let expected = match name {
            "gen3.urdf" => 7,
            "iiwa14.urdf" => 6,
            _ => 0,
        };
        assert_eq!(loaded.snaps.len(), expected, "{name}: {:?}", loaded.snaps);
        if name == "gen3.yaml" {
            let text = std::fs::read_to_string(robots_dir().join(name)).unwrap();
            assert_eq!(text.matches("# Snapped: ").count(), 7, "{name}");
        }
        let robot = &loaded.robot;
        let derived = derive(robot, Mode::Numeric);
        let floats = floats(&derived.pool, &derived.dynamics);
        println!("{name}: {floats} float numbers in D, C, g");
        assert_eq!(floats, 0, "{name}: floats in the closed forms");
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
#[dynsym(path = "../robots/gen3.urdf", numeric, functions = "gravity")]
struct Gen3Snapped;

#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "../robots/gen3.urdf",
    numeric,
    functions = "gravity",
    exact_angles
)]
struct Gen3Exact;

/// The derive's `exact_angles` keeps Kinova's `1.5708`: its gravity is the unsnapped robot's
/// (by the numeric Newton–Euler), 1e-6-level away from the snapped one.
#[test]
fn derive_exact_angles_keeps_the_file_values() {
    let path = robots_dir().join("gen3.urdf");
    let exact = LoadOptions {
        exact_angles: true,
        ..LoadOptions::default()
    };
    let kept = robot::load_with(&path, &exact).unwrap();
    let snapped = robot::load_with(&path, &LoadOptions::default()).unwrap();
    let (rk, rs) = (Rnea::new(&kept, &[]), Rnea::new(&snapped, &[]));
    let mut rng = Rng::new(3);
    let mut apart = 0.0f64;
    for _ in 0..10 {
        let v = rng.vector(7, 3.0);
        let q: [f64; 7] = std::array::from_fn(|i| v[i]);
        let (gk, gs) = (
            Gen3Exact::gravity(&q, &Default::default()),
            Gen3Snapped::gravity(&q, &Default::default()),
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
