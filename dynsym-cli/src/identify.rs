//! `dynsym identify FILE [--data SAMPLES.csv]`: the robot's base parameters — the largest set
//! of combinations of its standard inertial parameters that the joint torques determine — found
//! by a numerical rank analysis of the joint-torque regressor
//! (`dynsym_core::regressor::base_parameters`); with measured samples, their least-squares
//! estimates with standard deviations (`dynsym_core::regressor::identify`).

use crate::Input;
use anyhow::{Context, bail};
use dynsym_core::regressor::{self, BaseParameters, Sample};
use std::path::Path;

/// Arguments of `dynsym identify`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    #[command(flatten)]
    input: Input,
    /// Random states the regressor is stacked over (its rank counts the base parameters).
    #[arg(long, default_value_t = 200, value_parser = clap::value_parser!(u32).range(10..=100_000))]
    states: u32,
    /// Measured samples, CSV with a header naming the columns `q1`…`qN`, `qd1`…, `qdd1`…,
    /// `tau1`… (any order; other columns ignored), one sample a row, SI units: estimate the
    /// base parameters by least squares.
    #[arg(long, value_name = "SAMPLES.csv")]
    data: Option<std::path::PathBuf>,
    /// Write the identified description as YAML: the description with every link's inertial
    /// fields (and the joint terms it gives) set from the estimates. Within each base parameter
    /// (whose standard parameters the data cannot split) the change from the description goes to
    /// its most distal link's parameter, the others keep the description's values; refused, with
    /// nothing written, where the result is not a physical body.
    #[arg(long, value_name = "OUT.yaml", requires = "data")]
    write: Option<std::path::PathBuf>,
}

/// The samples of a CSV file for `n` joints.
fn read_samples(path: &Path, n: usize) -> anyhow::Result<Vec<Sample>> {
    let file = path.display();
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .with_context(|| format!("{file}: cannot read the samples"))?;
    let header = reader
        .headers()
        .with_context(|| format!("{file}: cannot read the header line"))?
        .clone();
    let mut columns = Vec::new();
    for group in ["q", "qd", "qdd", "tau"] {
        for i in 1..=n {
            let name = format!("{group}{i}");
            let Some(c) = header.iter().position(|h| h == name) else {
                let expected: Vec<String> = ["q", "qd", "qdd", "tau"]
                    .iter()
                    .map(|g| format!("{g}1…{g}{n}"))
                    .collect();
                bail!(
                    "{file}:1: no column `{name}`; the header must name {} ({n} joints)",
                    expected.join(", ")
                );
            };
            columns.push(c);
        }
    }
    let mut samples = Vec::new();
    for record in reader.records() {
        let record = record.with_context(|| format!("{file}: malformed CSV"))?;
        let line = record.position().map_or(0, csv::Position::line);
        let mut v = Vec::with_capacity(4 * n);
        for (k, &c) in columns.iter().enumerate() {
            let text = record.get(c).unwrap_or("");
            let x: f64 = text
                .parse()
                .ok()
                .filter(|x: &f64| x.is_finite())
                .ok_or_else(|| {
                    anyhow::anyhow!(
                        "{file}:{line}: `{text}` in column `{}` is not a finite number",
                        &header[columns[k]]
                    )
                })?;
            v.push(x);
        }
        samples.push(Sample {
            q: v[..n].to_vec(),
            qd: v[n..2 * n].to_vec(),
            qdd: v[2 * n..3 * n].to_vec(),
            tau: v[3 * n..].to_vec(),
        });
    }
    if samples.is_empty() {
        bail!("{file}: no samples after the header");
    }
    Ok(samples)
}

use regressor::number_text as number;

/// The identified description's YAML: `robot` with the standard parameters `pi`, checked by
/// reading it back (a loader's refusal, such as an inertia that is not positive semi-definite,
/// is an error naming the link, and nothing is written).
fn identified_yaml(
    robot: &dynsym_core::robot::Robot,
    pi: &[f64],
    data: &Path,
    target: &Path,
    samples: usize,
) -> anyhow::Result<String> {
    use dynsym_core::robot::yaml_write::{self, Comments};
    let refuse = |why: String| {
        anyhow::anyhow!(
            "{}: not written: the identified parameters are not a physical rigid body: {why}\n  help: the estimates are printed without --write; excite the trajectory more, or keep the link's description values",
            target.display()
        )
    };
    let identified = regressor::with_standard(robot, pi).map_err(refuse)?;
    let comments = Comments {
        header: vec![
            format!(
                "Identified by `dynsym identify --data {}` ({samples} samples) from the description `{}`: every link's mass, centre of mass and inertia, and the joint terms, by least squares on the base parameters.",
                data.display(),
                robot.name
            ),
            "Within each base parameter (its standard parameters are not identifiable apart) the change from the description is put on its most distal link's parameter; the others, and the geometry, are the description's.".into(),
        ],
        links: Vec::new(),
    };
    let text = yaml_write::to_yaml(&identified, &comments);
    let shown = target.display().to_string();
    dynsym_core::robot::yaml::parse(&text, &shown).map_err(|e| refuse(e.to_string()))?;
    Ok(text)
}

/// The text of one base parameter: `b3 = izz1 + 0.18225·m2 + …   (= 0.5)`, its value shown as
/// 0 where it is rounding noise (below 1e-12 of the largest).
fn line(k: usize, base: &BaseParameters, values: &[f64]) -> String {
    let top = values.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let v = if values[k].abs() <= 1e-12 * top {
        0.0
    } else {
        values[k]
    };
    format!("  b{} = {}   (= {})", k + 1, base.text[k], number(v))
}

pub(crate) fn run(args: &Args) -> anyhow::Result<()> {
    let robot = args.input.load()?;
    let base = regressor::base_parameters(&robot, args.states as usize);
    let values = base.values(&regressor::standard_numbers(&robot));
    let n = robot.dof();
    let joint = base.names.len() - 10 * n;
    let mut out = format!(
        "robot `{}`: {} joints, {} standard parameters (per link m, mx, my, mz, ixx, ixy, iyy, ixz, iyz, izz: mass, first moment, inertia about the link frame's origin, link axes{})\n",
        robot.name,
        n,
        base.names.len(),
        if joint == 0 {
            String::new()
        } else {
            format!("; then {joint} joint terms: ia armature, fv viscous and fc Coulomb friction")
        }
    );
    out.push_str(&format!(
        "base parameters ({}, the rank of the regressor stacked over {} random states; each over the standard parameters, by the closed-form regrouping rules and the rank analysis):\n",
        base.kept.len(),
        args.states
    ));
    for k in 0..base.len() {
        out.push_str(&line(k, &base, &values));
        out.push('\n');
    }
    let absent: Vec<String> = base
        .absent
        .iter()
        .map(|i| base.name(*i).to_owned())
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
    let counts = regressor::model_counts(&robot, &base);
    out.push_str(&format!(
        "inverse dynamics with the inertial parameters symbolic, per call: standard {} ({} with the parameter products prepared); regrouped over the base parameters {} ({})\n",
        counts.standard_raw, counts.standard_prepared, counts.base_raw, counts.base_prepared
    ));
    if let Some(path) = &args.data {
        let samples = read_samples(path, n)?;
        let y = regressor::NumericRegressor::regrouped(&robot);
        let estimate = regressor::identify(&y, &base, &samples)
            .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
        out.push_str(&format!(
            "least squares over {} samples ({} equations): condition number {}, residual {} N·m (rms)\n",
            samples.len(),
            samples.len() * n,
            number(estimate.condition),
            number(estimate.residual_rms)
        ));
        if let Some(target) = &args.write {
            let standard = regressor::standard_numbers(&robot);
            let pi = base.standard_from(&estimate.values, &standard);
            let text = identified_yaml(&robot, &pi, path, target, samples.len())?;
            crate::output::write_file(target, text.as_bytes())?;
            out.push_str(&format!(
                "wrote the identified description to {}\n",
                target.display()
            ));
        }
        out.push_str("  base   description   estimate   std. deviation\n");
        for (k, ((v, e), s)) in values
            .iter()
            .zip(&estimate.values)
            .zip(&estimate.std_dev)
            .enumerate()
        {
            out.push_str(&format!(
                "  b{:<4} {:>12}  {:>12}  {:>12}\n",
                k + 1,
                number(*v),
                number(*e),
                number(*s)
            ));
        }
    }
    if !base.exact {
        out.push_str(
            "note: where the rank analysis regrouped beyond the closed-form rules, the coefficients are numbers at the description's parameter values\n",
        );
    }
    crate::output::print(out.as_bytes())
}
