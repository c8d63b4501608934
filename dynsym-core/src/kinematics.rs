//! Symbolic kinematics: a robot's quantities lowered into a [`Pool`], joint transforms, link
//! frames, centres of mass and joint motions, all as expanded expressions.
//!
//! Every joint `j` is split as `A_j = pre_j · motion_j(q_j) · post_j` (`MATH.md`'s conventions):
//!
//! | placement | pre | motion | post |
//! | --- | --- | --- | --- |
//! | standard DH | `Tz(d)` or `Rz(θ)` | `Rz(q+offset)` or `Tz(q+offset)` | `Tx(a) Rx(α)` |
//! | modified DH | `Rx(α) Tx(a)` then `Tz(d)` or `Rz(θ)` | as DH | — |
//! | origin | `T(xyz) Rz(yaw) Ry(pitch) Rx(roll)` | about / along `axis` | — |
//!
//! The *joint frame* `J_j` is the frame after `motion_j`: in it joint `j`'s axis is a constant
//! vector through the origin. World kinematics compose the elementary rotations lazily, so that
//! consecutive rotations about the same axis become one rotation by the summed angle: the
//! planar RR's second frame turns by `q1 + q2`, giving `cos(q1 + q2)`, the lecture's `c12`.

use crate::expr::{Budget, ExprId, Number, Pool, Symbol};
use crate::robot::{JointFrame, JointKind, MAX_FIELD_TERMS, Quantity, Robot};

pub(crate) use crate::linalg::{Algebra, M3, V3, identity, mat_vec};
use crate::linalg::{mat_mul, vadd};

pub use crate::robot::Mode;

/// Angles within this distance of a multiple of π/2 are taken as that exact multiple, so that
/// `1.5707963267948966` in a file gives `cos = 0` rather than `6.1e-17`.
pub(crate) const RIGHT_ANGLE_SNAP: f64 = 1e-12;

/// An axis of rotation or translation.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Axis {
    /// The x axis.
    X,
    /// The y axis.
    Y,
    /// The z axis.
    Z,
    /// Any unit vector.
    General(V3),
}

/// An elementary rigid transform.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Elem {
    /// Rotation about an axis by an angle.
    Rot(Axis, ExprId),
    /// Translation by a vector.
    Trans(V3),
}

/// One joint lowered into a pool: `A = pre · motion · post`.
#[derive(Clone, Debug)]
pub struct JointParts {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// Constant transforms before the motion.
    pub pre: Vec<Elem>,
    /// The motion: a rotation about, or translation along, `axis` by `q + offset`.
    pub motion: Elem,
    /// The joint axis in the joint frame.
    pub axis: V3,
    /// Constant transforms after the motion, to the link frame.
    pub post: Vec<Elem>,
}

/// The robot lowered into a pool in one mode: coordinates, joints and inertial data.
#[derive(Clone, Debug)]
pub struct Lowered {
    /// Degrees of freedom.
    pub dof: usize,
    /// `q_i`, `qd_i`, `qdd_i` symbols, `i = 1..=n` stored at index `i − 1`.
    pub q: Vec<Symbol>,
    /// Joint velocities.
    pub qd: Vec<Symbol>,
    /// Joint accelerations.
    pub qdd: Vec<Symbol>,
    /// Each body's parent (`None`: the base), an earlier body ([`crate::robot::Link::parent`]).
    pub parent: Vec<Option<usize>>,
    /// The joints.
    pub joints: Vec<JointParts>,
    /// Link masses.
    pub mass: Vec<ExprId>,
    /// Centres of mass in the link frames.
    pub com: Vec<V3>,
    /// Inertia tensors about the centres of mass, in the link frames.
    pub inertia: Vec<M3>,
    /// Gravity in the base frame.
    pub gravity: V3,
    /// Per joint its armature, viscous and Coulomb friction, where the description gives them
    /// ([`crate::robot::JointDynamics`]).
    pub joint_terms: Vec<[Option<ExprId>; 3]>,
    /// The first field (as ``link `l1` mass``) whose expansion passed `FIELD_BUDGET`: it is
    /// lowered unexpanded, which the compact algebra takes as it is and the expanded
    /// derivation refuses.
    pub oversized: Option<String>,
}

/// The budget of one field's expansion: [`MAX_FIELD_TERMS`] terms (what the YAML loader allows
/// a symbolic field, [`crate::robot::yaml::parse_with`]), and work to match.
pub(crate) const FIELD_BUDGET: Budget = Budget {
    max_terms: MAX_FIELD_TERMS,
    max_work: 64 * (MAX_FIELD_TERMS as u64) * (MAX_FIELD_TERMS as u64),
};

/// Lowers the fields of one robot, remembering the first that passed [`FIELD_BUDGET`].
struct Fields<'a> {
    robot: &'a Robot,
    mode: Mode,
    oversized: Option<String>,
}

impl Fields<'_> {
    /// A field, expanded; one that passes [`FIELD_BUDGET`] stays unexpanded (the compact
    /// algebra takes it as it is) and is recorded as `what`.
    fn get(&mut self, pool: &mut Pool, q: &Quantity, what: impl FnOnce() -> String) -> ExprId {
        let e = lower_raw(pool, self.robot, self.mode, q);
        pool.expand_within(e, FIELD_BUDGET).unwrap_or_else(|| {
            self.oversized.get_or_insert_with(what);
            e
        })
    }

    /// An angle field, snapped to a multiple of π/2 (see [`RIGHT_ANGLE_SNAP`]).
    fn angle(&mut self, pool: &mut Pool, q: &Quantity, what: impl FnOnce() -> String) -> ExprId {
        let x = self.get(pool, q, what);
        snap_angle(pool, x)
    }
}

fn lower_raw(pool: &mut Pool, robot: &Robot, mode: Mode, q: &Quantity) -> ExprId {
    let go = |pool: &mut Pool, x: &Quantity| lower_raw(pool, robot, mode, x);
    match q {
        Quantity::Number(x) => pool.num(Number::from_decimal(*x)),
        Quantity::Param(i) => {
            let p = &robot.parameters[*i];
            match mode {
                Mode::Symbolic => pool.var(&p.name),
                Mode::Numeric => pool.num(Number::from_decimal(p.value)),
            }
        }
        Quantity::Pi => pool.pi(),
        Quantity::Neg(x) => {
            let x = go(pool, x);
            pool.neg(x)
        }
        Quantity::Add(x, y) => {
            let (x, y) = (go(pool, x), go(pool, y));
            pool.add(x, y)
        }
        Quantity::Sub(x, y) => {
            let (x, y) = (go(pool, x), go(pool, y));
            pool.sub(x, y)
        }
        Quantity::Mul(x, y) => {
            let (x, y) = (go(pool, x), go(pool, y));
            pool.mul(x, y)
        }
        Quantity::Div(x, y) => {
            let (x, y) = (go(pool, x), go(pool, y));
            let inv = pool.pow(y, -1);
            pool.mul(x, inv)
        }
        Quantity::Pow(x, n) => {
            let x = go(pool, x);
            pool.pow(x, *n)
        }
        Quantity::Sin(x) => {
            let x = go(pool, x);
            let x = snap_angle(pool, x);
            pool.sin(x)
        }
        Quantity::Cos(x) => {
            let x = go(pool, x);
            let x = snap_angle(pool, x);
            pool.cos(x)
        }
    }
}

/// A numeric angle near a multiple of π/2 becomes that exact multiple (see [`RIGHT_ANGLE_SNAP`]).
fn snap_angle(pool: &mut Pool, x: ExprId) -> ExprId {
    let Some(x) = pool.expand_within(x, FIELD_BUDGET) else {
        return x;
    };
    let Some(n) = pool.as_number(x) else { return x };
    let v = n.to_f64();
    let k = (v / std::f64::consts::FRAC_PI_2).round();
    if (v - k * std::f64::consts::FRAC_PI_2).abs() <= RIGHT_ANGLE_SNAP * v.abs().max(1.0) {
        let pi = pool.pi();
        pool.scale(pi, Number::rational(k as i128, 2))
    } else {
        x
    }
}

impl Lowered {
    /// Lowers a robot in a mode.
    pub fn new(pool: &mut Pool, robot: &Robot, mode: Mode) -> Lowered {
        let n = robot.dof();
        let sym = |pool: &mut Pool, p: &str, i: usize| pool.symbol(&format!("{p}{}", i + 1));
        let q: Vec<Symbol> = (0..n).map(|i| sym(pool, "q", i)).collect();
        let qd: Vec<Symbol> = (0..n).map(|i| sym(pool, "qd", i)).collect();
        let qdd: Vec<Symbol> = (0..n).map(|i| sym(pool, "qdd", i)).collect();
        let mut f = Fields {
            robot,
            mode,
            oversized: None,
        };
        let (zero, one) = (pool.zero(), pool.one());
        let z_axis = [zero, zero, one];
        let mut joints = Vec::with_capacity(n);
        let (mut mass, mut com, mut inertia) = (Vec::new(), Vec::new(), Vec::new());
        let mut joint_terms = Vec::with_capacity(n);
        for (i, link) in robot.links.iter().enumerate() {
            let name = &link.name;
            let at = |what: &str| format!("link `{name}` {what}");
            let qi = pool.sym(q[i]);
            let offset = f.get(pool, &link.joint.offset, || at("offset"));
            let variable = pool.add(qi, offset);
            let kind = link.joint.kind;
            let (mut pre, mut post) = (Vec::new(), Vec::new());
            let (motion, axis) = match &link.joint.frame {
                JointFrame::Dh(dh) | JointFrame::ModifiedDh(dh) => {
                    let a = f.get(pool, &dh.a, || at("a"));
                    let alpha = f.angle(pool, &dh.alpha, || at("alpha"));
                    let d = f.get(pool, &dh.d, || at("d"));
                    let theta = f.angle(pool, &dh.theta, || at("theta"));
                    let twist = [Elem::Rot(Axis::X, alpha), Elem::Trans([a, zero, zero])];
                    let modified = matches!(link.joint.frame, JointFrame::ModifiedDh(_));
                    if modified {
                        pre.extend(twist);
                    }
                    let motion = match kind {
                        JointKind::Revolute => {
                            pre.push(Elem::Trans([zero, zero, d]));
                            let angle = pool.add(variable, theta);
                            Elem::Rot(Axis::Z, snap_angle(pool, angle))
                        }
                        JointKind::Prismatic => {
                            pre.push(Elem::Rot(Axis::Z, theta));
                            let dist = pool.add(variable, d);
                            Elem::Trans([zero, zero, dist])
                        }
                    };
                    if !modified {
                        post.extend([twist[1], twist[0]]);
                    }
                    (motion, z_axis)
                }
                JointFrame::Origin { xyz, rpy, axis } => {
                    let xyz: V3 =
                        std::array::from_fn(|k| f.get(pool, &xyz[k], || at(&format!("xyz[{k}]"))));
                    let roll = f.angle(pool, &rpy[0], || at("rpy[0]"));
                    let pitch = f.angle(pool, &rpy[1], || at("rpy[1]"));
                    let yaw = f.angle(pool, &rpy[2], || at("rpy[2]"));
                    pre.extend([
                        Elem::Trans(xyz),
                        Elem::Rot(Axis::Z, yaw),
                        Elem::Rot(Axis::Y, pitch),
                        Elem::Rot(Axis::X, roll),
                    ]);
                    let axis: V3 = std::array::from_fn(|k| {
                        f.get(pool, &axis[k], || at(&format!("axis[{k}]")))
                    });
                    let motion = match kind {
                        // About −e_k by q is about e_k by −q: the exact path, and consecutive
                        // rotations about one coordinate axis still merge.
                        JointKind::Revolute => match negated_coordinate_axis(pool, axis) {
                            Some(e) => Elem::Rot(e, pool.neg(variable)),
                            None => Elem::Rot(axis_of(pool, axis), variable),
                        },
                        JointKind::Prismatic => {
                            let t = axis.map(|a| pool.mul_expanded(a, variable));
                            Elem::Trans(t)
                        }
                    };
                    (motion, axis)
                }
            };
            joints.push(JointParts {
                kind,
                pre,
                motion,
                axis,
                post,
            });
            mass.push(f.get(pool, &link.mass, || at("mass")));
            com.push(std::array::from_fn(|k| {
                f.get(pool, &link.com[k], || at(&format!("com[{k}]")))
            }));
            let m = link.inertia.matrix();
            inertia.push(std::array::from_fn(|r| {
                std::array::from_fn(|c| f.get(pool, m[r][c], || at("inertia")))
            }));
            let fields = link.joint.dynamics.fields();
            let keys = crate::robot::JOINT_TERMS;
            joint_terms.push(std::array::from_fn(|k| {
                fields[k].as_ref().map(|x| f.get(pool, x, || at(keys[k].0)))
            }));
        }
        let gravity =
            std::array::from_fn(|k| f.get(pool, &robot.gravity[k], || format!("gravity[{k}]")));
        Lowered {
            dof: n,
            q,
            qd,
            qdd,
            parent: robot.links.iter().map(|l| l.parent).collect(),
            joints,
            mass,
            com,
            inertia,
            gravity,
            joint_terms,
            oversized: f.oversized,
        }
    }
}

impl Lowered {
    /// Whether any joint has an armature.
    pub(crate) fn has_armature(&self) -> bool {
        self.joint_terms.iter().any(|t| t[0].is_some())
    }

    /// Adds each joint's armature to `D`'s diagonal.
    pub(crate) fn add_armature(&self, pool: &mut Pool, d: &mut [Vec<ExprId>]) {
        for (i, t) in self.joint_terms.iter().enumerate() {
            if let Some(ia) = t[0] {
                d[i][i] = pool.add(d[i][i], ia);
            }
        }
    }

    /// The friction torques `Fv_i qd_i + Fc_i sgn(qd_i)`, or `None` if no joint has friction.
    pub fn friction(&self, pool: &mut Pool, qd: &[ExprId]) -> Option<Vec<ExprId>> {
        if !self
            .joint_terms
            .iter()
            .any(|t| t[1].is_some() || t[2].is_some())
        {
            return None;
        }
        Some(
            (0..self.dof)
                .map(|i| {
                    let mut terms = Vec::new();
                    if let Some(fv) = self.joint_terms[i][1] {
                        terms.push(pool.mul(fv, qd[i]));
                    }
                    if let Some(fc) = self.joint_terms[i][2] {
                        let s = pool.sign(qd[i]);
                        terms.push(pool.mul(fc, s));
                    }
                    pool.add_all(&terms)
                })
                .collect(),
        )
    }

    /// `X_j = (R, t)`: joint frame `λ(j)` (the base for a body on it; `j − 1` in a chain) to
    /// joint frame `j`, that is `post_λ(j) · pre_j · motion_j`, with `x_λ(j) = R x_j + t`.
    pub(crate) fn joint_transform(&self, pool: &mut Pool, alg: Algebra, j: usize) -> (M3, V3) {
        let mut elems = Vec::new();
        if let Some(p) = self.parent[j] {
            elems.extend(self.joints[p].post.iter().copied());
        }
        elems.extend(self.joints[j].pre.iter().copied());
        elems.push(self.joints[j].motion);
        compose(pool, alg, &elems)
    }
}

/// Each body's children, in index order, from the bodies' parents (`λ(c) < c`).
pub(crate) fn children(parent: &[Option<usize>]) -> Vec<Vec<usize>> {
    let mut out = vec![Vec::new(); parent.len()];
    for (c, p) in parent.iter().enumerate() {
        if let Some(p) = p {
            out[*p].push(c);
        }
    }
    out
}

/// Per body, whether it is in body `j`'s subtree (`j` included).
pub(crate) fn in_subtree(parent: &[Option<usize>], j: usize) -> Vec<bool> {
    let mut inside = vec![false; parent.len()];
    inside[j] = true;
    for c in j + 1..parent.len() {
        inside[c] = parent[c].is_some_and(|p| inside[p]);
    }
    inside
}

/// The coordinate axis a unit vector is, if it is one.
fn axis_of(pool: &Pool, v: V3) -> Axis {
    let unit = |i: usize| {
        (0..3).all(|k| {
            if k == i {
                v[k] == pool.one()
            } else {
                pool.is_zero(v[k])
            }
        })
    };
    if unit(0) {
        Axis::X
    } else if unit(1) {
        Axis::Y
    } else if unit(2) {
        Axis::Z
    } else {
        Axis::General(v)
    }
}

/// The coordinate axis `e_k` if `v` is `−e_k`.
fn negated_coordinate_axis(pool: &Pool, v: V3) -> Option<Axis> {
    let minus_one = Number::int(-1);
    let k = (0..3).find(|&k| pool.as_number(v[k]) == Some(minus_one))?;
    if (0..3).all(|i| i == k || pool.is_zero(v[i])) {
        Some([Axis::X, Axis::Y, Axis::Z][k])
    } else {
        None
    }
}

/// The rotation matrix of an elementary rotation (Rodrigues for a general axis).
pub(crate) fn rotation(pool: &mut Pool, alg: Algebra, axis: Axis, angle: ExprId) -> M3 {
    let (z, o) = (pool.zero(), pool.one());
    let c = pool.cos(angle);
    let s = pool.sin(angle);
    let ns = pool.neg(s);
    match axis {
        Axis::X => [[o, z, z], [z, c, ns], [z, s, c]],
        Axis::Y => [[c, z, s], [z, o, z], [ns, z, c]],
        Axis::Z => [[c, ns, z], [s, c, z], [z, z, o]],
        Axis::General(u) => {
            // R = c I + s [u]× + (1 − c) u uᵀ
            let one_minus_c = pool.sub(o, c);
            std::array::from_fn(|i| {
                std::array::from_fn(|j| {
                    let uu = alg.mul(pool, u[i], u[j]);
                    let mut e = alg.mul(pool, one_minus_c, uu);
                    if i == j {
                        e = pool.add(e, c);
                    }
                    if i != j {
                        // [u]×[i][j] = −ε_ijk u_k, with k the third index.
                        let k = 3 - i - j;
                        let sign = if (i + 1) % 3 == j { -1 } else { 1 };
                        let su = alg.mul(pool, s, u[k]);
                        let su = pool.scale(su, Number::int(sign));
                        e = pool.add(e, su);
                    }
                    e
                })
            })
        }
    }
}

/// Whether an elementary transform does nothing.
fn is_identity(pool: &Pool, e: &Elem) -> bool {
    match e {
        Elem::Rot(_, angle) => pool.is_zero(*angle),
        Elem::Trans(v) => v.iter().all(|x| pool.is_zero(*x)),
    }
}

/// A rigid transform being composed, with the last rotation kept pending so that rotations
/// about the same axis merge into one by the summed angle.
#[derive(Clone, Debug)]
pub(crate) struct Composer {
    alg: Algebra,
    settled: M3,
    pending: Option<(Axis, ExprId)>,
    /// Origin of the current frame in the starting frame.
    pub position: V3,
}

impl Composer {
    /// The identity transform.
    pub(crate) fn new(pool: &mut Pool, alg: Algebra) -> Composer {
        let z = pool.zero();
        Composer {
            alg,
            settled: identity(pool),
            pending: None,
            position: [z, z, z],
        }
    }

    /// Appends an elementary transform on the right.
    pub(crate) fn apply(&mut self, pool: &mut Pool, e: &Elem) {
        let alg = self.alg;
        if is_identity(pool, e) {
            return;
        }
        match *e {
            Elem::Rot(axis, angle) => match self.pending {
                Some((a, phi)) if a == axis => {
                    let sum = pool.add(phi, angle);
                    self.pending = Some((axis, sum));
                }
                Some(_) => {
                    self.settle(pool);
                    self.pending = Some((axis, angle));
                }
                None => self.pending = Some((axis, angle)),
            },
            Elem::Trans(v) => {
                let r = self.rotation(pool);
                let d = mat_vec(pool, alg, &r, &v);
                self.position = vadd(pool, &self.position, &d);
            }
        }
    }

    fn settle(&mut self, pool: &mut Pool) {
        let alg = self.alg;
        if let Some((axis, angle)) = self.pending.take() {
            let r = rotation(pool, alg, axis, angle);
            let m = mat_mul(pool, alg, &self.settled, &r);
            self.settled = m.map(|row| row.map(|x| alg.tidy(pool, x)));
        }
    }

    /// Whether the rotation so far is one rotation about one axis (or none): every rotation
    /// applied has merged into the pending one.
    pub(crate) fn is_single_rotation(&self, pool: &Pool) -> bool {
        self.settled == identity(pool)
    }

    /// The rotation of the current frame in the starting frame.
    pub(crate) fn rotation(&self, pool: &mut Pool) -> M3 {
        let alg = self.alg;
        match self.pending {
            None => self.settled,
            Some((axis, angle)) => {
                let r = rotation(pool, alg, axis, angle);
                let m = mat_mul(pool, alg, &self.settled, &r);
                m.map(|row| row.map(|x| alg.tidy(pool, x)))
            }
        }
    }

    /// Maps a point of the current frame into the starting frame.
    pub(crate) fn point(&self, pool: &mut Pool, p: &V3) -> V3 {
        let alg = self.alg;
        let r = self.rotation(pool);
        let d = mat_vec(pool, alg, &r, p);
        vadd(pool, &self.position, &d)
    }
}

/// The rotation and translation of a sequence of elementary transforms.
pub(crate) fn compose(pool: &mut Pool, alg: Algebra, elems: &[Elem]) -> (M3, V3) {
    let mut c = Composer::new(pool, alg);
    for e in elems {
        c.apply(pool, e);
    }
    let r = c.rotation(pool);
    (r, c.position)
}
