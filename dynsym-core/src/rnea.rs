//! Numeric recursive Newton–Euler: the independent oracle for the symbolic derivation.
//!
//! [`Rnea`] folds a [`Robot`] at given parameter values into plain `f64` data once and then
//! evaluates the inverse dynamics `tau = ID(q, qd, qdd, gravity)` by the recursive Newton–Euler
//! algorithm of `MATH.md`, in link-frame coordinates. From it follow the mass matrix
//! `D(q)` (columns `ID(q, 0, e_j, 0)`), the Coriolis/centrifugal torque `C(q, qd)·qd =
//! ID(q, qd, 0, 0)` and the gravity torque `g(q) = ID(q, 0, 0, gravity)`, so that
//! `tau = D qdd + C qd + g`.
//!
//! [`Rnea::mass_matrix_crba`] computes the same `D(q)` by the composite-rigid-body algorithm, in
//! one pass instead of `n`: the numeric baseline for a generated mass matrix.
//!
//! From the same transforms, the kinematics oracle for generated kinematics: the link poses
//! ([`Rnea::link_poses`]), the geometric Jacobian of a point on a link in base-frame axes
//! ([`Rnea::jacobian`], Pinocchio's `LOCAL_WORLD_ALIGNED`), its bias `J̇ q̇`
//! ([`Rnea::jacobian_dot_qd`]) and the position Jacobians of the link origins
//! ([`Rnea::link_origin_jacobians`]).
//!
//! The kinematics are built here, from the model, and share no code with the rest of the crate:
//!
//! - standard DH: `A = Rz(θ) Tz(d) Tx(a) Rx(α)`, joint axis `z_{i−1}`;
//! - modified DH: `A = Rx(α) Tx(a) Rz(θ) Tz(d)`, joint axis `z_i`;
//! - general origin: `A = T(xyz) Rz(yaw) Ry(pitch) Rx(roll) M(q)`, `M` a rotation about (Rodrigues)
//!   or a translation along `axis`, given in the joint frame;
//!
//! with `θ = theta + q + offset` for a revolute joint and `d = d + q + offset` for a prismatic
//! one. Each link's centre of mass and inertia (about the centre of mass, `Ixy = −∫xy dm`) are in
//! its own frame `i` (the distal frame for standard DH).
//!
//! Every joint transform is written as `A_i = B_i · M_i(q_i) · F_i`, with constant `B_i`
//! (previous frame to the joint frame), the joint motion `M_i` about or along a unit axis through
//! the joint frame's origin, and constant `F_i` (moved joint frame to link frame `i`):
//!
//! | frame       | revolute `B`, `M`, `F`               | prismatic `B`, `M`, `F`             |
//! |-------------|--------------------------------------|-------------------------------------|
//! | standard DH | `1`, `Rz(θ)`, `Tz(d) Tx(a) Rx(α)`    | `1`, `Tz(d)`, `Rz(θ) Tx(a) Rx(α)`   |
//! | modified DH | `Rx(α) Tx(a)`, `Rz(θ)`, `Tz(d)`      | `Rx(α) Tx(a)`, `Tz(d)`, `Rz(θ)`     |
//! | origin      | `T(xyz) R(rpy)`, `Rot(axis, θ)`, `1` | `T(xyz) R(rpy)`, `Tr(axis, d)`, `1` |
//!
//! (`Rz(θ)` and `Tz(d)` commute.) The joint axis is invariant under `M`, so its direction `u_i`
//! and, for a revolute joint, a point `c_i` on it are constants in link frame `i`.

use crate::vecmath::{Mat3, Vec3};

use crate::robot::model::{Inertia, JointFrame, JointKind, Quantity, Robot};

/// A rigid transform `x ↦ rot·x + pos` (child coordinates to parent coordinates).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Rigid {
    rot: Mat3,
    pos: Vec3,
}

impl Rigid {
    fn identity() -> Self {
        Rigid {
            rot: Mat3::identity(),
            pos: Vec3::zeros(),
        }
    }

    fn rotation(rot: Mat3) -> Self {
        Rigid {
            rot,
            pos: Vec3::zeros(),
        }
    }

    fn translation(pos: Vec3) -> Self {
        Rigid {
            rot: Mat3::identity(),
            pos,
        }
    }

    /// `self · other`: first `self`, then `other` in the moved frame.
    fn then(&self, other: &Rigid) -> Rigid {
        Rigid {
            rot: self.rot * other.rot,
            pos: self.pos + self.rot * other.pos,
        }
    }
}

fn rot_x(angle: f64) -> Mat3 {
    let (s, c) = angle.sin_cos();
    Mat3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

fn rot_y(angle: f64) -> Mat3 {
    let (s, c) = angle.sin_cos();
    Mat3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

fn rot_z(angle: f64) -> Mat3 {
    let (s, c) = angle.sin_cos();
    Mat3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// Rotation by `angle` about the unit vector `u`: `cos θ·1 + sin θ·[u]× + (1 − cos θ)·u uᵀ`.
fn rodrigues(u: &Vec3, angle: f64) -> Mat3 {
    let (s, c) = angle.sin_cos();
    let k = Mat3::new(0.0, -u.z, u.y, u.z, 0.0, -u.x, -u.y, u.x, 0.0);
    Mat3::identity() * c + k * s + u.outer(u) * (1.0 - c)
}

/// The joint's motion as a rigid transform, for the joint value `v` (angle or displacement).
#[derive(Clone, Copy, Debug, PartialEq)]
enum Motion {
    /// Rotation about `z` (the DH variants).
    RotZ,
    /// Translation along `z` (the DH variants).
    TransZ,
    /// Rotation about a unit axis (general origin).
    Rot(Vec3),
    /// Translation along a unit axis (general origin).
    Trans(Vec3),
}

impl Motion {
    fn at(&self, v: f64) -> Rigid {
        match self {
            Motion::RotZ => Rigid::rotation(rot_z(v)),
            Motion::TransZ => Rigid::translation(Vec3::new(0.0, 0.0, v)),
            Motion::Rot(u) => Rigid::rotation(rodrigues(u, v)),
            Motion::Trans(u) => Rigid::translation(u * v),
        }
    }

    /// The unit axis in the joint frame.
    fn axis(&self) -> Vec3 {
        match self {
            Motion::RotZ | Motion::TransZ => Vec3::z(),
            Motion::Rot(u) | Motion::Trans(u) => *u,
        }
    }
}

/// The constant data of one joint and the link it carries, folded to numbers.
#[derive(Clone, Debug, PartialEq)]
struct JointData {
    kind: JointKind,
    /// The link this joint hangs from (`None`: the base); always an earlier one.
    parent: Option<usize>,
    /// Previous link frame to the joint frame.
    before: Rigid,
    /// The joint's motion.
    motion: Motion,
    /// Moved joint frame to link frame.
    after: Rigid,
    /// The constant added to the coordinate: `theta + offset` or `d + offset`.
    bias: f64,
    /// Unit joint axis in the link frame.
    axis: Vec3,
    /// A point of the joint axis in the link frame (the moved joint frame's origin).
    axis_point: Vec3,
    mass: f64,
    com: Vec3,
    inertia: Mat3,
    /// The link's inertia about its frame's origin (for the composite-rigid-body algorithm).
    body: BodyInertia,
    /// The joint's armature, viscous and Coulomb friction (0 where the description gives none).
    terms: [f64; 3],
}

impl JointData {
    /// `A_i(q)`: the link frame in the previous link frame.
    fn transform(&self, q: f64) -> Rigid {
        self.before
            .then(&self.motion.at(self.bias + q))
            .then(&self.after)
    }
}

/// The inertia of a rigid body (one link, or a composite of links) about a frame's origin, in
/// that frame's coordinates: what the spatial inertia holds, in 3D-vector form.
#[derive(Clone, Copy, Debug, PartialEq)]
struct BodyInertia {
    mass: f64,
    /// The first moment `m·c`, `c` the centre of mass.
    moment: Vec3,
    /// The rotational inertia about the origin, `Σ m (|r|² 1 − r rᵀ)`.
    inertia: Mat3,
}

impl BodyInertia {
    /// A body of mass `mass` with its centre of mass at `com` and inertia `inertia_com` about
    /// it (parallel-axis theorem).
    fn new(mass: f64, com: Vec3, inertia_com: Mat3) -> BodyInertia {
        let shift = Mat3::identity() * com.norm_squared() - com.outer(&com);
        BodyInertia {
            mass,
            moment: com * mass,
            inertia: inertia_com + shift * mass,
        }
    }

    /// The same body about another frame's origin, in its coordinates, `t` mapping this frame
    /// to that one: with `r' = R r + p` and `h = R·moment`,
    /// `I' = R I Rᵀ + (m |p|² + 2 p·h) 1 − m p pᵀ − h pᵀ − p hᵀ`.
    fn transformed(&self, t: &Rigid) -> BodyInertia {
        let (m, p, rot) = (self.mass, t.pos, &t.rot);
        let h = rot * self.moment;
        let rot_i = rot * self.inertia;
        let diagonal = m * p.norm_squared() + 2.0 * p.dot(&h);
        // Symmetric: one triangle.
        let mut inertia = Mat3::zeros();
        for a in 0..3 {
            for b in a..3 {
                let mut x = rot_i.row_dot(a, rot, b) - m * p[a] * p[b] - h[a] * p[b] - p[a] * h[b];
                if a == b {
                    x += diagonal;
                }
                inertia[(a, b)] = x;
                inertia[(b, a)] = x;
            }
        }
        BodyInertia {
            mass: m,
            moment: h + p * m,
            inertia,
        }
    }

    fn add(&mut self, other: &BodyInertia) {
        self.mass += other.mass;
        self.moment += other.moment;
        self.inertia += other.inertia;
    }

    /// The momentum (linear, angular about the origin) of the body moving with angular velocity
    /// `omega` and velocity `v` of the origin: `(m v + ω × h, I ω + h × v)`.
    fn momentum(&self, omega: &Vec3, v: &Vec3) -> (Vec3, Vec3) {
        (
            v * self.mass + omega.cross(&self.moment),
            self.inertia * omega + self.moment.cross(v),
        )
    }
}

/// One link's motion from the forward recursion, in its own frame `i`.
#[derive(Clone, Copy, Debug)]
struct LinkMotion {
    /// `A_i(q_i)`: frame `i` in frame `i − 1`.
    transform: Rigid,
    /// Angular velocity of link `i`.
    omega: Vec3,
    /// Angular acceleration of link `i`.
    omega_dot: Vec3,
    /// Linear acceleration of frame `i`'s origin.
    accel: Vec3,
}

fn vector(v: &[Quantity; 3], params: &[f64]) -> Vec3 {
    Vec3::new(v[0].eval(params), v[1].eval(params), v[2].eval(params))
}

fn inertia_matrix(inertia: &Inertia, params: &[f64]) -> Mat3 {
    let m = inertia.matrix();
    Mat3::from_fn(|r, c| m[r][c].eval(params))
}

/// Numeric model: constant per-joint data precomputed from a Robot at given parameter values.
///
/// Built once by [`Rnea::new`]; every evaluation is then plain `f64` arithmetic.
#[derive(Clone, Debug, PartialEq)]
pub struct Rnea {
    joints: Vec<JointData>,
    gravity: [f64; 3],
}

impl Rnea {
    /// Folds `robot` at the parameter values `params` (indexed like [`Robot::parameters`]; for
    /// example [`Robot::parameter_values`]).
    ///
    /// General-origin axes are normalised here (they are unit already in a validated model).
    ///
    /// # Panics
    ///
    /// If a quantity refers to a parameter index outside `params`.
    pub fn new(robot: &Robot, params: &[f64]) -> Rnea {
        let joints = robot
            .links
            .iter()
            .enumerate()
            .map(|(i, link)| {
                assert!(
                    link.parent.is_none_or(|p| p < i),
                    "link {i}'s parent {:?} is not an earlier link",
                    link.parent
                );
                let joint = &link.joint;
                let kind = joint.kind;
                let offset = joint.offset.eval(params);
                let revolute = kind == JointKind::Revolute;
                let (before, motion, after, bias) = match &joint.frame {
                    JointFrame::Dh(dh) => {
                        let (a, alpha) = (dh.a.eval(params), dh.alpha.eval(params));
                        let (d, theta) = (dh.d.eval(params), dh.theta.eval(params));
                        let tail = Rigid::translation(Vec3::new(a, 0.0, 0.0))
                            .then(&Rigid::rotation(rot_x(alpha)));
                        if revolute {
                            let after = Rigid::translation(Vec3::new(0.0, 0.0, d)).then(&tail);
                            (Rigid::identity(), Motion::RotZ, after, theta + offset)
                        } else {
                            let after = Rigid::rotation(rot_z(theta)).then(&tail);
                            (Rigid::identity(), Motion::TransZ, after, d + offset)
                        }
                    }
                    JointFrame::ModifiedDh(dh) => {
                        let (a, alpha) = (dh.a.eval(params), dh.alpha.eval(params));
                        let (d, theta) = (dh.d.eval(params), dh.theta.eval(params));
                        let before = Rigid::rotation(rot_x(alpha))
                            .then(&Rigid::translation(Vec3::new(a, 0.0, 0.0)));
                        if revolute {
                            let after = Rigid::translation(Vec3::new(0.0, 0.0, d));
                            (before, Motion::RotZ, after, theta + offset)
                        } else {
                            let after = Rigid::rotation(rot_z(theta));
                            (before, Motion::TransZ, after, d + offset)
                        }
                    }
                    JointFrame::Origin { xyz, rpy, axis } => {
                        let [roll, pitch, yaw] = [0, 1, 2].map(|k| rpy[k].eval(params));
                        let rot = rot_z(yaw) * rot_y(pitch) * rot_x(roll);
                        let before = Rigid {
                            rot,
                            pos: vector(xyz, params),
                        };
                        let u = vector(axis, params).normalize();
                        let motion = if revolute {
                            Motion::Rot(u)
                        } else {
                            Motion::Trans(u)
                        };
                        (before, motion, Rigid::identity(), offset)
                    }
                };
                // The axis passes through the moved joint frame's origin with direction
                // `motion.axis()` there; `after` maps that frame to the link frame.
                let after_inv = after.rot.transpose();
                let (mass, com) = (link.mass.eval(params), vector(&link.com, params));
                let inertia = inertia_matrix(&link.inertia, params);
                JointData {
                    kind,
                    parent: link.parent,
                    before,
                    motion,
                    after,
                    bias,
                    axis: after_inv * motion.axis(),
                    axis_point: -(after_inv * after.pos),
                    mass,
                    com,
                    inertia,
                    body: BodyInertia::new(mass, com, inertia),
                    terms: joint
                        .dynamics
                        .fields()
                        .map(|f| f.as_ref().map_or(0.0, |x| x.eval(params))),
                }
            })
            .collect();
        Rnea {
            joints,
            gravity: robot.gravity.each_ref().map(|g| g.eval(params)),
        }
    }

    /// Degrees of freedom: one per joint.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The robot's gravity vector at these parameter values.
    pub fn gravity(&self) -> [f64; 3] {
        self.gravity
    }

    /// ID(q, qd, qdd, gravity): joint forces/torques.
    ///
    /// `gravity` is the gravity acceleration in the base frame (for example `[0, 0, −9.81]`).
    /// Entry `i` is the torque about joint `i`'s axis (revolute) or the force along it
    /// (prismatic) that its parent (link `i − 1` in a chain) exerts on link `i`, with no
    /// external force at the leaves,
    /// plus the joint's rotor `Ia qdd` where the description gives an armature. No friction:
    /// that is [`Rnea::torques`]' (and [`Rnea::friction`]).
    ///
    /// # Panics
    ///
    /// If `q`, `qd` or `qdd` does not have [`Rnea::dof`] entries.
    pub fn inverse_dynamics(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        gravity: [f64; 3],
    ) -> Vec<f64> {
        let n = self.dof();
        assert_eq!(q.len(), n, "q has {} entries, expected {n}", q.len());
        assert_eq!(qd.len(), n, "qd has {} entries, expected {n}", qd.len());
        assert_eq!(qdd.len(), n, "qdd has {} entries, expected {n}", qdd.len());

        // Forward: the base accelerates at −g so that gravity is included.
        let motions = self.forward(q, qd, qdd, -Vec3::from(gravity));
        let mut forces = Vec::with_capacity(n);
        let mut moments = Vec::with_capacity(n);
        for (joint, m) in self.joints.iter().zip(&motions) {
            let (omega, omega_dot) = (m.omega, m.omega_dot);
            let com = joint.com;
            let a_com = m.accel + omega_dot.cross(&com) + omega.cross(&omega.cross(&com));
            forces.push(a_com * joint.mass);
            moments.push(joint.inertia * omega_dot + omega.cross(&(joint.inertia * omega)));
        }

        // Backward, children before parents: f, n = force and moment (about o_i) that the
        // parent exerts on link i, in frame i; each child's, moved into its parent's frame, is
        // summed into the parent's `carried`; nothing acts on a leaf.
        let mut tau = vec![0.0; n];
        let mut carried: Vec<Option<(Vec3, Vec3)>> = vec![None; n];
        for i in (0..n).rev() {
            let joint = &self.joints[i];
            let (f_child, m_child) = carried[i].unwrap_or((Vec3::zeros(), Vec3::zeros()));
            let f = forces[i] + f_child;
            let m = moments[i] + joint.com.cross(&forces[i]) + m_child;
            tau[i] = match joint.kind {
                JointKind::Revolute => (m - joint.axis_point.cross(&f)).dot(&joint.axis),
                JointKind::Prismatic => f.dot(&joint.axis),
            } + joint.terms[0] * qdd[i];
            if let Some(p) = joint.parent {
                let t = &motions[i].transform;
                let fc = t.rot * f;
                let mc = t.rot * m + t.pos.cross(&fc);
                carried[p] = Some(match carried[p] {
                    Some((fp, mp)) => (fp + fc, mp + mc),
                    None => (fc, mc),
                });
            }
        }
        tau
    }

    /// The joints' friction `Fv qd + Fc sgn(qd)` (`sgn(0) = 0`), zeros for a rigid-body model.
    ///
    /// # Panics
    ///
    /// If `qd` does not have [`Rnea::dof`] entries.
    pub fn friction(&self, qd: &[f64]) -> Vec<f64> {
        assert_eq!(qd.len(), self.dof(), "qd has {} entries", qd.len());
        self.joints
            .iter()
            .zip(qd)
            .map(|(j, &v)| {
                let sign = if v > 0.0 {
                    1.0
                } else if v < 0.0 {
                    -1.0
                } else {
                    0.0
                };
                j.terms[1] * v + j.terms[2] * sign
            })
            .collect()
    }

    /// The forward recursion of [`Rnea::inverse_dynamics`]: per link `i`, `A_i(q_i)` (frame `i`
    /// in its parent's) and the angular velocity, angular acceleration and linear acceleration
    /// of frame `i`'s origin, in frame `i`, each from its parent's, the base origin
    /// accelerating at `base_accel` (base frame) and at rest. Lengths are the caller's to check.
    fn forward(&self, q: &[f64], qd: &[f64], qdd: &[f64], base_accel: Vec3) -> Vec<LinkMotion> {
        let mut motions: Vec<LinkMotion> = Vec::with_capacity(self.dof());
        for (i, joint) in self.joints.iter().enumerate() {
            let (omega, omega_dot, accel) = match joint.parent {
                Some(p) => (motions[p].omega, motions[p].omega_dot, motions[p].accel),
                None => (Vec3::zeros(), Vec3::zeros(), base_accel),
            };
            let t = joint.transform(q[i]);
            let rt = t.rot.transpose();
            let w = rt * omega;
            let wd = rt * omega_dot;
            let a = rt * accel;
            // Origin of frame i seen from the origin of its parent's frame, in frame i.
            let r = rt * t.pos;
            let u = joint.axis;
            let (omega, omega_dot, accel) = match joint.kind {
                JointKind::Revolute => {
                    let c = joint.axis_point;
                    let omega = w + u * qd[i];
                    let omega_dot = wd + u * qdd[i] + w.cross(&(u * qd[i]));
                    // The axis point c is fixed in both links: carry the acceleration from
                    // the parent's origin to c on the parent, then from c to o_i on link i.
                    let to_c = r + c;
                    let a_c = a + wd.cross(&to_c) + w.cross(&w.cross(&to_c));
                    let from_c = -c;
                    let accel = a_c + omega_dot.cross(&from_c) + omega.cross(&omega.cross(&from_c));
                    (omega, omega_dot, accel)
                }
                JointKind::Prismatic => (
                    w,
                    wd,
                    a + wd.cross(&r)
                        + w.cross(&w.cross(&r))
                        + u * qdd[i]
                        + w.cross(&(u * qd[i])) * 2.0,
                ),
            };
            motions.push(LinkMotion {
                transform: t,
                omega,
                omega_dot,
                accel,
            });
        }
        motions
    }

    /// The whole model's tau with the robot's own gravity: [`Rnea::inverse_dynamics`] plus
    /// [`Rnea::friction`].
    ///
    /// # Panics
    ///
    /// As [`Rnea::inverse_dynamics`].
    pub fn torques(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
        let rigid = self.inverse_dynamics(q, qd, qdd, self.gravity);
        let friction = self.friction(qd);
        rigid.iter().zip(friction).map(|(t, f)| t + f).collect()
    }

    /// `qdd` with `D qdd = tau − torques(q, qd, 0)` (friction included), by an LU solve of
    /// [`Rnea::mass_matrix`]: the forward dynamics of the oracle. `None` where `D` is singular.
    ///
    /// # Panics
    ///
    /// If `q`, `qd` or `tau` does not have [`Rnea::dof`] entries.
    pub fn forward_dynamics(&self, q: &[f64], qd: &[f64], tau: &[f64]) -> Option<Vec<f64>> {
        let n = self.dof();
        let d = self.mass_matrix(q);
        let h = self.torques(q, qd, &vec![0.0; n]);
        let rhs = (0..n).map(|i| tau[i] - h[i]).collect();
        crate::vecmath::lu_solve(d, rhs)
    }

    /// D(q), column j = ID(q, 0, e_j, 0); returned as rows (Vec of rows), symmetric up to roundoff.
    ///
    /// # Panics
    ///
    /// If `q` does not have [`Rnea::dof`] entries.
    pub fn mass_matrix(&self, q: &[f64]) -> Vec<Vec<f64>> {
        let n = self.dof();
        let zero = vec![0.0; n];
        let mut rows = vec![vec![0.0; n]; n];
        for j in 0..n {
            let mut e = zero.clone();
            e[j] = 1.0;
            let column = self.inverse_dynamics(q, &zero, &e, [0.0; 3]);
            for (row, value) in rows.iter_mut().zip(column) {
                row[j] = value;
            }
        }
        rows
    }

    /// D(q) by the composite-rigid-body algorithm (Featherstone's CRBA, in 3D-vector form, in
    /// base coordinates like Pinocchio's); returned as rows, like [`Rnea::mass_matrix`], and
    /// exactly symmetric.
    ///
    /// Each link's inertia about the base origin, summed from the leaves into the composite
    /// inertia `I_i` of link `i`'s subtree; joint `j`'s unit motion `S_j` (angular velocity,
    /// velocity of the base origin); then `D_ji = S_jᵀ I_i S_i` for `j` on the path to `i`, the
    /// power of the momentum `I_i S_i` on `S_j` (zero for `j` on another branch). No force is carried from frame to frame: `O(n)` matrix work and `O(n²)` dot
    /// products.
    ///
    /// # Panics
    ///
    /// If `q` does not have [`Rnea::dof`] entries.
    pub fn mass_matrix_crba(&self, q: &[f64]) -> Vec<Vec<f64>> {
        let n = self.dof();
        assert_eq!(q.len(), n, "q has {} entries, expected {n}", q.len());
        let frames = self.frames(q);
        let mut composite = Vec::with_capacity(n);
        let mut motions = Vec::with_capacity(n);
        for (joint, (pose, _, _)) in self.joints.iter().zip(&frames) {
            let axis = pose.rot * joint.axis;
            motions.push(match joint.kind {
                JointKind::Revolute => {
                    let point = pose.rot * joint.axis_point + pose.pos;
                    (axis, point.cross(&axis))
                }
                JointKind::Prismatic => (Vec3::zeros(), axis),
            });
            composite.push(joint.body.transformed(pose));
        }
        for i in (0..n).rev() {
            if let Some(p) = self.joints[i].parent {
                let outer = composite[i];
                composite[p].add(&outer);
            }
        }
        let mut rows = vec![vec![0.0; n]; n];
        for (i, row) in rows.iter_mut().enumerate() {
            row[i] = self.joints[i].terms[0];
        }
        for i in 0..n {
            let (omega, v) = &motions[i];
            let (f, m) = composite[i].momentum(omega, v);
            for j in self.path(i) {
                let (omega_j, v_j) = &motions[j];
                let d = omega_j.dot(&m) + v_j.dot(&f) + rows[i][j];
                rows[i][j] = d;
                rows[j][i] = d;
            }
        }
        rows
    }

    /// C(q,qd)·qd = ID(q, qd, 0, 0).
    ///
    /// # Panics
    ///
    /// If `q` or `qd` does not have [`Rnea::dof`] entries.
    pub fn coriolis_torque(&self, q: &[f64], qd: &[f64]) -> Vec<f64> {
        self.inverse_dynamics(q, qd, &vec![0.0; self.dof()], [0.0; 3])
    }

    /// g(q) = ID(q, 0, 0, gravity).
    ///
    /// Uses the robot's own gravity ([`Rnea::gravity`]).
    ///
    /// # Panics
    ///
    /// If `q` does not have [`Rnea::dof`] entries.
    pub fn gravity_torque(&self, q: &[f64]) -> Vec<f64> {
        let zero = vec![0.0; self.dof()];
        self.inverse_dynamics(q, &zero, &zero, self.gravity)
    }

    /// Each link's potential energy `−m_i g⃗ · r_c,i`, by forward kinematics (the centre of mass
    /// `r_c,i` in the base frame), so that a test can compare the sum with a scale of its own
    /// (the sum of the terms' magnitudes).
    ///
    /// # Panics
    ///
    /// If `q` does not have [`Rnea::dof`] entries.
    pub fn potential_energy_terms(&self, q: &[f64]) -> Vec<f64> {
        assert_eq!(q.len(), self.dof(), "q has {} entries", q.len());
        let g = Vec3::from(self.gravity);
        self.joints
            .iter()
            .zip(self.frames(q))
            .map(|(joint, (pose, _, _))| {
                let com = pose.rot * joint.com + pose.pos;
                -joint.mass * g.dot(&com)
            })
            .collect()
    }

    /// The potential energy `P = −Σ m_i g⃗ · r_c,i`.
    ///
    /// # Panics
    ///
    /// As [`Rnea::potential_energy_terms`].
    pub fn potential_energy(&self, q: &[f64]) -> f64 {
        self.potential_energy_terms(q).iter().sum()
    }

    /// `∂D/∂q_k` at `q`, rows, by the fourth-order central difference of [`Rnea::mass_matrix`]
    /// with step `h` (relative error about `1e-12` at `h = 1e-3`).
    fn mass_matrix_derivative(&self, q: &[f64], k: usize, h: f64) -> Vec<Vec<f64>> {
        let at = |s: f64| {
            let mut x = q.to_vec();
            x[k] += s * h;
            self.mass_matrix(&x)
        };
        let (p1, m1, p2, m2) = (at(1.0), at(-1.0), at(2.0), at(-2.0));
        let n = self.dof();
        (0..n)
            .map(|i| {
                (0..n)
                    .map(|j| (8.0 * (p1[i][j] - m1[i][j]) - (p2[i][j] - m2[i][j])) / (12.0 * h))
                    .collect()
            })
            .collect()
    }

    /// The Christoffel Coriolis matrix by its definition (`MATH.md`): `C_kj = Σ_i c_ijk qd_i`,
    /// `c_ijk = ½ (∂d_kj/∂q_i + ∂d_ki/∂q_j − ∂d_ij/∂q_k)`, the derivatives of [`Rnea::mass_matrix`]
    /// by fourth-order central differences (step `1e-3`: relative error about `1e-11`). An oracle
    /// for tests, independent of every symbolic algorithm; rows.
    ///
    /// # Panics
    ///
    /// If `q` or `qd` does not have [`Rnea::dof`] entries.
    pub fn christoffel_matrix(&self, q: &[f64], qd: &[f64]) -> Vec<Vec<f64>> {
        let n = self.dof();
        assert_eq!(qd.len(), n, "qd has {} entries", qd.len());
        let dd: Vec<Vec<Vec<f64>>> = (0..n)
            .map(|k| self.mass_matrix_derivative(q, k, 1e-3))
            .collect();
        (0..n)
            .map(|k| {
                (0..n)
                    .map(|j| {
                        (0..n)
                            .map(|i| 0.5 * (dd[i][k][j] + dd[j][k][i] - dd[k][i][j]) * qd[i])
                            .sum()
                    })
                    .collect()
            })
            .collect()
    }

    // ------------------------------------------------------------------------ kinematics
    //
    // Built from the joint transforms above (`A_i = B_i M_i(q_i) F_i`, the constant axis `u_i`
    // and axis point `c_i` in frame `i`), nothing else: an oracle for generated kinematics.

    /// Per link `i`: the pose of frame `i` in the base frame, and its joint's unit axis `u_i` and
    /// axis point `c_i` in base coordinates. Lengths are the caller's to check.
    fn frames(&self, q: &[f64]) -> Vec<(Rigid, Vec3, Vec3)> {
        let mut frames: Vec<(Rigid, Vec3, Vec3)> = Vec::with_capacity(q.len());
        for (joint, &qi) in self.joints.iter().zip(q) {
            let pose = match joint.parent {
                Some(p) => frames[p].0.then(&joint.transform(qi)),
                None => Rigid::identity().then(&joint.transform(qi)),
            };
            let axis = pose.rot * joint.axis;
            let point = pose.rot * joint.axis_point + pose.pos;
            frames.push((pose, axis, point));
        }
        frames
    }

    /// The links from the base to link `i` (its ancestors, then `i`), base first.
    fn path(&self, i: usize) -> Vec<usize> {
        let mut path = vec![i];
        while let Some(p) = self.joints[*path.last().expect("not empty")].parent {
            path.push(p);
        }
        path.reverse();
        path
    }

    /// Joint `j`'s column of a point's geometric Jacobian, the point at `p` (base coordinates)
    /// moving with a link at or after `j`: `(u × (p − c), u)` for a revolute joint, `(u, 0)` for
    /// a prismatic one (linear, angular).
    fn column(&self, j: usize, frame: &(Rigid, Vec3, Vec3), p: &Vec3) -> (Vec3, Vec3) {
        let (_, u, c) = frame;
        match self.joints[j].kind {
            JointKind::Revolute => (u.cross(&(p - c)), *u),
            JointKind::Prismatic => (*u, Vec3::zeros()),
        }
    }

    /// The pose of every link frame `i` in the base frame, `T_i = T_λ(i) A_i(q_i)` (`A_1(q_1) ⋯
    /// A_i(q_i)` in a chain), as 4×4
    /// homogeneous matrices, row-major (`T[r][c]`; rows 0–2 `[R | p]`, row 3 `[0 0 0 1]`).
    ///
    /// Frame `i` is the one link `i`'s inertia is given in: the distal frame `i` for standard DH,
    /// frame `i` at joint `i` for modified DH, and for a general origin (a URDF joint) the
    /// joint's child link frame after the joint's motion.
    ///
    /// # Panics
    ///
    /// If `q` does not have [`Rnea::dof`] entries.
    pub fn link_poses(&self, q: &[f64]) -> Vec<[[f64; 4]; 4]> {
        let n = self.dof();
        assert_eq!(q.len(), n, "q has {} entries, expected {n}", q.len());
        self.frames(q)
            .iter()
            .map(|(pose, _, _)| {
                let (r, p) = (&pose.rot, &pose.pos);
                [
                    [r[(0, 0)], r[(0, 1)], r[(0, 2)], p.x],
                    [r[(1, 0)], r[(1, 1)], r[(1, 2)], p.y],
                    [r[(2, 0)], r[(2, 1)], r[(2, 2)], p.z],
                    [0.0, 0.0, 0.0, 1.0],
                ]
            })
            .collect()
    }

    /// The geometric Jacobian of the point `point` (coordinates in frame `link`, see
    /// [`Rnea::link_poses`]) moving with link `link` (0-based): 6 rows × [`Rnea::dof`] columns,
    /// `[v; ω] = J q̇`, rows 0–2 the linear velocity of the point and rows 3–5 the angular
    /// velocity of the link, both in base-frame axes (Pinocchio's `LOCAL_WORLD_ALIGNED`).
    ///
    /// Column `j` of a joint on the path from the base to `link` is `[u_j × (p − c_j); u_j]` for
    /// a revolute joint and `[u_j; 0]` for a prismatic one, with `u_j` the joint's unit axis,
    /// `c_j` a point of it and `p` the point, all in base coordinates; the other columns (joints
    /// after `link`, or on other branches) are zero.
    ///
    /// # Panics
    ///
    /// If `q` does not have [`Rnea::dof`] entries or `link` is not below it.
    pub fn jacobian(&self, q: &[f64], link: usize, point: &[f64; 3]) -> Vec<Vec<f64>> {
        let n = self.dof();
        assert_eq!(q.len(), n, "q has {} entries, expected {n}", q.len());
        assert!(
            link < n,
            "link {link} out of range: the robot has {n} links"
        );
        let frames = self.frames(&q[..=link]);
        let pose = &frames[link].0;
        let p = pose.rot * Vec3::from(*point) + pose.pos;
        let mut rows = vec![vec![0.0; n]; 6];
        for j in self.path(link) {
            let (linear, angular) = self.column(j, &frames[j], &p);
            for r in 0..3 {
                rows[r][j] = linear[r];
                rows[r + 3][j] = angular[r];
            }
        }
        rows
    }

    /// `J̇(q, q̇) q̇` of [`Rnea::jacobian`]`(q, link, point)`: `[p̈; ω̇]` at `q̈ = 0`, the classical
    /// acceleration of the point (the second time derivative of its base coordinates) and the
    /// angular acceleration of the link, in base-frame axes — the acceleration bias that
    /// operational-space control subtracts (`[p̈; ω̇] = J q̈ + J̇ q̇`).
    ///
    /// By the forward recursion of [`Rnea::inverse_dynamics`] at `q̈ = 0` with no gravity, the
    /// point's acceleration `a_o + ω̇ × r + ω × (ω × r)` from that of the frame origin.
    ///
    /// # Panics
    ///
    /// If `q` or `qd` does not have [`Rnea::dof`] entries or `link` is not below it.
    pub fn jacobian_dot_qd(
        &self,
        q: &[f64],
        qd: &[f64],
        link: usize,
        point: &[f64; 3],
    ) -> [f64; 6] {
        let n = self.dof();
        assert_eq!(q.len(), n, "q has {} entries, expected {n}", q.len());
        assert_eq!(qd.len(), n, "qd has {} entries, expected {n}", qd.len());
        assert!(
            link < n,
            "link {link} out of range: the robot has {n} links"
        );
        let zero = vec![0.0; n];
        let motions = self.forward(q, qd, &zero, Vec3::zeros());
        let rot = self
            .path(link)
            .iter()
            .fold(Mat3::identity(), |rot, &j| rot * motions[j].transform.rot);
        let m = &motions[link];
        let r = Vec3::from(*point);
        let a = rot * (m.accel + m.omega_dot.cross(&r) + m.omega.cross(&m.omega.cross(&r)));
        let wd = rot * m.omega_dot;
        [a.x, a.y, a.z, wd.x, wd.y, wd.z]
    }

    /// The position Jacobian of every link frame's origin: entry `i` is 3 rows × [`Rnea::dof`]
    /// columns, rows 0–2 of [`Rnea::jacobian`]`(q, i, &[0.0; 3])` (base-frame axes), computed in
    /// one pass — what maps a Cartesian force `F_i` on origin `i` to joint space, `τ = J_iᵀ F_i`.
    ///
    /// # Panics
    ///
    /// If `q` does not have [`Rnea::dof`] entries.
    pub fn link_origin_jacobians(&self, q: &[f64]) -> Vec<Vec<Vec<f64>>> {
        let n = self.dof();
        assert_eq!(q.len(), n, "q has {} entries, expected {n}", q.len());
        let frames = self.frames(q);
        frames
            .iter()
            .enumerate()
            .map(|(i, (pose, _, _))| {
                let mut rows = vec![vec![0.0; n]; 3];
                for j in self.path(i) {
                    let (linear, _) = self.column(j, &frames[j], &pose.pos);
                    for (r, row) in rows.iter_mut().enumerate() {
                        row[j] = linear[r];
                    }
                }
                rows
            })
            .collect()
    }
}

/// `∂f/∂x` by fourth-order central differences with `step` (truncation `O(step⁴)`), row-major:
/// row `i` the output `f_i`, column `j` the input `x_j`.
pub fn differences(f: &dyn Fn(&[f64]) -> Vec<f64>, x: &[f64], step: f64) -> Vec<f64> {
    let at = |j: usize, s: f64| {
        let mut y = x.to_vec();
        y[j] += s * step;
        f(&y)
    };
    let columns: Vec<Vec<f64>> = (0..x.len())
        .map(|j| {
            let (p1, m1, p2, m2) = (at(j, 1.0), at(j, -1.0), at(j, 2.0), at(j, -2.0));
            (0..p1.len())
                .map(|i| (8.0 * (p1[i] - m1[i]) - (p2[i] - m2[i])) / (12.0 * step))
                .collect()
        })
        .collect();
    let m = columns.first().map_or(0, Vec::len);
    (0..m)
        .flat_map(|i| columns.iter().map(move |c| c[i]))
        .collect()
}

#[cfg(test)]
mod tests;
