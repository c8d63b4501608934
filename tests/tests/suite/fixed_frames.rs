//! Fixed frames (`Robot::frames`): the links a URDF merges away kept as named frames, checked
//! against an independent forward kinematics of the URDF file; the YAML `frames:` list and its
//! errors; `dynsym convert`'s round trip.

// Matrix code: rows and columns by index.
#![allow(clippy::needless_range_loop)]

use dynsym_core::rnea::Rnea;
use dynsym_core::robot::{
    self, Error, FixedFrame, LoadOptions, Robot, rotation_rpy, rpy_rotation, yaml, yaml_write,
};
use dynsym_tests::{Rng, robots_dir};
use std::collections::HashMap;
use std::f64::consts::{FRAC_PI_2, PI};

type M4 = [[f64; 4]; 4];

fn mul(a: &M4, b: &M4) -> M4 {
    std::array::from_fn(|r| std::array::from_fn(|c| (0..4).map(|k| a[r][k] * b[k][c]).sum()))
}

fn identity() -> M4 {
    std::array::from_fn(|r| std::array::from_fn(|c| f64::from(u8::from(r == c))))
}

fn max_diff(a: &M4, b: &M4) -> f64 {
    (0..4)
        .flat_map(|r| (0..4).map(move |c| (r, c)))
        .fold(0.0, |m, (r, c)| f64::max(m, (a[r][c] - b[r][c]).abs()))
}

// ----- an independent forward kinematics of a URDF file -----

fn numbers(text: Option<&str>) -> [f64; 3] {
    let v: Vec<f64> = text
        .unwrap_or("0 0 0")
        .split_whitespace()
        .map(|t| t.parse().unwrap())
        .collect();
    [v[0], v[1], v[2]]
}

/// `T(xyz) Rz(y) Ry(p) Rx(r)`, written out entry by entry.
fn origin(xyz: [f64; 3], rpy: [f64; 3]) -> M4 {
    let (sr, cr) = rpy[0].sin_cos();
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    let rx = [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, cr, -sr, 0.0],
        [0.0, sr, cr, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    let ry = [
        [cp, 0.0, sp, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [-sp, 0.0, cp, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    let rz = [
        [cy, -sy, 0.0, 0.0],
        [sy, cy, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    let mut t = mul(&rz, &mul(&ry, &rx));
    for k in 0..3 {
        t[k][3] = xyz[k];
    }
    t
}

/// A joint's motion at value `v`: rotation about the unit axis (Rodrigues), or translation.
fn motion(kind: &str, axis: [f64; 3], v: f64) -> M4 {
    let n = axis.iter().map(|a| a * a).sum::<f64>().sqrt();
    let k = axis.map(|a| a / n);
    let mut t = identity();
    if kind == "prismatic" {
        for i in 0..3 {
            t[i][3] = k[i] * v;
        }
        return t;
    }
    if kind == "fixed" {
        return t;
    }
    let (s, c) = v.sin_cos();
    let kx = [[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]];
    for r in 0..3 {
        for col in 0..3 {
            let kk: f64 = (0..3).map(|m| kx[r][m] * kx[m][col]).sum();
            t[r][col] = f64::from(u8::from(r == col)) + s * kx[r][col] + (1.0 - c) * kk;
        }
    }
    t
}

/// Every link's pose in the root frame, the joints at `values` (0 where not given).
fn urdf_poses(text: &str, values: &HashMap<String, f64>) -> HashMap<String, M4> {
    let doc = roxmltree::Document::parse(text).unwrap();
    let robot = doc.root_element();
    struct J {
        name: String,
        kind: String,
        parent: String,
        child: String,
        t: M4,
        axis: [f64; 3],
    }
    let mut joints = Vec::new();
    for j in robot.children().filter(|n| n.has_tag_name("joint")) {
        let el = |tag: &str| j.children().find(|n| n.has_tag_name(tag));
        let o = el("origin");
        joints.push(J {
            name: j.attribute("name").unwrap().to_owned(),
            kind: j.attribute("type").unwrap().to_owned(),
            parent: el("parent").unwrap().attribute("link").unwrap().to_owned(),
            child: el("child").unwrap().attribute("link").unwrap().to_owned(),
            t: origin(
                numbers(o.and_then(|o| o.attribute("xyz"))),
                numbers(o.and_then(|o| o.attribute("rpy"))),
            ),
            axis: el("axis").map_or([1.0, 0.0, 0.0], |a| numbers(a.attribute("xyz"))),
        });
    }
    let links: Vec<String> = robot
        .children()
        .filter(|n| n.has_tag_name("link"))
        .map(|n| n.attribute("name").unwrap().to_owned())
        .collect();
    let root = links
        .iter()
        .find(|l| !joints.iter().any(|j| &j.child == *l))
        .unwrap();
    let mut poses = HashMap::from([(root.clone(), identity())]);
    // Repeated sweeps: the file need not list parents first.
    while poses.len() < links.len() {
        for j in &joints {
            if poses.contains_key(&j.child) {
                continue;
            }
            if let Some(p) = poses.get(&j.parent) {
                let v = values.get(&j.name).copied().unwrap_or(0.0);
                let t = mul(&mul(p, &j.t), &motion(&j.kind, j.axis, v));
                poses.insert(j.child.clone(), t);
            }
        }
    }
    poses
}

fn exact(tip: Option<&str>, lock: &[(&str, f64)]) -> LoadOptions {
    LoadOptions {
        tip: tip.map(str::to_owned),
        lock: lock.iter().map(|(j, v)| ((*j).to_owned(), *v)).collect(),
        exact_angles: true,
        ..LoadOptions::default()
    }
}

/// Each frame's world pose `link_poses(q)[link] · frame` (and each chain link's) against the
/// file's forward kinematics at random states, to 1e-12; returns the frames as (name, link).
fn check_urdf(file: &str, options: &LoadOptions) -> Vec<(String, Option<String>)> {
    let text = std::fs::read_to_string(robots_dir().join(file)).unwrap();
    check_urdf_text(file, &text, options)
}

fn check_urdf_text(file: &str, text: &str, options: &LoadOptions) -> Vec<(String, Option<String>)> {
    let import = robot::urdf::import(text, file, options).unwrap_or_else(|e| panic!("{e}"));
    let robot = &import.robot;
    let rnea = Rnea::new(robot, &robot.parameter_values());
    let mut rng = Rng::new(11);
    let mut worst = 0.0f64;
    for _ in 0..20 {
        let q = rng.vector(robot.dof(), PI);
        let mut values: HashMap<String, f64> = import.locked.iter().cloned().collect();
        values.extend(import.joints.iter().cloned().zip(q.iter().copied()));
        let want = urdf_poses(text, &values);
        let poses = rnea.link_poses(&q);
        for (i, link) in robot.links.iter().enumerate() {
            worst = worst.max(max_diff(&poses[i], &want[&link.name]));
        }
        for f in &robot.frames {
            let at = f.link.map_or_else(identity, |i| poses[i]);
            let got = mul(&at, &f.transform());
            let d = max_diff(&got, &want[&f.name]);
            assert!(d < 1e-12, "{file}: frame `{}` off by {d:e}", f.name);
            worst = worst.max(d);
        }
    }
    assert!(worst < 1e-12, "{file}: off by {worst:e}");
    println!("{file} {options:?}: worst {worst:.1e}");
    for f in &robot.frames {
        // Orthonormal rotations.
        let r = &f.rotation;
        for a in 0..3 {
            for b in 0..3 {
                let dot: f64 = (0..3).map(|k| r[k][a] * r[k][b]).sum();
                assert!((dot - f64::from(u8::from(a == b))).abs() < 1e-15);
            }
        }
        assert!(robot.frame(&f.name) == Some(f));
    }
    frames_of(robot)
}

fn frames_of(robot: &Robot) -> Vec<(String, Option<String>)> {
    robot
        .frames
        .iter()
        .map(|f| (f.name.clone(), f.link.map(|i| robot.links[i].name.clone())))
        .collect()
}

fn named(list: &[(&str, Option<&str>)]) -> Vec<(String, Option<String>)> {
    list.iter()
        .map(|(n, l)| ((*n).to_owned(), l.map(str::to_owned)))
        .collect()
}

#[test]
fn ur5_frames_match_the_urdf() {
    let frames = check_urdf("ur5.urdf", &exact(None, &[]));
    assert_eq!(
        frames,
        named(&[
            ("base_link", None),
            ("ee_link", Some("wrist_3_link")),
            ("base", None),
            ("tool0", Some("wrist_3_link")),
            ("world", None),
        ])
    );
}

#[test]
fn panda_frames_match_the_urdf() {
    let hand = [
        ("panda_link0", None),
        ("panda_link8", Some("panda_link7")),
        ("panda_hand", Some("panda_link7")),
        ("panda_hand_tcp", Some("panda_link7")),
        ("panda_leftfinger", Some("panda_link7")),
        ("panda_rightfinger", Some("panda_link7")),
    ];
    // The file's own tip (panda_link8), the hand, and the fingers locked open (the right one
    // as it mimics the left).
    assert_eq!(check_urdf("panda.urdf", &exact(None, &[])), named(&hand));
    assert_eq!(
        check_urdf("panda.urdf", &exact(Some("panda_hand"), &[])),
        named(&hand)
    );
    let open = exact(Some("panda_hand_tcp"), &[("panda_finger_joint1", 0.03)]);
    assert_eq!(check_urdf("panda.urdf", &open), named(&hand));
    let robot = robot::import_urdf(&robots_dir().join("panda.urdf"), &open)
        .unwrap()
        .robot;
    let tcp = robot.frame("panda_hand_tcp").unwrap();
    let left = robot.frame("panda_leftfinger").unwrap();
    assert!((tcp.xyz[2] - 0.2104).abs() < 1e-15, "{:?}", tcp.xyz);
    assert!((left.xyz[2] - 0.1654).abs() < 1e-15, "{:?}", left.xyz);
    // A finger at 0.03 along the hand's y, which is rotated by −π/4 about z.
    let r = (left.xyz[0].powi(2) + left.xyz[1].powi(2)).sqrt();
    assert!((r - 0.03).abs() < 1e-15, "{:?}", left.xyz);
}

#[test]
fn iiwa14_frames_match_the_urdf() {
    let frames = check_urdf("iiwa14.urdf", &exact(None, &[]));
    assert_eq!(
        frames,
        named(&[
            ("world", None),
            ("iiwa_link_0", None),
            ("iiwa_link_ee", Some("iiwa_link_7")),
            ("iiwa_link_ee_kuka", Some("iiwa_link_7")),
        ])
    );
}

#[test]
fn gen3_frames_match_the_urdf() {
    let frames = check_urdf("gen3.urdf", &exact(None, &[]));
    assert_eq!(
        frames,
        named(&[
            ("base_link", None),
            ("EndEffector_Link", Some("Bracelet_Link")),
        ])
    );
}

/// A tree: a fixed joint on the chain (between two coordinates), a locked revolute branch off
/// it with a fixed link behind, a rotated link fixed to the root, and links behind the tip.
const TREE: &str = r#"<robot name="tree">
  <link name="root"/>
  <link name="plate"/>
  <link name="a"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="a_flange"/>
  <link name="arm"/>
  <link name="arm_tool"/>
  <link name="b"><inertial><mass value="1"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tcp"/>
  <joint name="j1" type="revolute"><parent link="root"/><child link="a"/>
    <origin xyz="0.1 0.2 0.3" rpy="0.1 0.2 0.3"/><axis xyz="0 0 1"/></joint>
  <joint name="fix_plate" type="fixed"><parent link="root"/><child link="plate"/>
    <origin xyz="0 0 -0.05" rpy="0.5 -0.4 2.0"/></joint>
  <joint name="fix_flange" type="fixed"><parent link="a"/><child link="a_flange"/>
    <origin xyz="0.3 0 0.1" rpy="0 1.2 0"/></joint>
  <joint name="j2" type="revolute"><parent link="a_flange"/><child link="b"/>
    <origin xyz="0 0.2 0" rpy="-0.3 0 0.7"/><axis xyz="1 1 0"/></joint>
  <joint name="side" type="revolute"><parent link="a"/><child link="arm"/>
    <origin xyz="0 -0.1 0.2" rpy="0.2 0 0"/><axis xyz="0 1 0"/></joint>
  <joint name="fix_arm_tool" type="fixed"><parent link="arm"/><child link="arm_tool"/>
    <origin xyz="0.4 0 0" rpy="0 0 1.5"/></joint>
  <joint name="fix_tcp" type="fixed"><parent link="b"/><child link="tcp"/>
    <origin xyz="0 0 0.15" rpy="3.0 0.1 -0.2"/></joint>
</robot>"#;

#[test]
fn a_tree_with_fixed_and_locked_joints_keeps_every_merged_link() {
    let frames = named(&[
        ("root", None),
        ("plate", None),
        ("a_flange", Some("a")),
        ("arm", Some("a")),
        ("arm_tool", Some("a")),
        ("tcp", Some("b")),
    ]);
    for value in [0.0, 0.7, -2.5] {
        let options = exact(Some("b"), &[("side", value)]);
        assert_eq!(check_urdf_text("tree.urdf", TREE, &options), frames);
    }
    // Without the tip the locked branch must be locked anyway: `side` is then at 0.
    let options = exact(None, &[("side", 0.3)]);
    assert_eq!(check_urdf_text("tree.urdf", TREE, &options), frames);
}

#[test]
fn frames_are_not_snapped_but_their_links_are() {
    // Snapping moves the chain's right angles (1.5708 → π/2), not the frames' poses in their
    // links: the same frames either way.
    for file in ["ur5.urdf", "iiwa14.urdf", "gen3.urdf", "panda.urdf"] {
        let path = robots_dir().join(file);
        let snap = LoadOptions {
            snap_angles: Some(robot::SNAP_TOLERANCE),
            ..LoadOptions::default()
        };
        let snapped = robot::import_urdf(&path, &snap).unwrap();
        let written = robot::import_urdf(&path, &exact(None, &[])).unwrap();
        assert_eq!(snapped.robot.frames, written.robot.frames, "{file}");
        assert!(!snapped.robot.frames.is_empty());
    }
}

// ----- rpy and the writer -----

#[test]
fn rpy_recovers_rotations_at_and_near_gimbal_lock() {
    let mut rng = Rng::new(5);
    let mut cases = vec![
        [0.3, FRAC_PI_2, 0.0],
        [0.3, -FRAC_PI_2, 0.0],
        [0.3, FRAC_PI_2, 1.1],
        [-2.0, -FRAC_PI_2, 0.7],
        [0.0, FRAC_PI_2 - 1e-9, 2.0],
        [1.0, -FRAC_PI_2 + 1e-13, -3.0],
        [PI, 0.0, -PI],
        [0.0; 3],
    ];
    for _ in 0..200 {
        cases.push([
            rng.uniform(-PI, PI),
            rng.uniform(-FRAC_PI_2, FRAC_PI_2),
            rng.uniform(-PI, PI),
        ]);
    }
    for rpy in cases {
        let r = rpy_rotation(rpy);
        let back = rpy_rotation(rotation_rpy(&r));
        let d = (0..3)
            .flat_map(|i| (0..3).map(move |j| (i, j)))
            .fold(0.0, |m, (i, j)| f64::max(m, (r[i][j] - back[i][j]).abs()));
        assert!(d < 1e-15, "{rpy:?}: {d:e}");
    }
    // At exact gimbal lock (no trace of the yaw left) yaw is 0 and the roll takes the rest.
    let r = [[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]];
    assert_eq!(rotation_rpy(&r), [0.0, FRAC_PI_2, 0.0]);
    let r = [[0.0, -0.6, -0.8], [0.0, 0.8, -0.6], [1.0, 0.0, 0.0]];
    let rpy = rotation_rpy(&r);
    assert_eq!((rpy[1], rpy[2]), (-FRAC_PI_2, 0.0));
    let back = rpy_rotation(rpy);
    for i in 0..3 {
        for j in 0..3 {
            assert!((back[i][j] - r[i][j]).abs() < 1e-15, "{back:?}");
        }
    }
    // Pitch ±π/2 comes back exactly, with yaw 0.
    let got = rotation_rpy(&rpy_rotation([0.3, FRAC_PI_2, 0.0]));
    assert_eq!((got[1], got[2]), (FRAC_PI_2, 0.0));
    let got = rotation_rpy(&rpy_rotation([0.3, -FRAC_PI_2, 1.1]));
    assert_eq!(got[1], -FRAC_PI_2);
}

fn frame_diff(a: &FixedFrame, b: &FixedFrame) -> f64 {
    assert_eq!((&a.name, a.link), (&b.name, b.link));
    let mut d = 0.0f64;
    for i in 0..3 {
        d = d.max((a.xyz[i] - b.xyz[i]).abs());
        for j in 0..3 {
            d = d.max((a.rotation[i][j] - b.rotation[i][j]).abs());
        }
    }
    d
}

#[test]
fn convert_round_trip_keeps_the_frames() {
    let cases: [(&str, LoadOptions); 6] = [
        ("ur5.urdf", LoadOptions::default()),
        ("ur5.urdf", exact(None, &[])),
        (
            "panda.urdf",
            exact(Some("panda_hand"), &[("panda_finger_joint1", 0.01)]),
        ),
        ("iiwa14.urdf", LoadOptions::default()),
        ("iiwa14.urdf", exact(None, &[])),
        ("gen3.urdf", exact(None, &[])),
    ];
    for (file, options) in cases {
        let robot = robot::import_urdf(&robots_dir().join(file), &options)
            .unwrap()
            .robot;
        let text = yaml_write::to_yaml(&robot, &Default::default());
        assert!(text.contains("\nframes:\n"), "{text}");
        let back = yaml::parse(&text, "converted.yaml").unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(back.frames.len(), robot.frames.len());
        for (a, b) in robot.frames.iter().zip(&back.frames) {
            let d = frame_diff(a, b);
            assert!(d <= 1e-15, "{file}: frame `{}` off by {d:e}", a.name);
            // The translation bit for bit.
            assert_eq!(a.xyz, b.xyz);
        }
        // And the YAML converts to itself exactly: the same `frames:` text, the same frames.
        let again = yaml_write::to_yaml(&back, &Default::default());
        let section = |t: &str| t[t.find("\nframes:\n").unwrap()..].to_owned();
        assert_eq!(section(&again), section(&text), "{file}");
        let twice = yaml::parse(&again, "again.yaml").unwrap();
        assert_eq!(twice.frames, back.frames, "{file}");
    }
}

#[test]
#[allow(clippy::approx_constant)] // a rounded right angle, on purpose
fn gimbal_lock_frames_round_trip_through_yaml() {
    let text = format!(
        "{BASE}frames:\n  - {{ name: up, link: l1, xyz: [0.1, 0, 0], rpy: [0.3, \"pi/2\", 0.2] }}\n  - {{ name: down, link: l1, rpy: [-1.2, \"-pi/2\", 2.5] }}\n  - {{ name: near, link: base, rpy: [0.4, 1.5707963, -0.9] }}\n"
    );
    let robot = yaml::parse(&text, "lock.yaml").unwrap_or_else(|e| panic!("{e}"));
    for (f, rpy) in robot.frames.iter().zip([
        [0.3, FRAC_PI_2, 0.2],
        [-1.2, -FRAC_PI_2, 2.5],
        [0.4, 1.5707963, -0.9],
    ]) {
        let r = rpy_rotation(rpy);
        for i in 0..3 {
            for j in 0..3 {
                assert!((f.rotation[i][j] - r[i][j]).abs() < 1e-16);
            }
        }
    }
    let written = yaml_write::to_yaml(&robot, &Default::default());
    // As written, although at pitch ±π/2 only roll ∓ yaw is defined: the f64 of π/2 leaves the
    // matrix a trace of the yaw, and the writer finds the angles that give it back bit for bit.
    assert!(written.contains("rpy: [0.3, \"pi/2\", 0.2]"), "{written}");
    assert!(written.contains("rpy: [-1.2, \"-pi/2\", 2.5]"), "{written}");
    assert!(written.contains("rpy: [0.4, 1.5707963, -0.9]"), "{written}");
    let back = yaml::parse(&written, "back.yaml").unwrap_or_else(|e| panic!("{e}\n{written}"));
    assert_eq!(back, robot, "{written}");
    assert_eq!(back.frame("near").unwrap().link, None);
}

// ----- YAML `frames:` -----

const BASE: &str = "name: two
gravity: [0, 0, -9.81]
links:
  - name: l1
    joint: revolute
    dh: { a: 1 }
    mass: 1
    com: [0, 0, 0]
  - name: l2
    joint: revolute
    dh: { a: 1 }
    mass: 1
    com: [0, 0, 0]
";

fn with_frames(frames: &str) -> String {
    format!("{BASE}parameters_are_not_here: 0\n").replace("parameters_are_not_here: 0\n", frames)
}

fn error(text: &str) -> robot::Diagnostic {
    match yaml::parse(text, "frames.yaml") {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(Error::Invalid(d)) => *d,
        Err(e) => panic!("{e:?}"),
    }
}

#[track_caller]
fn expect(frames: &str, at: (u64, u64), message: &str, help: &str) {
    let d = error(&with_frames(frames));
    assert_eq!((d.line, d.column), at, "{d}");
    assert!(d.message.contains(message), "{d}");
    assert!(d.help.as_deref().unwrap_or("").contains(help), "{d}");
}

#[test]
fn yaml_frames_load() {
    let robot = yaml::parse(
        &with_frames(
            "frames:\n  - name: tool\n    link: l2\n    xyz: [0.1, \"0.2/2\", -0.3]\n    rpy: [0, 0, \"pi/2\"]\n  - name: mount\n    link: base\n",
        ),
        "f.yaml",
    )
    .unwrap_or_else(|e| panic!("{e}"));
    let tool = robot.frame("tool").unwrap();
    assert_eq!(tool.link, Some(1));
    assert_eq!(tool.xyz, [0.1, 0.1, -0.3]);
    assert_eq!(tool.rotation, rpy_rotation([0.0, 0.0, FRAC_PI_2]));
    let mount = robot.frame("mount").unwrap();
    assert_eq!((mount.link, mount.xyz), (None, [0.0; 3]));
    assert_eq!(mount.rotation, rpy_rotation([0.0; 3]));
    assert!(robot.frame("l2").is_none());
    // The frame's world pose: link 2's pose times the frame's.
    let q = [0.4, -1.1];
    let poses = Rnea::new(&robot, &[]).link_poses(&q);
    let world = mul(&poses[1], &tool.transform());
    let (s12, c12) = (q[0] + q[1]).sin_cos();
    let x = q[0].cos() + c12 + 0.1 * c12 - 0.1 * s12;
    let y = q[0].sin() + s12 + 0.1 * s12 + 0.1 * c12;
    assert!((world[0][3] - x).abs() < 1e-14 && (world[1][3] - y).abs() < 1e-14);
    assert!((world[2][3] + 0.3).abs() < 1e-15);
}

#[test]
fn yaml_frame_errors_are_located() {
    // Lines: BASE has 13; `frames:` is line 14, the first entry's keys from line 15.
    let entry = |body: &str| format!("frames:\n  - name: tool\n{body}");
    expect(
        &entry("    link: l3\n"),
        (16, 11),
        "frame `tool` is attached to link `l3`, which is not defined",
        "did you mean `l1`?",
    );
    expect(
        &entry("    link: hand\n"),
        (16, 11),
        "link `hand`, which is not defined",
        "`base` for the immobile base",
    );
    expect(
        "frames:\n  - { name: tool, link: l1 }\n  - { name: tool, link: l2 }\n",
        (16, 13),
        "a second frame named `tool` (the first at line 15)",
        "unique",
    );
    expect(
        "frames:\n  - { name: l2, link: l1 }\n",
        (15, 13),
        "frame `l2` has the name of a link (line 9)",
        "rename the frame",
    );
    expect(
        "frames:\n  - { name: \" \", link: l1 }\n",
        (15, 13),
        "a frame's `name` is empty",
        "name the frame",
    );
    expect(
        &entry("    link: l1\n    xyz: [0, .nan, 0]\n"),
        (17, 14),
        "frame `tool` xyz[1] is NaN",
        ".nan",
    );
    expect(
        &entry("    link: l1\n    xyz: [0, 0, 2e3]\n"),
        (17, 17),
        "frame `tool` xyz[2] is 2e3, beyond ±1e3",
        "lengths and angles at most",
    );
    expect(
        &entry("    link: l1\n    rpy: [1e4, 0, 0]\n"),
        (17, 11),
        "frame `tool` rpy[0] is 1e4, beyond ±1e3",
        "check the units",
    );
    expect(
        &entry("    link: l1\n    rpy: [0, \"1/0\", 0]\n"),
        (17, 14),
        "frame `tool` rpy[1] is inf",
        "division by zero",
    );
    expect(
        &entry("    link: l1\n    xyz: [0, 0]\n"),
        (17, 10),
        "frame `tool`: `xyz` has 2 entries; it needs 3",
        "xyz: [x, y, z]",
    );
    expect(
        &entry("    link: l1\n    rpy: [0, 0, \"a + 1\"]\n"),
        (17, 18),
        "`a` in frame `tool` rpy[2] is not a number: a frame's pose is made of constants",
        "parameters are not allowed in `frames`",
    );
    expect(
        &entry("    link: l1\n    rpy: [0, 0, \"1 +\"]\n"),
        (17, 21),
        "frame `tool` rpy[2] `1 +`",
        "",
    );
    expect(
        &entry("    link: l1\n    colour: red\n"),
        (17, 5),
        "unknown field `colour`",
        "",
    );
    expect(&entry("    xyz: [0, 0, 0]\n"), (15, 5), "link", "");
}

#[test]
fn yaml_frames_take_constants_only() {
    let text = BASE.replace("gravity:", "parameters:\n  d: 0.1\ngravity:")
        + "frames:\n  - { name: tool, link: l1, xyz: [d, 0, 0] }\n";
    let d = error(&text);
    assert_eq!((d.line, d.column), (17, 35), "{d}");
    assert!(
        d.message.contains(
            "frame `tool` xyz[0] uses parameter `d`: a frame's pose is made of constants"
        ),
        "{d}"
    );
    assert!(d.help.unwrap().contains("parameters are not allowed"));
}

#[test]
fn a_link_named_base_makes_the_base_tilde() {
    let text = BASE.replace("name: l2", "name: base")
        + "frames:\n  - { name: on_link, link: base, xyz: [1, 0, 0] }\n  - { name: on_base, link: ~, xyz: [2, 0, 0] }\n";
    let robot = yaml::parse(&text, "b.yaml").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(robot.frame("on_link").unwrap().link, Some(1));
    assert_eq!(robot.frame("on_base").unwrap().link, None);
    let written = yaml_write::to_yaml(&robot, &Default::default());
    assert!(written.contains("    link: ~\n"), "{written}");
    assert_eq!(yaml::parse(&written, "w.yaml").unwrap(), robot);
}
