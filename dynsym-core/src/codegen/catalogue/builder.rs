//! The shared pieces the forms of the catalogue are built from, each built once on first use,
//! and the choice among the forms of an entry.

use super::super::{Arg, cost_with};
use super::{
    CLOSED_FORM_BUDGET, CUBIC_FORM_MAX_DOF, ClosedForms, Form, FunctionId, Spec,
    closed_forms_affordable,
};
use crate::chain::Chain;
use crate::expr::{ExprId, Number, Pool, Symbol};
use crate::kinematics::{Lowered, Mode};
use crate::lagrange::{self, Dynamics};
use crate::linalg::{self, Algebra};
use crate::robot::Robot;
use Arg::{Beta, Q, Qd, Qdd, Tau};
use rustc_hash::FxHashMap;

/// The terms of the torques a Newton–Euler pass includes (`Builder::newton_euler`): those
/// left out are zero, so that their terms fold away.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Terms {
    /// The velocity terms (Coriolis and centrifugal).
    pub velocity: bool,
    /// The acceleration terms (inertial).
    pub acceleration: bool,
    /// The gravity terms.
    pub gravity: bool,
}

impl Terms {
    /// The Coriolis and centrifugal torques `C qd`.
    pub(crate) const VELOCITY: Terms = Terms {
        velocity: true,
        acceleration: false,
        gravity: false,
    };
    /// The gravity torques `g`.
    pub(crate) const GRAVITY: Terms = Terms {
        velocity: false,
        acceleration: false,
        gravity: true,
    };
    /// The whole inverse dynamics `D qdd + C qd + g`.
    pub const ALL: Terms = Terms {
        velocity: true,
        acceleration: true,
        gravity: true,
    };
    /// The bias torques `C qd + g`.
    pub(crate) const BIAS: Terms = Terms {
        velocity: true,
        acceleration: false,
        gravity: true,
    };
}

/// How a Newton–Euler pass adds its running sums.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub(crate) enum Sums {
    /// Into flat sums (the pool flattens sums).
    Flattened,
    /// Each running sum kept as one term of the next ([`Chain::inverse_dynamics_kept_sums`]).
    Kept,
}

/// The shared pieces the forms are built from, each built once on first use.
pub struct Builder<'a> {
    /// The pool every expression lives in.
    pub pool: &'a mut Pool,
    robot: &'a Robot,
    mode: Mode,
    closed_forms: ClosedForms,
    frame: super::super::Frame,
    /// The lowered robot.
    pub low: Lowered,
    /// Degrees of freedom.
    pub n: usize,
    tau: Vec<Symbol>,
    /// The base parameters' symbols (`beta{k}`), made with the base parameters.
    beta: Vec<Symbol>,
    mass_matrix: Option<Vec<Vec<ExprId>>>,
    chain: Option<Chain>,
    newton_euler: FxHashMap<(Terms, Sums), Vec<ExprId>>,
    closed: Option<Option<Dynamics>>,
    chosen: FxHashMap<FunctionId, (Vec<ExprId>, &'static str)>,
    /// The entries being built, outermost first: a form that asks for one of them would
    /// recurse without end ([`Builder::build`] names the cycle instead).
    visiting: Vec<FunctionId>,
    base: Option<crate::regressor::BaseParameters>,
    /// In symbolic mode with parameters, the argument arrays' symbols: what depends on the
    /// parameters alone costs nothing ([`super::cost_with`]).
    inputs: Option<rustc_hash::FxHashSet<Symbol>>,
}

impl<'a> Builder<'a> {
    /// A builder over a robot's lowered form.
    pub fn new(
        pool: &'a mut Pool,
        robot: &'a Robot,
        mode: Mode,
        closed_forms: ClosedForms,
        frame: super::super::Frame,
    ) -> Builder<'a> {
        let low = Lowered::new(pool, robot, mode);
        let n = low.dof;
        let tau: Vec<Symbol> = (0..n)
            .map(|i| pool.fresh_symbol(&format!("tau{}", i + 1)))
            .collect();
        let inputs = (mode == Mode::Symbolic && !robot.parameters.is_empty()).then(|| {
            low.q
                .iter()
                .chain(&low.qd)
                .chain(&low.qdd)
                .chain(&tau)
                .copied()
                .collect()
        });
        Builder {
            pool,
            robot,
            mode,
            closed_forms,
            frame,
            low,
            n,
            tau,
            beta: Vec::new(),
            mass_matrix: None,
            chain: None,
            newton_euler: FxHashMap::default(),
            closed: None,
            chosen: FxHashMap::default(),
            visiting: Vec::new(),
            base: None,
            inputs,
        }
    }

    /// The symbols of an argument array.
    pub fn symbols(&self, arg: Arg) -> &[Symbol] {
        match arg {
            Q => &self.low.q,
            Qd => &self.low.qd,
            Qdd => &self.low.qdd,
            Tau => &self.tau,
            Beta => &self.beta,
        }
    }

    /// The variables of an argument array, as expressions (for [`Arg::Beta`], the base
    /// parameters are found first: their number is the array's length).
    pub(crate) fn vars(&mut self, arg: Arg) -> Vec<ExprId> {
        if arg == Beta {
            self.base();
        }
        let symbols = self.symbols(arg).to_vec();
        symbols.iter().map(|s| self.pool.sym(*s)).collect()
    }

    /// The link of the functions of one frame and its point, as expressions.
    pub fn frame_point(&mut self) -> (usize, crate::linalg::V3) {
        let point = crate::chain::point_expr(self.pool, &self.frame.point);
        (self.frame.link, point)
    }

    /// The axes of the frame of the functions of one frame in its link's frame, as numbers.
    pub(crate) fn frame_rotation(&mut self) -> crate::kinematics::M3 {
        let r = self.frame.rotation;
        std::array::from_fn(|i| crate::chain::point_expr(self.pool, &r[i]))
    }

    /// The chosen expressions of a catalogue entry, built (and memoised) on first use, with the
    /// name of the form chosen.
    ///
    /// # Panics
    ///
    /// If a form of the entry asks, directly or through other entries, for the entry itself (a
    /// cycle between forms, which would otherwise recurse until the stack overflows): the
    /// message names the cycle.
    pub fn build(&mut self, spec: &'static Spec) -> (Vec<ExprId>, &'static str) {
        if let Some(done) = self.chosen.get(&spec.id) {
            return done.clone();
        }
        let mut best: Option<(Vec<ExprId>, &'static str, usize)> = None;
        for form in spec.forms {
            let Some(roots) = self.build_form(spec, form) else {
                continue;
            };
            let c = cost_with(self.pool, &roots, self.inputs.as_ref());
            if best.as_ref().is_none_or(|b| c < b.2) {
                best = Some((roots, form.name, c));
            }
        }
        let (roots, form, _) = best.expect("one form of every entry is always available");
        self.chosen.insert(spec.id, (roots.clone(), form));
        (roots, form)
    }

    /// One form of an entry's expressions (`None` where not affordable), with the entry marked
    /// as being built, so that the form's asking for it again is caught as a cycle.
    ///
    /// # Panics
    ///
    /// On a cycle between forms, as [`Builder::build`].
    pub(crate) fn build_form(&mut self, spec: &'static Spec, form: &Form) -> Option<Vec<ExprId>> {
        if let Some(at) = self.visiting.iter().position(|id| *id == spec.id) {
            let cycle: Vec<&str> = self.visiting[at..]
                .iter()
                .chain([&spec.id])
                .map(|id| id.name())
                .collect();
            panic!(
                "a cycle between the catalogue's forms: {} (form \"{}\")",
                cycle.join(" → "),
                form.name
            );
        }
        self.visiting.push(spec.id);
        let roots = (form.build)(self);
        self.visiting.pop();
        roots
    }

    /// The base parameters of the robot, by the rank analysis of its regressor at the
    /// parameters' defaults ([`crate::regressor::base_parameters`]), found once.
    pub fn base(&mut self) -> &crate::regressor::BaseParameters {
        if self.base.is_none() {
            let base = find_base_parameters(self.robot);
            self.beta = (0..base.len())
                .map(|k| self.pool.fresh_symbol(&format!("beta{}", k + 1)))
                .collect();
            self.base = Some(base);
        }
        self.base.as_ref().expect("just found")
    }

    /// The torques of the regrouped model on the Newton–Euler chain
    /// (`crate::regressor::regrouped_model`), with the model's symbols: the kept regrouped
    /// parameters as symbols (`None`: differentiated, the base regressor) or as `beta` (the
    /// regrouped model over given base parameters), the others zero.
    pub(crate) fn regrouped_torques(
        &mut self,
        beta: Option<Vec<ExprId>>,
    ) -> (Vec<ExprId>, Vec<Symbol>) {
        let qd = self.vars(Qd);
        let qdd = self.vars(Qdd);
        let gravity = self.low.gravity;
        let joint_terms = self.low.joint_terms.clone();
        let base = self.base().clone();
        self.with_chain(|chain, pool| {
            let model = match &beta {
                None => crate::regressor::regrouped_model(
                    pool,
                    chain,
                    &joint_terms,
                    &base.removed,
                    Some(&base.kept),
                ),
                Some(beta) => crate::regressor::regrouped_model_over(
                    pool,
                    chain,
                    &joint_terms,
                    &base.removed,
                    &base.kept,
                    beta,
                ),
            };
            let tau = model.inverse_dynamics(pool, &qd, &qdd, &gravity);
            (tau, model.symbols)
        })
    }

    /// The base parameters, if a function asked for them.
    pub(crate) fn take_base(&mut self) -> Option<crate::regressor::BaseParameters> {
        self.base.take()
    }

    /// The chosen expressions of this catalogue entry.
    pub fn function(&mut self, id: FunctionId) -> Vec<ExprId> {
        self.build(id.spec()).0
    }

    /// `D` by the composite-inertia recursion, compact.
    pub(crate) fn compact_mass_matrix(&mut self) -> Vec<Vec<ExprId>> {
        if self.mass_matrix.is_none() {
            self.mass_matrix = Some(lagrange::mass_matrix(
                self.pool,
                Algebra::Compact,
                &self.low,
            ));
        }
        self.mass_matrix.clone().expect("just built")
    }

    /// `f` of the Newton–Euler chain (transforms and inertial data as compact expressions,
    /// built once) and the pool.
    pub(crate) fn with_chain<T>(&mut self, f: impl FnOnce(&Chain, &mut Pool) -> T) -> T {
        if self.chain.is_none() {
            self.chain = Some(Chain::new(self.pool, &self.low));
        }
        f(self.chain.as_ref().expect("just built"), self.pool)
    }

    /// Whether forms with `O(n³)` nodes (differentiating `D`, an unrolled `LDLᵀ`) are worth
    /// building: at most [`CUBIC_FORM_MAX_DOF`] joints.
    pub(crate) fn cubic_affordable(&self) -> bool {
        self.n <= CUBIC_FORM_MAX_DOF
    }

    /// The symbolic Newton–Euler with the terms asked for (zeros for the others, so that their
    /// terms fold away), its running sums as [`Sums`] says.
    pub(crate) fn newton_euler(&mut self, terms: Terms, sums: Sums) -> Vec<ExprId> {
        let key = (terms, sums);
        if let Some(done) = self.newton_euler.get(&key) {
            return done.clone();
        }
        if self.chain.is_none() {
            self.chain = Some(Chain::new(self.pool, &self.low));
        }
        let zeros = vec![self.pool.zero(); self.n];
        let qd = if terms.velocity {
            self.vars(Qd)
        } else {
            zeros.clone()
        };
        let qdd = if terms.acceleration {
            self.vars(Qdd)
        } else {
            zeros
        };
        let z = self.pool.zero();
        let g = if terms.gravity {
            self.low.gravity
        } else {
            [z, z, z]
        };
        let chain = self.chain.as_ref().expect("just built");
        let tau = match sums {
            Sums::Kept => chain.inverse_dynamics_kept_sums(self.pool, &qd, &qdd, &g),
            Sums::Flattened => chain.inverse_dynamics(self.pool, &qd, &qdd, &g),
        };
        self.newton_euler.insert(key, tau.clone());
        tau
    }

    /// The expanded closed forms of [`crate::lagrange`], if affordable: `None` where
    /// `closed_forms_affordable` says no or the expansion passes `CLOSED_FORM_BUDGET`.
    pub fn closed(&mut self) -> Option<&Dynamics> {
        if self.closed.is_none() {
            let affordable = self.closed_forms == ClosedForms::WithinBudget
                && closed_forms_affordable(self.robot);
            self.closed = Some(if affordable {
                lagrange::derive_within(
                    self.pool,
                    self.robot,
                    lagrange::Options { mode: self.mode },
                    CLOSED_FORM_BUDGET,
                )
                .ok()
            } else {
                None
            });
        }
        self.closed.as_ref().and_then(Option::as_ref)
    }

    /// `C_kj = ½ (Ḋ_kj + ∂p_k/∂q_j − ∂p_j/∂q_k)` with `p = D qd`, `Ḋ = Σ_i ∂D/∂q_i qd_i`, over
    /// the composite-inertia `D`: the Christoffel matrix `Σ_i c_ijk qd_i`, row-major.
    pub fn christoffel_matrix(&mut self) -> Vec<ExprId> {
        let d = self.compact_mass_matrix();
        let qd = self.vars(Qd);
        let q = self.low.q.clone();
        let pool = &mut *self.pool;
        let n = d.len();
        let p: Vec<ExprId> = (0..n)
            .map(|k| {
                let terms: Vec<ExprId> = (0..n).map(|i| pool.mul(d[k][i], qd[i])).collect();
                pool.add_all(&terms)
            })
            .collect();
        let dp: Vec<Vec<ExprId>> = (0..n)
            .map(|k| (0..n).map(|j| pool.diff(p[k], q[j])).collect())
            .collect();
        let half = Number::rational(1, 2);
        let mut c = Vec::with_capacity(n * n);
        for k in 0..n {
            for j in 0..n {
                let terms: Vec<ExprId> = (0..n)
                    .map(|i| {
                        let dd = pool.diff(d[k][j], q[i]);
                        pool.mul(dd, qd[i])
                    })
                    .collect();
                let d_dot = pool.add_all(&terms);
                let s = pool.add(d_dot, dp[k][j]);
                let s = pool.sub(s, dp[j][k]);
                c.push(pool.scale(s, half));
            }
        }
        c
    }

    /// `½ qdᵀ D qd` over the upper triangle of `d`.
    pub(crate) fn quadratic_form(&mut self, d: &[Vec<ExprId>]) -> ExprId {
        let qd = self.vars(Qd);
        let n = self.n;
        let mut terms = Vec::new();
        for i in 0..n {
            for j in i..n {
                let t = self.pool.mul_all(&[d[i][j], qd[i], qd[j]]);
                terms.push(if i == j {
                    self.pool.scale(t, Number::rational(1, 2))
                } else {
                    t
                });
            }
        }
        self.pool.add_all(&terms)
    }

    /// The chosen `coriolis_torque` plus the chosen `gravity` (plus the friction, if any).
    pub(crate) fn separate_bias(&mut self) -> Vec<ExprId> {
        let c = self.function(FunctionId::CoriolisTorque);
        let g = self.function(FunctionId::Gravity);
        let h = (0..self.n).map(|k| self.pool.add(c[k], g[k])).collect();
        self.with_friction(h)
    }

    /// The bias torques `C qd + g` by the Newton–Euler ([`Builder::newton_euler`]), plus the
    /// friction, if any.
    pub(crate) fn bias(&mut self, sums: Sums) -> Vec<ExprId> {
        let h = self.newton_euler(Terms::BIAS, sums);
        self.with_friction(h)
    }

    /// The joints' friction `Fv qd + Fc sgn(qd)`, if any joint has some.
    pub fn friction(&mut self) -> Option<Vec<ExprId>> {
        let qd = self.vars(Qd);
        self.low.friction(self.pool, &qd)
    }

    /// `tau` plus the friction, if any.
    pub(crate) fn with_friction(&mut self, tau: Vec<ExprId>) -> Vec<ExprId> {
        match self.friction() {
            Some(f) => (0..self.n).map(|k| self.pool.add(tau[k], f[k])).collect(),
            None => tau,
        }
    }

    /// `tau` minus the friction, if any (what accelerates the rigid bodies).
    pub(crate) fn minus_friction(&mut self, tau: Vec<ExprId>) -> Vec<ExprId> {
        match self.friction() {
            Some(f) => (0..self.n).map(|k| self.pool.sub(tau[k], f[k])).collect(),
            None => tau,
        }
    }

    /// The chosen `mass_matrix` times `qdd`, plus `h`.
    pub(crate) fn inertial_plus(&mut self, h: &[ExprId]) -> Vec<ExprId> {
        let d = self.function(FunctionId::MassMatrix);
        let qdd = self.vars(Qdd);
        let n = self.n;
        (0..n)
            .map(|k| {
                let mut terms: Vec<ExprId> = (0..n)
                    .map(|j| self.pool.mul(d[k * n + j], qdd[j]))
                    .collect();
                terms.push(h[k]);
                self.pool.add_all(&terms)
            })
            .collect()
    }

    /// `∂f/∂x` for each argument array `x` of `args` in turn: per argument an `f.len() × N`
    /// row-major block, row `i` the output `f_i`, column `j` the argument's entry `j` (forward
    /// mode over the pool: memoised per node and symbol, so each partial is a shared node).
    pub fn derivatives(&mut self, f: &[ExprId], args: &[Arg]) -> Vec<ExprId> {
        let mut out = Vec::new();
        for arg in args {
            let xs = self.symbols(*arg).to_vec();
            for y in f {
                for x in &xs {
                    out.push(self.pool.diff(*y, *x));
                }
            }
        }
        out
    }

    /// `(∂qdd/∂q, ∂qdd/∂qd, D⁻¹)` row-major with the chosen `inverse_mass_matrix`
    /// ([`Builder::forward_derivatives_with`]).
    pub(crate) fn forward_derivatives(&mut self, dtau: &[ExprId]) -> Vec<ExprId> {
        let minv = self.function(FunctionId::InverseMassMatrix);
        self.forward_derivatives_with(dtau, minv)
    }

    /// `(∂qdd/∂q, ∂qdd/∂qd, D⁻¹)` row-major: `−D⁻¹ ∂tau/∂x` for `dtau` the derivatives
    /// `(∂tau/∂q, ∂tau/∂qd)` taken at the forward dynamics' `qdd`, and `minv` = `D⁻¹`.
    pub(crate) fn forward_derivatives_with(
        &mut self,
        dtau: &[ExprId],
        minv: Vec<ExprId>,
    ) -> Vec<ExprId> {
        let n = self.n;
        let mut out = Vec::with_capacity(3 * n * n);
        for part in dtau.chunks(n * n) {
            for i in 0..n {
                for j in 0..n {
                    let terms: Vec<ExprId> = (0..n)
                        .map(|k| self.pool.mul(minv[i * n + k], part[k * n + j]))
                        .collect();
                    let s = self.pool.add_all(&terms);
                    out.push(self.pool.neg(s));
                }
            }
        }
        out.extend(minv);
        out
    }

    /// `(∂tau/∂q, ∂tau/∂qd)` row-major at `(qd, qdd)` by [`Chain::inverse_dynamics_derivatives`],
    /// the viscous friction on `∂tau/∂qd`'s diagonal. `qdd` may be expressions.
    pub(crate) fn analytical_derivatives(&mut self, qd: &[ExprId], qdd: &[ExprId]) -> Vec<ExprId> {
        let gravity = self.low.gravity;
        let mut out = self
            .with_chain(|chain, pool| chain.inverse_dynamics_derivatives(pool, qd, qdd, &gravity));
        self.add_viscous(&mut out);
        out
    }

    /// Adds the viscous friction to the diagonal of `∂tau/∂qd`, the second block of `dtau`.
    fn add_viscous(&mut self, dtau: &mut [ExprId]) {
        let n = self.n;
        for k in 0..n {
            if let Some(fv) = self.low.joint_terms[k][1] {
                let at = n * n + k * n + k;
                dtau[at] = self.pool.add(dtau[at], fv);
            }
        }
    }

    /// `(∂qdd/∂q, ∂qdd/∂qd, D⁻¹)` row-major with `qdd = D⁻¹ (tau − h − friction)`, `D⁻¹` the
    /// chosen `inverse_mass_matrix`, and `h` and the derivatives from one set of base-frame
    /// quantities (`Chain::forward_dynamics_and_derivatives`).
    pub(crate) fn forward_derivatives_shared(&mut self) -> Vec<ExprId> {
        let n = self.n;
        let minv = self.function(FunctionId::InverseMassMatrix);
        let qd = self.vars(Qd);
        let tau = self.vars(Tau);
        let friction = self.friction();
        let gravity = self.low.gravity;
        let m = minv.clone();
        let mut dtau = self.with_chain(|chain, pool| {
            chain.forward_dynamics_and_derivatives(pool, &qd, &gravity, |pool, h| {
                let rhs: Vec<ExprId> = (0..n)
                    .map(|i| {
                        let r = pool.sub(tau[i], h[i]);
                        match &friction {
                            Some(f) => pool.sub(r, f[i]),
                            None => r,
                        }
                    })
                    .collect();
                linalg::times_vector(pool, &m, &rhs)
            })
        });
        self.add_viscous(&mut dtau);
        self.forward_derivatives_with(&dtau, minv)
    }

    /// `∂(C qd + friction)/∂qd = 2 C + diag(Fv)`, row-major (the Christoffel symbols are
    /// symmetric in their first two indices).
    pub(crate) fn twice_coriolis_plus_viscous(&mut self) -> Vec<ExprId> {
        let c = self.function(FunctionId::CoriolisMatrix);
        let two = Number::int(2);
        let n = self.n;
        let viscous: Vec<Option<ExprId>> = self.low.joint_terms.iter().map(|t| t[1]).collect();
        c.iter()
            .enumerate()
            .map(|(k, x)| {
                let e = self.pool.scale(*x, two);
                match viscous[k / n] {
                    Some(fv) if k / n == k % n => self.pool.add(e, fv),
                    _ => e,
                }
            })
            .collect()
    }

    /// `D x = tau − h`, by `linalg::ldlt_solve`.
    pub fn solve(&mut self, d: &[Vec<ExprId>], h: &[ExprId]) -> Vec<ExprId> {
        let tau = self.vars(Tau);
        let rhs: Vec<ExprId> = (0..self.n).map(|i| self.pool.sub(tau[i], h[i])).collect();
        linalg::ldlt_solve(self.pool, d, &rhs)
    }
}

/// `m`'s entries, row-major.
pub(super) fn flat(m: &[Vec<ExprId>]) -> Vec<ExprId> {
    m.iter().flatten().copied().collect()
}

/// [`crate::regressor::base_parameters`] over [`BASE_STATES`] states.
#[cfg(feature = "base-parameters")]
fn find_base_parameters(robot: &Robot) -> crate::regressor::BaseParameters {
    crate::regressor::base_parameters(robot, super::BASE_STATES)
}

/// Never called: `generate` refuses the `base_*` functions without the feature
/// ([`super::super::Error::NoBaseParameters`]).
#[cfg(not(feature = "base-parameters"))]
fn find_base_parameters(_: &Robot) -> crate::regressor::BaseParameters {
    unreachable!("`generate` refuses the base functions without the `base-parameters` feature")
}
