//! Nanoseconds per call of the generated kinematics functions (numeric mode: `link_poses`,
//! `frame_pose`, `jacobian`, `jacobian_dot_qd`, `link_origin_jacobians`) of the Panda (the URDF
//! cut at `panda_hand`, so the tip frame is `panda_link7`, and the YAML) and the UR5 (URDF),
//! against two numeric baselines in the same run:
//!
//! - `rnea_*`: the numeric Newton–Euler's own transforms (`Rnea::link_poses`, `Rnea::jacobian`,
//!   …; `Vec`-based, allocating);
//! - `hand_*`: what a user would write by hand on fixed-size nalgebra types, non-allocating:
//!   constant joint placements (`Matrix3` + `Vector3`) precomputed from the loaded robot, each
//!   pose composed as `T_{i-1} · placement_i · Rot(u_i, q_i)` (Rodrigues), the Jacobian columns
//!   `[u × (p − o); u]`, `J̇ q̇` by the forward velocity/acceleration recursion at `q̈ = 0`;
//!   `hand_iso_link_poses` the same poses composed as `Isometry3` (unit quaternions).
//!
//! `sin_cos_xN` is N calls of `f64::sin_cos` on the state's `q`, to see what part of
//! `link_poses` the trigonometry is.
//!
//! `cargo bench -p dynsym-tests --bench kinematics [-- --warm-up-time 1 --measurement-time 3]`
//!
//! Each robot's operation counts are printed once, before its benchmarks, and every baseline is
//! checked against the generated code (≤ 1e-9) on all states first. Every call takes the next
//! of 64 precomputed random states; inputs and outputs go through `black_box`.

// The UR5's folded URDF numbers include 1.570796… and 3.14159… literals, which the generated
// code does not yet exempt from `clippy::approx_constant`.
#![allow(clippy::approx_constant)]

use criterion::{Criterion, criterion_group, criterion_main};
use dynsym::Kinematics;
use dynsym_core::codegen::{Functions, Options, select};
use dynsym_core::expr::Pool;
use dynsym_core::kinematics::Mode;
use dynsym_core::rnea::Rnea;
use dynsym_core::robot::{self, JointFrame, JointKind, LoadOptions, Robot};
use dynsym_tests::{Rng, robots_dir};
use nalgebra::{Isometry3, Matrix3, Translation3, Unit, UnitQuaternion, Vector3};
use std::hint::black_box;

mod common;
use common::{STATES, cycle};

const KINEMATICS: &str = "link_poses, link_origin_jacobians, frame_pose, jacobian, jacobian_dot_qd";

#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "../robots/panda.urdf",
    tip = "panda_hand",
    numeric,
    functions = "link_poses, link_origin_jacobians, frame_pose, jacobian, jacobian_dot_qd"
)]
struct PandaUrdf;

#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "../robots/panda.yaml",
    numeric,
    functions = "link_poses, link_origin_jacobians, frame_pose, jacobian, jacobian_dot_qd"
)]
struct PandaYaml;

#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "../robots/ur5.urdf",
    numeric,
    functions = "link_poses, link_origin_jacobians, frame_pose, jacobian, jacobian_dot_qd"
)]
struct Ur5;

/// One random state, as arrays and as vectors for the RNEA.
struct State<const N: usize> {
    q: [f64; N],
    qd: [f64; N],
    q_vec: Vec<f64>,
    qd_vec: Vec<f64>,
}

fn states<const N: usize>() -> Vec<State<N>> {
    let mut rng = Rng::new(0x6b1e ^ N as u64);
    (0..STATES)
        .map(|_| {
            let q_vec = rng.vector(N, std::f64::consts::PI);
            let qd_vec = rng.vector(N, 2.0);
            State {
                q: q_vec.clone().try_into().unwrap(),
                qd: qd_vec.clone().try_into().unwrap(),
                q_vec,
                qd_vec,
            }
        })
        .collect()
}

/// One joint of the hand-written kinematics: the constant placement of the joint frame in the
/// previous link frame, the joint's unit axis in the joint frame, and its offset.
#[derive(Clone, Copy)]
struct HandJoint {
    rot: Matrix3<f64>,
    /// `rot · [u]×` and `rot · [u]×²`, `u` the axis in the joint frame.
    rot_sin: Matrix3<f64>,
    rot_vers: Matrix3<f64>,
    pos: Vector3<f64>,
    /// The axis in the previous link frame, `rot · u`.
    axis: Vector3<f64>,
    /// The axis in the joint frame.
    motion_axis: Vector3<f64>,
    revolute: bool,
    offset: f64,
    /// The placement as an isometry, for [`Hand::link_poses_iso`].
    iso: Isometry3<f64>,
}

/// Forward kinematics as a user would write it by hand on fixed-size nalgebra types.
struct Hand<const N: usize> {
    joints: [HandJoint; N],
}

/// Link frames: rotation and origin in the base frame, and the joint axis in base axes.
type Frames<const N: usize> = [(Matrix3<f64>, Vector3<f64>, Vector3<f64>); N];

fn homogeneous(rot: &Matrix3<f64>, pos: &Vector3<f64>) -> [[f64; 4]; 4] {
    [
        [rot[(0, 0)], rot[(0, 1)], rot[(0, 2)], pos.x],
        [rot[(1, 0)], rot[(1, 1)], rot[(1, 2)], pos.y],
        [rot[(2, 0)], rot[(2, 1)], rot[(2, 2)], pos.z],
        [0.0, 0.0, 0.0, 1.0],
    ]
}

impl<const N: usize> Hand<N> {
    /// From a loaded robot whose joints all have a general origin (URDF-style).
    fn new(robot: &Robot) -> Hand<N> {
        let params = robot.parameter_values();
        let joints: Vec<HandJoint> = robot
            .links
            .iter()
            .map(|link| {
                let JointFrame::Origin { xyz, rpy, axis } = &link.joint.frame else {
                    panic!(
                        "{}: the hand-written baseline takes origins only",
                        link.name
                    )
                };
                let [x, y, z] = xyz.each_ref().map(|v| v.eval(&params));
                let [roll, pitch, yaw] = rpy.each_ref().map(|v| v.eval(&params));
                let [ax, ay, az] = axis.each_ref().map(|v| v.eval(&params));
                let r = robot::rpy_rotation([roll, pitch, yaw]);
                let rot = Matrix3::from_fn(|i, j| r[i][j]);
                let pos = Vector3::new(x, y, z);
                let iso = Isometry3::from_parts(
                    Translation3::from(pos),
                    UnitQuaternion::from_matrix(&rot),
                );
                let u = Vector3::new(ax, ay, az).normalize();
                let k = u.cross_matrix();
                HandJoint {
                    rot,
                    rot_sin: rot * k,
                    rot_vers: rot * k * k,
                    pos,
                    axis: rot * u,
                    motion_axis: u,
                    revolute: link.joint.kind == JointKind::Revolute,
                    offset: link.joint.offset.eval(&params),
                    iso,
                }
            })
            .collect();
        Hand {
            joints: joints.try_into().ok().expect("N joints"),
        }
    }

    /// Calls `visit(i, rot, origin, axis)` for every link frame `i`, base to tip: its rotation
    /// and origin in the base frame and its joint's axis in base axes.
    #[inline(always)]
    fn walk(
        &self,
        q: &[f64; N],
        mut visit: impl FnMut(usize, &Matrix3<f64>, &Vector3<f64>, &Vector3<f64>),
    ) {
        let mut rot = Matrix3::identity();
        let mut pos = Vector3::zeros();
        for (i, (j, &qi)) in self.joints.iter().zip(q).enumerate() {
            pos += rot * j.pos;
            let axis = rot * j.axis;
            let v = qi + j.offset;
            if j.revolute {
                // placement · Rot(u, v) = P + sin v · P[u]× + (1 − cos v) · P[u]×².
                let (s, c) = v.sin_cos();
                rot *= j.rot + j.rot_sin * s + j.rot_vers * (1.0 - c);
            } else {
                rot *= j.rot;
                pos += axis * v;
            }
            visit(i, &rot, &pos, &axis);
        }
    }

    /// Every link frame, base to tip.
    #[inline(always)]
    fn frames(&self, q: &[f64; N]) -> Frames<N> {
        let mut out = [(Matrix3::zeros(), Vector3::zeros(), Vector3::zeros()); N];
        self.walk(q, |i, rot, pos, axis| out[i] = (*rot, *pos, *axis));
        out
    }

    fn link_poses(&self, q: &[f64; N]) -> [[[f64; 4]; 4]; N] {
        let mut out = [[[0.0; 4]; 4]; N];
        self.walk(q, |i, rot, pos, _| out[i] = homogeneous(rot, pos));
        out
    }

    /// The same poses composed as isometries (unit quaternions).
    fn link_poses_iso(&self, q: &[f64; N]) -> [[[f64; 4]; 4]; N] {
        let mut pose = Isometry3::identity();
        let mut out = [[[0.0; 4]; 4]; N];
        for ((j, &qi), t) in self.joints.iter().zip(q).zip(out.iter_mut()) {
            pose *= j.iso;
            if j.revolute {
                pose *= UnitQuaternion::from_axis_angle(
                    &Unit::new_unchecked(j.motion_axis),
                    qi + j.offset,
                );
            } else {
                pose *= Translation3::from(j.motion_axis * (qi + j.offset));
            }
            let rot = pose.rotation.to_rotation_matrix();
            *t = homogeneous(rot.matrix(), &pose.translation.vector);
        }
        out
    }

    fn frame_pose(&self, q: &[f64; N]) -> [[f64; 4]; 4] {
        let mut out = [[0.0; 4]; 4];
        self.walk(q, |i, rot, pos, _| {
            if i == N - 1 {
                out = homogeneous(rot, pos);
            }
        });
        out
    }

    /// Joint `j`'s column for a point at `p`: linear part.
    #[inline]
    fn linear(
        &self,
        j: usize,
        frame: &(Matrix3<f64>, Vector3<f64>, Vector3<f64>),
        p: &Vector3<f64>,
    ) -> Vector3<f64> {
        let (_, o, u) = frame;
        if self.joints[j].revolute {
            u.cross(&(p - o))
        } else {
            *u
        }
    }

    fn jacobian(&self, q: &[f64; N]) -> [[f64; N]; 6] {
        let frames = self.frames(q);
        let p = frames[N - 1].1;
        let mut jac = [[0.0; N]; 6];
        for (j, frame) in frames.iter().enumerate() {
            let linear = self.linear(j, frame, &p);
            let angular = if self.joints[j].revolute {
                frame.2
            } else {
                Vector3::zeros()
            };
            for r in 0..3 {
                jac[r][j] = linear[r];
                jac[r + 3][j] = angular[r];
            }
        }
        jac
    }

    fn link_origin_jacobians(&self, q: &[f64; N]) -> [[[f64; N]; 3]; N] {
        let frames = self.frames(q);
        let mut out = [[[0.0; N]; 3]; N];
        for (i, jac) in out.iter_mut().enumerate() {
            let p = frames[i].1;
            for (j, frame) in frames[..=i].iter().enumerate() {
                let linear = self.linear(j, frame, &p);
                for r in 0..3 {
                    jac[r][j] = linear[r];
                }
            }
        }
        out
    }

    /// `J̇ q̇` of the tip: the forward recursion of velocities and accelerations at `q̈ = 0`,
    /// all in base axes (each frame origin lies on its joint's axis).
    fn jacobian_dot_qd(&self, q: &[f64; N], qd: &[f64; N]) -> [f64; 6] {
        let frames = self.frames(q);
        let (mut w, mut wd, mut a) = (Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
        let mut o = Vector3::zeros();
        for ((j, (_, p, u)), &v) in self.joints.iter().zip(&frames).zip(qd) {
            let r = p - o;
            a += wd.cross(&r) + w.cross(&w.cross(&r));
            if j.revolute {
                let wj = u * v;
                wd += w.cross(&wj);
                w += wj;
            } else {
                a += 2.0 * w.cross(&(u * v));
            }
            o = *p;
        }
        [a.x, a.y, a.z, wd.x, wd.y, wd.z]
    }
}

fn assert_close(what: &str, a: &[f64], b: &[f64]) {
    assert_eq!(a.len(), b.len(), "{what}");
    let err = a
        .iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(err <= 1e-9, "{what}: differs by {err:e}");
}

/// The baselines against the generated code on every state.
fn check<R: Kinematics<N>, const N: usize>(
    name: &str,
    states: &[State<N>],
    rnea: &Rnea,
    hand: &Hand<N>,
    p: &R::Params,
) {
    let flat = |t: &[[[f64; 4]; 4]]| t.as_flattened().as_flattened().to_vec();
    let tip = N - 1;
    for s in states {
        let poses = R::link_poses(&s.q, p);
        assert_close(name, &flat(&rnea.link_poses(&s.q_vec)), &flat(&poses));
        assert_close(name, &flat(&hand.link_poses(&s.q)), &flat(&poses));
        assert_close(name, &flat(&hand.link_poses_iso(&s.q)), &flat(&poses));
        let pose = R::frame_pose(&s.q, p);
        assert_close(name, &flat(&[hand.frame_pose(&s.q)]), &flat(&[pose]));
        let jac = R::jacobian(&s.q, p);
        let rnea_jac = rnea.jacobian(&s.q_vec, tip, &[0.0; 3]);
        assert_close(name, &rnea_jac.concat(), jac.as_flattened());
        assert_close(name, hand.jacobian(&s.q).as_flattened(), jac.as_flattened());
        let bias = R::jacobian_dot_qd(&s.q, &s.qd, p);
        let rnea_bias = rnea.jacobian_dot_qd(&s.q_vec, &s.qd_vec, tip, &[0.0; 3]);
        assert_close(name, &rnea_bias, &bias);
        assert_close(name, &hand.jacobian_dot_qd(&s.q, &s.qd), &bias);
        let origins = R::link_origin_jacobians(&s.q, p);
        let rnea_origins = rnea.link_origin_jacobians(&s.q_vec).concat().concat();
        let origins = origins.as_flattened().as_flattened();
        assert_close(name, &rnea_origins, origins);
        assert_close(
            name,
            hand.link_origin_jacobians(&s.q)
                .as_flattened()
                .as_flattened(),
            origins,
        );
    }
}

fn bench_robot<R: Kinematics<N>, const N: usize>(
    c: &mut Criterion,
    name: &str,
    file: &str,
    tip: Option<&str>,
) {
    let options = LoadOptions {
        tip: tip.map(str::to_owned),
        ..LoadOptions::default()
    };
    let robot =
        robot::load_with(&robots_dir().join(file), &options).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(robot.dof(), N, "{file}");
    let rnea = Rnea::new(&robot, &robot.parameter_values());
    let hand = Hand::<N>::new(&robot);

    let mut pool = Pool::new();
    let mut options = Options::new(Mode::Numeric);
    options.selection = select(KINEMATICS).expect("kinematics functions");
    let functions = Functions::with(&mut pool, &robot, &options).expect("generates");
    eprintln!(
        "{name} ({file}, {N} DOF, numeric, frame {}): operation counts",
        functions.frame.name
    );
    for program in functions.programs(&pool) {
        let counts = program.counts();
        eprintln!(
            "  {:<22} {counts} ({} arithmetic)",
            program.name,
            counts.arithmetic()
        );
    }

    let states = states::<N>();
    let p = R::Params::default();
    check::<R, N>(name, &states, &rnea, &hand, &p);
    let tip = N - 1;
    let mut group = c.benchmark_group(name);
    cycle(&mut group, "link_poses", &states, |s| {
        R::link_poses(&s.q, &p)
    });
    cycle(&mut group, "hand_link_poses", &states, |s| {
        hand.link_poses(&s.q)
    });
    cycle(&mut group, "hand_iso_link_poses", &states, |s| {
        hand.link_poses_iso(&s.q)
    });
    cycle(&mut group, "rnea_link_poses", &states, |s| {
        rnea.link_poses(&s.q_vec)
    });
    cycle(&mut group, &format!("sin_cos_x{N}"), &states, |s| {
        s.q.map(|x| black_box(x).sin_cos())
    });
    cycle(&mut group, "frame_pose", &states, |s| {
        R::frame_pose(&s.q, &p)
    });
    cycle(&mut group, "hand_frame_pose", &states, |s| {
        hand.frame_pose(&s.q)
    });
    cycle(&mut group, "jacobian", &states, |s| R::jacobian(&s.q, &p));
    cycle(&mut group, "hand_jacobian", &states, |s| {
        hand.jacobian(&s.q)
    });
    cycle(&mut group, "rnea_jacobian", &states, |s| {
        rnea.jacobian(&s.q_vec, tip, &[0.0; 3])
    });
    cycle(&mut group, "jacobian_dot_qd", &states, |s| {
        R::jacobian_dot_qd(&s.q, &s.qd, &p)
    });
    cycle(&mut group, "hand_jacobian_dot_qd", &states, |s| {
        hand.jacobian_dot_qd(&s.q, &s.qd)
    });
    cycle(&mut group, "rnea_jacobian_dot_qd", &states, |s| {
        rnea.jacobian_dot_qd(&s.q_vec, &s.qd_vec, tip, &[0.0; 3])
    });
    cycle(&mut group, "link_origin_jacobians", &states, |s| {
        R::link_origin_jacobians(&s.q, &p)
    });
    cycle(&mut group, "hand_link_origin_jacobians", &states, |s| {
        hand.link_origin_jacobians(&s.q)
    });
    cycle(&mut group, "rnea_link_origin_jacobians", &states, |s| {
        rnea.link_origin_jacobians(&s.q_vec)
    });
    group.finish();
}

fn bench(c: &mut Criterion) {
    bench_robot::<PandaUrdf, 7>(c, "panda_urdf", "panda.urdf", Some("panda_hand"));
    bench_robot::<PandaYaml, 7>(c, "panda_yaml", "panda.yaml", None);
    bench_robot::<Ur5, 6>(c, "ur5", "ur5.urdf", None);
}

criterion_group!(benches, bench);
criterion_main!(benches);
