//! `dynsym eval FILE --q … [--qd …] [--qdd …] [--rnea]`: one state in, one JSON object out.
//!
//! The keys are `dof`, `D` (rows), `C` (rows; not with `--rnea`), `Cqd`, `g` and `tau`
//! (`D qdd + C qd + g`), with the file's gravity. Scripts depend on this shape: keep it stable.
//! With `--functions NAMES` the keys are instead `dof` and the named generated functions (rows
//! for a matrix), computed by the same expressions as `dynsym rust` emits.
//!
//! The values come from the generated functions' compact expressions (polynomial in the joint
//! count), evaluated on a tape: a 100-link chain takes seconds, never the closed forms' memory.
//!
//! Every number printed is finite: JSON has no inf or NaN (serde_json writes them as `null`). A
//! state at which an entry overflows f64 (`--qd 1e200`: `Cqd` grows with qd squared) is an error
//! naming the entry and the flag to change, with nothing on standard output. The state's values
//! themselves need only be finite.

use crate::Input;
use anyhow::{Context, bail};
use dynsym_core::codegen::{Arg, Functions, Selection, Shape};
use dynsym_core::expr::{Pool, Tape};
use dynsym_core::kinematics::Mode;
use dynsym_core::rnea::Rnea;
use serde::Serialize;

/// Arguments of `dynsym eval`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    #[command(flatten)]
    input: Input,
    /// Joint positions, comma-separated (one per joint).
    #[arg(long, allow_hyphen_values = true)]
    q: String,
    /// Joint velocities (default zero).
    #[arg(long, allow_hyphen_values = true)]
    qd: Option<String>,
    /// Joint accelerations (default zero).
    #[arg(long, allow_hyphen_values = true)]
    qdd: Option<String>,
    /// Joint forces and torques, for `forward_dynamics` (default zero).
    #[arg(long, allow_hyphen_values = true)]
    tau: Option<String>,
    /// Compute with the numeric Newton–Euler instead (D by columns; C omitted).
    #[arg(long, conflicts_with = "functions")]
    rnea: bool,
    /// Print these generated functions instead, comma-separated, by name (mass_matrix,
    /// coriolis_matrix, coriolis_torque, gravity, nonlinear_effects, inverse_dynamics,
    /// forward_dynamics, kinetic_energy, potential_energy; `all`).
    #[arg(long, value_name = "NAMES", value_parser = crate::rust::parse_selection)]
    functions: Option<Selection>,
}

#[derive(Debug, Serialize)]
struct Output {
    dof: usize,
    #[serde(rename = "D")]
    d: Vec<Vec<f64>>,
    #[serde(rename = "C", skip_serializing_if = "Option::is_none")]
    c: Option<Vec<Vec<f64>>>,
    #[serde(rename = "Cqd")]
    cqd: Vec<f64>,
    g: Vec<f64>,
    tau: Vec<f64>,
}

fn vector(text: Option<&str>, n: usize, flag: &str) -> anyhow::Result<Vec<f64>> {
    let Some(text) = text else {
        return Ok(vec![0.0; n]);
    };
    let values: Vec<f64> = text
        .split(',')
        .map(|s| {
            let s = s.trim();
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .with_context(|| format!("--{flag}: `{s}` is not a finite number"))
        })
        .collect::<anyhow::Result<_>>()?;
    if values.len() != n {
        bail!(
            "--{flag} has {} values; the robot has {n} joints",
            values.len()
        );
    }
    Ok(values)
}

pub(crate) fn run(args: &Args) -> anyhow::Result<()> {
    let robot = args.input.load()?;
    let n = robot.dof();
    let q = vector(Some(&args.q), n, "q")?;
    let qd = vector(args.qd.as_deref(), n, "qd")?;
    let qdd = vector(args.qdd.as_deref(), n, "qdd")?;
    let output = if args.rnea {
        let rnea = Rnea::new(&robot, &robot.parameter_values());
        Output {
            dof: n,
            d: rnea.mass_matrix(&q),
            c: None,
            cqd: rnea.coriolis_torque(&q, &qd),
            g: rnea.gravity_torque(&q),
            tau: rnea.torques(&q, &qd, &qdd),
        }
    } else {
        let state = State {
            q: &q,
            qd: &qd,
            qdd: &qdd,
            tau: &vector(args.tau.as_deref(), n, "tau")?,
        };
        if let Some(selection) = &args.functions {
            return print_functions(args, &robot, selection, &state);
        }
        let selection = dynsym_core::codegen::select(
            "mass_matrix, coriolis_matrix, coriolis_torque, gravity, inverse_dynamics",
        )
        .expect("catalogue names");
        let values = evaluate(args, &robot, &selection, &state)?;
        let get = |name: &str| values.iter().find(|v| v.0 == name).map(|v| v.1.clone());
        let rows = |x: Vec<f64>| x.chunks(n).map(<[f64]>::to_vec).collect::<Vec<_>>();
        let (Some(d), Some(c), Some(cqd), Some(g), Some(tau)) = (
            get("mass_matrix"),
            get("coriolis_matrix"),
            get("coriolis_torque"),
            get("gravity"),
            get("inverse_dynamics"),
        ) else {
            bail!("internal error: a generated function is missing");
        };
        Output {
            dof: n,
            d: rows(d),
            c: Some(rows(c)),
            cqd,
            g,
            tau,
        }
    };
    output.check_finite()?;
    let mut text = serde_json::to_string(&output)?;
    text.push('\n');
    crate::output::print(text.as_bytes())
}

/// The state the functions are evaluated at.
struct State<'a> {
    q: &'a [f64],
    qd: &'a [f64],
    qdd: &'a [f64],
    tau: &'a [f64],
}

/// The selected generated functions at one state, by name, in catalogue order (matrices
/// row-major). The parameters are folded in: the values are the same in either mode.
fn evaluate(
    args: &Args,
    robot: &dynsym_core::robot::Robot,
    selection: &Selection,
    state: &State<'_>,
) -> anyhow::Result<Vec<(&'static str, Vec<f64>, Shape)>> {
    let mut pool = Pool::new();
    let _stage = crate::progress::stage(&format!(
        "evaluating `{}` ({} joints)",
        robot.name,
        robot.dof()
    ));
    let options = dynsym_core::codegen::Options {
        selection: selection.clone(),
        closed_forms: dynsym_core::codegen::ClosedForms::Never,
        ..dynsym_core::codegen::Options::new(Mode::Numeric)
    };
    let functions = Functions::with(&mut pool, robot, &options)
        .map_err(|e| anyhow::anyhow!("{}: {e}", args.input.file.display()))?;
    let mut values = vec![0.0; pool.symbol_count()];
    for (arg, symbols) in &functions.symbols {
        let v = match arg {
            Arg::Q => state.q,
            Arg::Qd => state.qd,
            Arg::Qdd => state.qdd,
            Arg::Tau => state.tau,
        };
        for (s, x) in symbols.iter().zip(v) {
            values[s.index()] = *x;
        }
    }
    Ok(functions
        .functions
        .iter()
        .map(|f| (f.name, Tape::new(&pool, &f.roots).eval(&values), f.shape))
        .collect())
}

/// `{"dof": n, "<function>": value, …}` for `--functions`.
fn print_functions(
    args: &Args,
    robot: &dynsym_core::robot::Robot,
    selection: &Selection,
    state: &State<'_>,
) -> anyhow::Result<()> {
    let n = robot.dof();
    let mut map = serde_json::Map::new();
    map.insert("dof".into(), n.into());
    for (name, value, shape) in evaluate(args, robot, selection, state)? {
        if let Some(k) = value.iter().position(|x| !x.is_finite()) {
            bail!(
                "`{name}` overflows at this state: entry {} is {}; pass a smaller state (--q of a prismatic joint, --qd, --qdd, --tau), or a state where D is not singular",
                k + 1,
                overflow(value[k])
            );
        }
        let json = match shape {
            Shape::Scalar => serde_json::json!(value[0]),
            Shape::Vector => serde_json::json!(value),
            Shape::Matrix => serde_json::json!(value.chunks(n).collect::<Vec<_>>()),
        };
        map.insert(name.into(), json);
    }
    let mut text = serde_json::to_string(&map)?;
    text.push('\n');
    crate::output::print(text.as_bytes())
}

/// A non-finite result, for messages.
fn overflow(x: f64) -> String {
    if x.is_nan() {
        "NaN (from terms beyond f64's ±1.8e308)".into()
    } else {
        format!("{x} (beyond f64's ±1.8e308)")
    }
}

impl Output {
    /// Every printed number is finite (JSON has no inf or NaN; serde_json would print `null`):
    /// otherwise an error naming the first entry that overflowed and what to change.
    fn check_finite(&self) -> anyhow::Result<()> {
        let matrices = [
            (
                "D",
                "the mass matrix",
                Some(&self.d),
                "the description's numbers (or a prismatic joint's --q) are too large",
            ),
            (
                "C",
                "the Coriolis matrix",
                self.c.as_ref(),
                "pass smaller --qd",
            ),
        ];
        for (key, what, m, fix) in matrices {
            for (i, row) in m.into_iter().flatten().enumerate() {
                if let Some(j) = row.iter().position(|x| !x.is_finite()) {
                    bail!(
                        "{what} `{key}` overflows at this state: row {}, column {} is {}; {fix}",
                        i + 1,
                        j + 1,
                        overflow(row[j])
                    );
                }
            }
        }
        let vectors = [
            (
                "Cqd",
                "the Coriolis torque",
                &self.cqd,
                "pass smaller --qd (it grows with qd squared)",
            ),
            (
                "g",
                "the gravity torque",
                &self.g,
                "the description's numbers (or a prismatic joint's --q) are too large",
            ),
            (
                "tau",
                "the joint torque",
                &self.tau,
                "pass smaller --qd (it grows with qd squared) or --qdd",
            ),
        ];
        for (key, what, v, fix) in vectors {
            if let Some(k) = v.iter().position(|x| !x.is_finite()) {
                bail!(
                    "{what} `{key}` overflows at this state: entry {} is {}; {fix}",
                    k + 1,
                    overflow(v[k])
                );
            }
        }
        Ok(())
    }
}
