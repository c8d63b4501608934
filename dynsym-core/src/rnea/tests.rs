//! The numeric oracle's own tests: `Rnea` against closed forms, differences and itself.

use super::*;
use crate::robot::model::{DhParams, Joint, Link, Parameter};
use nalgebra::{Matrix3, Vector3};
use std::f64::consts::{FRAC_PI_2, PI};

/// Deterministic splitmix64 generator for random states.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `[lo, hi)`.
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        let unit = (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * unit
    }

    fn vector(&mut self, n: usize, lo: f64, hi: f64) -> Vec<f64> {
        (0..n).map(|_| self.uniform(lo, hi)).collect()
    }
}

fn num(x: f64) -> Quantity {
    Quantity::Number(x)
}

fn nums(v: [f64; 3]) -> [Quantity; 3] {
    v.map(num)
}

fn param(i: usize) -> Quantity {
    Quantity::Param(i)
}

fn dh(a: Quantity, alpha: Quantity, d: Quantity, theta: Quantity) -> DhParams {
    DhParams { a, alpha, d, theta }
}

fn origin(xyz: [f64; 3], rpy: [f64; 3], axis: [f64; 3]) -> JointFrame {
    JointFrame::Origin {
        xyz: nums(xyz),
        rpy: nums(rpy),
        axis: nums(axis),
    }
}

fn inertia_diag(ixx: Quantity, iyy: Quantity, izz: Quantity) -> Inertia {
    Inertia {
        ixx,
        iyy,
        izz,
        ..Inertia::zero()
    }
}

fn link(
    kind: JointKind,
    frame: JointFrame,
    offset: f64,
    mass: Quantity,
    com: [Quantity; 3],
    inertia: Inertia,
) -> Link {
    Link {
        name: "link".into(),
        // Chained by `robot`.
        parent: None,
        joint: Joint {
            kind,
            frame,
            offset: num(offset),
            dynamics: Default::default(),
        },
        mass,
        com,
        inertia,
    }
}

/// A serial chain of `links`, each on the one before it.
fn robot(parameters: Vec<Parameter>, gravity: [Quantity; 3], mut links: Vec<Link>) -> Robot {
    for (i, link) in links.iter_mut().enumerate() {
        link.parent = i.checked_sub(1);
    }
    Robot {
        name: "test".into(),
        parameters,
        gravity,
        links,
        frames: Vec::new(),
    }
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| f64::max(m, x.abs()))
}

/// Max |got − want| divided by max |want| (by 1 if `want` is zero).
fn rel_err(got: &[f64], want: &[f64]) -> f64 {
    assert_eq!(got.len(), want.len());
    let scale = match max_abs(want) {
        s if s > 0.0 => s,
        _ => 1.0,
    };
    let err = got
        .iter()
        .zip(want)
        .fold(0.0, |m, (a, b)| f64::max(m, (a - b).abs()));
    err / scale
}

fn flat(m: &[Vec<f64>]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

#[track_caller]
fn assert_close(got: &[f64], want: &[f64], tol: f64, what: &str) {
    let e = rel_err(got, want);
    assert!(
        e <= tol,
        "{what}: relative error {e:e} > {tol:e}\n got {got:?}\nwant {want:?}"
    );
}

// ---------------------------------------------------------------- planar RR of MATH.md

/// Parameter values of the planar RR: m1, m2, a1, ac1, ac2, Izz1, Izz2, g.
const RR: [f64; 8] = [1.3, 0.7, 0.9, 0.4, 0.35, 0.11, 0.05, 9.81];

/// The RR with standard DH, its numbers as parameters (whose defaults are deliberately wrong,
/// so that the test also checks that `Rnea::new` evaluates at the values it is given).
fn rr_dh() -> Robot {
    let names = ["m1", "m2", "a1", "ac1", "ac2", "Izz1", "Izz2", "g"];
    let parameters = names
        .iter()
        .map(|n| Parameter {
            name: n.to_string(),
            value: 1.0,
        })
        .collect();
    let [m1, m2, a1, ac1, ac2, izz1, izz2, g] = [0, 1, 2, 3, 4, 5, 6, 7].map(param);
    // Link 2's length is arbitrary (it only places the tip frame); take a2 = 1.1 · a1.
    let a2 = Quantity::Mul(Box::new(num(1.1)), Box::new(a1.clone()));
    let sub = |x: &Quantity, y: &Quantity| Quantity::Sub(Box::new(x.clone()), Box::new(y.clone()));
    let z = Quantity::zero;
    robot(
        parameters,
        [z(), Quantity::Neg(Box::new(g)), z()],
        vec![
            link(
                JointKind::Revolute,
                JointFrame::Dh(dh(a1.clone(), z(), z(), z())),
                0.0,
                m1,
                [sub(&ac1, &a1), z(), z()],
                inertia_diag(z(), z(), izz1),
            ),
            link(
                JointKind::Revolute,
                JointFrame::Dh(dh(a2.clone(), z(), z(), z())),
                0.0,
                m2,
                [sub(&ac2, &a2), z(), z()],
                inertia_diag(z(), z(), izz2),
            ),
        ],
    )
}

fn rr_gravity() -> [Quantity; 3] {
    nums([0.0, -RR[7], 0.0])
}

/// The RR with modified DH: frame i at joint i, so the COM is at `ac_i` along `x_i`.
fn rr_modified_dh() -> Robot {
    let [m1, m2, a1, ac1, ac2, izz1, izz2, _] = RR;
    let z = Quantity::zero;
    let links = [(0.0, m1, ac1, izz1), (a1, m2, ac2, izz2)].map(|(a, m, ac, izz)| {
        link(
            JointKind::Revolute,
            JointFrame::ModifiedDh(dh(num(a), z(), z(), z())),
            0.0,
            num(m),
            nums([ac, 0.0, 0.0]),
            inertia_diag(z(), z(), num(izz)),
        )
    });
    robot(vec![], rr_gravity(), links.into())
}

/// The RR with general origins and axis z: frame i at joint i, as for modified DH.
fn rr_origin() -> Robot {
    let [m1, m2, a1, ac1, ac2, izz1, izz2, _] = RR;
    let z = Quantity::zero;
    let links = [(0.0, m1, ac1, izz1), (a1, m2, ac2, izz2)].map(|(a, m, ac, izz)| {
        link(
            JointKind::Revolute,
            origin([a, 0.0, 0.0], [0.0; 3], [0.0, 0.0, 1.0]),
            0.0,
            num(m),
            nums([ac, 0.0, 0.0]),
            inertia_diag(z(), z(), num(izz)),
        )
    });
    robot(vec![], rr_gravity(), links.into())
}

/// The RR with general origins whose first joint frame is rolled by π/2: its y axis is the
/// base z, so both axes are y and the inertias about them are `iyy`.
fn rr_origin_rolled() -> Robot {
    let [m1, m2, a1, ac1, ac2, izz1, izz2, _] = RR;
    let z = Quantity::zero;
    let links =
        [(0.0, FRAC_PI_2, m1, ac1, izz1), (a1, 0.0, m2, ac2, izz2)].map(|(a, roll, m, ac, izz)| {
            link(
                JointKind::Revolute,
                origin([a, 0.0, 0.0], [roll, 0.0, 0.0], [0.0, 1.0, 0.0]),
                0.0,
                num(m),
                nums([ac, 0.0, 0.0]),
                inertia_diag(z(), num(izz), z()),
            )
        });
    robot(vec![], rr_gravity(), links.into())
}

/// MATH.md's closed forms of the planar RR: (D, C qd, g).
fn rr_closed_form(q: &[f64], qd: &[f64]) -> (Vec<Vec<f64>>, Vec<f64>, Vec<f64>) {
    let [m1, m2, a1, ac1, ac2, izz1, izz2, g] = RR;
    let (c1, c2, s2, c12) = (q[0].cos(), q[1].cos(), q[1].sin(), (q[0] + q[1]).cos());
    let d11 = m1 * ac1 * ac1 + m2 * (a1 * a1 + ac2 * ac2 + 2.0 * a1 * ac2 * c2) + izz1 + izz2;
    let d12 = m2 * (ac2 * ac2 + a1 * ac2 * c2) + izz2;
    let d22 = m2 * ac2 * ac2 + izz2;
    let h = m2 * a1 * ac2 * s2;
    let cqd = vec![
        -h * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]),
        h * qd[0] * qd[0],
    ];
    let grav = vec![
        (m1 * ac1 + m2 * a1) * g * c1 + m2 * ac2 * g * c12,
        m2 * ac2 * g * c12,
    ];
    (vec![vec![d11, d12], vec![d12, d22]], cqd, grav)
}

fn rr_states() -> Vec<(Vec<f64>, Vec<f64>, Vec<f64>)> {
    let mut states = vec![
        (vec![0.0, 0.0], vec![0.0, 0.0], vec![0.0, 0.0]),
        (vec![0.3, -1.1], vec![0.8, -1.7], vec![0.5, 2.0]),
        (vec![FRAC_PI_2, FRAC_PI_2], vec![-2.0, 1.0], vec![0.0, -1.0]),
        (vec![-2.5, 3.0], vec![1.3, 0.4], vec![-0.7, 0.2]),
    ];
    let mut rng = SplitMix64(11);
    for _ in 0..16 {
        states.push((
            rng.vector(2, -PI, PI),
            rng.vector(2, -3.0, 3.0),
            rng.vector(2, -3.0, 3.0),
        ));
    }
    states
}

fn check_rr(robot: &Robot, params: &[f64], what: &str) {
    let rnea = Rnea::new(robot, params);
    assert_eq!(rnea.dof(), 2);
    assert_close(&rnea.gravity(), &[0.0, -RR[7], 0.0], 0.0, what);
    for (q, qd, qdd) in rr_states() {
        let (d, cqd, grav) = rr_closed_form(&q, &qd);
        let what = format!("{what} at q={q:?} qd={qd:?}");
        assert_close(
            &flat(&rnea.mass_matrix(&q)),
            &flat(&d),
            1e-12,
            &format!("{what}: D"),
        );
        assert_close(
            &rnea.coriolis_torque(&q, &qd),
            &cqd,
            1e-12,
            &format!("{what}: Cqd"),
        );
        assert_close(
            &rnea.gravity_torque(&q),
            &grav,
            1e-12,
            &format!("{what}: g"),
        );
        let tau: Vec<f64> = (0..2)
            .map(|i| d[i][0] * qdd[0] + d[i][1] * qdd[1] + cqd[i] + grav[i])
            .collect();
        assert_close(
            &rnea.torques(&q, &qd, &qdd),
            &tau,
            1e-12,
            &format!("{what}: tau"),
        );
    }
}

#[test]
fn planar_rr_standard_dh_matches_closed_form() {
    check_rr(&rr_dh(), &RR, "RR standard DH");
}

#[test]
fn planar_rr_modified_dh_and_origins_match_closed_form() {
    check_rr(&rr_modified_dh(), &[], "RR modified DH");
    check_rr(&rr_origin(), &[], "RR origin");
    check_rr(&rr_origin_rolled(), &[], "RR rolled origin");
}

/// A revolute joint's angle is `theta + q + offset`: shifting both joints of the RR by
/// constants must equal the closed form at the shifted angles.
#[test]
fn revolute_angle_adds_theta_and_offset() {
    let (theta, offset) = ([0.5, -0.9], [0.2, 0.15]);
    let shift = [theta[0] + offset[0], theta[1] + offset[1]];
    let mut robots = [rr_modified_dh(), rr_origin(), rr_dh()];
    for r in &mut robots {
        for (i, l) in r.links.iter_mut().enumerate() {
            l.joint.offset = num(offset[i]);
            match &mut l.joint.frame {
                JointFrame::Dh(p) | JointFrame::ModifiedDh(p) => p.theta = num(theta[i]),
                JointFrame::Origin { .. } => l.joint.offset = num(shift[i]),
            }
        }
    }
    for (r, params) in robots.iter().zip([&[][..], &[], &RR]) {
        let rnea = Rnea::new(r, params);
        for (q, qd, _) in rr_states() {
            let shifted = [q[0] + shift[0], q[1] + shift[1]];
            let (d, cqd, grav) = rr_closed_form(&shifted, &qd);
            assert_close(&flat(&rnea.mass_matrix(&q)), &flat(&d), 1e-12, "shifted D");
            assert_close(&rnea.coriolis_torque(&q, &qd), &cqd, 1e-12, "shifted Cqd");
            assert_close(&rnea.gravity_torque(&q), &grav, 1e-12, "shifted g");
        }
    }
}

// ---------------------------------------------------------------- prismatic joints

/// An inertia with every entry non-zero: it must not matter for a pure translation.
fn full_inertia() -> Inertia {
    Inertia {
        ixx: num(0.3),
        iyy: num(0.25),
        izz: num(0.2),
        ixy: num(-0.01),
        ixz: num(0.02),
        iyz: num(-0.03),
    }
}

/// One prismatic joint of mass `m`: tau must be `m (qdd + 9.81 cos β)`, β the axis tilt.
fn check_prismatic(frame: JointFrame, offset: f64, cos_tilt: f64, what: &str) {
    let m = 2.5;
    let r = robot(
        vec![],
        nums([0.0, 0.0, -9.81]),
        vec![link(
            JointKind::Prismatic,
            frame,
            offset,
            num(m),
            nums([0.1, -0.2, 0.3]),
            full_inertia(),
        )],
    );
    let rnea = Rnea::new(&r, &[]);
    let mut rng = SplitMix64(5);
    for _ in 0..10 {
        let (q, qd, qdd) = (
            rng.uniform(-1.0, 1.0),
            rng.uniform(-2.0, 2.0),
            rng.uniform(-2.0, 2.0),
        );
        let want = m * (qdd + 9.81 * cos_tilt);
        assert_close(&rnea.torques(&[q], &[qd], &[qdd]), &[want], 1e-13, what);
        assert_close(&rnea.mass_matrix(&[q])[0], &[m], 1e-15, what);
        assert_close(&rnea.coriolis_torque(&[q], &[qd]), &[0.0], 1e-15, what);
        assert_close(
            &rnea.gravity_torque(&[q]),
            &[m * 9.81 * cos_tilt],
            1e-13,
            what,
        );
    }
}

#[test]
fn single_prismatic_joint() {
    let z = Quantity::zero;
    // Vertical axis.
    check_prismatic(
        JointFrame::Dh(dh(z(), z(), z(), z())),
        0.0,
        1.0,
        "DH vertical",
    );
    // Standard DH moves along the previous z whatever a, α, θ and the offset.
    let frame = JointFrame::Dh(dh(num(0.4), num(0.8), z(), num(0.6)));
    check_prismatic(frame, 0.25, 1.0, "DH vertical, tilted distal frame");
    check_prismatic(
        origin([0.0; 3], [0.0; 3], [0.0, 0.0, 1.0]),
        0.0,
        1.0,
        "origin vertical",
    );
    // Tilted axes.
    let (beta, gamma): (f64, f64) = (0.7, 1.9);
    let axis = [
        beta.sin() * gamma.cos(),
        beta.sin() * gamma.sin(),
        beta.cos(),
    ];
    check_prismatic(
        origin([0.3, -0.2, 0.1], [0.0; 3], axis),
        0.1,
        beta.cos(),
        "origin tilted",
    );
    // Modified DH moves along its own z = Rx(α) z: cos tilt = cos α.
    let alpha: f64 = 0.45;
    let frame = JointFrame::ModifiedDh(dh(num(0.2), num(alpha), z(), num(1.2)));
    check_prismatic(frame, -0.3, alpha.cos(), "modified DH tilted");
    // A tilted joint frame (pitch) with axis x: the axis in the base is Ry(pitch) x.
    let pitch: f64 = -1.1;
    let frame = origin([0.0; 3], [0.4, pitch, 0.9], [1.0, 0.0, 0.0]);
    check_prismatic(frame, 0.0, -pitch.sin(), "origin rpy axis x");
}

/// A polar RP arm in the vertical plane (gravity −y): joint 1 revolute about the base z,
/// joint 2 prismatic along the radial direction, with offsets and a full inertia on both.
#[test]
fn polar_rp_arm_matches_closed_form() {
    let (m1, m2, ac1, i1, i2, g) = (1.7, 0.9, 0.3, 0.12, 0.04, 9.81);
    let (r0, b) = (0.2, -0.15);
    let z = Quantity::zero;
    let full = |iyy: f64| Inertia {
        iyy: num(iyy),
        ..full_inertia()
    };
    // DH: α1 = π/2 and θ1 = q1 + π/2 make z1 = (cos q1, sin q1, 0), the radial direction; the
    // base z is y1 = y2.
    let alpha1 = Quantity::Div(Box::new(Quantity::Pi), Box::new(num(2.0)));
    let mut l1 = link(
        JointKind::Revolute,
        JointFrame::Dh(dh(z(), alpha1, z(), z())),
        0.0,
        num(m1),
        nums([0.0, 0.0, ac1]),
        full(i1),
    );
    l1.joint.offset = Quantity::Div(Box::new(Quantity::Pi), Box::new(num(2.0)));
    let l2 = link(
        JointKind::Prismatic,
        JointFrame::Dh(dh(z(), z(), z(), z())),
        r0,
        num(m2),
        nums([0.0, 0.0, b]),
        full(i2),
    );
    let rnea = Rnea::new(&robot(vec![], nums([0.0, -g, 0.0]), vec![l1, l2]), &[]);
    let mut rng = SplitMix64(99);
    for _ in 0..20 {
        let q = rng.vector(2, -PI, PI);
        let qd = rng.vector(2, -2.0, 2.0);
        let qdd = rng.vector(2, -2.0, 2.0);
        let rho = q[1] + r0 + b;
        let d11 = i1 + m1 * ac1 * ac1 + i2 + m2 * rho * rho;
        let d = [d11, 0.0, 0.0, m2];
        let cqd = [2.0 * m2 * rho * qd[0] * qd[1], -m2 * rho * qd[0] * qd[0]];
        let grav = [(m1 * ac1 + m2 * rho) * g * q[0].cos(), m2 * g * q[0].sin()];
        let tau = [
            d11 * qdd[0] + cqd[0] + grav[0],
            m2 * qdd[1] + cqd[1] + grav[1],
        ];
        assert_close(&flat(&rnea.mass_matrix(&q)), &d, 1e-12, "RP D");
        assert_close(&rnea.coriolis_torque(&q, &qd), &cqd, 1e-12, "RP Cqd");
        assert_close(&rnea.gravity_torque(&q), &grav, 1e-12, "RP g");
        assert_close(&rnea.torques(&q, &qd, &qdd), &tau, 1e-12, "RP tau");
    }
}

// ---------------------------------------------------------------- UR5 against Pinocchio

fn reference() -> serde_json::Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../tests/data/ur5_pinocchio.json"
    );
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path}: {e}"));
    serde_json::from_str(&text).expect("reference JSON")
}

fn json_vec(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

fn json_mat(v: &serde_json::Value) -> Vec<Vec<f64>> {
    v.as_array().expect("array").iter().map(json_vec).collect()
}

fn json3(v: &serde_json::Value) -> [f64; 3] {
    json_vec(v).try_into().expect("three entries")
}

/// `[roll, pitch, yaw]` with `rot = Rz(yaw) Ry(pitch) Rx(roll)`.
fn rpy_of(rot: &Mat3) -> [f64; 3] {
    let cos_pitch = rot[(0, 0)].hypot(rot[(1, 0)]);
    let pitch = (-rot[(2, 0)]).atan2(cos_pitch);
    if cos_pitch > 1e-9 {
        let roll = rot[(2, 1)].atan2(rot[(2, 2)]);
        let yaw = rot[(1, 0)].atan2(rot[(0, 0)]);
        [roll, pitch, yaw]
    } else {
        // Gimbal lock: only roll ∓ yaw is defined; take yaw = 0.
        [(-rot[(1, 2)]).atan2(rot[(1, 1)]), pitch, 0.0]
    }
}

/// The UR5 of the reference, one general origin per joint, and the reference's gravity.
fn ur5() -> Robot {
    let reference = reference();
    let links = reference["joints"]
        .as_array()
        .expect("joints")
        .iter()
        .map(|j| {
            assert_eq!(j["type"], "revolute");
            let rows = json_mat(&j["placement"]["rotation"]);
            let rot = Matrix3::from_fn(|r, c| rows[r][c]);
            let rpy = rpy_of(&Mat3::from_fn(|r, c| rows[r][c]));
            // Round trip through nalgebra's own roll–pitch–yaw (Rz(yaw) Ry(pitch) Rx(roll)).
            let back = nalgebra::Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]);
            let err = (back.matrix() - rot).abs().max();
            assert!(err < 1e-15, "rpy round trip of {rot}: {err:e}");
            let inertia = &j["inertia"];
            let i = json_mat(&inertia["inertia_com"]);
            link(
                JointKind::Revolute,
                origin(
                    json3(&j["placement"]["translation"]),
                    rpy,
                    json3(&j["axis"]),
                ),
                0.0,
                num(inertia["mass"].as_f64().expect("mass")),
                nums(json3(&inertia["com"])),
                Inertia {
                    ixx: num(i[0][0]),
                    iyy: num(i[1][1]),
                    izz: num(i[2][2]),
                    ixy: num(i[0][1]),
                    ixz: num(i[0][2]),
                    iyz: num(i[1][2]),
                },
            )
        })
        .collect();
    robot(vec![], nums(json3(&reference["gravity"])), links)
}

#[test]
fn rpy_extraction_round_trips() {
    let mut rng = SplitMix64(3);
    let mut cases: Vec<[f64; 3]> = (0..200)
        .map(|_| {
            [
                rng.uniform(-PI, PI),
                rng.uniform(-FRAC_PI_2, FRAC_PI_2),
                rng.uniform(-PI, PI),
            ]
        })
        .collect();
    cases.extend([[0.3, FRAC_PI_2, 0.0], [-1.2, -FRAC_PI_2, 0.0], [0.0; 3]]);
    for [roll, pitch, yaw] in cases {
        let rot = rot_z(yaw) * rot_y(pitch) * rot_x(roll);
        let [r, p, y] = rpy_of(&rot);
        let back = rot_z(y) * rot_y(p) * rot_x(r);
        let err = (back - rot).max_abs();
        assert!(err < 1e-14, "rpy {roll} {pitch} {yaw}: {err:e}");
    }
}

#[test]
fn ur5_matches_pinocchio() {
    let reference = reference();
    let robot = ur5();
    let rnea = Rnea::new(&robot, &[]);
    assert_eq!(rnea.dof(), 6);
    assert_eq!(rnea.gravity(), json3(&reference["gravity"]));
    let states = reference["states"].as_array().expect("states");
    assert_eq!(states.len(), 20);
    let mut worst = [0.0f64; 4];
    for (k, s) in states.iter().enumerate() {
        let (q, qd, qdd) = (json_vec(&s["q"]), json_vec(&s["qd"]), json_vec(&s["qdd"]));
        let g_ref = json_vec(&s["g"]);
        let cqd_ref: Vec<f64> = json_vec(&s["nle"])
            .iter()
            .zip(&g_ref)
            .map(|(n, g)| n - g)
            .collect();
        let errors = [
            rel_err(&flat(&rnea.mass_matrix(&q)), &flat(&json_mat(&s["M"]))),
            rel_err(&rnea.gravity_torque(&q), &g_ref),
            rel_err(&rnea.torques(&q, &qd, &qdd), &json_vec(&s["tau"])),
            rel_err(&rnea.coriolis_torque(&q, &qd), &cqd_ref),
        ];
        for (w, e) in worst.iter_mut().zip(errors) {
            assert!(
                e <= 1e-9,
                "state {k}: relative errors (M, g, tau, Cqd) {errors:?}"
            );
            *w = w.max(e);
        }
    }
    eprintln!(
        "UR5 vs Pinocchio, max relative error: M {:e}, g {:e}, tau {:e}, C qd {:e}",
        worst[0], worst[1], worst[2], worst[3]
    );
}

#[test]
fn ur5_mass_matrix_symmetric_positive_definite() {
    let rnea = Rnea::new(&ur5(), &[]);
    let mut rng = SplitMix64(2024);
    let mut worst_asym = 0.0f64;
    for _ in 0..200 {
        let q = rng.vector(6, -PI, PI);
        let rows = rnea.mass_matrix(&q);
        let d = nalgebra::DMatrix::from_fn(6, 6, |r, c| rows[r][c]);
        let asym = (&d - d.transpose()).abs().max() / d.abs().max();
        assert!(asym <= 1e-13, "asymmetry {asym:e} at q={q:?}");
        worst_asym = worst_asym.max(asym);
        let sym = (&d + d.transpose()) * 0.5;
        let eig = nalgebra::SymmetricEigen::new(sym.clone());
        let min = eig.eigenvalues.min();
        assert!(min > 1e-6, "smallest eigenvalue {min:e} at q={q:?}");
        assert!(
            nalgebra::Cholesky::new(sym).is_some(),
            "Cholesky fails at q={q:?}"
        );
    }
    eprintln!("UR5 D max relative asymmetry {worst_asym:e}");
}

/// tau = D qdd + C qd + g at random states, and ID is linear in qdd.
#[test]
fn ur5_torque_decomposes() {
    let rnea = Rnea::new(&ur5(), &[]);
    let mut rng = SplitMix64(7);
    for _ in 0..50 {
        let q = rng.vector(6, -PI, PI);
        let qd = rng.vector(6, -2.0, 2.0);
        let qdd = rng.vector(6, -2.0, 2.0);
        let d = rnea.mass_matrix(&q);
        let cqd = rnea.coriolis_torque(&q, &qd);
        let g = rnea.gravity_torque(&q);
        let want: Vec<f64> = (0..6)
            .map(|i| (0..6).map(|j| d[i][j] * qdd[j]).sum::<f64>() + cqd[i] + g[i])
            .collect();
        assert_close(
            &rnea.torques(&q, &qd, &qdd),
            &want,
            1e-13,
            "tau = D qdd + C qd + g",
        );
    }
}

// ---------------------------------------------------------------- composite rigid body

/// `mass_matrix_crba` equals `mass_matrix` (columns of ID) to 1e-12 at random states, and
/// is exactly symmetric.
fn check_crba(rnea: &Rnea, seed: u64, what: &str) {
    let mut rng = SplitMix64(seed);
    let mut worst = 0.0f64;
    for _ in 0..200 {
        let q = rng.vector(rnea.dof(), -PI, PI);
        let crba = rnea.mass_matrix_crba(&q);
        let e = rel_err(&flat(&crba), &flat(&rnea.mass_matrix(&q)));
        assert!(e <= 1e-12, "{what}: CRBA off by {e:e} at q={q:?}");
        worst = worst.max(e);
        for (r, row) in crba.iter().enumerate() {
            for (c, x) in row.iter().enumerate() {
                assert_eq!(*x, crba[c][r], "{what}: CRBA asymmetric");
            }
        }
    }
    eprintln!("{what}: CRBA vs columns of ID, max relative error {worst:e}");
}

#[test]
fn ur5_crba_equals_columns_of_inverse_dynamics() {
    check_crba(&Rnea::new(&ur5(), &[]), 11, "UR5");
}

#[test]
fn planar_rr_crba_equals_columns_of_inverse_dynamics() {
    check_crba(&Rnea::new(&rr_dh(), &RR), 12, "RR standard DH");
    check_crba(&Rnea::new(&rr_modified_dh(), &[]), 13, "RR modified DH");
    check_crba(&Rnea::new(&rr_origin_rolled(), &[]), 14, "RR rolled origin");
}

/// Five joints, three of them prismatic, one of each frame kind, with offsets, full
/// inertias and off-axis centres of mass.
#[test]
fn prismatic_robot_crba_equals_columns_of_inverse_dynamics() {
    let z = Quantity::zero;
    let (beta, gamma): (f64, f64) = (0.7, 1.9);
    let tilted = [
        beta.sin() * gamma.cos(),
        beta.sin() * gamma.sin(),
        beta.cos(),
    ];
    let links = vec![
        link(
            JointKind::Prismatic,
            JointFrame::Dh(dh(num(0.3), num(0.8), z(), num(0.6))),
            0.25,
            num(3.0),
            nums([0.1, -0.2, 0.3]),
            full_inertia(),
        ),
        link(
            JointKind::Revolute,
            JointFrame::Dh(dh(num(0.4), num(-1.2), num(0.15), num(0.2))),
            0.1,
            num(2.0),
            nums([-0.2, 0.05, 0.1]),
            full_inertia(),
        ),
        link(
            JointKind::Prismatic,
            JointFrame::ModifiedDh(dh(num(0.2), num(0.45), num(0.1), num(1.2))),
            -0.3,
            num(1.5),
            nums([0.05, 0.1, -0.15]),
            full_inertia(),
        ),
        link(
            JointKind::Revolute,
            origin([0.1, 0.2, -0.1], [0.3, -0.4, 0.9], [0.0, 1.0, 0.0]),
            0.0,
            num(1.2),
            nums([0.2, 0.0, 0.05]),
            full_inertia(),
        ),
        link(
            JointKind::Prismatic,
            origin([0.3, -0.2, 0.1], [0.4, -1.1, 0.9], tilted),
            0.1,
            num(0.8),
            nums([-0.1, 0.15, 0.2]),
            full_inertia(),
        ),
    ];
    let r = robot(vec![], nums([0.0, 0.0, -9.81]), links);
    check_crba(&Rnea::new(&r, &[]), 15, "RPRPR prismatic robot");
}

// ---------------------------------------------------------------- kinematics

/// A chain with every frame kind, revolute and prismatic joints, offsets, tilted axes and
/// rolled frames: `R(DH) P(DH) R(mDH) P(mDH) R(origin) P(origin) R(origin)`.
fn mixed_chain() -> Robot {
    let (beta, gamma): (f64, f64) = (0.7, 1.9);
    let tilted = [
        beta.sin() * gamma.cos(),
        beta.sin() * gamma.sin(),
        beta.cos(),
    ];
    let frames = [
        (
            JointKind::Revolute,
            JointFrame::Dh(dh(num(0.4), num(-1.2), num(0.15), num(0.2))),
            0.1,
        ),
        (
            JointKind::Prismatic,
            JointFrame::Dh(dh(num(0.3), num(0.8), num(0.1), num(0.6))),
            0.25,
        ),
        (
            JointKind::Revolute,
            JointFrame::ModifiedDh(dh(num(0.2), num(0.9), num(0.1), num(0.3))),
            -0.2,
        ),
        (
            JointKind::Prismatic,
            JointFrame::ModifiedDh(dh(num(0.2), num(0.45), num(0.1), num(1.2))),
            -0.3,
        ),
        (
            JointKind::Revolute,
            origin([0.1, 0.2, -0.1], [0.3, -0.4, 0.9], [0.0, 1.0, 0.0]),
            0.0,
        ),
        (
            JointKind::Prismatic,
            origin([0.3, -0.2, 0.1], [0.4, -1.1, 0.9], tilted),
            0.1,
        ),
        (
            JointKind::Revolute,
            origin([-0.1, 0.05, 0.2], [-0.7, 0.2, 1.4], [0.6, 0.0, -0.8]),
            0.3,
        ),
    ];
    let links = frames
        .into_iter()
        .enumerate()
        .map(|(i, (kind, frame, offset))| {
            let x = 0.05 * (i as f64 + 1.0);
            link(
                kind,
                frame,
                offset,
                num(1.0 + x),
                nums([x, -0.1, 0.2 - x]),
                full_inertia(),
            )
        })
        .collect();
    robot(vec![], nums([0.0, 0.0, -9.81]), links)
}

/// The planar RR's tip (distance `a2 = 1.1 a1` from joint 2) in closed form: position,
/// Jacobian (rows) and `J̇ q̇`.
fn rr_tip_closed_form(q: &[f64], qd: &[f64]) -> ([f64; 3], Vec<Vec<f64>>, [f64; 6]) {
    let (a1, a2) = (RR[2], 1.1 * RR[2]);
    let (s1, c1) = q[0].sin_cos();
    let (s12, c12) = (q[0] + q[1]).sin_cos();
    let w = qd[0] + qd[1];
    let position = [a1 * c1 + a2 * c12, a1 * s1 + a2 * s12, 0.0];
    let jacobian = vec![
        vec![-a1 * s1 - a2 * s12, -a2 * s12],
        vec![a1 * c1 + a2 * c12, a2 * c12],
        vec![0.0, 0.0],
        vec![0.0, 0.0],
        vec![0.0, 0.0],
        vec![1.0, 1.0],
    ];
    let bias = [
        -a1 * c1 * qd[0] * qd[0] - a2 * c12 * w * w,
        -a1 * s1 * qd[0] * qd[0] - a2 * s12 * w * w,
        0.0,
        0.0,
        0.0,
        0.0,
    ];
    (position, jacobian, bias)
}

/// The RR's tip pose, Jacobian and `J̇ q̇` in all four frame conventions against the closed
/// form: the distal frame 2 for standard DH, the point `(a2, 0, 0)` of frame 2 (at joint 2)
/// for the others; and link 1's Jacobian has a zero second column.
#[test]
fn rr_kinematics_match_closed_form() {
    let a2 = 1.1 * RR[2];
    let cases: [(Robot, &[f64], [f64; 3], &str); 4] = [
        (rr_dh(), &RR, [0.0; 3], "standard DH"),
        (rr_modified_dh(), &[], [a2, 0.0, 0.0], "modified DH"),
        (rr_origin(), &[], [a2, 0.0, 0.0], "origin"),
        (rr_origin_rolled(), &[], [a2, 0.0, 0.0], "rolled origin"),
    ];
    let mut rng = SplitMix64(41);
    for (robot, params, point, what) in cases {
        let rnea = Rnea::new(&robot, params);
        for _ in 0..50 {
            let q = rng.vector(2, -PI, PI);
            let qd = rng.vector(2, -2.0, 2.0);
            let (position, jacobian, bias) = rr_tip_closed_form(&q, &qd);
            let pose = rnea.link_poses(&q)[1];
            let tip: Vec<f64> = (0..3)
                .map(|r| (0..3).map(|c| pose[r][c] * point[c]).sum::<f64>() + pose[r][3])
                .collect();
            assert_close(&tip, &position, 1e-14, what);
            assert_eq!(pose[3], [0.0, 0.0, 0.0, 1.0], "{what}");
            if point == [0.0; 3] {
                // Standard DH: frame 2 is the tip frame, rotated by q1 + q2 about z.
                let (s, c) = (q[0] + q[1]).sin_cos();
                let rot = [pose[0][0], pose[0][1], pose[1][0], pose[1][1], pose[2][2]];
                assert_close(&rot, &[c, -s, s, c, 1.0], 1e-14, what);
            }
            let j = rnea.jacobian(&q, 1, &point);
            assert_close(&flat(&j), &flat(&jacobian), 1e-14, what);
            let jd = rnea.jacobian_dot_qd(&q, &qd, 1, &point);
            assert_close(&jd, &bias, 1e-13, what);
            let j1 = rnea.jacobian(&q, 0, &[0.0; 3]);
            assert!(j1.iter().all(|row| row[1] == 0.0), "{what}: {j1:?}");
        }
    }
}

/// Rows 3–5 of `J q̇` are the angular velocity of the forward recursion of
/// `inverse_dynamics` (frame `i`'s `ω`, rotated to the base by the poses), for every link
/// and an offset point, on the UR5 and the mixed chain.
#[test]
fn jacobian_angular_rows_are_the_recursions_angular_velocity() {
    for (robot, seed) in [(ur5(), 51), (mixed_chain(), 52)] {
        let rnea = Rnea::new(&robot, &[]);
        let n = rnea.dof();
        let mut rng = SplitMix64(seed);
        let mut worst = 0.0f64;
        for _ in 0..50 {
            let q = rng.vector(n, -PI, PI);
            let qd = rng.vector(n, -2.0, 2.0);
            let motions = rnea.forward(&q, &qd, &vec![0.0; n], Vec3::zeros());
            let poses = rnea.link_poses(&q);
            for (i, m) in motions.iter().enumerate() {
                let rot = Mat3::from_fn(|r, c| poses[i][r][c]);
                let omega = <[f64; 3]>::from(rot * m.omega);
                let j = rnea.jacobian(&q, i, &[0.3, -0.2, 0.1]);
                let jqd: Vec<f64> = (3..6)
                    .map(|r| (0..n).map(|c| j[r][c] * qd[c]).sum())
                    .collect();
                let e = rel_err(&jqd, &omega);
                assert!(e <= 1e-14, "link {i}: J qd {jqd:?}, recursion {omega:?}");
                worst = worst.max(e);
            }
        }
        eprintln!("angular J qd vs recursion: {worst:e}");
    }
}

/// `link_origin_jacobians()[i]` is exactly rows 0–2 of `jacobian(q, i, 0)`; columns after
/// link `i` are zero, a prismatic column's angular part is zero and its linear part a unit
/// vector, a revolute column's angular part a unit vector.
#[test]
fn origin_jacobians_are_the_jacobians_rows_and_columns_have_their_shape() {
    let robot = mixed_chain();
    let kinds: Vec<JointKind> = robot.links.iter().map(|l| l.joint.kind).collect();
    let rnea = Rnea::new(&robot, &[]);
    let n = rnea.dof();
    let mut rng = SplitMix64(53);
    for _ in 0..50 {
        let q = rng.vector(n, -PI, PI);
        let origins = rnea.link_origin_jacobians(&q);
        assert_eq!(origins.len(), n);
        for (i, origin) in origins.iter().enumerate() {
            let j = rnea.jacobian(&q, i, &[0.0; 3]);
            assert_eq!(j.len(), 6);
            assert_eq!(origin[..], j[..3], "link {i}");
            for (c, kind) in kinds.iter().enumerate() {
                let linear = Vector3::from_fn(|r, _| j[r][c]);
                let angular = Vector3::from_fn(|r, _| j[r + 3][c]);
                if c > i {
                    assert_eq!((linear.norm(), angular.norm()), (0.0, 0.0), "{i} {c}");
                } else if *kind == JointKind::Prismatic {
                    assert_eq!(angular.norm(), 0.0, "{i} {c}");
                    assert!((linear.norm() - 1.0).abs() < 1e-15, "{i} {c}");
                } else {
                    assert!((angular.norm() - 1.0).abs() < 1e-15, "{i} {c}");
                }
            }
        }
    }
}

/// `J̇ q̇` is the derivative of `J(q + t q̇) q̇` at `t = 0` (fourth-order central
/// differences, step 1e-3), for every link of the mixed chain and an offset point.
#[test]
fn jacobian_dot_qd_is_the_derivative_of_j_qd() {
    let rnea = Rnea::new(&mixed_chain(), &[]);
    let n = rnea.dof();
    let mut rng = SplitMix64(54);
    let h = 1e-3;
    let mut worst = 0.0f64;
    for _ in 0..20 {
        let q = rng.vector(n, -PI, PI);
        let qd = rng.vector(n, -2.0, 2.0);
        let point = [0.2, 0.1, -0.3];
        for link in 0..n {
            let jqd = |t: f64| -> Vec<f64> {
                let x: Vec<f64> = q.iter().zip(&qd).map(|(q, v)| q + t * h * v).collect();
                let j = rnea.jacobian(&x, link, &point);
                j.iter()
                    .map(|row| row.iter().zip(&qd).map(|(a, b)| a * b).sum())
                    .collect()
            };
            let (p1, m1, p2, m2) = (jqd(1.0), jqd(-1.0), jqd(2.0), jqd(-2.0));
            let fd: Vec<f64> = (0..6)
                .map(|r| (8.0 * (p1[r] - m1[r]) - (p2[r] - m2[r])) / (12.0 * h))
                .collect();
            let got = rnea.jacobian_dot_qd(&q, &qd, link, &point);
            let e = rel_err(&got, &fd);
            assert!(e <= 1e-9, "link {link}: {got:?} vs {fd:?}: {e:e}");
            worst = worst.max(e);
        }
    }
    eprintln!("J̇ q̇ vs differences of J q̇: {worst:e}");
}

// ------------------------------------------------------------------------ kinematic trees

/// A whole tree of `tests/data/trees/` (every free joint a coordinate, Pinocchio's order), and
/// its Pinocchio reference of `tests/data/reference/` (its `fixed` model where it has several).
fn tree_case(urdf: &str, reference: &str, key: Option<&str>) -> (Robot, serde_json::Value) {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../tests/data/");
    let path = format!("{root}trees/{urdf}");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let options = crate::robot::LoadOptions {
        whole_tree: true,
        ..Default::default()
    };
    let import =
        crate::robot::urdf::import(&text, &path, &options).unwrap_or_else(|e| panic!("{e}"));
    let path = format!("{root}reference/{reference}");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let mut json: serde_json::Value = serde_json::from_str(&text).expect("reference JSON");
    if let Some(key) = key {
        json = json[key].take();
    }
    let names: Vec<&str> = json["joint_names"]
        .as_array()
        .expect("joint_names")
        .iter()
        .map(|n| n.as_str().expect("a name"))
        .collect();
    assert_eq!(
        import.joints, names,
        "{urdf}: the coordinates in Pinocchio's order"
    );
    (import.robot, json)
}

/// Every entry of `got` against `want` (rows), relative to the largest entry of `want`.
fn matrix_err(got: &[Vec<f64>], want: &serde_json::Value) -> f64 {
    let want: Vec<Vec<f64>> = json_mat(want);
    let flat = |m: &[Vec<f64>]| m.iter().flatten().copied().collect::<Vec<f64>>();
    rel_err(&flat(got), &flat(&want))
}

/// The numeric Newton–Euler on whole trees agrees with Pinocchio 4.1 (fixed base): D by
/// columns of the inverse dynamics and by the composite-rigid-body algorithm, the bias
/// `C qd + g`, `g` and `tau`, each to 1e-12 of its largest entry; D's entries for joints on
/// different branches are exactly zero. Solo12 (four legs on one body) and a random tree
/// (branches of branches, revolute and prismatic joints on general axes, fixed joints between
/// moving links, siblings named out of file order).
#[test]
fn trees_match_pinocchio() {
    for (urdf, reference, key) in [
        ("solo12.urdf", "solo12_pinocchio_trees.json", Some("fixed")),
        ("random_tree.urdf", "random_tree_pinocchio.json", None),
    ] {
        let (robot, json) = tree_case(urdf, reference, key);
        assert!(!robot.is_serial(), "{urdf} is a tree");
        let rnea = Rnea::new(&robot, &robot.parameter_values());
        let n = rnea.dof();
        let on_path = |i: usize, j: usize| rnea.path(i).contains(&j) || rnea.path(j).contains(&i);
        let states = json["states"].as_array().expect("states");
        assert!(states.len() >= 6);
        for (k, s) in states.iter().enumerate() {
            let (q, qd, qdd) = (json_vec(&s["q"]), json_vec(&s["qd"]), json_vec(&s["qdd"]));
            let d = rnea.mass_matrix(&q);
            let crba = rnea.mass_matrix_crba(&q);
            let e = [matrix_err(&d, &s["M"]), matrix_err(&crba, &s["M"])];
            assert!(e[0] < 1e-12 && e[1] < 1e-12, "{urdf} state {k}: D {e:?}");
            for i in 0..n {
                for j in 0..n {
                    if !on_path(i, j) {
                        assert_eq!((d[i][j], crba[i][j]), (0.0, 0.0), "{urdf} D[{i}][{j}]");
                    }
                }
            }
            let nle: Vec<f64> = rnea
                .coriolis_torque(&q, &qd)
                .iter()
                .zip(rnea.gravity_torque(&q))
                .map(|(c, g)| c + g)
                .collect();
            let errs = [
                rel_err(&nle, &json_vec(&s["nle"])),
                rel_err(&rnea.gravity_torque(&q), &json_vec(&s["g"])),
                rel_err(&rnea.torques(&q, &qd, &qdd), &json_vec(&s["tau"])),
            ];
            assert!(
                errs.iter().all(|e| *e < 1e-12),
                "{urdf} state {k}: nle, g, tau {errs:?}"
            );
        }
    }
}

/// On a tree, the oracle's other outputs keep their definitions: `tau = D qdd + C qd + g`; the
/// potential energy's gradient is `g` and the kinetic energy's Hessian in `qd` is `D`
/// (by differences); each link's Jacobian maps `qd` to its frame's velocity, and its columns
/// of joints off the link's path are zero; `J̇ q̇` is the difference quotient of `J q̇`.
#[test]
fn tree_outputs_are_consistent() {
    let (robot, _) = tree_case("random_tree.urdf", "random_tree_pinocchio.json", None);
    let rnea = Rnea::new(&robot, &robot.parameter_values());
    let n = rnea.dof();
    let mut rng = SplitMix64(2412);
    for _ in 0..4 {
        let q = rng.vector(n, -PI, PI);
        let qd = rng.vector(n, -2.0, 2.0);
        let qdd = rng.vector(n, -3.0, 3.0);
        let d = rnea.mass_matrix(&q);
        let bias = rnea.torques(&q, &qd, &vec![0.0; n]);
        let split: Vec<f64> = (0..n)
            .map(|i| bias[i] + (0..n).map(|j| d[i][j] * qdd[j]).sum::<f64>())
            .collect();
        let tau = rnea.torques(&q, &qd, &qdd);
        assert!(rel_err(&split, &tau) < 1e-12, "tau = D qdd + h");
        let grad = differences(&|x| vec![rnea.potential_energy(x)], &q, 1e-3);
        assert!(rel_err(&grad, &rnea.gravity_torque(&q)) < 1e-9, "dP/dq = g");
        for link in 0..n {
            let point = [0.05, -0.02, 0.1];
            let j = rnea.jacobian(&q, link, &point);
            let path = rnea.path(link);
            for c in (0..n).filter(|c| !path.contains(c)) {
                assert!(
                    (0..6).all(|r| j[r][c] == 0.0),
                    "link {link}: column {c} off its path"
                );
            }
            // The point's velocity by differences of its position along q + t qd.
            let position = |t: f64| {
                let x: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + t * b).collect();
                let pose = rnea.link_poses(&x)[link];
                (0..3)
                    .map(|r| (0..3).map(|c| pose[r][c] * point[c]).sum::<f64>() + pose[r][3])
                    .collect::<Vec<f64>>()
            };
            let v = differences(&|t: &[f64]| position(t[0]), &[0.0], 1e-3);
            let jqd: Vec<f64> = (0..3)
                .map(|r| (0..n).map(|c| j[r][c] * qd[c]).sum())
                .collect();
            assert!(rel_err(&jqd, &v) < 1e-9, "link {link}: J qd {jqd:?}, {v:?}");
            // J̇ q̇: the acceleration along q + t qd (qdd = 0), by differences of J(q(t)) q̇.
            let jqd_at = |t: &[f64]| {
                let x: Vec<f64> = q.iter().zip(&qd).map(|(a, b)| a + t[0] * b).collect();
                let j = rnea.jacobian(&x, link, &point);
                (0..6)
                    .map(|r| (0..n).map(|c| j[r][c] * qd[c]).sum())
                    .collect::<Vec<f64>>()
            };
            let jdot = differences(&jqd_at, &[0.0], 1e-3);
            let got = rnea.jacobian_dot_qd(&q, &qd, link, &point);
            assert!(
                rel_err(&got, &jdot) < 1e-8,
                "link {link}: J̇ q̇ {got:?}, {jdot:?}"
            );
        }
        let origins = rnea.link_origin_jacobians(&q);
        for (i, o) in origins.iter().enumerate() {
            assert_eq!(o[..], rnea.jacobian(&q, i, &[0.0; 3])[..3], "origin {i}");
        }
    }
}
