//! The catalogue of generated functions: one entry per function, in emission order. The module
//! emitter, `dynsym program`, `dynsym crate`, the derive and `dynsym eval` all iterate
//! [`CATALOGUE`]; a user may ask for a subset ([`select`]).
//!
//! Each entry lists the forms its expressions may take. One, polynomial in the joints, is
//! always built; every other one is built where it is affordable (`O(n³)` forms up to
//! `CUBIC_FORM_MAX_DOF` joints, the expanded closed forms of [`crate::lagrange`] only within
//! `CLOSED_FORM_BUDGET`); the one of lowest [`super::cost`] is kept. A form may use the chosen expressions of an earlier entry ([`Builder::function`]), even
//! when that entry was not asked for.

use super::{Arg, Shape, cost_with};
use crate::chain::Chain;
use crate::expr::{ExprId, Number, Pool, Symbol};
use crate::kinematics::{Lowered, Mode};
use crate::lagrange::{self, Dynamics};
use crate::linalg::{self, Algebra};
use crate::robot::Robot;
use rustc_hash::FxHashMap;

/// One way of building a function's expressions.
pub struct Form {
    /// How it is built, for `dynsym program` and the docs.
    pub name: &'static str,
    /// The expressions, or `None` where this form is not affordable for the robot.
    build: fn(&mut Builder<'_>) -> Option<Vec<ExprId>>,
}

impl Form {
    /// This form's expressions, or `None` where it is not affordable for the robot (what
    /// [`Builder::build`] compares; tests check every form, chosen or not).
    pub fn build_with(&self, b: &mut Builder<'_>) -> Option<Vec<ExprId>> {
        (self.build)(b)
    }
}

/// One generated function: every fact about it that the emitters, the derive, `dynsym crate`
/// and the CLI need, so that adding a function is adding an entry (and its row in the `dynsym`
/// crate's table of traits, which a test compares with this one).
pub struct Spec {
    /// Its key: `CATALOGUE[id as usize]` is this entry.
    pub id: FunctionId,
    /// The Rust name.
    pub name: &'static str,
    /// Its trait in the `dynsym` crate, which the derive implements.
    pub trait_name: &'static str,
    /// What kind of function it is (the CLI's lists, the titles, the umbrella traits).
    pub group: Group,
    /// Whether it is generated only when named (or with `all`).
    pub opt_in: bool,
    /// One line of documentation.
    pub doc: &'static str,
    /// The array arguments (all `&[f64; N]`), before `p: &Params`.
    pub args: &'static [Arg],
    /// The result shape.
    pub shape: Shape,
    /// The forms it may take; at least one is always available.
    pub forms: &'static [Form],
    /// Whether it divides by `D`'s pivots, so that `D` must be regular
    /// (`super::check_mass_matrix`).
    pub needs_regular_mass_matrix: bool,
    /// Whether it is of the one chosen frame ([`super::Frame`]).
    pub of_frame: bool,
    /// Whether it needs the base parameters, so the rank analysis must be affordable
    /// ([`crate::regressor::check_rank_size`]).
    pub needs_base_parameters: bool,
    /// For which robots it is generated at all.
    pub only_if: OnlyIf,
    /// What its documentation adds for a robot with joint terms.
    pub joint_terms_doc: JointTermsDoc,
    /// The statement of a generated crate's `tests/reference.rs` that checks it at recorded
    /// case `c` (with `i` its index, `s` its torque scale, `p` the parameters).
    pub recorded_check: &'static str,
}

impl Spec {
    /// Whether it is generated for this robot at all ([`OnlyIf`]).
    pub(crate) fn applies_to(&self, robot: &Robot) -> bool {
        match self.only_if {
            OnlyIf::Always => true,
            OnlyIf::RobotHasFriction => robot.has_friction(),
        }
    }

    /// What its documentation adds for a robot with armatures and/or friction: one sentence,
    /// the armature's where the entry has one, else the friction's (nothing for a rigid-body
    /// model, whose code stays as it was).
    pub(crate) fn joint_terms_doc(&self, armature: bool, friction: bool) -> &'static str {
        let JointTermsDoc {
            armature: a,
            friction: f,
        } = self.joint_terms_doc;
        if armature && !a.is_empty() {
            a
        } else if friction {
            f
        } else {
            ""
        }
    }
}

/// The key of a catalogue entry: `Builder::function(FunctionId::MassMatrix)` cannot name an
/// entry that does not exist, as a string could.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
#[allow(missing_docs)]
pub enum FunctionId {
    MassMatrix,
    CoriolisMatrix,
    CoriolisTorque,
    Gravity,
    Friction,
    NonlinearEffects,
    DynamicsTerms,
    InverseDynamics,
    ForwardDynamics,
    KineticEnergy,
    PotentialEnergy,
    Regressor,
    StandardParameters,
    BaseRegressor,
    BaseParameters,
    BaseInverseDynamics,
    InverseDynamicsDerivatives,
    InverseMassMatrix,
    ForwardDynamicsDerivatives,
    LinkPoses,
    LinkOriginJacobians,
    FramePose,
    Jacobian,
    JacobianDotQd,
}

impl FunctionId {
    /// Its entry.
    pub fn spec(self) -> &'static Spec {
        &CATALOGUE[self as usize]
    }

    /// Its Rust name.
    pub fn name(self) -> &'static str {
        self.spec().name
    }
}

// Every entry sits at its id's index, so `FunctionId::spec` is a lookup, not a search.
const _: () = {
    let mut i = 0;
    while i < CATALOGUE.len() {
        assert!(
            CATALOGUE[i].id as usize == i,
            "a catalogue entry out of its id's place"
        );
        i += 1;
    }
};

/// What kind of function an entry is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Group {
    /// The equations of motion and their parts.
    Dynamics,
    /// The regressors and parameters of identification.
    Identification,
    /// The derivatives of the dynamics.
    Derivatives,
    /// The poses and Jacobians.
    Kinematics,
}

/// For which robots an entry is generated: named for a robot it does not apply to, it is an
/// error ([`super::Error::NoFriction`]); `all` skips it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OnlyIf {
    /// Every robot.
    Always,
    /// A robot whose joints give friction (its friction torques would be zero otherwise).
    RobotHasFriction,
}

/// What an entry's documentation adds for a robot with joint terms
/// ([`crate::robot::JointDynamics`]), each sentence empty where it adds nothing.
#[derive(Clone, Copy, Debug)]
pub struct JointTermsDoc {
    /// For a robot with armatures.
    pub armature: &'static str,
    /// For a robot with friction.
    pub friction: &'static str,
}

use Arg::{Beta, Q, Qd, Qdd, Tau};

/// Every function dynsym generates, in emission order.
pub const CATALOGUE: &[Spec] = &[
    Spec {
        id: FunctionId::MassMatrix,
        name: "mass_matrix",
        trait_name: "MassMatrix",
        group: Group::Dynamics,
        opt_in: false,
        doc: "The mass matrix `D(q)`, symmetric positive definite. Row-major: `m[i][j]` is `D_ij` (row `i`, column `j`).",
        args: &[Q],
        shape: Shape::MATRIX,
        forms: &[
            Form {
                name: "composite inertia, joint frames",
                build: |b| b.cubic_affordable().then(|| flat(&b.compact_mass_matrix())),
            },
            Form {
                name: "composite rigid bodies, base frame",
                build: |b| Some(b.with_chain(|chain, pool| chain.mass_matrix(pool))),
            },
            Form {
                name: "closed form",
                build: |b| b.closed().map(|c| flat(&c.mass_matrix)),
            },
        ],
        needs_regular_mass_matrix: false,
        of_frame: false,
        needs_base_parameters: false,
        only_if: OnlyIf::Always,
        joint_terms_doc: JointTermsDoc {
            armature: "The joints' armatures (rotor inertias) are on `D`'s diagonal.",
            friction: "",
        },
        recorded_check: r#"check(i, "mass_matrix (per entry)", entry_err(&flat(&mass_matrix(&c.q, &p)), &flat(&c.mass_matrix)), 1e-9);"#,
    },
    Spec {
        id: FunctionId::CoriolisMatrix,
        name: "coriolis_matrix",
        trait_name: "CoriolisMatrix",
        group: Group::Dynamics,
        opt_in: false,
        doc: "The Coriolis/centrifugal matrix `C(q, qd)` of the Christoffel symbols: `C_kj = Σ_i c_ijk qd_i`. Row-major: `m[k][j]` is `C_kj` (row `k`, column `j`; `C` is not symmetric).",
        args: &[Q, Qd],
        shape: Shape::MATRIX,
        forms: &[
            Form {
                name: "Σ Jᵀ (I J̇ + B(I, v) J), spatial composites",
                build: |b| {
                    let qd = b.vars(Qd);
                    Some(b.with_chain(|chain, pool| chain.coriolis_matrix(pool, &qd)))
                },
            },
            Form {
                name: "½ (Ḋ + ∂(D qd)/∂q − (∂(D qd)/∂q)ᵀ)",
                build: |b| b.cubic_affordable().then(|| b.christoffel_matrix()),
            },
            Form {
                name: "closed form",
                build: |b| b.closed().map(|c| flat(&c.coriolis)),
            },
        ],
        needs_regular_mass_matrix: false,
        of_frame: false,
        needs_base_parameters: false,
        only_if: OnlyIf::Always,
        joint_terms_doc: JointTermsDoc {
            armature: "",
            friction: "",
        },
        recorded_check: r#"check(i, "coriolis_matrix (per entry)", entry_err(&flat(&coriolis_matrix(&c.q, &c.qd, &p)), &flat(&c.coriolis_matrix)), 1e-8); check(i, "coriolis_matrix · qd", rel_err(&mat_vec(&coriolis_matrix(&c.q, &c.qd, &p), &c.qd), &c.coriolis_torque, s), 1e-9);"#,
    },
    Spec {
        id: FunctionId::CoriolisTorque,
        name: "coriolis_torque",
        trait_name: "CoriolisTorque",
        group: Group::Dynamics,
        opt_in: false,
        doc: "The Coriolis and centrifugal torques `C(q, qd) qd`.",
        args: &[Q, Qd],
        shape: Shape::VECTOR,
        forms: &[
            Form {
                name: "Newton–Euler",
                build: |b| Some(b.newton_euler(Terms::VELOCITY, Sums::Flattened)),
            },
            Form {
                name: "Newton–Euler, running sums kept",
                build: |b| Some(b.newton_euler(Terms::VELOCITY, Sums::Kept)),
            },
            Form {
                name: "closed form",
                build: |b| b.closed().map(|c| c.coriolis_torque.clone()),
            },
        ],
        needs_regular_mass_matrix: false,
        of_frame: false,
        needs_base_parameters: false,
        only_if: OnlyIf::Always,
        joint_terms_doc: JointTermsDoc {
            armature: "",
            friction: "",
        },
        recorded_check: r#"check(i, "coriolis_torque", rel_err(&coriolis_torque(&c.q, &c.qd, &p), &c.coriolis_torque, s), 1e-9);"#,
    },
    Spec {
        id: FunctionId::Gravity,
        name: "gravity",
        trait_name: "Gravity",
        group: Group::Dynamics,
        opt_in: false,
        doc: "The gravity torques `g(q)`.",
        args: &[Q],
        shape: Shape::VECTOR,
        forms: &[
            Form {
                name: "Newton–Euler",
                build: |b| Some(b.newton_euler(Terms::GRAVITY, Sums::Flattened)),
            },
            Form {
                name: "Newton–Euler, running sums kept",
                build: |b| Some(b.newton_euler(Terms::GRAVITY, Sums::Kept)),
            },
            Form {
                name: "closed form",
                build: |b| b.closed().map(|c| c.gravity.clone()),
            },
        ],
        needs_regular_mass_matrix: false,
        of_frame: false,
        needs_base_parameters: false,
        only_if: OnlyIf::Always,
        joint_terms_doc: JointTermsDoc {
            armature: "",
            friction: "",
        },
        recorded_check: r#"check(i, "gravity", rel_err(&gravity(&c.q, &p), &c.gravity, s), 1e-9);"#,
    },
    Spec {
        id: FunctionId::Friction,
        name: "friction",
        trait_name: "Friction",
        group: Group::Dynamics,
        opt_in: false,
        doc: "The joints' friction torques `Fv qd + Fc sgn(qd)` (viscous and Coulomb, per joint), with `sgn(0) = 0`: part of `nonlinear_effects`, `inverse_dynamics` and `forward_dynamics`. Generated only for a description that gives some.",
        args: &[Qd],
        shape: Shape::VECTOR,
        forms: &[Form {
            name: "Fv qd + Fc sgn(qd)",
            build: |b| {
                let f = b.friction();
                Some(f.unwrap_or_else(|| vec![b.pool.zero(); b.n]))
            },
        }],
        needs_regular_mass_matrix: false,
        of_frame: false,
        needs_base_parameters: false,
        only_if: OnlyIf::RobotHasFriction,
        joint_terms_doc: JointTermsDoc {
            armature: "",
            friction: "",
        },
        recorded_check: r#"check(i, "friction", rel_err(&friction(&c.qd, &p), &c.friction, s), 1e-9);"#,
    },
    Spec {
        id: FunctionId::NonlinearEffects,
        name: "nonlinear_effects",
        trait_name: "NonlinearEffects",
        group: Group::Dynamics,
        opt_in: false,
        doc: "The bias torques `C(q, qd) qd + g(q)` in one call (the nonlinear effects).",
        args: &[Q, Qd],
        shape: Shape::VECTOR,
        forms: &[
            Form {
                name: "Newton–Euler",
                build: |b| Some(b.bias(Sums::Flattened)),
            },
            Form {
                name: "Newton–Euler, running sums kept",
                build: |b| Some(b.bias(Sums::Kept)),
            },
            Form {
                name: "coriolis_torque + gravity",
                build: |b| Some(b.separate_bias()),
            },
        ],
        needs_regular_mass_matrix: false,
        of_frame: false,
        needs_base_parameters: false,
        only_if: OnlyIf::Always,
        joint_terms_doc: JointTermsDoc {
            armature: "",
            friction: "It includes the joints' friction `Fv qd + Fc sgn(qd)` (`friction`).",
        },
        recorded_check: r#"check(i, "nonlinear_effects", rel_err(&nonlinear_effects(&c.q, &c.qd, &p), &add(&c.coriolis_torque, &c.gravity, &c.friction), s), 1e-9);"#,
    },
    Spec {
        id: FunctionId::DynamicsTerms,
        name: "dynamics_terms",
        trait_name: "DynamicsTerms",
        group: Group::Dynamics,
        opt_in: false,
        doc: "The mass matrix and the bias torques at one state in one call, `(D(q), C(q, qd) qd + g(q))`, with `tau = D qdd + h`: what a computed-torque or operational-space controller needs each cycle, their sines, cosines and kinematics computed once. `D` row-major, as `mass_matrix`.",
        args: &[Q, Qd],
        shape: Shape::MATRIX_VECTOR,
        forms: &[Form {
            name: "mass_matrix and nonlinear_effects, shared subexpressions once",
            build: |b| {
                let mut roots = b.function(FunctionId::MassMatrix);
                roots.extend(b.function(FunctionId::NonlinearEffects));
                Some(roots)
            },
        }],
        needs_regular_mass_matrix: false,
        of_frame: false,
        needs_base_parameters: false,
        only_if: OnlyIf::Always,
        joint_terms_doc: JointTermsDoc {
            armature: "The joints' armatures (rotor inertias) are on `D`'s diagonal.",
            friction: "It includes the joints' friction `Fv qd + Fc sgn(qd)` (`friction`).",
        },
        recorded_check: r#"let (d, h) = dynamics_terms(&c.q, &c.qd, &p); check(i, "dynamics_terms: D (per entry)", entry_err(&flat(&d), &flat(&c.mass_matrix)), 1e-9); check(i, "dynamics_terms: h", rel_err(&h, &add(&c.coriolis_torque, &c.gravity, &c.friction), s), 1e-9);"#,
    },
    Spec {
        id: FunctionId::InverseDynamics,
        name: "inverse_dynamics",
        trait_name: "InverseDynamics",
        group: Group::Dynamics,
        opt_in: false,
        doc: "Inverse dynamics: `tau = D(q) qdd + C(q, qd) qd + g(q)`.",
        args: &[Q, Qd, Qdd],
        shape: Shape::VECTOR,
        forms: &[
            Form {
                name: "Newton–Euler",
                build: |b| {
                    let tau = b.newton_euler(Terms::ALL, Sums::Flattened);
                    Some(b.with_friction(tau))
                },
            },
            Form {
                name: "Newton–Euler, running sums kept",
                build: |b| {
                    let tau = b.newton_euler(Terms::ALL, Sums::Kept);
                    Some(b.with_friction(tau))
                },
            },
            Form {
                name: "mass_matrix · qdd + nonlinear_effects",
                build: |b| {
                    let h = b.function(FunctionId::NonlinearEffects);
                    Some(b.inertial_plus(&h))
                },
            },
        ],
        needs_regular_mass_matrix: false,
        of_frame: false,
        needs_base_parameters: false,
        only_if: OnlyIf::Always,
        joint_terms_doc: JointTermsDoc {
            armature: "",
            friction: "It includes the joints' friction `Fv qd + Fc sgn(qd)` (`friction`).",
        },
        recorded_check: r#"check(i, "inverse_dynamics", rel_err(&inverse_dynamics(&c.q, &c.qd, &c.qdd, &p), &c.tau, s), 1e-9);"#,
    },
    Spec {
        id: FunctionId::ForwardDynamics,
        name: "forward_dynamics",
        trait_name: "ForwardDynamics",
        group: Group::Dynamics,
        opt_in: false,
        doc: "Forward dynamics: `qdd = D(q)⁻¹ (tau − C(q, qd) qd − g(q))`.",
        args: &[Q, Qd, Tau],
        shape: Shape::VECTOR,
        forms: &[
            Form {
                name: "articulated-body algorithm",
                build: |b| {
                    let qd = b.vars(Qd);
                    let tau = b.vars(Tau);
                    let tau = b.minus_friction(tau);
                    let gravity = b.low.gravity;
                    Some(b.with_chain(|chain, pool| {
                        chain.forward_dynamics(pool, &qd, &tau, &gravity)
                    }))
                },
            },
            Form {
                name: "LDLᵀ of the composite-inertia D, Newton–Euler bias",
                build: |b| {
                    if !b.cubic_affordable() {
                        return None;
                    }
                    let d = b.compact_mass_matrix();
                    let h = b.bias(Sums::Flattened);
                    Some(b.solve(&d, &h))
                },
            },
            Form {
                name: "LDLᵀ of mass_matrix, nonlinear_effects",
                build: |b| {
                    if !b.cubic_affordable() {
                        return None;
                    }
                    let d = b.function(FunctionId::MassMatrix);
                    let d: Vec<Vec<ExprId>> = d.chunks(b.n).map(<[ExprId]>::to_vec).collect();
                    let h = b.function(FunctionId::NonlinearEffects);
                    Some(b.solve(&d, &h))
                },
            },
        ],
        needs_regular_mass_matrix: true,
        of_frame: false,
        needs_base_parameters: false,
        only_if: OnlyIf::Always,
        joint_terms_doc: JointTermsDoc {
            armature: "",
            friction: "The torques are reduced by the joints' friction `Fv qd + Fc sgn(qd)` (`friction`) first.",
        },
        recorded_check: r#"check(i, "forward_dynamics", rel_err(&forward_dynamics(&c.q, &c.qd, &c.tau, &p), &c.qdd, 0.0), c.forward_tolerance);"#,
    },
    Spec {
        id: FunctionId::KineticEnergy,
        name: "kinetic_energy",
        trait_name: "KineticEnergy",
        group: Group::Dynamics,
        opt_in: false,
        doc: "The kinetic energy `½ qdᵀ D(q) qd`.",
        args: &[Q, Qd],
        shape: Shape::SCALAR,
        forms: &[
            Form {
                name: "Σ ½ (m v·v + 2 v·(ω × h) + ω·K ω), velocity recursion",
                build: |b| {
                    let qd = b.vars(Qd);
                    Some(vec![
                        b.with_chain(|chain, pool| chain.kinetic_energy(pool, &qd)),
                    ])
                },
            },
            Form {
                name: "½ qdᵀ D qd, composite-inertia D",
                build: |b| {
                    if !b.cubic_affordable() {
                        return None;
                    }
                    let d = b.compact_mass_matrix();
                    Some(vec![b.quadratic_form(&d)])
                },
            },
            Form {
                name: "closed form",
                build: |b| b.closed().map(|c| vec![c.kinetic_energy]),
            },
        ],
        needs_regular_mass_matrix: false,
        of_frame: false,
        needs_base_parameters: false,
        only_if: OnlyIf::Always,
        joint_terms_doc: JointTermsDoc {
            armature: "The joints' armatures (rotor inertias) are on `D`'s diagonal.",
            friction: "",
        },
        recorded_check: r#"check(i, "kinetic_energy", rel_err(&[kinetic_energy(&c.q, &c.qd, &p)], &[quadratic_form(&c.mass_matrix, &c.qd) / 2.0], 0.0), 1e-9);"#,
    },
    Spec {
        id: FunctionId::PotentialEnergy,
        name: "potential_energy",
        trait_name: "PotentialEnergy",
        group: Group::Dynamics,
        opt_in: false,
        doc: "The potential energy `−Σ m_i g⃗ · r_c,i` (zero with every centre of mass at the base origin).",
        args: &[Q],
        shape: Shape::SCALAR,
        forms: &[
            Form {
                name: "−g⃗ · Σ m c, base-frame running sums",
                build: |b| {
                    let gravity = b.low.gravity;
                    Some(vec![b.with_chain(|chain, pool| {
                        chain.potential_energy(pool, &gravity)
                    })])
                },
            },
            Form {
                name: "closed form",
                build: |b| b.closed().map(|c| vec![c.potential_energy]),
            },
        ],
        needs_regular_mass_matrix: false,
        of_frame: false,
        needs_base_parameters: false,
        only_if: OnlyIf::Always,
        joint_terms_doc: JointTermsDoc {
            armature: "",
            friction: "",
        },
        recorded_check: r#"check(i, "potential_energy", (potential_energy(&c.q, &p) - c.potential_energy).abs() / c.potential_scale.max(1e-300), 1e-9);"#,
    },
    Spec {
        id: FunctionId::Regressor,
        name: "regressor",
        trait_name: "Regressor",
        group: Group::Identification,
        opt_in: true,
        doc: "The joint-torque regressor `Y(q, qd, qdd)`, `N × P` row-major: `inverse_dynamics = Y π` with `π` the standard parameters (`standard_parameters`: per link `m, m·cx, m·cy, m·cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz`, about the link frame's origin, link axes; then the joint terms the description gives, `Ia, Fv, Fc` per joint, whose columns are `qdd_i`, `qd_i`, `sgn(qd_i)`), for identification.",
        args: &[Q, Qd, Qdd],
        shape: Shape::REGRESSOR,
        forms: &[Form {
            name: "∂τ/∂π of the Newton–Euler over symbolic standard parameters",
            build: |b| {
                let qd = b.vars(Qd);
                let qdd = b.vars(Qdd);
                let gravity = b.low.gravity;
                let joint_terms = b.low.joint_terms.clone();
                Some(b.with_chain(|chain, pool| {
                    let model = crate::regressor::standard_model(pool, chain, &joint_terms);
                    crate::regressor::regressor(pool, &model, &qd, &qdd, &gravity)
                }))
            },
        }],
        needs_regular_mass_matrix: false,
        of_frame: false,
        needs_base_parameters: false,
        only_if: OnlyIf::Always,
        joint_terms_doc: JointTermsDoc {
            armature: "",
            friction: "",
        },
        recorded_check: r#"let y = regressor(&c.q, &c.qd, &c.qdd, &p); let y_pi: Vec<f64> = y.iter().map(|row| row.iter().zip(&STANDARD).map(|(a, b)| a * b).sum()).collect(); check(i, "regressor · standard parameters", rel_err(&y_pi, &c.tau, s), 1e-9);"#,
    },
    Spec {
        id: FunctionId::StandardParameters,
        name: "standard_parameters",
        trait_name: "StandardParameters",
        group: Group::Identification,
        opt_in: true,
        doc: "The description's standard parameters `π`, the columns of `regressor`: per link `m, m·cx, m·cy, m·cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz` (mass, first moment, inertia about the link frame's origin, link axes), then the joint terms it gives (armature, viscous, Coulomb friction, joint by joint).",
        args: &[],
        shape: Shape::STANDARD,
        forms: &[Form {
            name: "m, m c, I_c + m (|c|² 1 − c cᵀ)",
            build: |b| Some(crate::regressor::standard_values(b.pool, &b.low)),
        }],
        needs_regular_mass_matrix: false,
        of_frame: false,
        needs_base_parameters: false,
        only_if: OnlyIf::Always,
        joint_terms_doc: JointTermsDoc {
            armature: "",
            friction: "",
        },
        recorded_check: r#"check(i, "standard_parameters", rel_err(&standard_parameters(&p), &STANDARD, 0.0), 1e-12);"#,
    },
    Spec {
        id: FunctionId::BaseRegressor,
        name: "base_regressor",
        trait_name: "BaseRegressor",
        group: Group::Identification,
        opt_in: true,
        doc: "The base regressor `Y_b(q, qd, qdd)`, `N × B` row-major, with `inverse_dynamics = Y_b β` (`β = base_parameters`): the regressor over the parameters regrouped by the closed-form rules (each link's part its joint cannot move, carried into the previous link), the columns the rank analysis keeps (`dynsym identify` prints each base parameter over the standard ones).",
        args: &[Q, Qd, Qdd],
        shape: Shape::BASE_REGRESSOR,
        forms: &[Form {
            name: "∂τ/∂β of the Newton–Euler over the regrouped parameters",
            build: |b| {
                let (tau, symbols) = b.regrouped_torques(None);
                let kept: Vec<Symbol> = b.base().kept.iter().map(|k| symbols[*k]).collect();
                Some(
                    tau.iter()
                        .flat_map(|t| kept.iter().map(move |s| (*t, *s)))
                        .map(|(t, s)| b.pool.diff(t, s))
                        .collect(),
                )
            },
        }],
        needs_regular_mass_matrix: false,
        of_frame: false,
        needs_base_parameters: true,
        only_if: OnlyIf::Always,
        joint_terms_doc: JointTermsDoc {
            armature: "",
            friction: "",
        },
        recorded_check: r#"let y = base_regressor(&c.q, &c.qd, &c.qdd, &p); let y_b: Vec<f64> = y.iter().map(|row| row.iter().zip(&BASE).map(|(a, b)| a * b).sum()).collect(); check(i, "base_regressor · base parameters", rel_err(&y_b, &c.tau, s), 1e-9);"#,
    },
    Spec {
        id: FunctionId::BaseParameters,
        name: "base_parameters",
        trait_name: "BaseParameters",
        group: Group::Identification,
        opt_in: true,
        doc: "The description's base parameters `β`, the columns of `base_regressor`: combinations of the standard parameters, exact in the description's parameters where the closed-form rules cover them (`dynsym identify` prints them).",
        args: &[],
        shape: Shape::BASE,
        forms: &[Form {
            name: "regrouped parameters of the description's links",
            build: |b| {
                let q = b.low.q.clone();
                let joint_terms = b.low.joint_terms.clone();
                let base = b.base().clone();
                Some(b.with_chain(|chain, pool| {
                    let rho = crate::regressor::regrouped_values(
                        pool,
                        chain,
                        &q,
                        &joint_terms,
                        &base.removed,
                    );
                    base.kept
                        .iter()
                        .zip(&base.regrouped)
                        .map(|(k, group)| {
                            let mut terms = vec![rho[*k]];
                            for (d, c) in group {
                                terms.push(pool.scale(rho[*d], Number::float(*c)));
                            }
                            pool.add_all(&terms)
                        })
                        .collect()
                }))
            },
        }],
        needs_regular_mass_matrix: false,
        of_frame: false,
        needs_base_parameters: true,
        only_if: OnlyIf::Always,
        joint_terms_doc: JointTermsDoc {
            armature: "",
            friction: "",
        },
        recorded_check: r#"check(i, "base_parameters", rel_err(&base_parameters(&p), &BASE, 0.0), 1e-9);"#,
    },
    Spec {
        id: FunctionId::BaseInverseDynamics,
        name: "base_inverse_dynamics",
        trait_name: "BaseInverseDynamics",
        group: Group::Identification,
        opt_in: true,
        doc: "The regrouped model: inverse dynamics over the base parameters `beta` alone (`base_parameters` for the description's, or estimates from `dynsym identify`), `tau = Y_b(q, qd, qdd) beta` as one Newton–Euler over the regrouped parameters, the others zero: what an identified robot's controller calls.",
        args: &[Q, Qd, Qdd, Beta],
        shape: Shape::VECTOR,
        forms: &[Form {
            name: "Newton–Euler over the regrouped parameters",
            build: |b| {
                let beta = b.vars(Beta);
                Some(b.regrouped_torques(Some(beta)).0)
            },
        }],
        needs_regular_mass_matrix: false,
        of_frame: false,
        needs_base_parameters: true,
        only_if: OnlyIf::Always,
        joint_terms_doc: JointTermsDoc {
            armature: "",
            friction: "",
        },
        recorded_check: r#"check(i, "base_inverse_dynamics at the base parameters", rel_err(&base_inverse_dynamics(&c.q, &c.qd, &c.qdd, &BASE, &p), &c.tau, s), 1e-9);"#,
    },
    Spec {
        id: FunctionId::InverseDynamicsDerivatives,
        name: "inverse_dynamics_derivatives",
        trait_name: "InverseDynamicsDerivatives",
        group: Group::Derivatives,
        opt_in: true,
        doc: "The derivatives of `inverse_dynamics` at `(q, qd, qdd)`: `(∂tau/∂q, ∂tau/∂qd)`, each row-major, row `i` the torque `tau_i`, column `j` the input (`∂tau/∂qdd` is `mass_matrix`). Coulomb friction's `sgn` counts as constant (its derivative is 0 but at rest). For linearising the dynamics (MPC, DDP, direct collocation).",
        args: &[Q, Qd, Qdd],
        shape: Shape::MATRIX_PAIR,
        forms: &[
            Form {
                name: "∂ of inverse_dynamics",
                build: |b| {
                    let tau = b.function(FunctionId::InverseDynamics);
                    Some(b.derivatives(&tau, &[Q, Qd]))
                },
            },
            Form {
                name: "base-frame analytical derivatives (shared with coriolis_matrix) + Fv",
                build: |b| {
                    let qd = b.vars(Qd);
                    let qdd = b.vars(Qdd);
                    Some(b.analytical_derivatives(&qd, &qdd))
                },
            },
            Form {
                name: "tangents of the Newton–Euler by q; 2 coriolis_matrix + Fv by qd",
                build: |b| {
                    let qd = b.vars(Qd);
                    let qdd = b.vars(Qdd);
                    let gravity = b.low.gravity;
                    let mut out = b.with_chain(|chain, pool| {
                        chain.inverse_dynamics_dq(pool, &qd, &qdd, &gravity)
                    });
                    out.extend(b.twice_coriolis_plus_viscous());
                    Some(out)
                },
            },
        ],
        needs_regular_mass_matrix: false,
        of_frame: false,
        needs_base_parameters: false,
        only_if: OnlyIf::Always,
        joint_terms_doc: JointTermsDoc {
            armature: "",
            friction: "",
        },
        recorded_check: r#"let (a, b) = inverse_dynamics_derivatives(&c.q, &c.qd, &c.qdd, &p); check(i, "inverse_dynamics_derivatives: ∂tau/∂q (per entry)", entry_err(&flat(&a), &c.derivatives[..N * N]), 1e-7); check(i, "inverse_dynamics_derivatives: ∂tau/∂qd (per entry)", entry_err(&flat(&b), &c.derivatives[N * N..2 * N * N]), 1e-7);"#,
    },
    Spec {
        id: FunctionId::InverseMassMatrix,
        name: "inverse_mass_matrix",
        trait_name: "InverseMassMatrix",
        group: Group::Derivatives,
        opt_in: true,
        doc: "`D(q)⁻¹`, row-major, symmetric, by the unrolled `LDLᵀ` of `D` solved for the unit vectors.",
        args: &[Q],
        shape: Shape::MATRIX,
        forms: &[Form {
            name: "LDLᵀ of mass_matrix, unit columns",
            build: |b| {
                let d = b.function(FunctionId::MassMatrix);
                let d: Vec<Vec<ExprId>> = d.chunks(b.n).map(<[ExprId]>::to_vec).collect();
                Some(linalg::symmetric_inverse(b.pool, &d))
            },
        }],
        needs_regular_mass_matrix: true,
        of_frame: false,
        needs_base_parameters: false,
        only_if: OnlyIf::Always,
        joint_terms_doc: JointTermsDoc {
            armature: "",
            friction: "",
        },
        recorded_check: r#"check(i, "inverse_mass_matrix (per entry)", entry_err(&flat(&inverse_mass_matrix(&c.q, &p)), &c.derivatives[4 * N * N..]), 1e-9);"#,
    },
    Spec {
        id: FunctionId::ForwardDynamicsDerivatives,
        name: "forward_dynamics_derivatives",
        trait_name: "ForwardDynamicsDerivatives",
        group: Group::Derivatives,
        opt_in: true,
        doc: "The derivatives of `forward_dynamics` at `(q, qd, tau)`: `(∂qdd/∂q, ∂qdd/∂qd, ∂qdd/∂tau)`, each row-major, row `i` the acceleration `qdd_i`, column `j` the input; `∂qdd/∂x = −D⁻¹ ∂tau/∂x` at `qdd = forward_dynamics(q, qd, tau)`, and `∂qdd/∂tau = D⁻¹`.",
        args: &[Q, Qd, Tau],
        shape: Shape::MATRIX_TRIPLE,
        forms: &[
            Form {
                name: "−D⁻¹ ∂tau/∂x, the chosen derivatives at qdd = forward_dynamics",
                build: |b| {
                    let qdd = b.function(FunctionId::ForwardDynamics);
                    let dtau = b.function(FunctionId::InverseDynamicsDerivatives);
                    let map: FxHashMap<Symbol, ExprId> =
                        b.symbols(Qdd).iter().copied().zip(qdd).collect();
                    let dtau = b.pool.substitute_all(&dtau, &map);
                    Some(b.forward_derivatives(&dtau))
                },
            },
            Form {
                name: "−D⁻¹ ∂tau/∂x, base-frame derivatives at qdd = D⁻¹ (tau − h), h from the same base-frame forces",
                build: |b| Some(b.forward_derivatives_shared()),
            },
        ],
        needs_regular_mass_matrix: true,
        of_frame: false,
        needs_base_parameters: false,
        only_if: OnlyIf::Always,
        joint_terms_doc: JointTermsDoc {
            armature: "",
            friction: "",
        },
        recorded_check: r#"let (a, b, m) = forward_dynamics_derivatives(&c.q, &c.qd, &c.tau, &p); check(i, "forward_dynamics_derivatives: ∂qdd/∂q (per entry)", entry_err(&flat(&a), &c.derivatives[2 * N * N..3 * N * N]), 1e-7); check(i, "forward_dynamics_derivatives: ∂qdd/∂qd (per entry)", entry_err(&flat(&b), &c.derivatives[3 * N * N..4 * N * N]), 1e-7); check(i, "forward_dynamics_derivatives: ∂qdd/∂tau (per entry)", entry_err(&flat(&m), &c.derivatives[4 * N * N..]), 1e-9);"#,
    },
    Spec {
        id: FunctionId::LinkPoses,
        name: "link_poses",
        trait_name: "LinkPoses",
        group: Group::Kinematics,
        opt_in: false,
        doc: "The pose of every link frame in the base frame, homogeneous: `t[i]` is link `i`'s `[[R, p], [0, 1]]`, row-major (`t[i][r][3]` the origin's coordinate `r`).",
        args: &[Q],
        shape: Shape::POSES,
        forms: &[Form {
            name: "composed joint transforms",
            build: |b| Some(b.with_chain(|chain, pool| chain.link_poses(pool))),
        }],
        needs_regular_mass_matrix: false,
        of_frame: false,
        needs_base_parameters: false,
        only_if: OnlyIf::Always,
        joint_terms_doc: JointTermsDoc {
            armature: "",
            friction: "",
        },
        recorded_check: r#"check(i, "link_poses", rel_err(&link_poses(&c.q, &p).iter().flatten().flatten().copied().collect::<Vec<_>>(), &c.link_poses, 0.0), 1e-9);"#,
    },
    Spec {
        id: FunctionId::LinkOriginJacobians,
        name: "link_origin_jacobians",
        trait_name: "LinkOriginJacobians",
        group: Group::Kinematics,
        opt_in: false,
        doc: "The position Jacobian of every link frame's origin, base axes: `j[i]` is link `i`'s `3 × N` matrix (`ṗ_i = j[i] qd`; columns of the joints after link `i` are zero), what maps a force on the origin to joint torques (`tau = j[i]ᵀ f`).",
        args: &[Q],
        shape: Shape::POSITION_JACOBIANS,
        forms: &[Form {
            name: "u × (p − o) per joint",
            build: |b| Some(b.with_chain(|chain, pool| chain.link_origin_jacobians(pool))),
        }],
        needs_regular_mass_matrix: false,
        of_frame: false,
        needs_base_parameters: false,
        only_if: OnlyIf::Always,
        joint_terms_doc: JointTermsDoc {
            armature: "",
            friction: "",
        },
        recorded_check: r#"check(i, "link_origin_jacobians", rel_err(&link_origin_jacobians(&c.q, &p).iter().flatten().flatten().copied().collect::<Vec<_>>(), &c.link_origin_jacobians, 0.0), 1e-9);"#,
    },
    Spec {
        id: FunctionId::FramePose,
        name: "frame_pose",
        trait_name: "FramePose",
        group: Group::Kinematics,
        opt_in: false,
        doc: "The pose of the frame in the base frame, homogeneous, row-major: `[[R, p], [0, 1]]`.",
        args: &[Q],
        shape: Shape::POSE,
        forms: &[Form {
            name: "composed joint transforms",
            build: |b| {
                let (k, point) = b.frame_point();
                let rotation = b.frame_rotation();
                Some(b.with_chain(|chain, pool| chain.frame_pose(pool, k, &point, &rotation)))
            },
        }],
        needs_regular_mass_matrix: false,
        of_frame: true,
        needs_base_parameters: false,
        only_if: OnlyIf::Always,
        joint_terms_doc: JointTermsDoc {
            armature: "",
            friction: "",
        },
        recorded_check: r#"check(i, "frame_pose", rel_err(&frame_pose(&c.q, &p).iter().flatten().copied().collect::<Vec<_>>(), &c.frame_pose, 0.0), 1e-9);"#,
    },
    Spec {
        id: FunctionId::Jacobian,
        name: "jacobian",
        trait_name: "Jacobian",
        group: Group::Kinematics,
        opt_in: false,
        doc: "The geometric Jacobian of the frame, `6 × N` row-major: rows 0–2 the linear velocity of its point, rows 3–5 the angular velocity, both in base axes (`LOCAL_WORLD_ALIGNED`).",
        args: &[Q],
        shape: Shape::JACOBIAN,
        forms: &[Form {
            name: "u × (p − o) per joint",
            build: |b| {
                let (k, point) = b.frame_point();
                Some(b.with_chain(|chain, pool| chain.jacobian(pool, k, &point)))
            },
        }],
        needs_regular_mass_matrix: false,
        of_frame: true,
        needs_base_parameters: false,
        only_if: OnlyIf::Always,
        joint_terms_doc: JointTermsDoc {
            armature: "",
            friction: "",
        },
        recorded_check: r#"check(i, "jacobian", rel_err(&jacobian(&c.q, &p).iter().flatten().copied().collect::<Vec<_>>(), &c.jacobian, 0.0), 1e-9);"#,
    },
    Spec {
        id: FunctionId::JacobianDotQd,
        name: "jacobian_dot_qd",
        trait_name: "JacobianDotQd",
        group: Group::Kinematics,
        opt_in: false,
        doc: "`J̇(q, qd) qd` of the frame: the acceleration of its point (entries 0–2) and the angular acceleration (3–5) at `qdd = 0`, base axes, what operational-space control subtracts (`ẍ = J qdd + J̇ qd`).",
        args: &[Q, Qd],
        shape: Shape::SIX,
        forms: &[
            Form {
                name: "velocity recursion, base axes",
                build: |b| {
                    let (k, point) = b.frame_point();
                    let qd = b.vars(Qd);
                    Some(b.with_chain(|chain, pool| chain.jacobian_dot_qd(pool, &qd, k, &point)))
                },
            },
            Form {
                name: "velocity recursion, joint frames",
                build: |b| {
                    let (k, point) = b.frame_point();
                    let qd = b.vars(Qd);
                    Some(b.with_chain(|chain, pool| {
                        chain.jacobian_dot_qd_local(pool, &qd, k, &point)
                    }))
                },
            },
        ],
        needs_regular_mass_matrix: false,
        of_frame: true,
        needs_base_parameters: false,
        only_if: OnlyIf::Always,
        joint_terms_doc: JointTermsDoc {
            armature: "",
            friction: "",
        },
        recorded_check: r#"check(i, "jacobian_dot_qd", rel_err(&jacobian_dot_qd(&c.q, &c.qd, &p), &c.jacobian_dot_qd, 0.0), 1e-9);"#,
    },
];

/// The names of every function, in emission order.
pub fn names() -> Vec<&'static str> {
    CATALOGUE.iter().map(|s| s.name).collect()
}

/// The entry of this name.
pub fn spec(name: &str) -> Option<&'static Spec> {
    CATALOGUE.iter().find(|s| s.name == name)
}

/// A name in a list of functions that the catalogue does not have.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownFunction {
    /// The name as written.
    pub name: String,
}

impl std::fmt::Display for UnknownFunction {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.name.is_empty() {
            write!(f, "an empty function name in the list")?;
        } else {
            write!(f, "no generated function `{}`", self.name)?;
        }
        write!(
            f,
            "; the functions are {} (comma-separated, or `all`)",
            names().join(", ")
        )
    }
}

impl std::error::Error for UnknownFunction {}

/// The functions a comma-separated list names (`all`: every one), in catalogue order, each
/// once.
pub fn select(list: &str) -> Result<Selection, UnknownFunction> {
    let mut chosen = vec![false; CATALOGUE.len()];
    let mut named = vec![false; CATALOGUE.len()];
    for name in list.split(',').map(str::trim) {
        if name == "all" {
            chosen.iter_mut().for_each(|c| *c = true);
            continue;
        }
        match CATALOGUE.iter().position(|s| s.name == name) {
            Some(i) => (chosen[i], named[i]) = (true, true),
            None => {
                return Err(UnknownFunction {
                    name: name.to_owned(),
                });
            }
        }
    }
    Ok(Selection(chosen, named))
}

/// A subset of [`CATALOGUE`], and which of its functions were named (rather than implied by
/// `all` or the default).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Selection(Vec<bool>, Vec<bool>);

impl Selection {
    /// These functions, as named in a list.
    pub fn of(ids: &[FunctionId]) -> Selection {
        let chosen: Vec<bool> = CATALOGUE.iter().map(|s| ids.contains(&s.id)).collect();
        Selection(chosen.clone(), chosen)
    }

    /// Every function.
    pub fn all() -> Selection {
        Selection(vec![true; CATALOGUE.len()], vec![false; CATALOGUE.len()])
    }

    /// Whether the function of this name was named in the list (not only implied by `all`):
    /// `friction` named for a robot without friction is an error, `all` skips it.
    pub fn names(&self, name: &str) -> bool {
        CATALOGUE
            .iter()
            .position(|s| s.name == name)
            .is_some_and(|i| self.1[i])
    }

    /// Whether the function of this name is in it.
    pub fn contains(&self, name: &str) -> bool {
        CATALOGUE
            .iter()
            .position(|s| s.name == name)
            .is_some_and(|i| self.0[i])
    }

    /// Its entries, in catalogue order.
    pub fn specs(&self) -> impl Iterator<Item = &'static Spec> + '_ {
        CATALOGUE
            .iter()
            .zip(&self.0)
            .filter(|(_, c)| **c)
            .map(|(s, _)| s)
    }
}

impl Default for Selection {
    /// Every function but the opt-in ones ([`Spec::opt_in`]).
    fn default() -> Selection {
        Selection(
            CATALOGUE.iter().map(|s| !s.opt_in).collect(),
            vec![false; CATALOGUE.len()],
        )
    }
}

/// The random states the base parameters' rank analysis stacks the regressor over.
pub(crate) const BASE_STATES: usize = 200;

/// Whether the expanded closed forms are worth trying, and within what.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ClosedForms {
    /// Only where `closed_forms_affordable` says so, within `CLOSED_FORM_BUDGET`.
    WithinBudget,
    /// Never (the compact forms alone).
    Never,
}

/// The budget of the expanded closed forms during code generation: a small part of a
/// generation's time. The bundled 6-joint robots whose closed forms win a function fit with
/// room to spare; the 7-joint arms do not (their expansions take seconds), and their compact
/// forms are the cheaper for every function anyway.
pub(crate) const CLOSED_FORM_BUDGET: crate::expr::Budget = crate::expr::Budget {
    max_terms: 20_000,
    max_work: 100_000,
};

/// The most joints whose closed forms code generation tries to expand. The expanded algebra
/// grows exponentially with the joints (a planar chain of 10 needs 6.7 M units of work), so
/// beyond this the attempt would only spend [`CLOSED_FORM_BUDGET`] to fail.
pub(crate) const CLOSED_FORM_MAX_DOF: usize = 8;

/// Whether the closed forms are worth expanding for this robot, estimated before anything is
/// built: at most [`CLOSED_FORM_MAX_DOF`] joints. The budget then bounds the attempt.
pub(crate) fn closed_forms_affordable(robot: &Robot) -> bool {
    robot.dof() <= CLOSED_FORM_MAX_DOF
}

/// The most joints for which forms with `O(n³)` nodes or operations are built (the Coriolis
/// matrix by differentiating `D`, forward dynamics by an unrolled `LDLᵀ`, the composite-inertia
/// `D` of the joint frames and what reads it): on the 6–7-joint arms they are often the
/// cheapest, on long chains the `O(n²)` and `O(n)` spatial algorithms always are, by a margin
/// that grows with the joints (the census, `tests/tests/suite/census.rs`, shows which wins
/// where; `dynsym-core/examples/forms.rs` prints every form's cost).
pub(crate) const CUBIC_FORM_MAX_DOF: usize = 12;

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
    frame: super::Frame,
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
        frame: super::Frame,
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
            let base = crate::regressor::base_parameters(self.robot, BASE_STATES);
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
fn flat(m: &[Vec<ExprId>]) -> Vec<ExprId> {
    m.iter().flatten().copied().collect()
}

#[cfg(test)]
mod tests {
    use super::{Builder, CATALOGUE, ClosedForms, FunctionId, Group, spec};

    /// The groups are contiguous, in the order the CLI and the docs list them, so that the
    /// kinematics come after the dynamics.
    #[test]
    fn the_groups_are_contiguous_with_the_kinematics_last() {
        let order = [
            Group::Dynamics,
            Group::Identification,
            Group::Derivatives,
            Group::Kinematics,
        ];
        let ranks: Vec<usize> = CATALOGUE
            .iter()
            .map(|s| order.iter().position(|g| *g == s.group).unwrap())
            .collect();
        assert!(ranks.windows(2).all(|w| w[0] <= w[1]), "{ranks:?}");
        let kinematics: Vec<&str> = CATALOGUE
            .iter()
            .filter(|s| s.group == Group::Kinematics)
            .map(|s| s.name)
            .collect();
        let tail: Vec<&str> = CATALOGUE[CATALOGUE.len() - kinematics.len()..]
            .iter()
            .map(|s| s.name)
            .collect();
        assert_eq!(tail, kinematics);
    }

    /// Each entry's id, name and trait agree, and the opt-in ones are the identification and
    /// derivative functions.
    #[test]
    fn every_entry_is_at_its_id_and_named_after_it() {
        for s in CATALOGUE {
            assert_eq!(s.id.spec().name, s.name);
            assert_eq!(spec(s.name).map(|e| e.id), Some(s.id));
            let camel: String = s
                .name
                .split('_')
                .map(|w| w[..1].to_uppercase() + &w[1..])
                .collect();
            assert_eq!(s.trait_name, camel, "{}", s.name);
            assert_eq!(format!("{:?}", s.id), camel);
            assert_eq!(
                s.opt_in,
                matches!(s.group, Group::Identification | Group::Derivatives),
                "{}",
                s.name
            );
            assert!(
                s.recorded_check.contains(&format!("{}(", s.name)),
                "{}",
                s.name
            );
        }
    }

    /// Every form of every entry, each in a fresh builder (so that what it asks for is built
    /// through the forms of other entries, not found memoised), on robots with and without joint
    /// terms and parameters: none asks for an entry that is being built. A cycle would panic
    /// naming it ([`Builder::build_form`]) rather than loop.
    #[test]
    fn no_form_asks_for_an_entry_being_built() {
        let load = |name: &str| {
            let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../robots")
                .join(name);
            crate::robot::load(&path).unwrap_or_else(|e| panic!("{e}"))
        };
        for robot in [
            load("planar_rr.yaml"),
            load("puma560.yaml"),
            spatial_chain(3),
        ] {
            for mode in [
                crate::kinematics::Mode::Numeric,
                crate::kinematics::Mode::Symbolic,
            ] {
                for s in CATALOGUE {
                    for form in s.forms {
                        let mut pool = crate::expr::Pool::new();
                        let frame = crate::codegen::Frame::tip(&robot);
                        let mut b =
                            Builder::new(&mut pool, &robot, mode, ClosedForms::Never, frame);
                        b.build_form(s, form);
                    }
                }
            }
        }
    }

    /// A form that asks for its own entry is reported as a cycle, named.
    #[test]
    #[should_panic(expected = "a cycle between the catalogue's forms: mass_matrix → mass_matrix")]
    fn a_form_asking_for_its_own_entry_is_a_named_cycle() {
        static CYCLIC: super::Form = super::Form {
            name: "cyclic",
            build: |b| Some(b.function(FunctionId::MassMatrix)),
        };
        let robot = spatial_chain(2);
        let mut pool = crate::expr::Pool::new();
        let frame = crate::codegen::Frame::tip(&robot);
        let mut b = Builder::new(
            &mut pool,
            &robot,
            crate::kinematics::Mode::Numeric,
            ClosedForms::Never,
            frame,
        );
        b.build_form(FunctionId::MassMatrix.spec(), &CYCLIC);
    }

    /// An `n`-link spatial chain (general origins and axes), numbers only.
    fn spatial_chain(n: usize) -> crate::robot::Robot {
        let mut s = format!("name: spatial{n}\ngravity: [0.3, -0.2, -9.81]\nlinks:\n");
        for i in 1..=n {
            let x = 0.1 + 0.01 * i as f64;
            s += &format!(
                "  - name: link{i}\n    joint: revolute\n    origin: {{ xyz: [{x}, 0.02, -0.03], rpy: [0.3, {x}, -0.7] }}\n    axis: [0.48, 0.6, 0.64]\n    mass: {}\n    com: [0.05, -0.02, {x}]\n    inertia: {{ ixx: 0.03, iyy: 0.04, izz: 0.05, ixy: 0.001 }}\n",
                1.0 + 0.1 * i as f64
            );
        }
        crate::robot::yaml::parse(&s, "spatial.yaml").unwrap_or_else(|e| panic!("{e}"))
    }

    /// The pool bytes of `dynsym eval`'s functions on an `n`-link spatial chain.
    fn eval_bytes(n: usize) -> usize {
        let robot = spatial_chain(n);
        let mut pool = crate::expr::Pool::new();
        let options = crate::codegen::Options {
            selection: super::select(
                "mass_matrix, coriolis_matrix, coriolis_torque, gravity, inverse_dynamics",
            )
            .unwrap(),
            closed_forms: super::ClosedForms::Never,
            ..crate::codegen::Options::new(crate::kinematics::Mode::Numeric)
        };
        crate::codegen::Functions::with(&mut pool, &robot, &options).unwrap();
        pool.bytes()
    }

    /// What `dynsym eval` builds grows at most like the entries of `D` and `C` (n²), with a
    /// constant that keeps 1,000 links within memory (the joint frames' composite-inertia `D`,
    /// 22 nodes per n², is no longer built past `CUBIC_FORM_MAX_DOF` joints).
    #[test]
    fn the_expressions_of_eval_grow_at_most_like_the_matrices() {
        let sizes: Vec<usize> = [20, 40, 80].map(eval_bytes).to_vec();
        for (k, n) in [20usize, 40, 80].iter().enumerate() {
            let per = sizes[k] / (n * n);
            assert!(per < 20_000, "{n} links: {} bytes, {per} per n²", sizes[k]);
        }
        // With each distinct constant stored once (8-byte terms) the bound holds with room;
        // it failed when every term held its 48-byte number.
        assert!(sizes[2] / (80 * 80) < 3_000, "{sizes:?}");
        for k in 1..3 {
            let ratio = sizes[k] as f64 / sizes[k - 1] as f64;
            assert!(ratio <= 4.0, "x{ratio:.2} from {sizes:?}");
        }
    }

    /// Past the size limit, code generation stops at once with an error that names the function
    /// being built, how large it had grown and the limit, and has built no more than the limit.
    #[test]
    fn a_size_limit_stops_code_generation_with_what_to_do() {
        let robot = spatial_chain(40);
        let limit = eval_bytes(40) / 2;
        let mut pool = crate::expr::Pool::new();
        let options = crate::codegen::Options {
            pool_limit: limit,
            ..crate::codegen::Options::new(crate::kinematics::Mode::Numeric)
        };
        let e = match crate::codegen::Functions::with(&mut pool, &robot, &options) {
            Err(e) => e,
            Ok(_) => panic!("built past the limit"),
        };
        let crate::codegen::Error::TooLarge {
            dof,
            function: Some(function),
            size,
            limit: l,
        } = e
        else {
            panic!("{e:?}")
        };
        assert_eq!((dof, l), (40, limit));
        assert!(size > limit && spec(function).is_some(), "{e}");
        assert!(pool.bytes() <= limit, "{} bytes built", pool.bytes());
        let text = e.to_string();
        for part in [
            "40-joint",
            function,
            "MB",
            "--functions",
            "dynsym eval --rnea",
        ] {
            assert!(text.contains(part), "{part}: {text}");
        }
        // The pool is whole: it builds the functions afresh within the default limit.
        let f = crate::codegen::Functions::new(&mut pool, &robot, crate::kinematics::Mode::Numeric);
        assert!(f.is_ok());
    }

    /// The emitters refuse more statements than they can format, saying how many.
    #[test]
    fn too_many_statements_are_refused_before_emitting() {
        let robot = spatial_chain(20);
        let mut pool = crate::expr::Pool::new();
        let f = crate::codegen::Functions::new(&mut pool, &robot, crate::kinematics::Mode::Numeric)
            .unwrap();
        let programs = f.programs(&pool);
        let total: usize = programs.iter().map(|p| p.stmts.len()).sum();
        assert!(crate::codegen::check_emitted_size_within(20, &programs, total).is_ok());
        let e = crate::codegen::check_emitted_size_within(20, &programs, total - 1).unwrap_err();
        let text = e.to_string();
        let count = format!("{total} statements");
        for part in [count.as_str(), "--functions", "dynsym eval"] {
            assert!(text.contains(part), "{part}: {text}");
        }
    }

    /// A sum of many fused terms is emitted in stretches of at most `MAX_FMA_NESTING` nested
    /// `fma` calls (a 100-link chain's overflowed the stack of the code's parser).
    #[test]
    fn long_fused_sums_nest_a_bounded_depth() {
        let robot = spatial_chain(70);
        let mut pool = crate::expr::Pool::new();
        let options = crate::codegen::Options {
            selection: super::select("kinetic_energy").unwrap(),
            ..crate::codegen::Options::new(crate::kinematics::Mode::Numeric)
        };
        let f = crate::codegen::Functions::with(&mut pool, &robot, &options).unwrap();
        let code = crate::codegen::rust::module_source(&pool, &f, &Default::default()).unwrap();
        assert!(code.contains("partial_sum"));
        // The deepest nesting of `fma(` calls: a stack of open brackets, marked where `fma(`.
        let (mut open, mut depth, mut deepest) = (Vec::new(), 0, 0);
        for (i, c) in code.char_indices() {
            match c {
                '(' => {
                    let fma = code[..i].ends_with("fma");
                    depth += usize::from(fma);
                    deepest = deepest.max(depth);
                    open.push(fma);
                }
                ')' => depth -= usize::from(open.pop().unwrap()),
                _ => {}
            }
        }
        assert!((40..=48).contains(&deepest), "{deepest} nested fma calls");
    }
}
