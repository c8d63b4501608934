//! `dynsym eval FILE --q … [--qd …] [--qdd …] [--rnea]`: one state in, one JSON object out.
//!
//! The keys are `dof`, `D` (rows), `C` (rows; not with `--rnea`), `Cqd`, `g` and `tau`
//! (`D qdd + C qd + g`), with the file's gravity. Scripts depend on this shape: keep it stable.
//!
//! Every number printed is finite: JSON has no inf or NaN (serde_json writes them as `null`). A
//! state at which an entry overflows f64 (`--qd 1e200`: `Cqd` grows with qd squared) is an error
//! naming the entry and the flag to change, with nothing on standard output. The state's values
//! themselves need only be finite.

use crate::Input;
use anyhow::{Context, bail};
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
    /// Compute with the numeric Newton–Euler instead (D by columns; C omitted).
    #[arg(long)]
    rnea: bool,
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
        let (_, pool, dy) = args.input.derive()?;
        let e = dy.evaluator(&pool, &robot).eval(&q, &qd, &qdd);
        Output {
            dof: n,
            d: e.mass_matrix,
            c: Some(e.coriolis),
            cqd: e.coriolis_torque,
            g: e.gravity,
            tau: e.tau,
        }
    };
    output.check_finite()?;
    let mut text = serde_json::to_string(&output)?;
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
