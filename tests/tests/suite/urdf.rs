//! URDF import: the bundled URDFs, an independent energy check of the tree-to-chain conversion
//! (merging, locking, fixed joints on the chain, axes), `dynsym convert`'s round trip, and every
//! documented default and error.

use assert_cmd::Command;
use dynsym_core::kinematics::Mode;
use dynsym_core::robot::{self, JointFrame, LoadOptions, Robot, urdf, yaml, yaml_write};
use dynsym_tests::{Rng, derive, rel_err, rel_err_mat, robots_dir};
use std::path::PathBuf;

fn options(tip: Option<&str>, lock: &[(&str, f64)]) -> LoadOptions {
    LoadOptions {
        tip: tip.map(str::to_owned),
        lock: lock.iter().map(|(j, v)| ((*j).to_owned(), *v)).collect(),
        lenient_inertia: false,
        snap_angles: None,
        exact_angles: false,
        joint_friction: false,
        whole_tree: false,
    }
}

fn from_text(text: &str, opts: &LoadOptions) -> Result<Robot, robot::Error> {
    urdf::parse(text, "test.urdf", opts)
}

fn ok(text: &str, opts: &LoadOptions) -> Robot {
    from_text(text, opts).unwrap_or_else(|e| panic!("{e}"))
}

/// The error's text (file:line:column: message + help).
fn err(text: &str, opts: &LoadOptions) -> String {
    match from_text(text, opts) {
        Ok(_) => panic!("expected an error for\n{text}"),
        Err(e) => e.to_string(),
    }
}

fn bundled_urdf(name: &str) -> PathBuf {
    robots_dir().join(format!("{name}.urdf"))
}

/// Worst relative differences of D, C·qd and g between two robots at random states.
fn compare(a: &Robot, b: &Robot, states: usize) -> [f64; 3] {
    assert_eq!(a.dof(), b.dof());
    let (da, db) = (derive(a, Mode::Numeric), derive(b, Mode::Numeric));
    let n = a.dof();
    let mut rng = Rng::new(0xfeed ^ n as u64);
    let mut worst = [0.0f64; 3];
    for _ in 0..states {
        let q = rng.vector(n, std::f64::consts::PI);
        let qd = rng.vector(n, 2.0);
        let zero = vec![0.0; n];
        let (ea, eb) = (
            da.evaluator.eval(&q, &qd, &zero),
            db.evaluator.eval(&q, &qd, &zero),
        );
        let e = [
            rel_err_mat(&ea.mass_matrix, &eb.mass_matrix),
            rel_err(&ea.coriolis_torque, &eb.coriolis_torque),
            rel_err(&ea.gravity, &eb.gravity),
        ];
        for (w, e) in worst.iter_mut().zip(e) {
            *w = w.max(e);
        }
    }
    worst
}

fn assert_same_dynamics(a: &Robot, b: &Robot, tolerance: f64, what: &str) {
    let w = compare(a, b, 30);
    for (name, w) in ["D", "C qd", "g"].iter().zip(w) {
        assert!(w <= tolerance, "{what}: {name} differs by {w:e} (relative)");
    }
    println!("{what}: D {:.1e}, Cqd {:.1e}, g {:.1e}", w[0], w[1], w[2]);
}

// ----- the bundled robots -----

#[test]
fn panda_urdf_equals_the_hand_written_yaml() {
    let yaml = dynsym_tests::load("panda");
    let by_file = robot::load(&bundled_urdf("panda")).unwrap();
    assert_eq!(by_file.dof(), 7);
    let names: Vec<&str> = by_file.links.iter().map(|l| l.name.as_str()).collect();
    assert_eq!(
        names,
        (1..=7)
            .map(|i| format!("panda_link{i}"))
            .collect::<Vec<_>>()
    );
    assert_same_dynamics(
        &by_file,
        &yaml,
        1e-9,
        "panda.urdf (file's tip) vs panda.yaml",
    );
    for tip in ["panda_link8", "panda_hand"] {
        let explicit = robot::load_with(
            &bundled_urdf("panda"),
            &options(Some(tip), &[("panda_finger_joint1", 0.0)]),
        )
        .unwrap();
        assert_same_dynamics(&explicit, &yaml, 1e-9, &format!("panda.urdf tip {tip}"));
    }
    // The merged link 7, against the hand-written (12-digit) values.
    let l7 = &by_file.links[6];
    let y7 = &yaml.links[6];
    let v = |q: &robot::Quantity| q.eval(&[]);
    assert!((v(&l7.mass) - v(&y7.mass)).abs() < 1e-12);
    for k in 0..3 {
        assert!((v(&l7.com[k]) - v(&y7.com[k])).abs() < 1e-11, "com[{k}]");
    }
    let (a, b) = (l7.inertia.matrix(), y7.inertia.matrix());
    for r in 0..3 {
        for c in 0..3 {
            assert!((v(a[r][c]) - v(b[r][c])).abs() < 1e-12, "I[{r}][{c}]");
        }
    }
}

#[test]
fn panda_branches_at_the_hand_without_a_tip() {
    let text = std::fs::read_to_string(bundled_urdf("panda")).unwrap();
    let without = text.replace("<dynsym tip=\"panda_link8\"/>", "");
    let e = err(&without, &LoadOptions::default());
    assert!(e.contains("branches at link `panda_hand`"), "{e}");
    for leaf in ["panda_hand_tcp", "panda_leftfinger", "panda_rightfinger"] {
        assert!(e.contains(leaf), "{e}");
    }
    assert!(e.contains("--tip"), "{e}");
    // A tip past the fingers' mimic joint: mimic joints are not supported yet.
    let e = err(&without, &options(Some("panda_rightfinger"), &[]));
    assert!(
        e.contains("`panda_finger_joint2`") && e.contains("mimic joints are not supported yet"),
        "{e}"
    );
    let e = err(&without, &options(Some("panda_leftfinger"), &[]));
    assert!(
        e.contains("mimics joint `panda_finger_joint1` of the chain"),
        "{e}"
    );
}

#[test]
#[allow(clippy::approx_constant)] // the UR5's rounded right angle, on purpose
fn ur5_is_one_chain_with_its_fixed_frames_merged() {
    let import = robot::import_urdf(&bundled_urdf("ur5"), &LoadOptions::default()).unwrap();
    assert_eq!(import.root, "world");
    assert_eq!(import.tip, "wrist_3_link");
    assert_eq!(
        import.joints,
        [
            "shoulder_pan_joint",
            "shoulder_lift_joint",
            "elbow_joint",
            "wrist_1_joint",
            "wrist_2_joint",
            "wrist_3_joint"
        ]
    );
    assert_eq!(import.base_links, ["world", "base_link", "base"]);
    assert_eq!(import.merged[5], ["wrist_3_link", "ee_link", "tool0"]);
    // The URDF's rounded right angle `1.57079632679` is taken as π/2 (4.9e-12 rad off: decimal
    // rounding), and kept bit for bit with `exact_angles`.
    let robot::JointFrame::Origin { rpy, .. } = &import.robot.links[1].joint.frame else {
        panic!("an origin");
    };
    assert_eq!(rpy[1], robot::Quantity::Number(std::f64::consts::FRAC_PI_2));
    assert_eq!(import.angles.rounded.len(), 2, "{:?}", import.angles);
    assert!(import.angles.snapped.is_empty() && import.angles.kept.is_empty());
    let exact = LoadOptions {
        exact_angles: true,
        ..LoadOptions::default()
    };
    let kept = robot::import_urdf(&bundled_urdf("ur5"), &exact).unwrap();
    let robot::JointFrame::Origin { rpy, .. } = &kept.robot.links[1].joint.frame else {
        panic!("an origin");
    };
    assert_eq!(rpy[1], robot::Quantity::Number(1.57079632679));
}

#[test]
fn iiwa14_and_gen3_load() {
    for (name, dof, first, last) in [
        ("iiwa14", 7, "iiwa_joint_1", "iiwa_joint_7"),
        ("gen3", 7, "Actuator1", "Actuator7"),
    ] {
        let import = robot::import_urdf(&bundled_urdf(name), &LoadOptions::default())
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(import.robot.dof(), dof, "{name}");
        assert_eq!(import.joints.first().unwrap(), first);
        assert_eq!(import.joints.last().unwrap(), last);
    }
}

/// Every bundled URDF with a YAML of the same name: that YAML is what `dynsym convert` writes.
#[test]
fn bundled_yaml_conversions_are_up_to_date() {
    let mut checked = 0;
    for path in dynsym_tests::bundled() {
        if path.extension().is_none_or(|e| e != "urdf") {
            continue;
        }
        let yaml_path = path.with_extension("yaml");
        if !yaml_path.exists() || path.file_stem().is_some_and(|s| s == "panda") {
            continue;
        }
        let dir = tempdir();
        let out = dir.join(yaml_path.file_name().unwrap());
        Command::cargo_bin("dynsym")
            .unwrap()
            .arg("convert")
            .arg(&path)
            .arg("-o")
            .arg(&out)
            .assert()
            .success();
        let written = std::fs::read_to_string(&out).unwrap();
        let committed = std::fs::read_to_string(&yaml_path).unwrap();
        assert!(
            written == committed,
            "{} is not what `dynsym convert {}` writes; regenerate it",
            yaml_path.display(),
            path.display()
        );
        checked += 1;
    }
    assert!(checked >= 3, "ur5, iiwa14 and gen3 have converted YAMLs");
}

// ----- the round trip -----

/// `pool.to_text` of every derived root, in numeric mode.
fn texts(robot: &Robot) -> Vec<String> {
    let d = derive(robot, Mode::Numeric);
    d.dynamics
        .roots()
        .into_iter()
        .map(|r| d.pool.to_text(r))
        .collect()
}

/// Every number of a robot's model, in a fixed order.
fn values(robot: &Robot) -> Vec<u64> {
    let p = robot.parameter_values();
    let mut out: Vec<f64> = robot.gravity.iter().map(|q| q.eval(&p)).collect();
    for l in &robot.links {
        if let robot::JointFrame::Origin { xyz, rpy, axis } = &l.joint.frame {
            out.extend(xyz.iter().chain(rpy).chain(axis).map(|q| q.eval(&p)));
        }
        out.push(l.joint.offset.eval(&p));
        out.push(l.mass.eval(&p));
        out.extend(l.com.iter().map(|q| q.eval(&p)));
        out.extend(l.inertia.matrix().iter().flatten().map(|q| q.eval(&p)));
    }
    out.into_iter().map(f64::to_bits).collect()
}

#[test]
fn convert_round_trip_gives_identical_expressions() {
    let mut checked = 0;
    for path in dynsym_tests::bundled() {
        if path.extension().is_none_or(|e| e != "urdf") {
            continue;
        }
        let import = robot::import_urdf(&path, &LoadOptions::default()).unwrap();
        let text = yaml_write::to_yaml(&import.robot, &Default::default());
        let back = yaml::parse(&text, "converted.yaml").unwrap_or_else(|e| panic!("{e}\n{text}"));
        // Equal up to `pi/2` written for 1.5707963267948966: the same values, bit for bit.
        assert_eq!(values(&back), values(&import.robot), "{}", path.display());
        let (a, b) = (texts(&import.robot), texts(&back));
        assert_eq!(a.len(), b.len());
        for (i, (x, y)) in a.iter().zip(&b).enumerate() {
            assert!(x == y, "{}: root {i} differs", path.display());
        }
        println!("{}: {} roots identical", path.display(), a.len());
        checked += 1;
    }
    assert!(checked >= 4);
}

#[test]
fn yaml_descriptions_convert_to_themselves() {
    // The writer also handles parameters and expressions (`dynsym convert robot.yaml`).
    for path in dynsym_tests::bundled() {
        if path.extension().is_none_or(|e| e != "yaml") {
            continue;
        }
        let robot = robot::load(&path).unwrap();
        let text = yaml_write::to_yaml(&robot, &Default::default());
        let back = yaml::parse(&text, "converted.yaml").unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(back, robot, "{}", path.display());
    }
}

// ----- an independent check of the conversion: energies of the whole tree -----

type M3 = [[f64; 3]; 3];

fn mul(a: &M3, b: &M3) -> M3 {
    std::array::from_fn(|r| std::array::from_fn(|c| (0..3).map(|k| a[r][k] * b[k][c]).sum()))
}

fn apply(a: &M3, v: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|r| (0..3).map(|k| a[r][k] * v[k]).sum())
}

fn transpose(a: &M3) -> M3 {
    std::array::from_fn(|r| std::array::from_fn(|c| a[c][r]))
}

fn about(axis: [f64; 3], angle: f64) -> M3 {
    let n = axis.iter().map(|a| a * a).sum::<f64>().sqrt();
    let [x, y, z] = axis.map(|a| a / n);
    let (s, c) = angle.sin_cos();
    let t = 1.0 - c;
    [
        [t * x * x + c, t * x * y - s * z, t * x * z + s * y],
        [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
        [t * x * z - s * y, t * y * z + s * x, t * z * z + c],
    ]
}

fn rpy(r: [f64; 3]) -> M3 {
    let rz = about([0.0, 0.0, 1.0], r[2]);
    let ry = about([0.0, 1.0, 0.0], r[1]);
    let rx = about([1.0, 0.0, 0.0], r[0]);
    mul(&rz, &mul(&ry, &rx))
}

/// Mass, com, inertial rpy, principal moments.
type TInertial = (f64, [f64; 3], [f64; 3], [f64; 3]);

struct TLink {
    name: &'static str,
    inertial: Option<TInertial>,
}

struct TJoint {
    name: &'static str,
    kind: &'static str,
    parent: usize,
    child: usize,
    xyz: [f64; 3],
    rpy: [f64; 3],
    axis: Option<[f64; 3]>,
}

/// A tree with every feature: a fixed joint mid-chain (rotated), a rigid side branch, a locked
/// revolute branch and a locked prismatic one, a continuous joint without `<axis>`, non-unit
/// axes, inertial rpy, a massless link, and a fixed end link.
fn feature_tree(rng: &mut Rng, general_axis: bool) -> (Vec<TLink>, Vec<TJoint>) {
    let j1_axis = if general_axis {
        [0.3, -0.2, 2.0]
    } else {
        [0.0, 0.0, 2.5]
    };
    let inertial = |rng: &mut Rng| {
        let m = rng.uniform(0.5, 3.0);
        let com = rng.vector(3, 0.2).try_into().unwrap();
        let r = rng.vector(3, 3.0).try_into().unwrap();
        // A box's principal moments: physical.
        let (a, b, c) = (
            rng.uniform(0.05, 0.4),
            rng.uniform(0.05, 0.4),
            rng.uniform(0.05, 0.4),
        );
        let i = [
            m * (b * b + c * c) / 12.0,
            m * (a * a + c * c) / 12.0,
            m * (a * a + b * b) / 12.0,
        ];
        Some((m, com, r, i))
    };
    let links = vec![
        TLink {
            name: "base",
            inertial: inertial(rng),
        },
        TLink {
            name: "l1",
            inertial: inertial(rng),
        },
        TLink {
            name: "l1b",
            inertial: inertial(rng),
        },
        TLink {
            name: "l2",
            inertial: inertial(rng),
        },
        TLink {
            name: "side",
            inertial: inertial(rng),
        },
        TLink {
            name: "lock_r",
            inertial: inertial(rng),
        },
        TLink {
            name: "lock_r2",
            inertial: inertial(rng),
        },
        TLink {
            name: "lock_p",
            inertial: inertial(rng),
        },
        TLink {
            name: "l3",
            inertial: inertial(rng),
        },
        TLink {
            name: "l4",
            inertial: None,
        },
        TLink {
            name: "l5",
            inertial: inertial(rng),
        },
    ];
    let v3 = |rng: &mut Rng, a: f64| -> [f64; 3] { rng.vector(3, a).try_into().unwrap() };
    let j = |name, kind, parent, child, xyz, rpy, axis| TJoint {
        name,
        kind,
        parent,
        child,
        xyz,
        rpy,
        axis,
    };
    let joints = vec![
        j(
            "j1",
            "revolute",
            0,
            1,
            v3(rng, 0.3),
            v3(rng, 3.0),
            Some(j1_axis),
        ),
        j("f1", "fixed", 1, 2, v3(rng, 0.3), v3(rng, 3.0), None),
        j(
            "j2",
            "prismatic",
            2,
            3,
            v3(rng, 0.3),
            v3(rng, 3.0),
            Some([0.0, 0.6, 0.8]),
        ),
        j("side", "fixed", 3, 4, v3(rng, 0.3), v3(rng, 3.0), None),
        j(
            "lock_r",
            "revolute",
            3,
            5,
            v3(rng, 0.3),
            v3(rng, 3.0),
            Some(v3(rng, 1.0)),
        ),
        j("lock_r2", "fixed", 5, 6, v3(rng, 0.3), v3(rng, 3.0), None),
        j(
            "lock_p",
            "prismatic",
            3,
            7,
            v3(rng, 0.3),
            v3(rng, 3.0),
            Some(v3(rng, 1.0)),
        ),
        j("j3", "continuous", 3, 8, v3(rng, 0.3), v3(rng, 3.0), None),
        j(
            "j4",
            "revolute",
            8,
            9,
            v3(rng, 0.3),
            [0.0; 3],
            Some([0.0, 0.0, 1.0]),
        ),
        j("end", "fixed", 9, 10, v3(rng, 0.3), v3(rng, 3.0), None),
    ];
    (links, joints)
}

/// The rotation from the principal axes to the inertial frame of every test link.
const EXTRA: [f64; 3] = [0.3, -0.4, 0.5];

fn v(x: [f64; 3]) -> String {
    format!("{:?} {:?} {:?}", x[0], x[1], x[2])
}

fn to_urdf(links: &[TLink], joints: &[TJoint]) -> String {
    let mut s = String::from("<?xml version=\"1.0\"?>\n<robot name=\"tree\">\n");
    for l in links {
        match l.inertial {
            None => s += &format!("  <link name=\"{}\"/>\n", l.name),
            Some((m, com, r, i)) => {
                // The tensor about the com in the inertial frame is diagonal; the URDF carries
                // it rotated by a second, random-looking rotation compensated in rpy, so the
                // off-diagonal entries are exercised too.
                let extra = rpy(EXTRA);
                let d = [[i[0], 0.0, 0.0], [0.0, i[1], 0.0], [0.0, 0.0, i[2]]];
                let t = mul(&extra, &mul(&d, &transpose(&extra)));
                s += &format!(
                    "  <link name=\"{}\">\n    <inertial>\n      <origin xyz=\"{}\" rpy=\"{}\"/>\n      <mass value=\"{m:?}\"/>\n      <inertia ixx=\"{:?}\" ixy=\"{:?}\" ixz=\"{:?}\" iyy=\"{:?}\" iyz=\"{:?}\" izz=\"{:?}\"/>\n    </inertial>\n  </link>\n",
                    l.name,
                    v(com),
                    v(r),
                    t[0][0],
                    t[0][1],
                    t[0][2],
                    t[1][1],
                    t[1][2],
                    t[2][2]
                );
            }
        }
    }
    for j in joints {
        s += &format!(
            "  <joint name=\"{}\" type=\"{}\">\n    <parent link=\"{}\"/>\n    <child link=\"{}\"/>\n    <origin xyz=\"{}\" rpy=\"{}\"/>\n",
            j.name,
            j.kind,
            links[j.parent].name,
            links[j.child].name,
            v(j.xyz),
            v(j.rpy)
        );
        if let Some(a) = j.axis {
            s += &format!("    <axis xyz=\"{}\"/>\n", v(a));
        }
        s += "  </joint>\n";
    }
    s + "</robot>\n"
}

/// World rotation and position of every link, with each joint at `value(joint)`.
fn poses(links: &[TLink], joints: &[TJoint], value: &dyn Fn(&str) -> f64) -> Vec<(M3, [f64; 3])> {
    let id: M3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut out = vec![(id, [0.0; 3]); links.len()];
    // Joints are listed parents first.
    for j in joints {
        let (rp, pp) = out[j.parent];
        let mut r = mul(&rp, &rpy(j.rpy));
        let o = apply(&rp, j.xyz);
        let mut p = [pp[0] + o[0], pp[1] + o[1], pp[2] + o[2]];
        let axis = j.axis.unwrap_or([1.0, 0.0, 0.0]);
        let q = value(j.name);
        match j.kind {
            "revolute" | "continuous" => r = mul(&r, &about(axis, q)),
            "prismatic" => {
                let n = axis.iter().map(|a| a * a).sum::<f64>().sqrt();
                let t = apply(&r, axis.map(|a| a / n * q));
                p = [p[0] + t[0], p[1] + t[1], p[2] + t[2]];
            }
            _ => {}
        }
        out[j.child] = (r, p);
    }
    out
}

/// Potential and kinetic energy of every link but the base, computed on the tree directly.
fn tree_energies(
    links: &[TLink],
    joints: &[TJoint],
    coordinates: &[&str],
    locks: &[(&str, f64)],
    q: &[f64],
    qd: &[f64],
) -> (f64, f64) {
    let at = |q: &[f64]| {
        let value = |name: &str| {
            if let Some(i) = coordinates.iter().position(|c| *c == name) {
                q[i]
            } else {
                locks.iter().find(|l| l.0 == name).map_or(0.0, |l| l.1)
            }
        };
        poses(links, joints, &value)
    };
    let h = 1e-5;
    let plus: Vec<f64> = q.iter().zip(qd).map(|(a, b)| a + h * b).collect();
    let minus: Vec<f64> = q.iter().zip(qd).map(|(a, b)| a - h * b).collect();
    let (now, ahead, behind) = (at(q), at(&plus), at(&minus));
    let (mut potential, mut kinetic) = (0.0, 0.0);
    for (k, l) in links.iter().enumerate().skip(1) {
        let Some((m, com, r, i)) = l.inertial else {
            continue;
        };
        let world = |(rot, p): &(M3, [f64; 3])| {
            let c = apply(rot, com);
            [p[0] + c[0], p[1] + c[1], p[2] + c[2]]
        };
        let c = world(&now[k]);
        potential += m * 9.81 * c[2];
        let (ca, cb) = (world(&ahead[k]), world(&behind[k]));
        let vel: Vec<f64> = (0..3).map(|x| (ca[x] - cb[x]) / (2.0 * h)).collect();
        let rdot: M3 = std::array::from_fn(|a| {
            std::array::from_fn(|b| (ahead[k].0[a][b] - behind[k].0[a][b]) / (2.0 * h))
        });
        let w = mul(&rdot, &transpose(&now[k].0));
        let omega = [w[2][1], w[0][2], w[1][0]];
        // The tensor is diagonal in the inertial frame turned by `EXTRA` (see `to_urdf`).
        let frame = mul(&now[k].0, &mul(&rpy(r), &rpy(EXTRA)));
        let body = apply(&transpose(&frame), omega);
        kinetic += 0.5 * m * vel.iter().map(|x| x * x).sum::<f64>()
            + 0.5 * (0..3).map(|x| i[x] * body[x] * body[x]).sum::<f64>();
    }
    (potential, kinetic)
}

#[test]
fn tree_conversion_matches_the_energies_of_the_whole_tree() {
    tree_check(false);
}

/// The same with a revolute chain joint about a general axis.
#[test]
fn tree_conversion_with_a_general_revolute_axis() {
    tree_check(true);
}

fn tree_check(general_axis: bool) {
    let coordinates = ["j1", "j2", "j3", "j4"];
    let locks = [("lock_r", 0.7), ("lock_p", -0.05)];
    for seed in 0..4u64 {
        let mut rng = Rng::new(0x7aee + seed);
        let (links, joints) = feature_tree(&mut rng, general_axis);
        let text = to_urdf(&links, &joints);
        let import = urdf::import(&text, "tree.urdf", &options(Some("l5"), &locks))
            .unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(import.joints, coordinates);
        assert_eq!(import.merged[0], ["l1", "l1b"]);
        assert_eq!(
            import.merged[1],
            ["l2", "side", "lock_r", "lock_r2", "lock_p"]
        );
        assert_eq!(import.merged[3], ["l4", "l5"]);
        assert!(
            import
                .notes
                .iter()
                .any(|n| n.contains("`j3` has no <axis>"))
        );
        assert!(
            import
                .notes
                .iter()
                .any(|n| n.contains("`l4` has no <inertial>"))
        );
        assert!(import.notes.iter().any(|n| n.contains("`j1`: the axis")));
        let derived = derive(&import.robot, Mode::Numeric);
        let mut worst = [0.0f64; 2];
        for _ in 0..10 {
            let q = rng.vector(4, 3.0);
            let qd = rng.vector(4, 2.0);
            let e = derived.evaluator.eval(&q, &qd, &[0.0; 4]);
            let (_, kinetic) = tree_energies(&links, &joints, &coordinates, &locks, &q, &qd);
            worst[0] = worst[0].max((e.kinetic_energy - kinetic).abs() / kinetic.abs().max(1e-3));
            // g = dP/dq by central differences of the tree's potential energy.
            let g: Vec<f64> = (0..4)
                .map(|i| {
                    let h = 1e-6;
                    let mut a = q.clone();
                    let mut b = q.clone();
                    a[i] += h;
                    b[i] -= h;
                    let pa = tree_energies(&links, &joints, &coordinates, &locks, &a, &qd).0;
                    let pb = tree_energies(&links, &joints, &coordinates, &locks, &b, &qd).0;
                    (pa - pb) / (2.0 * h)
                })
                .collect();
            worst[1] = worst[1].max(rel_err(&e.gravity, &g));
        }
        println!("tree seed {seed}: K {:.1e}, g {:.1e}", worst[0], worst[1]);
        assert!(worst[0] < 1e-8, "kinetic energy differs by {:e}", worst[0]);
        assert!(worst[1] < 1e-7, "gravity differs by {:e}", worst[1]);
    }
}

/// A three-link arm for the quirk tests: `{J2}` is replaced by the second joint's text.
const ARM: &str = r#"<?xml version="1.0"?>
<robot name="arm">
  <link name="base"/>
  <link name="a">
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.005"/>
    </inertial>
  </link>
  <link name="b">
    <inertial>
      <origin xyz="0.2 0.05 0" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.008"/>
    </inertial>
  </link>
  <joint name="j1" type="revolute">
    <parent link="base"/>
    <child link="a"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  {J2}
</robot>
"#;

const J2: &str = r#"<joint name="j2" type="revolute">
    <parent link="a"/>
    <child link="b"/>
    <origin xyz="0 0 0.2" rpy="0.1 0.2 0.3"/>
    <axis xyz="1 0 0"/>
  </joint>"#;

fn arm(j2: &str) -> String {
    ARM.replace("{J2}", j2)
}

fn arm_with(from: &str, to: &str) -> String {
    assert!(ARM.contains(from) || J2.contains(from), "{from}");
    arm(J2).replace(from, to)
}

fn none() -> LoadOptions {
    LoadOptions::default()
}

#[test]
fn documented_defaults() {
    let reference = ok(&arm(J2), &none());
    assert_eq!(reference.dof(), 2);
    assert_eq!(reference.name, "arm");
    assert_eq!(
        reference.gravity,
        [0.0, 0.0, -9.81].map(robot::Quantity::Number)
    );
    // A missing <axis> is URDF's x axis.
    let no_axis = ok(&arm_with("<axis xyz=\"1 0 0\"/>", ""), &none());
    assert_eq!(no_axis, reference);
    // A non-unit axis is normalised.
    let long = ok(
        &arm_with("<axis xyz=\"1 0 0\"/>", "<axis xyz=\"2.5 0 0\"/>"),
        &none(),
    );
    assert_eq!(long, reference);
    // Continuous is revolute.
    let continuous = ok(
        &arm_with(
            "type=\"revolute\">\n    <parent link=\"a\"/>",
            "type=\"continuous\">\n    <parent link=\"a\"/>",
        ),
        &none(),
    );
    assert_eq!(continuous, reference);
    // A missing <inertial> is a massless link (allowed); the first link then carries nothing.
    let text = arm(J2).replace(
        "<inertial>\n      <origin xyz=\"0 0 0.1\" rpy=\"0 0 0\"/>\n      <mass value=\"1.5\"/>\n      <inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.005\"/>\n    </inertial>",
        "",
    );
    let massless = urdf::import(&text, "t.urdf", &none()).unwrap();
    assert_eq!(massless.robot.links[0].mass, robot::Quantity::Number(0.0));
    assert!(
        massless
            .notes
            .iter()
            .any(|n| n.contains("link `a` has no <inertial>: it is massless"))
    );
    // Inertial rpy rotates the tensor into the link frame.
    let rotated = ok(
        &arm_with(
            "<origin xyz=\"0.2 0.05 0\" rpy=\"0 0 0\"/>\n      <mass value=\"1\"/>\n      <inertia ixx=\"0.004\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\"",
            "<origin xyz=\"0.2 0.05 0\" rpy=\"0 0 1.5707963267948966\"/>\n      <mass value=\"1\"/>\n      <inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.004\"",
        ),
        &none(),
    );
    assert_same_dynamics(&rotated, &reference, 1e-12, "inertial rpy");
    // A fixed joint on the chain is composed into the next joint's origin.
    let split = arm(&J2.replace(
        "<parent link=\"a\"/>",
        "<parent link=\"mid\"/>",
    ))
    .replace(
        "{J2}",
        "",
    )
    .replace(
        "</robot>",
        "<link name=\"mid\"/>\n<joint name=\"f\" type=\"fixed\"><parent link=\"a\"/><child link=\"mid\"/><origin xyz=\"0 0 0.1\" rpy=\"0 0 0.4\"/></joint>\n</robot>",
    )
    .replace("<origin xyz=\"0 0 0.2\" rpy=\"0.1 0.2 0.3\"/>", "<origin xyz=\"0 0 0.1\" rpy=\"0.1 0.2 -0.1\"/>");
    // Rz(0.4) · Rz(-0.1) Ry(0.2) Rx(0.1) = Rz(0.3) Ry(0.2) Rx(0.1); the offsets add along z.
    let split = ok(&split, &none());
    assert_same_dynamics(&split, &reference, 1e-12, "fixed joint on the chain");
}

#[test]
fn locked_joints_move_their_subtrees() {
    // Locking a finger at 0.03 equals fixed fingers placed 0.03 apart from the hand's centre.
    let text = std::fs::read_to_string(bundled_urdf("panda")).unwrap();
    let locked = ok(&text, &options(None, &[("panda_finger_joint1", 0.03)]));
    let fixed = text
        .replace(
            "<joint name=\"panda_finger_joint1\" type=\"prismatic\">",
            "<joint name=\"panda_finger_joint1\" type=\"fixed\">",
        )
        .replace(
            "<joint name=\"panda_finger_joint2\" type=\"prismatic\">",
            "<joint name=\"panda_finger_joint2\" type=\"fixed\">",
        )
        .replacen(
            "<origin rpy=\"0 0 0\" xyz=\"0 0 0.0584\"/>",
            "<origin rpy=\"0 0 0\" xyz=\"0 0.03 0.0584\"/>",
            1,
        )
        .replacen(
            "<origin rpy=\"0 0 0\" xyz=\"0 0 0.0584\"/>",
            "<origin rpy=\"0 0 0\" xyz=\"0 -0.03 0.0584\"/>",
            1,
        );
    let fixed = ok(&fixed, &none());
    assert_same_dynamics(&locked, &fixed, 1e-12, "panda fingers locked at 0.03");
    let closed = ok(&text, &none());
    assert!(
        compare(&locked, &closed, 5)[0] > 1e-9,
        "the lock value matters"
    );
    // A revolute joint locked at 0.5 equals a fixed joint turned by 0.5 about its axis.
    let tip = options(Some("a"), &[("j2", 0.5)]);
    let locked = ok(&arm(J2), &tip);
    let direct = ARM
        .replace(
            "{J2}",
            r#"<link name="mid"/>
  <joint name="o" type="fixed"><parent link="a"/><child link="mid"/><origin xyz="0 0 0.2" rpy="0.1 0.2 0.3"/></joint>
  <joint name="j2" type="fixed"><parent link="mid"/><child link="b"/><origin xyz="0 0 0" rpy="0.5 0 0"/></joint>"#,
        );
    let direct = ok(&direct, &options(Some("a"), &[]));
    assert_eq!(locked.dof(), 1);
    let l = |r: &Robot| {
        let i = r.links[0].inertia.matrix();
        let mut v: Vec<f64> = r.links[0].com.iter().map(|q| q.eval(&[])).collect();
        v.push(r.links[0].mass.eval(&[]));
        v.extend(i.iter().flatten().map(|q| q.eval(&[])));
        v
    };
    let (a, b) = (l(&locked), l(&direct));
    assert!(rel_err(&a, &b) < 1e-14, "{a:?} vs {b:?}");
}

#[test]
fn malformed_numbers_are_refused_with_their_line() {
    let cases: [(&str, &str, &str); 8] = [
        (
            "xyz=\"0 0 0.2\"",
            "xyz=\"0 0 abc 1\"",
            "joint `j2`: <origin> xyz=\"0 0 abc 1\": `abc` is not a number",
        ),
        (
            "rpy=\"0.1 0.2 0.3\"",
            "rpy=\"0.1 0.2\"",
            "joint `j2`: <origin> rpy=\"0.1 0.2\" has 2 numbers; it needs 3",
        ),
        (
            "<axis xyz=\"1 0 0\"/>",
            "<axis xyz=\"1 0 0 0\"/>",
            "joint `j2`: <axis> xyz=\"1 0 0 0\" has 4 numbers; it needs 3",
        ),
        (
            "<mass value=\"1\"/>",
            "<mass value=\"1kg\"/>",
            "link `b`: <mass> value=\"1kg\": `1kg` is not a number",
        ),
        (
            "<mass value=\"1\"/>",
            "<mass value=\"nan\"/>",
            "link `b`: <mass> value=\"nan\": `nan` is not a finite number",
        ),
        (
            "ixx=\"0.004\"",
            "ixx=\"0,004\"",
            "link `b`: <inertia> ixx=\"0,004\": `0,004` is not a number",
        ),
        (
            "<origin xyz=\"0.2 0.05 0\"",
            "<origin xyz=\"0.2 0 inf\"",
            "link `b`: <origin> xyz=\"0.2 0 inf\": `inf` is not a finite number",
        ),
        (
            "ixx=\"0.004\" ",
            "",
            "link `b`: <inertia> has no `ixx` attribute",
        ),
    ];
    for (from, to, message) in cases {
        let text = arm_with(from, to);
        let line = text
            .lines()
            .position(|l| {
                if to.is_empty() {
                    l.contains("<inertia ixy")
                } else {
                    l.contains(to.trim())
                }
            })
            .map(|i| i + 1)
            .expect("the changed line");
        let e = err(&text, &none());
        assert!(e.contains(message), "expected `{message}` in\n{e}");
        assert!(
            e.starts_with(&format!("test.urdf:{line}:")),
            "line {line} in\n{e}"
        );
        assert!(e.contains("help:"), "{e}");
    }
}

#[test]
fn structural_errors_name_the_joint_or_link() {
    let cases: Vec<(String, LoadOptions, &str)> = vec![
        (
            arm_with("<child link=\"b\"/>", "<child link=\"c\"/>"),
            none(),
            "joint `j2` names the child link `c`, which is not defined",
        ),
        (
            arm_with("<parent link=\"a\"/>\n    <child link=\"b\"/>", "<parent link=\"q\"/>\n    <child link=\"b\"/>"),
            none(),
            "joint `j2` names the parent link `q`, which is not defined",
        ),
        (
            arm_with("<parent link=\"a\"/>\n    <child link=\"b\"/>", "<parent link=\"base\"/>\n    <child link=\"a\"/>"),
            none(),
            "`a` is the child of two joints, `j1` and `j2`: the links form a loop",
        ),
        (
            arm(J2).replace("</robot>", "<link name=\"c\"/><link name=\"d\"/><joint name=\"x\" type=\"fixed\"><parent link=\"c\"/><child link=\"d\"/></joint><joint name=\"y\" type=\"fixed\"><parent link=\"d\"/><child link=\"c\"/></joint></robot>"),
            none(),
            "the joints form a loop through links `c`, `d`",
        ),
        (
            arm(J2).replace("</robot>", "<link name=\"extra\"/></robot>"),
            none(),
            "several root links (links that are no joint's child): `base`, `extra`",
        ),
        (
            arm_with("<mass value=\"1\"/>", "<mass value=\"-1\"/>"),
            none(),
            "link `b` has a negative mass (-1)",
        ),
        (
            arm_with("ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.008\"", "ixy=\"0.05\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.008\""),
            none(),
            "link `b`: the inertia tensor is not positive semi-definite",
        ),
        (
            arm_with("ixx=\"0.004\"", "ixx=\"0.05\""),
            none(),
            "link `b`: the principal moments",
        ),
        (
            arm_with("<axis xyz=\"1 0 0\"/>", "<axis xyz=\"0 0 0\"/>"),
            none(),
            "joint `j2`: the axis has length zero",
        ),
        (
            arm_with("<axis xyz=\"1 0 0\"/>", "<axis xyz=\"1 0 0\"/><mimic joint=\"j1\"/>"),
            none(),
            "joint `j2` on the chain mimics joint `j1`: mimic joints are not supported yet",
        ),
        (arm(J2), options(None, &[("j9", 0.0)]), "--lock names joint `j9`, which `arm` does not have"),
        (arm(J2), options(Some("nowhere"), &[]), "the tip `nowhere` (--tip) is not a link of `arm`"),
        (arm(J2), options(Some("base"), &[]), "no movable joint between the root `base` and the tip `base`"),
        (
            arm_with("type=\"revolute\">\n    <parent link=\"a\"/>", "type=\"floating\">\n    <parent link=\"a\"/>"),
            none(),
            "joint `j2`: joint type `floating` has more than one degree of freedom",
        ),
        (
            arm_with("type=\"revolute\">\n    <parent link=\"a\"/>", "type=\"hinge\">\n    <parent link=\"a\"/>"),
            none(),
            "joint `j2`: unknown joint type `hinge`",
        ),
        (
            arm(J2).replace("<mass value=\"1.5\"/>", "<mass value=\"0\"/>").replace("<mass value=\"1\"/>", "<mass value=\"0\"/>"),
            none(),
            "has total mass 0: it must be positive",
        ),
        (
            arm(J2).replace("<robot name=\"arm\">", "<robot name=\"arm\"><link name=\"a\"/>"),
            none(),
            "a second link named `a`",
        ),
        (arm(J2).replace("</robot>", "</robt>"), none(), "not well-formed XML"),
    ];
    for (text, opts, message) in cases {
        let e = err(&text, &opts);
        assert!(e.contains(message), "expected `{message}` in\n{e}");
        assert!(e.starts_with("test.urdf"), "{e}");
        assert!(e.contains("help:") || message.contains("XML"), "{e}");
    }
    // A branching tree without a tip lists its leaves.
    let branching = arm(J2).replace(
        "</robot>",
        "<link name=\"c\"><inertial><mass value=\"1\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial></link><joint name=\"j3\" type=\"prismatic\"><parent link=\"a\"/><child link=\"c\"/><axis xyz=\"0 0 1\"/></joint></robot>",
    );
    let e = err(&branching, &none());
    assert!(
        e.contains("branches at link `a`") && e.contains("`b`, `c`"),
        "{e}"
    );
    assert!(e.contains("--tip"), "{e}");
    assert_eq!(ok(&branching, &options(Some("c"), &[])).dof(), 2);
}

#[test]
fn file_format_is_chosen_by_extension_or_content() {
    let dir = tempdir();
    let plain = dir.join("arm.xml");
    std::fs::write(&plain, arm(J2)).unwrap();
    assert_eq!(robot::load(&plain).unwrap().dof(), 2);
    let yaml = robots_dir().join("planar_rr.yaml");
    let e = robot::load_with(&yaml, &options(Some("x"), &[])).unwrap_err();
    assert!(
        e.to_string().contains("apply to URDF descriptions only"),
        "{e}"
    );
    let other = dir.join("notes.txt");
    std::fs::write(&other, "hello").unwrap();
    assert!(
        robot::load(&other)
            .unwrap_err()
            .to_string()
            .contains("unknown description format")
    );
}

// ----- the command line -----

fn tempdir() -> dynsym_tests::Scratch {
    dynsym_tests::scratch("urdf")
}

#[test]
fn cli_convert_writes_yaml_and_leaves_nothing_on_error() {
    let dir = tempdir();
    let out = dir.join("panda.yaml");
    Command::cargo_bin("dynsym")
        .unwrap()
        .args(["convert"])
        .arg(bundled_urdf("panda"))
        .arg("-o")
        .arg(&out)
        .args(["--lock", "panda_finger_joint1=0.01"])
        .assert()
        .success()
        .stdout("");
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("panda_finger_joint1 = 0.01,"), "{text}");
    assert!(text.contains("panda_finger_joint2 = 0.01."), "{text}");
    let robot = robot::load(&out).unwrap();
    assert_eq!(robot.dof(), 7);
    // An error: no output file, no temporary file left.
    let bad = dir.join("bad.urdf");
    std::fs::write(&bad, arm_with("xyz=\"0 0 0.2\"", "xyz=\"0 0 abc 1\"")).unwrap();
    let target = dir.join("bad.yaml");
    let stderr = Command::cargo_bin("dynsym")
        .unwrap()
        .arg("convert")
        .arg(&bad)
        .arg("-o")
        .arg(&target)
        .assert()
        .failure()
        .stdout("")
        .get_output()
        .stderr
        .clone();
    let stderr = String::from_utf8(stderr).unwrap();
    assert!(
        stderr.contains("bad.urdf:") && stderr.contains("`abc` is not a number"),
        "{stderr}"
    );
    assert!(!target.exists());
    let left: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left.len(), 2, "{left:?}");
    // An existing output stays as it was when the conversion fails.
    std::fs::write(&target, "old").unwrap();
    Command::cargo_bin("dynsym")
        .unwrap()
        .arg("convert")
        .arg(&bad)
        .arg("-o")
        .arg(&target)
        .assert()
        .failure();
    assert_eq!(std::fs::read_to_string(&target).unwrap(), "old");
}

#[test]
fn cli_derive_and_eval_take_tip_and_locks() {
    let out = Command::cargo_bin("dynsym")
        .unwrap()
        .args(["derive", "--numeric", "--counts"])
        .arg(bundled_urdf("ur5"))
        .args(["--tip", "forearm_link"])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let out = String::from_utf8(out).unwrap();
    assert!(out.contains("robot ur5: 3 joints"), "{out}");
    let out = Command::cargo_bin("dynsym")
        .unwrap()
        .args(["eval", "--q", "0.1,0.2"])
        .arg(bundled_urdf("ur5"))
        .args(["--tip", "upper_arm_link"])
        .assert()
        .success()
        .get_output()
        .stdout
        .clone();
    let json: serde_json::Value = serde_json::from_slice(&out).unwrap();
    assert_eq!(json["dof"], 2);
    let out = Command::cargo_bin("dynsym")
        .unwrap()
        .args(["derive", "--counts"])
        .arg(bundled_urdf("ur5"))
        .args(["--lock", "elbow_joint"])
        .assert()
        .failure()
        .get_output()
        .stderr
        .clone();
    assert!(
        String::from_utf8(out)
            .unwrap()
            .contains("is not JOINT=VALUE")
    );
}

// ----- issue 8: hardening and real-world URDFs -----

/// The arm with the first `<axis>` (j1's, `0 0 1`) replaced.
fn arm_with_axis1(axis: &str) -> String {
    arm(J2).replace("<axis xyz=\"0 0 1\"/>", &format!("<axis xyz=\"{axis}\"/>"))
}

#[test]
fn huge_and_tiny_axes_normalise_to_their_direction() {
    // Row 3: 1e200 squared overflows; scaled by the largest component first it is `1 1 0`.
    let reference = ok(&arm_with_axis1("1 1 0"), &none());
    for axis in [
        "1e200 1e200 0",
        "1e-200 1e-200 0",
        "3e300 3e300 0",
        "-1e308 -1e308 0",
    ] {
        let robot = ok(&arm_with_axis1(axis), &none());
        let sign = if axis.starts_with('-') { -1.0 } else { 1.0 };
        let JointFrame::Origin { axis: got, .. } = &robot.links[0].joint.frame else {
            panic!("an origin frame")
        };
        let expected = sign * (1.0 / 2.0f64.sqrt());
        assert_eq!(got[0], robot::Quantity::Number(expected), "{axis}");
        assert_eq!(got[1], robot::Quantity::Number(expected), "{axis}");
        if sign > 0.0 {
            assert_eq!(robot, reference, "{axis}");
        }
        let d = derive(&robot, Mode::Numeric)
            .evaluator
            .eval(&[0.3, 0.4], &[0.0; 2], &[0.0; 2]);
        assert!(
            d.mass_matrix[0][0] > 0.01,
            "{axis}: D = {:?}",
            d.mass_matrix
        );
    }
    // Zero, or so small that no direction is left (subnormal): a located error.
    for axis in ["0 0 0", "4e-320 0 0", "0 -5e-324 0"] {
        let text = arm_with_axis1(axis);
        let e = err(&text, &none());
        let line = text
            .lines()
            .position(|l| l.contains(&format!("xyz=\"{axis}\"")))
            .unwrap()
            + 1;
        assert!(e.starts_with(&format!("test.urdf:{line}:")), "{e}");
        assert!(e.contains("joint `j1`: the axis has length zero"), "{e}");
    }
}

#[test]
fn deep_nesting_is_refused_before_any_parser() {
    // Row 4: 20,000 nested elements (urdf-rs overflowed its stack on them), inside <robot> in
    // an element dynsym ignores, and around it; also 1,000,000.
    for (levels, inside) in [(20_000, true), (20_000, false), (1_000_000, true)] {
        let deep = format!(
            "{}{}",
            "<gazebo>".repeat(levels),
            "</gazebo>".repeat(levels)
        );
        let text = if inside {
            arm(J2).replace("</robot>", &format!("{deep}\n</robot>"))
        } else {
            format!("<a>{}</a>", deep)
        };
        let e = err(&text, &none());
        assert!(e.contains("elements nest more than 64 levels deep"), "{e}");
        let line = if inside { text.lines().count() - 1 } else { 1 };
        assert!(e.starts_with(&format!("test.urdf:{line}:")), "{e}");
    }
    // 64 levels are fine (comments, CDATA, quoted `>` and self-closing tags do not count).
    let nested = format!(
        "{}<x a=\">\"/><!-- <y> --><![CDATA[<z>]]>{}",
        "<gazebo>".repeat(62),
        "</gazebo>".repeat(62)
    );
    ok(
        &arm(J2).replace("</robot>", &format!("{nested}</robot>")),
        &none(),
    );
}

#[test]
fn elements_the_dynamics_do_not_read_never_fail_a_load() {
    // Row 14: each would have failed urdf-rs (`custom: invalid float literal`, `missing field
    // filename`); none of them is read.
    let reference = ok(&arm(J2), &none());
    let extras = [
        "<limit effort=\"abc\" velocity=\"1\"/>",
        "<limit lower=\"1\" upper=\"-1\" effort=\"-3\"/>",
        "<dynamics damping=\"x\"/>",
        "<safety_controller k_velocity=\"?\"/>",
        "<calibration rising=\"nan\"/>",
        "<visual><geometry><mesh/></geometry></visual>",
        "<collision><geometry><box size=\"0.1 abc\"/></geometry></collision>",
        "<unknown><deeper x=\"1e999\"/></unknown>",
    ];
    for extra in extras {
        let in_joint = arm(J2).replace(
            "<axis xyz=\"1 0 0\"/>",
            &format!("<axis xyz=\"1 0 0\"/>{extra}"),
        );
        assert_eq!(ok(&in_joint, &none()), reference, "in a joint: {extra}");
        let in_link = arm(J2).replace(
            "<link name=\"base\"/>",
            &format!("<link name=\"base\">{extra}</link>"),
        );
        assert_eq!(ok(&in_link, &none()), reference, "in a link: {extra}");
    }
    let top = arm(J2).replace(
        "</robot>",
        "<material name=\"m\"><color rgba=\"grey\"/></material><transmission name=\"t\"><joint name=\"none\"/></transmission><gazebo reference=\"a\"><plugin filename=\"\"/></gazebo></robot>",
    );
    assert_eq!(ok(&top, &none()), reference);
    // What the dynamics do read is checked by our pass, with line, column and element.
    let text = arm_with("<mass value=\"1\"/>", "<mass value=\"1 kg\"/>");
    let e = err(&text, &none());
    let line = text.lines().position(|l| l.contains("1 kg")).unwrap() + 1;
    assert!(
        e.starts_with(&format!("test.urdf:{line}:"))
            && e.contains("link `b`: <mass> value=\"1 kg\"")
            && e.contains("`kg` is not a number"),
        "{e}"
    );
}

#[test]
fn locked_joints_are_not_movable_when_the_chain_is_found() {
    // Row 15: the Panda without its <dynsym tip>, both fingers locked, no --tip.
    let text = std::fs::read_to_string(bundled_urdf("panda")).unwrap();
    let without = text.replace("<dynsym tip=\"panda_link8\"/>", "");
    let fingers = [("panda_finger_joint1", 0.02), ("panda_finger_joint2", 0.02)];
    let import = urdf::import(&without, "panda.urdf", &options(None, &fingers)).unwrap();
    assert_eq!(import.robot.dof(), 7);
    assert_eq!(import.joints.last().unwrap(), "panda_joint7");
    let last = import.merged.last().unwrap();
    for link in [
        "panda_hand",
        "panda_leftfinger",
        "panda_rightfinger",
        "panda_hand_tcp",
    ] {
        assert!(last.contains(&link.to_owned()), "{last:?}");
    }
    // The same dynamics as the chain to the hand, named explicitly.
    let to_hand = ok(&without, &options(Some("panda_hand"), &fingers));
    assert_same_dynamics(&import.robot, &to_hand, 1e-12, "panda, fingers locked");
    // Locking the mimicked finger locks its mimic too.
    let one = ok(&without, &options(None, &fingers[..1]));
    assert_same_dynamics(&one, &to_hand, 1e-12, "panda, finger 1 locked");
    // A locked joint on the path is rigid at its value, never a coordinate.
    let locked_j2 = urdf::import(&arm(J2), "test.urdf", &options(None, &[("j2", 0.1)])).unwrap();
    assert_eq!(locked_j2.joints, ["j1"]);
    assert_eq!(locked_j2.locked, [("j2".to_owned(), 0.1)]);
    let tip_b = ok(&arm(J2), &options(Some("b"), &[("j2", 0.1)]));
    assert_eq!(tip_b, locked_j2.robot);
}

const BASE_FLAW: &str = r#"<link name="base">
    <inertial>
      <mass value="0.001"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="3e-6"/>
    </inertial>
  </link>"#;

#[test]
fn inertia_is_checked_on_moving_bodies_with_a_published_file_tolerance() {
    // Row 16. The base's links play no part: a flawed base (principal moments 0, 0, 3e-6 and a
    // tensor that is not positive semi-definite) loads.
    let reference = ok(&arm(J2), &none());
    let base = arm(J2).replace("<link name=\"base\"/>", BASE_FLAW);
    assert_eq!(ok(&base, &none()), reference);
    let not_psd = base.replace("ixx=\"0\" ixy=\"0\"", "ixx=\"1e-6\" ixy=\"5e-6\"");
    assert_eq!(ok(&not_psd, &none()), reference);
    // Rounding-level flaws of moving links pass: the triangle inequality broken by 1e-9
    // relative, a principal moment of -2.2e-22.
    let rounding = arm(J2)
        .replace(
            "ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.005\"",
            "ixx=\"0.001\" ixy=\"0\" ixz=\"0\" iyy=\"0.001\" iyz=\"0\" izz=\"0.002000000002\"",
        )
        .replace("ixx=\"0.004\"", "ixx=\"-2.2e-22\"")
        .replace(
            "iyy=\"0.01\" iyz=\"0\" izz=\"0.008\"",
            "iyy=\"3e-6\" iyz=\"0\" izz=\"3e-6\"",
        );
    let (robot, warnings) = import_warnings(&rounding, &none()).unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
    assert_eq!(robot.dof(), 2);
    // A point mass whose tensor is rounding noise (principal moments -5.4e-20, -5.4e-20, 0).
    let point = arm_with(
        "ixx=\"0.004\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.008\"",
        "ixx=\"-5.42101e-20\" ixy=\"0\" ixz=\"0\" iyy=\"-5.42101e-20\" iyz=\"0\" izz=\"0\"",
    );
    assert_eq!(ok(&point, &none()).dof(), 2);
    // ... but not a real flaw of a light body.
    let light = point
        .replace("-5.42101e-20", "-1e-9")
        .replace("<mass value=\"1\"/>", "<mass value=\"0.001\"/>");
    assert!(err(&light, &none()).contains("not positive semi-definite"));
    // Beyond the tolerance on a moving link: refused at its <inertial>, the help naming the
    // opt-out; with it, loaded with one warning at the same place.
    let published = arm_with(
        "ixx=\"0.004\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.008\"",
        "ixx=\"6.617816e-4\" ixy=\"0\" ixz=\"0\" iyy=\"6.793633e-4\" iyz=\"0\" izz=\"6.565310e-3\"",
    );
    let line = published
        .lines()
        .position(|l| l.contains("6.617816e-4"))
        .unwrap(); // <inertial> is 3 lines up
    let e = err(&published, &none());
    assert!(e.starts_with(&format!("test.urdf:{}:", line - 2)), "{e}");
    assert!(
        e.contains("link `b`: the principal moments") && e.contains("triangle inequality"),
        "{e}"
    );
    assert!(
        e.contains("--lenient-inertia") && e.contains("lenient_inertia"),
        "{e}"
    );
    let lenient = LoadOptions {
        lenient_inertia: true,
        ..none()
    };
    let (robot, warnings) = import_warnings(&published, &lenient).unwrap();
    assert_eq!(robot.dof(), 2);
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert_eq!(warnings[0].line as usize, line - 2);
    assert!(warnings[0].message.contains("link `b`"), "{}", warnings[0]);
    // A flawed link merged into a consistent body is checked as the body.
    let merged = published.replace("<mass value=\"1\"/>", "<mass value=\"0.1\"/>").replace(
        "</robot>",
        "<link name=\"cap\"><inertial><origin xyz=\"0.25 0.05 0\"/><mass value=\"1\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial></link><joint name=\"cap\" type=\"fixed\"><parent link=\"b\"/><child link=\"cap\"/></joint></robot>",
    );
    assert_eq!(ok(&merged, &none()).dof(), 2);
    // ... and a merged body that breaks it names the body and its worst link.
    let merged_bad = published.replace(
        "</robot>",
        "<link name=\"tag\"><inertial><mass value=\"0.001\"/><inertia ixx=\"1e-9\" ixy=\"0\" ixz=\"0\" iyy=\"1e-9\" iyz=\"0\" izz=\"1e-9\"/></inertial></link><joint name=\"tag\" type=\"fixed\"><parent link=\"b\"/><child link=\"tag\"/></joint></robot>",
    );
    let e = err(&merged_bad, &none());
    assert!(
        e.contains("the body moved by joint `j2` (links `b`, `tag` merged; `b` first in doubt)"),
        "{e}"
    );
    // A negative mass is never waived.
    let negative = arm_with("<mass value=\"1\"/>", "<mass value=\"-1\"/>");
    assert!(import_warnings(&negative, &lenient).is_err());
}

fn import_warnings(
    text: &str,
    opts: &LoadOptions,
) -> Result<(Robot, Vec<robot::Diagnostic>), robot::Error> {
    urdf::import(text, "test.urdf", opts).map(|i| (i.robot, i.warnings))
}

#[test]
fn locks_are_given_once_and_finite_and_the_xml_version_is_checked() {
    // Row 17.
    let e = err(&arm(J2), &options(Some("a"), &[("j2", 1.0), ("j2", 1.0)]));
    assert!(e.contains("--lock names joint `j2` twice"), "{e}");
    assert!(e.contains("help:"), "{e}");
    for v in [1e308, -1e7, f64::INFINITY, f64::NAN] {
        let e = err(&arm(J2), &options(Some("a"), &[("j2", v)]));
        assert!(
            e.contains("the value of joint `j2`") && e.contains("1e6"),
            "{v}: {e}"
        );
    }
    ok(&arm(J2), &options(Some("a"), &[("j2", 1e6)]));
    let in_file = |locks: &str| {
        arm(J2).replace(
            "<robot name=\"arm\">",
            &format!("<robot name=\"arm\">\n<dynsym tip=\"a\">{locks}</dynsym>"),
        )
    };
    let e = err(
        &in_file("<lock joint=\"j2\" value=\"1\"/><lock joint=\"j2\" value=\"2\"/>"),
        &none(),
    );
    assert!(
        e.starts_with("test.urdf:3:") && e.contains("locks joint `j2` twice"),
        "{e}"
    );
    let e = err(&in_file("<lock joint=\"j2\" value=\"1e308\"/>"), &none());
    assert!(
        e.starts_with("test.urdf:3:") && e.contains("exceeds 1e6 in magnitude"),
        "{e}"
    );
    // The command line overrides the file (no duplicate).
    let both = in_file("<lock joint=\"j2\" value=\"1\"/>");
    let import = urdf::import(&both, "test.urdf", &options(None, &[("j2", 0.5)])).unwrap();
    assert_eq!(import.locked, [("j2".to_owned(), 0.5)]);
    // XML 1.0 and 1.1 only, located at the version's value.
    for version in ["1e308", "2.0", "1", ""] {
        let text = arm(J2).replace("version=\"1.0\"", &format!("version=\"{version}\""));
        let e = err(&text, &none());
        assert!(
            e.starts_with("test.urdf:1:16:") && e.contains(&format!("version is `{version}`")),
            "{e}"
        );
    }
    ok(
        &arm(J2).replace("version=\"1.0\"", "version='1.1'"),
        &none(),
    );
    ok(&arm(J2).replace("<?xml version=\"1.0\"?>", ""), &none());
}

#[test]
fn dynamics_numbers_beyond_max_magnitude_are_refused() {
    assert_eq!(robot::MAX_MAGNITUDE, 1e12);
    // Lengths and angles have the tighter bounds MAX_LENGTH and MAX_ANGLE.
    assert_eq!((robot::MAX_LENGTH, robot::MAX_ANGLE), (1e3, 1e3));
    let cases = [
        (
            "<origin xyz=\"0 0 0.3\" rpy=\"0 0 0\"/>",
            "<origin xyz=\"0 0 3e3\" rpy=\"0 0 0\"/>",
            "joint `j1`: <origin> xyz",
            "1e3",
        ),
        (
            "<origin xyz=\"0 0 0.3\" rpy=\"0 0 0\"/>",
            "<origin xyz=\"0 0 0.3\" rpy=\"0 -1e13 0\"/>",
            "joint `j1`: <origin> rpy",
            "1e3",
        ),
        (
            "<mass value=\"1\"/>",
            "<mass value=\"1e13\"/>",
            "link `b`: <mass> value",
            "1e12",
        ),
        (
            "ixx=\"0.004\"",
            "ixx=\"2e12\"",
            "link `b`: <inertia> ixx",
            "1e12",
        ),
        (
            "<origin xyz=\"0.2 0.05 0\" rpy=\"0 0 0\"/>",
            "<origin xyz=\"1e200 0.05 0\" rpy=\"0 0 0\"/>",
            "link `b`: <origin> xyz",
            "1e3",
        ),
    ];
    for (from, to, what, bound) in cases {
        let text = arm_with(from, to);
        let e = err(&text, &none());
        let line = text.lines().position(|l| l.contains(to)).unwrap() + 1;
        assert!(e.starts_with(&format!("test.urdf:{line}:")), "{e}");
        assert!(
            e.contains(what) && e.contains(&format!("exceeds {bound} in magnitude")),
            "{what}: {e}"
        );
    }
    ok(
        &arm_with("<mass value=\"1\"/>", "<mass value=\"1e12\"/>"),
        &none(),
    );
    ok(
        &arm_with(
            "<origin xyz=\"0 0 0.3\" rpy=\"0 0 0\"/>",
            "<origin xyz=\"0 0 1e3\" rpy=\"0 0 0\"/>",
        ),
        &none(),
    );
}

#[test]
fn quaternion_origins_of_urdf_1_1() {
    let (s, c) = 0.15f64.sin_cos();
    let rpy = arm(J2).replace(
        "<origin xyz=\"0 0 0.3\" rpy=\"0 0 0\"/>",
        "<origin xyz=\"0 0 0.3\" rpy=\"0 0 0.3\"/>",
    );
    let quat = arm(J2)
        .replace(
            "<robot name=\"arm\">",
            "<robot name=\"arm\" version=\"1.1\">",
        )
        .replace(
            "<origin xyz=\"0 0 0.3\" rpy=\"0 0 0\"/>",
            &format!("<origin xyz=\"0 0 0.3\" quat_xyzw=\"0 0 {s} {c}\"/>"),
        );
    assert_same_dynamics(&ok(&quat, &none()), &ok(&rpy, &none()), 1e-14, "quat_xyzw");
    // Before 1.1 it is ignored (as urdfdom does); both at once, or a zero quaternion, is an error.
    let old = quat.replace(" version=\"1.1\"", "");
    assert_eq!(ok(&old, &none()), ok(&arm(J2), &none()));
    let e = err(
        &quat.replace("quat_xyzw=", "rpy=\"0 0 0\" quat_xyzw="),
        &none(),
    );
    assert!(e.contains("both rpy and quat_xyzw"), "{e}");
    let e = err(&quat.replace(&format!("0 0 {s} {c}"), "0 0 0 0"), &none());
    assert!(e.contains("quat_xyzw is zero"), "{e}");
}

/// The quirk files: name, whether it loads (with `--lenient-inertia`, warnings expected), and
/// a piece of the error or warning.
const QUIRKS: [(&str, bool, bool, &str); 8] = [
    ("non_dynamics_elements", true, false, ""),
    ("base_inertia_flaw", true, false, ""),
    ("rounding_level_flaw", true, false, ""),
    ("merged_flaw", true, false, ""),
    ("published_inertia_flaw", true, true, "--lenient-inertia"),
    (
        "undefined_mimic",
        true,
        false,
        "mimics joint `finger_q1`, which is not defined",
    ),
    (
        "empty_robot",
        false,
        false,
        "holds no links: the file describes no robot",
    ),
    (
        "no_movable_joint",
        false,
        false,
        "fixed-base serial chains with at least one",
    ),
];

#[test]
fn real_world_quirks() {
    let dir = dynsym_tests::data_dir().join("urdf-quirks");
    for (name, loads, lenient, message) in QUIRKS {
        let path = dir.join(format!("{name}.urdf"));
        let strict = robot::load_with_warnings(&path, &none());
        if !loads {
            let e = strict.unwrap_err().to_string();
            assert!(
                e.contains(message) && e.contains(&format!("{name}.urdf:")),
                "{name}: {e}"
            );
            continue;
        }
        let (robot, warnings) = if lenient {
            let e = strict.unwrap_err().to_string();
            assert!(e.contains(message), "{name}: {e}");
            let opts = LoadOptions {
                lenient_inertia: true,
                ..none()
            };
            robot::load_with_warnings(&path, &opts).unwrap_or_else(|e| panic!("{e}"))
        } else {
            strict.unwrap_or_else(|e| panic!("{name}: {e}"))
        };
        assert_eq!(
            warnings.is_empty(),
            message.is_empty() && !lenient,
            "{name}: {warnings:?}"
        );
        if !message.is_empty() && !lenient {
            assert!(
                warnings[0].message.contains(message),
                "{name}: {}",
                warnings[0]
            );
        }
        // The closed form agrees with the Newton–Euler.
        let d = derive(&robot, Mode::Numeric);
        let rnea = dynsym_core::rnea::Rnea::new(&robot, &robot.parameter_values());
        let mut rng = Rng::new(8);
        for _ in 0..5 {
            let (q, qd, qdd) = (rng.vector(2, 3.0), rng.vector(2, 2.0), rng.vector(2, 2.0));
            let e = d.evaluator.eval(&q, &qd, &qdd);
            assert!(
                rel_err_mat(&e.mass_matrix, &rnea.mass_matrix(&q)) < 1e-12,
                "{name}"
            );
            assert!(
                rel_err(&e.gravity, &rnea.gravity_torque(&q)) < 1e-12,
                "{name}"
            );
            assert!(
                rel_err(&e.coriolis_torque, &rnea.coriolis_torque(&q, &qd)) < 1e-12,
                "{name}"
            );
        }
    }
    // The non-dynamics elements change nothing.
    let plain = robot::load(&dir.join("base_inertia_flaw.urdf")).unwrap();
    let quirky = robot::load(&dir.join("non_dynamics_elements.urdf")).unwrap();
    assert_same_dynamics(&plain, &quirky, 0.0, "non-dynamics elements");
}

#[test]
fn cli_warns_on_stderr_and_takes_lenient_inertia_everywhere() {
    let file = dynsym_tests::data_dir().join("urdf-quirks/published_inertia_flaw.urdf");
    let refused = Command::cargo_bin("dynsym")
        .unwrap()
        .args(["eval", "--rnea", "--q", "0,0"])
        .arg(&file)
        .assert()
        .failure()
        .stdout("")
        .get_output()
        .stderr
        .clone();
    let refused = String::from_utf8(refused).unwrap();
    assert!(
        refused.contains("published_inertia_flaw.urdf:12:5:")
            && refused.contains("--lenient-inertia"),
        "{refused}"
    );
    for args in [
        &["eval", "--q", "0,0", "--lenient-inertia"][..],
        &["derive", "--numeric", "--counts", "--lenient-inertia"],
        &["latex", "--numeric", "--lenient-inertia"],
        &["rust", "--numeric", "--lenient-inertia"],
    ] {
        let out = Command::cargo_bin("dynsym")
            .unwrap()
            .args(args)
            .arg(&file)
            .assert()
            .success();
        let stderr = String::from_utf8(out.get_output().stderr.clone()).unwrap();
        assert!(
            stderr.starts_with(&format!(
                "warning: {}:12:5: link `b`: the principal moments",
                file.display()
            )),
            "{args:?}: {stderr}"
        );
        assert_eq!(stderr.matches("warning:").count(), 1, "{stderr}");
    }
    // A joint locked twice on the command line.
    let out = Command::cargo_bin("dynsym")
        .unwrap()
        .args(["derive", "--counts", "--tip", "upper_arm_link"])
        .arg(bundled_urdf("ur5"))
        .args(["--lock", "elbow_joint=1", "--lock", "elbow_joint=1"])
        .assert()
        .failure()
        .get_output()
        .stderr
        .clone();
    assert!(
        String::from_utf8(out)
            .unwrap()
            .contains("--lock names joint `elbow_joint` twice")
    );
}

/// The derive's `lenient_inertia`: without it this would be a compile error naming the option.
#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "data/urdf-quirks/published_inertia_flaw.urdf",
    numeric,
    lenient_inertia
)]
struct PublishedFlaw;

#[test]
fn derive_takes_lenient_inertia() {
    let path = dynsym_tests::data_dir().join("urdf-quirks/published_inertia_flaw.urdf");
    let lenient = LoadOptions {
        lenient_inertia: true,
        ..none()
    };
    let robot = robot::load_with(&path, &lenient).unwrap();
    let rnea = dynsym_core::rnea::Rnea::new(&robot, &[]);
    let q = [0.3, -0.7];
    let p = PublishedFlawParams::default();
    let d = PublishedFlaw::mass_matrix(&q, &p);
    let d: Vec<Vec<f64>> = d.iter().map(|r| r.to_vec()).collect();
    assert!(rel_err_mat(&d, &rnea.mass_matrix(&q)) < 1e-12);
}

/// `<dynamics damping friction>`: read as the joints' viscous and Coulomb friction only with
/// `joint_friction` (`--urdf-friction`); then checked like every number the dynamics read.
#[test]
fn joint_friction_is_read_only_when_asked() {
    let path = bundled_urdf("iiwa14");
    let text = std::fs::read_to_string(&path).unwrap();
    let rigid = robot::import_urdf(&path, &LoadOptions::default()).unwrap();
    assert!(rigid.robot.links.iter().all(|l| !l.joint.dynamics.any()));
    assert!(!rigid.robot.has_friction());
    assert_eq!(rigid.dynamics_joints.len(), 7);
    let asked = LoadOptions {
        joint_friction: true,
        ..LoadOptions::default()
    };
    let with = robot::import_urdf(&path, &asked).unwrap();
    assert!(with.robot.has_friction());
    for link in &with.robot.links {
        let d = &link.joint.dynamics;
        assert_eq!(with.robot.value(d.viscous.as_ref().unwrap()), 0.5);
        assert_eq!(with.robot.value(d.coulomb.as_ref().unwrap()), 0.0);
        assert!(d.armature.is_none());
    }
    // Everything else is the same robot.
    let mut stripped = with.robot.clone();
    for l in &mut stripped.links {
        l.joint.dynamics = Default::default();
    }
    assert_eq!(stripped, rigid.robot);
    assert!(text.contains("<dynamics damping=\"0.5\"/>"));
    // Bad values: refused, with their place, when read.
    let bad = arm(J2).replace(
        "<axis xyz=\"1 0 0\"/>",
        "<axis xyz=\"1 0 0\"/><dynamics damping=\"x\" friction=\"0.1\"/>",
    );
    assert_eq!(
        ok(&bad, &none()).links[1].joint.dynamics,
        Default::default()
    );
    let e = err(&bad, &asked);
    assert!(
        e.contains("damping=\"x\"") && e.contains("not a number"),
        "{e}"
    );
    assert!(e.starts_with("test.urdf:"), "{e}");
    let negative = bad.replace("damping=\"x\"", "damping=\"-0.2\"");
    let e = err(&negative, &asked);
    assert!(e.contains("<dynamics damping> is negative (-0.2)"), "{e}");
    let fine = bad.replace("damping=\"x\"", "damping=\"0.2\"");
    let r = ok(&fine, &asked);
    let d = &r.links[1].joint.dynamics;
    assert_eq!(
        (
            r.value(d.viscous.as_ref().unwrap()),
            r.value(d.coulomb.as_ref().unwrap())
        ),
        (0.2, 0.1)
    );
}

/// A link with a unit inertial, named `name`.
fn unit_link(name: &str) -> String {
    format!(
        "<link name=\"{name}\"><inertial><mass value=\"1\"/><inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial></link>\n"
    )
}

/// A joint of `kind` from `parent` to `child`.
fn joint(name: &str, kind: &str, parent: &str, child: &str) -> String {
    format!(
        "<joint name=\"{name}\" type=\"{kind}\"><parent link=\"{parent}\"/><child link=\"{child}\"/><axis xyz=\"0 0 1\"/></joint>\n"
    )
}

#[test]
fn a_branching_tree_suggests_only_tips_past_a_movable_joint() {
    // ANYmal's shape: the base carries an inertia link by a fixed joint and two legs; the
    // error suggested `--tip base_inertia`, which then failed (no movable joint on the way).
    let text = format!(
        "<robot name=\"legs\">\n{}{}{}{}{}{}{}{}{}{}</robot>\n",
        unit_link("base"),
        unit_link("base_inertia"),
        joint("fix", "fixed", "base", "base_inertia"),
        unit_link("thigh_l"),
        joint("hip_l", "revolute", "base", "thigh_l"),
        unit_link("foot_l"),
        joint("ankle_l", "fixed", "thigh_l", "foot_l"),
        unit_link("thigh_r"),
        joint("hip_r", "revolute", "base", "thigh_r"),
        unit_link("foot_r") + &joint("ankle_r", "fixed", "thigh_r", "foot_r"),
    );
    let e = err(&text, &none());
    assert!(
        e.contains("branches at link `base`")
            && e.contains("its leaves past a movable joint are `foot_l`, `foot_r`\n"),
        "{e}"
    );
    assert!(e.contains("--tip foot_l"), "{e}");
    assert!(!e.contains("base_inertia"), "{e}");
    // What the error suggests works; what it leaves out does not.
    assert_eq!(ok(&text, &options(Some("foot_l"), &[])).dof(), 1);
    let e = err(&text, &options(Some("base_inertia"), &[]));
    assert!(e.contains("no movable joint between the root"), "{e}");
    // An unknown tip lists the same leaves, and none with every movable joint locked.
    let e = err(&text, &options(Some("toe"), &[]));
    assert!(
        e.contains("the leaf links past a movable joint are `foot_l`, `foot_r`"),
        "{e}"
    );
    let e = err(
        &text,
        &options(Some("toe"), &[("hip_l", 0.0), ("hip_r", 0.0)]),
    );
    assert!(
        e.contains("no leaf link is past a movable joint that is not locked"),
        "{e}"
    );
    // A leaf fixed past a branch point that is itself past a movable joint is a fine tip (the
    // Panda's `panda_hand_tcp`): it stays listed.
    let text = format!(
        "<robot name=\"hand\">\n{}{}{}{}{}{}{}{}</robot>\n",
        unit_link("base"),
        unit_link("hand"),
        joint("wrist", "revolute", "base", "hand"),
        unit_link("tcp"),
        joint("tcp_joint", "fixed", "hand", "tcp"),
        unit_link("finger_l") + &joint("slide_l", "prismatic", "hand", "finger_l"),
        unit_link("finger_r"),
        joint("slide_r", "prismatic", "hand", "finger_r"),
    );
    let e = err(&text, &none());
    assert!(
        e.contains("its leaves past a movable joint are `tcp`, `finger_l`, `finger_r`"),
        "{e}"
    );
}

/// A URDF of a base and `n` links, each on a revolute joint of its own off the base.
fn star(n: usize) -> String {
    let mut text = String::from("<robot name=\"star\">\n<link name=\"base\"/>\n");
    for i in 0..n {
        text.push_str(&unit_link(&format!("l{i}")));
        text.push_str(&joint(
            &format!("j{i}"),
            "revolute",
            "base",
            &format!("l{i}"),
        ));
    }
    text + "</robot>\n"
}

#[test]
fn a_large_urdf_loads_and_its_errors_list_a_bounded_number_of_names() {
    // 10^5 links: positions were computed for every element, each counting from the start of
    // the file (minutes); now only for what an error names.
    let n = 100_000;
    let text = star(n);
    let robot = ok(&text, &options(Some("l99999"), &[]));
    assert_eq!(robot.dof(), 1);
    assert_eq!(robot.frames.len(), n);
    // Without a tip: the branching error lists 12 leaves and says how many more.
    let e = err(&text, &none());
    assert!(
        e.contains("`l0`, `l1`,") && e.contains("`l11`, and 99988 more\n"),
        "{e}"
    );
    assert!(e.len() < 1000, "{} bytes", e.len());
    // 10^5 root links, each with a long name: the list, and each name, are cut.
    let long = "x".repeat(70);
    let mut roots = String::from("<robot name=\"roots\">\n");
    for i in 0..n {
        roots.push_str(&format!("<link name=\"{long}{i}\"/>\n"));
    }
    roots.push_str("</robot>\n");
    let e = err(&roots, &none());
    assert!(
        e.contains("several root links") && e.contains("and 99988 more"),
        "{e}"
    );
    assert!(e.len() < 2000, "{} bytes", e.len());
    // The error's place: the second root, on line 3.
    assert!(e.starts_with("test.urdf:3:1: "), "{e}");
}
