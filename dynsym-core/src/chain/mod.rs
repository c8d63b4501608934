//! The model the symbolic algorithms run on: a [`Chain`] of bodies, each with its joint
//! transform, joint axis and inertial data as compact expressions, and one file per algorithm
//! over it (the layout of Pinocchio's `algorithm/`): [`rnea`] (inverse dynamics),
//! [`rnea_derivatives`], [`crba`] (the mass matrix), [`coriolis`], [`aba`] (forward dynamics),
//! [`aba_derivatives`], [`energy`], [`kinematics`] and [`jacobian`], with `base_frame` the
//! base-frame quantities that several share. Every vector of body `j` is in joint frame `J_j`
//! (see [`crate::kinematics`]) unless said otherwise. Used only by code generation, and checked,
//! like everything else, against the numeric [`crate::rnea`].

use crate::expr::{ExprId, Pool};
use crate::kinematics::{Lowered, compose};
use crate::linalg::spatial::{Rigid, S6};
use crate::linalg::{Algebra, M3, V3, dot, mat_mul, mat_vec, transpose, vadd, vscale, zero3};
use crate::robot::JointKind;

pub mod aba;
pub mod aba_derivatives;
mod base_frame;
pub mod coriolis;
pub mod crba;
pub mod energy;
pub mod jacobian;
pub mod kinematics;
mod passes;
pub mod rnea;
pub mod rnea_derivatives;

pub(crate) use kinematics::point_expr;

const C: Algebra = Algebra::Compact;

/// The model of the symbolic algorithms: per body `j` (0-based) its parent, joint transform,
/// joint axis and kind, link frame and inertial data, in joint frames, and the armatures.
///
/// Each body knows its parent `λ(j)` ([`Chain::parent`], Featherstone's λ); the algorithms are
/// passes over the bodies in index order, a parent before its children going out
/// ([`Chain::forward`]) and a child before its parent coming back ([`Chain::backward`]), so that
/// they read `λ(j)`, never `j − 1`. [`Chain::new`] takes the lowered robot's parents (a serial
/// chain, `λ(j) = j − 1`, is what the loaders produce for the derivation; a whole tree is what
/// the tree work is making every algorithm take); `λ(j) < j` always.
#[derive(Clone, Debug)]
pub struct Chain {
    /// Per body its parent `λ(j)`: `None` for a body on the base, else `Some(i)` with `i < j`.
    pub parent: Vec<Option<usize>>,
    /// `X_j = (R_j, t_j)`, joint frame `λ(j)` (the base for a body on the base) to joint frame
    /// `j`.
    pub transforms: Vec<(M3, V3)>,
    /// The joint axes in their joint frames.
    pub axes: Vec<V3>,
    /// `(R, t)` from joint frame `j` to link frame `j` (constant: the lowered joint's `post`).
    pub links: Vec<(M3, V3)>,
    /// Revolute or prismatic.
    pub kinds: Vec<JointKind>,
    /// Link masses.
    pub mass: Vec<ExprId>,
    /// First moments `m c` about the joint frame origins.
    pub moment: Vec<V3>,
    /// Inertias about the joint frame origins, in joint frame axes.
    pub inertia: Vec<M3>,
    /// Gravity in the base frame.
    pub gravity: V3,
    /// Per joint its armature (rotor inertia), where the description gives one: part of `D`'s
    /// diagonal, so of every function here that involves `D` (inverse dynamics, the mass
    /// matrix, forward dynamics, the kinetic energy).
    pub armature: Vec<Option<ExprId>>,
}

/// The inertia about the origin of a body of mass `m` whose centre of mass is at `c` and whose
/// inertia about it is `i_c` (the parallel-axis theorem, `I_c + m (|c|² 1 − c cᵀ)`), expanded.
pub(crate) fn about_origin(pool: &mut Pool, m: ExprId, c: &V3, i_c: &M3) -> M3 {
    let e = Algebra::Expanded;
    let cc = dot(pool, e, c, c);
    std::array::from_fn(|r| {
        std::array::from_fn(|s| {
            let ccrs = pool.mul_expanded(c[r], c[s]);
            let mut pt = pool.neg(ccrs);
            if r == s {
                pt = pool.add(pt, cc);
            }
            let mpt = pool.mul_expanded(m, pt);
            pool.add(i_c[r][s], mpt)
        })
    })
}

impl Chain {
    /// The chain of a lowered robot, as compact expressions.
    pub fn new(pool: &mut Pool, low: &Lowered) -> Chain {
        let n = low.dof;
        let mut transforms = Vec::with_capacity(n);
        let (mut mass, mut moment, mut inertia) = (Vec::new(), Vec::new(), Vec::new());
        let mut links = Vec::with_capacity(n);
        for j in 0..n {
            transforms.push(low.joint_transform(pool, C, j));
            // The link's inertial data, moved from the link frame into the joint frame. These
            // are constants (or parameter expressions): expand them so they fold to numbers.
            let e = Algebra::Expanded;
            let (rp, tp) = compose(pool, e, &low.joints[j].post);
            let c = mat_vec(pool, e, &rp, &low.com[j]);
            let c = vadd(pool, &c, &tp);
            let ri = mat_mul(pool, e, &rp, &low.inertia[j]);
            let i_c = mat_mul(pool, e, &ri, &transpose(&rp));
            let m = low.mass[j];
            let k = about_origin(pool, m, &c, &i_c).map(|r| r.map(|x| pool.simplify_trig(x)));
            links.push((rp, tp));
            mass.push(m);
            moment.push(vscale(pool, e, m, &c).map(|x| pool.simplify_trig(x)));
            inertia.push(k);
        }
        Chain {
            parent: low.parent.clone(),
            transforms,
            axes: low.joints.iter().map(|j| j.axis).collect(),
            links,
            kinds: low.joints.iter().map(|j| j.kind).collect(),
            mass,
            moment,
            inertia,
            gravity: low.gravity,
            armature: low.joint_terms.iter().map(|t| t[0]).collect(),
        }
    }

    /// Joint `j`'s unit motion in its own frame.
    fn local_axis(&self, pool: &Pool, j: usize) -> S6 {
        let z = zero3(pool);
        match self.kinds[j] {
            JointKind::Revolute => (self.axes[j], z),
            JointKind::Prismatic => (z, self.axes[j]),
        }
    }

    fn local_inertia(&self, j: usize) -> Rigid {
        Rigid {
            m: self.mass[j],
            h: self.moment[j],
            k: self.inertia[j],
        }
    }
}
