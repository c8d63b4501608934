//! Operation counts of the inverse dynamics over symbolic inertial parameters, for `dynsym
//! identify`'s summary: the regressor's models scheduled as generated code.

use super::prepare::Hoisted;
use super::{Arg, Frame, Function, Functions, OpCounts, Param, Program, Shape};
use crate::expr::{ExprId, Symbol};
use crate::regressor::{BaseParameters, Folded, regrouped_model};
use crate::robot::Robot;

/// Operation counts per call of the inverse dynamics with the inertial parameters symbolic:
/// over the ten standard parameters of every link (`standard`), and over the base parameters
/// alone (`base`: the regrouped model, every other standard parameter zero), each as emitted —
/// with what depends on the parameters alone prepared once (`prepared`) — and without that
/// (`raw`, every parameter product computed on every call, as a model with parameters as
/// plain symbols would).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ModelCounts {
    /// Standard parameters, raw.
    pub standard_raw: OpCounts,
    /// Standard parameters, prepared.
    pub standard_prepared: OpCounts,
    /// Base parameters, raw.
    pub base_raw: OpCounts,
    /// Base parameters, prepared.
    pub base_prepared: OpCounts,
}

/// [`ModelCounts`] of `robot`'s inverse dynamics (its geometry folded).
pub fn model_counts(robot: &Robot, base: &BaseParameters) -> ModelCounts {
    let Folded {
        mut pool,
        low,
        chain,
        standard,
        qd,
        qdd,
    } = Folded::new(robot);
    let tau = standard.inverse_dynamics(&mut pool, &qd, &qdd, &low.gravity);
    let regrouped = regrouped_model(
        &mut pool,
        &chain,
        &low.joint_terms,
        &base.removed,
        Some(&base.kept),
    );
    let tau_base = regrouped.inverse_dynamics(&mut pool, &qd, &qdd, &low.gravity);
    let symbols: Vec<Symbol> = standard
        .symbols
        .iter()
        .chain(&regrouped.symbols)
        .copied()
        .collect();
    let args = vec![
        (Arg::Q, low.q.clone()),
        (Arg::Qd, low.qd.clone()),
        (Arg::Qdd, low.qdd.clone()),
    ];
    let inputs: rustc_hash::FxHashSet<Symbol> =
        args.iter().flat_map(|(_, s)| s.iter().copied()).collect();
    let mut counts = |roots: &[ExprId], prepared: bool| {
        let hoisted = if prepared {
            Hoisted::new(&mut pool, roots, &inputs)
        } else {
            Hoisted::none()
        };
        let functions = Functions {
            robot: robot.name.clone(),
            dof: low.dof,
            params: symbols
                .iter()
                .enumerate()
                .map(|(i, s)| Param {
                    name: format!("p{i}"),
                    value: 0.0,
                    symbol: *s,
                })
                .collect(),
            symbols: args.clone(),
            functions: vec![Function {
                name: "inverse_dynamics",
                doc: String::new(),
                args: vec![Arg::Q, Arg::Qd, Arg::Qdd],
                shape: Shape::VECTOR,
                trait_name: "",
                form: "",
                roots: roots.to_vec(),
            }],
            frame: Frame::tip(robot),
            hoisted,
            base: None,
            standard: symbols.len(),
        };
        Program::new(&pool, &functions, &functions.functions[0]).counts()
    };
    ModelCounts {
        standard_raw: counts(&tau, false),
        standard_prepared: counts(&tau, true),
        base_raw: counts(&tau_base, false),
        base_prepared: counts(&tau_base, true),
    }
}
