//! The table of generated functions: one entry per function, in emission order, with the
//! forms its expressions may take.

use super::super::{Arg, Shape};
use super::builder::{Sums, Terms, flat};
use super::{Form, FunctionId, Group, JointTermsDoc, OnlyIf, Spec};
use crate::expr::{ExprId, Number, Symbol};
use crate::linalg::{self};
use Arg::{Beta, Q, Qd, Qdd, Tau};
use rustc_hash::FxHashMap;

/// What most entries share; an entry states what differs (`..DEFAULTS`). Its name, trait,
/// doc, arguments, forms and check are placeholders that every entry replaces (the tests of
/// `mod.rs` check each entry's name against its id, and that each has a recorded check).
const DEFAULTS: Spec = Spec {
    id: FunctionId::MassMatrix,
    name: "",
    trait_name: "",
    group: Group::Dynamics,
    opt_in: false,
    doc: "",
    args: &[],
    shape: Shape::VECTOR,
    forms: &[],
    needs_regular_mass_matrix: false,
    of_frame: false,
    needs_base_parameters: false,
    only_if: OnlyIf::Always,
    joint_terms_doc: JointTermsDoc {
        armature: "",
        friction: "",
    },
    recorded_check: "",
};

/// Every function dynsym generates, in emission order.
pub const CATALOGUE: &[Spec] = &[
    Spec {
        id: FunctionId::MassMatrix,
        name: "mass_matrix",
        trait_name: "MassMatrix",
        group: Group::Dynamics,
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
        joint_terms_doc: JointTermsDoc {
            armature: "The joints' armatures (rotor inertias) are on `D`'s diagonal.",
            friction: "",
        },
        recorded_check: r#"check(i, "mass_matrix (per entry)", entry_err(&flat(&mass_matrix(&c.q, &p)), &flat(&c.mass_matrix)), 1e-9);"#,
        ..DEFAULTS
    },
    Spec {
        id: FunctionId::CoriolisMatrix,
        name: "coriolis_matrix",
        trait_name: "CoriolisMatrix",
        group: Group::Dynamics,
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
        recorded_check: r#"check(i, "coriolis_matrix (per entry)", entry_err(&flat(&coriolis_matrix(&c.q, &c.qd, &p)), &flat(&c.coriolis_matrix)), 1e-8); check(i, "coriolis_matrix · qd", rel_err(&mat_vec(&coriolis_matrix(&c.q, &c.qd, &p), &c.qd), &c.coriolis_torque, s), 1e-9);"#,
        ..DEFAULTS
    },
    Spec {
        id: FunctionId::CoriolisTorque,
        name: "coriolis_torque",
        trait_name: "CoriolisTorque",
        group: Group::Dynamics,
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
        recorded_check: r#"check(i, "coriolis_torque", rel_err(&coriolis_torque(&c.q, &c.qd, &p), &c.coriolis_torque, s), 1e-9);"#,
        ..DEFAULTS
    },
    Spec {
        id: FunctionId::Gravity,
        name: "gravity",
        trait_name: "Gravity",
        group: Group::Dynamics,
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
        recorded_check: r#"check(i, "gravity", rel_err(&gravity(&c.q, &p), &c.gravity, s), 1e-9);"#,
        ..DEFAULTS
    },
    Spec {
        id: FunctionId::Friction,
        name: "friction",
        trait_name: "Friction",
        group: Group::Dynamics,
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
        only_if: OnlyIf::RobotHasFriction,
        recorded_check: r#"check(i, "friction", rel_err(&friction(&c.qd, &p), &c.friction, s), 1e-9);"#,
        ..DEFAULTS
    },
    Spec {
        id: FunctionId::NonlinearEffects,
        name: "nonlinear_effects",
        trait_name: "NonlinearEffects",
        group: Group::Dynamics,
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
        joint_terms_doc: JointTermsDoc {
            armature: "",
            friction: "It includes the joints' friction `Fv qd + Fc sgn(qd)` (`friction`).",
        },
        recorded_check: r#"check(i, "nonlinear_effects", rel_err(&nonlinear_effects(&c.q, &c.qd, &p), &add(&c.coriolis_torque, &c.gravity, &c.friction), s), 1e-9);"#,
        ..DEFAULTS
    },
    Spec {
        id: FunctionId::DynamicsTerms,
        name: "dynamics_terms",
        trait_name: "DynamicsTerms",
        group: Group::Dynamics,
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
        joint_terms_doc: JointTermsDoc {
            armature: "The joints' armatures (rotor inertias) are on `D`'s diagonal.",
            friction: "It includes the joints' friction `Fv qd + Fc sgn(qd)` (`friction`).",
        },
        recorded_check: r#"let (d, h) = dynamics_terms(&c.q, &c.qd, &p); check(i, "dynamics_terms: D (per entry)", entry_err(&flat(&d), &flat(&c.mass_matrix)), 1e-9); check(i, "dynamics_terms: h", rel_err(&h, &add(&c.coriolis_torque, &c.gravity, &c.friction), s), 1e-9);"#,
        ..DEFAULTS
    },
    Spec {
        id: FunctionId::InverseDynamics,
        name: "inverse_dynamics",
        trait_name: "InverseDynamics",
        group: Group::Dynamics,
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
        joint_terms_doc: JointTermsDoc {
            armature: "",
            friction: "It includes the joints' friction `Fv qd + Fc sgn(qd)` (`friction`).",
        },
        recorded_check: r#"check(i, "inverse_dynamics", rel_err(&inverse_dynamics(&c.q, &c.qd, &c.qdd, &p), &c.tau, s), 1e-9);"#,
        ..DEFAULTS
    },
    Spec {
        id: FunctionId::ForwardDynamics,
        name: "forward_dynamics",
        trait_name: "ForwardDynamics",
        group: Group::Dynamics,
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
        joint_terms_doc: JointTermsDoc {
            armature: "",
            friction: "The torques are reduced by the joints' friction `Fv qd + Fc sgn(qd)` (`friction`) first.",
        },
        recorded_check: r#"check(i, "forward_dynamics", rel_err(&forward_dynamics(&c.q, &c.qd, &c.tau, &p), &c.qdd, 0.0), c.forward_tolerance);"#,
        ..DEFAULTS
    },
    Spec {
        id: FunctionId::KineticEnergy,
        name: "kinetic_energy",
        trait_name: "KineticEnergy",
        group: Group::Dynamics,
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
        joint_terms_doc: JointTermsDoc {
            armature: "The joints' armatures (rotor inertias) are on `D`'s diagonal.",
            friction: "",
        },
        recorded_check: r#"check(i, "kinetic_energy", rel_err(&[kinetic_energy(&c.q, &c.qd, &p)], &[quadratic_form(&c.mass_matrix, &c.qd) / 2.0], 0.0), 1e-9);"#,
        ..DEFAULTS
    },
    Spec {
        id: FunctionId::PotentialEnergy,
        name: "potential_energy",
        trait_name: "PotentialEnergy",
        group: Group::Dynamics,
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
        recorded_check: r#"check(i, "potential_energy", (potential_energy(&c.q, &p) - c.potential_energy).abs() / c.potential_scale.max(1e-300), 1e-9);"#,
        ..DEFAULTS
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
        recorded_check: r#"let y = regressor(&c.q, &c.qd, &c.qdd, &p); let y_pi: Vec<f64> = y.iter().map(|row| row.iter().zip(&STANDARD).map(|(a, b)| a * b).sum()).collect(); check(i, "regressor · standard parameters", rel_err(&y_pi, &c.tau, s), 1e-9);"#,
        ..DEFAULTS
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
        recorded_check: r#"check(i, "standard_parameters", rel_err(&standard_parameters(&p), &STANDARD, 0.0), 1e-12);"#,
        ..DEFAULTS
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
        needs_base_parameters: true,
        recorded_check: r#"let y = base_regressor(&c.q, &c.qd, &c.qdd, &p); let y_b: Vec<f64> = y.iter().map(|row| row.iter().zip(&BASE).map(|(a, b)| a * b).sum()).collect(); check(i, "base_regressor · base parameters", rel_err(&y_b, &c.tau, s), 1e-9);"#,
        ..DEFAULTS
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
        needs_base_parameters: true,
        recorded_check: r#"check(i, "base_parameters", rel_err(&base_parameters(&p), &BASE, 0.0), 1e-9);"#,
        ..DEFAULTS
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
        needs_base_parameters: true,
        recorded_check: r#"check(i, "base_inverse_dynamics at the base parameters", rel_err(&base_inverse_dynamics(&c.q, &c.qd, &c.qdd, &BASE, &p), &c.tau, s), 1e-9);"#,
        ..DEFAULTS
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
        recorded_check: r#"let (a, b) = inverse_dynamics_derivatives(&c.q, &c.qd, &c.qdd, &p); check(i, "inverse_dynamics_derivatives: ∂tau/∂q (per entry)", entry_err(&flat(&a), &c.derivatives[..N * N]), 1e-7); check(i, "inverse_dynamics_derivatives: ∂tau/∂qd (per entry)", entry_err(&flat(&b), &c.derivatives[N * N..2 * N * N]), 1e-7);"#,
        ..DEFAULTS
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
        recorded_check: r#"check(i, "inverse_mass_matrix (per entry)", entry_err(&flat(&inverse_mass_matrix(&c.q, &p)), &c.derivatives[4 * N * N..]), 1e-9);"#,
        ..DEFAULTS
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
        recorded_check: r#"let (a, b, m) = forward_dynamics_derivatives(&c.q, &c.qd, &c.tau, &p); check(i, "forward_dynamics_derivatives: ∂qdd/∂q (per entry)", entry_err(&flat(&a), &c.derivatives[2 * N * N..3 * N * N]), 1e-7); check(i, "forward_dynamics_derivatives: ∂qdd/∂qd (per entry)", entry_err(&flat(&b), &c.derivatives[3 * N * N..4 * N * N]), 1e-7); check(i, "forward_dynamics_derivatives: ∂qdd/∂tau (per entry)", entry_err(&flat(&m), &c.derivatives[4 * N * N..]), 1e-9);"#,
        ..DEFAULTS
    },
    Spec {
        id: FunctionId::LinkPoses,
        name: "link_poses",
        trait_name: "LinkPoses",
        group: Group::Kinematics,
        doc: "The pose of every link frame in the base frame, homogeneous: `t[i]` is link `i`'s `[[R, p], [0, 1]]`, row-major (`t[i][r][3]` the origin's coordinate `r`).",
        args: &[Q],
        shape: Shape::POSES,
        forms: &[Form {
            name: "composed joint transforms",
            build: |b| Some(b.with_chain(|chain, pool| chain.link_poses(pool))),
        }],
        recorded_check: r#"check(i, "link_poses", rel_err(&link_poses(&c.q, &p).iter().flatten().flatten().copied().collect::<Vec<_>>(), &c.link_poses, 0.0), 1e-9);"#,
        ..DEFAULTS
    },
    Spec {
        id: FunctionId::LinkOriginJacobians,
        name: "link_origin_jacobians",
        trait_name: "LinkOriginJacobians",
        group: Group::Kinematics,
        doc: "The position Jacobian of every link frame's origin, base axes: `j[i]` is link `i`'s `3 × N` matrix (`ṗ_i = j[i] qd`; columns of the joints after link `i` are zero), what maps a force on the origin to joint torques (`tau = j[i]ᵀ f`).",
        args: &[Q],
        shape: Shape::POSITION_JACOBIANS,
        forms: &[Form {
            name: "u × (p − o) per joint",
            build: |b| Some(b.with_chain(|chain, pool| chain.link_origin_jacobians(pool))),
        }],
        recorded_check: r#"check(i, "link_origin_jacobians", rel_err(&link_origin_jacobians(&c.q, &p).iter().flatten().flatten().copied().collect::<Vec<_>>(), &c.link_origin_jacobians, 0.0), 1e-9);"#,
        ..DEFAULTS
    },
    Spec {
        id: FunctionId::FramePose,
        name: "frame_pose",
        trait_name: "FramePose",
        group: Group::Kinematics,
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
        of_frame: true,
        recorded_check: r#"check(i, "frame_pose", rel_err(&frame_pose(&c.q, &p).iter().flatten().copied().collect::<Vec<_>>(), &c.frame_pose, 0.0), 1e-9);"#,
        ..DEFAULTS
    },
    Spec {
        id: FunctionId::Jacobian,
        name: "jacobian",
        trait_name: "Jacobian",
        group: Group::Kinematics,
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
        of_frame: true,
        recorded_check: r#"check(i, "jacobian", rel_err(&jacobian(&c.q, &p).iter().flatten().copied().collect::<Vec<_>>(), &c.jacobian, 0.0), 1e-9);"#,
        ..DEFAULTS
    },
    Spec {
        id: FunctionId::JacobianDotQd,
        name: "jacobian_dot_qd",
        trait_name: "JacobianDotQd",
        group: Group::Kinematics,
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
        of_frame: true,
        recorded_check: r#"check(i, "jacobian_dot_qd", rel_err(&jacobian_dot_qd(&c.q, &c.qd, &p), &c.jacobian_dot_qd, 0.0), 1e-9);"#,
        ..DEFAULTS
    },
];
