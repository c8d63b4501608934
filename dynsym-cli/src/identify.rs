//! `dynsym identify FILE`: the robot's base parameters — the largest set of combinations of
//! its standard inertial parameters that the joint torques determine — found by a numerical
//! rank analysis of the joint-torque regressor (`dynsym_core::regressor::base_parameters`).

use crate::Input;
use dynsym_core::regressor::{self, BaseParameters};

/// Arguments of `dynsym identify`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    #[command(flatten)]
    input: Input,
    /// Random states the regressor is stacked over (its rank counts the base parameters).
    #[arg(long, default_value_t = 200, value_parser = clap::value_parser!(u32).range(10..=100_000))]
    states: u32,
}

/// A coefficient for printing: twelve significant digits, trailing zeros dropped.
fn number(x: f64) -> String {
    let text = format!("{:.11e}", x);
    let value: f64 = text.parse().unwrap_or(x);
    format!("{value}")
}

/// The text of one base parameter: `b3 = izz1 + 0.18225·m2 + …`.
fn line(k: usize, base: &BaseParameters, b: usize, values: &[f64]) -> String {
    let mut text = format!("  b{} = {}", k + 1, BaseParameters::name(b));
    for (d, c) in &base.regrouped[k] {
        let sign = if *c < 0.0 { '−' } else { '+' };
        let name = BaseParameters::name(*d);
        if (c.abs() - 1.0).abs() < 1e-12 {
            text.push_str(&format!(" {sign} {name}"));
        } else {
            text.push_str(&format!(" {sign} {}·{name}", number(c.abs())));
        }
    }
    format!("{text}   (= {})", number(values[k]))
}

pub(crate) fn run(args: &Args) -> anyhow::Result<()> {
    let robot = args.input.load()?;
    let base = regressor::base_parameters(&robot, args.states as usize);
    // The description's standard parameters, by the same folding as the regressor's.
    let mut pool = dynsym_core::expr::Pool::new();
    let low = dynsym_core::kinematics::Lowered::new(
        &mut pool,
        &robot,
        dynsym_core::kinematics::Mode::Numeric,
    );
    let standard: Vec<f64> = regressor::standard_values(&mut pool, &low)
        .iter()
        .map(|e| pool.as_number(*e).map_or(f64::NAN, |x| x.to_f64()))
        .collect();
    let values = base.values(&standard);
    let n = robot.dof();
    let mut out = format!(
        "robot `{}`: {} joints, {} standard parameters (per link m, mx, my, mz, ixx, ixy, iyy, ixz, iyz, izz: mass, first moment, inertia about the link frame's origin, link axes)\n",
        robot.name,
        n,
        10 * n
    );
    out.push_str(&format!(
        "base parameters ({}, the rank of the regressor stacked over {} random states; each a standard parameter with the ones regrouped into it):\n",
        base.kept.len(),
        args.states
    ));
    for (k, &b) in base.kept.iter().enumerate() {
        out.push_str(&line(k, &base, b, &values));
        out.push('\n');
    }
    let absent: Vec<String> = base
        .absent
        .iter()
        .map(|i| BaseParameters::name(*i))
        .collect();
    out.push_str(&format!(
        "not in the dynamics at all ({}): {}\n",
        absent.len(),
        if absent.is_empty() {
            "none".to_owned()
        } else {
            absent.join(", ")
        }
    ));
    if !robot.parameters.is_empty() {
        out.push_str(
            "note: the coefficients are numbers at the description's parameter values (the analysis is numerical)\n",
        );
    }
    crate::output::print(out.as_bytes())
}
