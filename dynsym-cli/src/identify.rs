//! `dynsym identify FILE [--data SAMPLES.csv [--write OUT.yaml]]`: the robot's base
//! parameters — the largest set of combinations of its standard inertial parameters that the
//! joint torques determine — by the closed-form regrouping rules, then a numerical rank analysis
//! of the regressor over what they leave (`dynsym_core::regressor::base_parameters`); with
//! measured samples, their least-squares estimates with standard deviations, accumulated as the
//! file streams (`dynsym_core::identification::LeastSquares`); with `--write`, the closest physically
//! consistent description that reproduces them (`dynsym_core::identification::consistent_standard`).

use crate::Input;
use anyhow::{Context, bail};
use dynsym_core::identification::{self, Sample};
use dynsym_core::regressor::{self, BaseParameters};
use std::path::Path;

/// Arguments of `dynsym identify`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    #[command(flatten)]
    input: Input,
    /// Random states the regressor is stacked over (its rank counts the base parameters); past
    /// 2,400 rows (states × joints), only as many as give four rows per regrouped parameter.
    #[arg(long, default_value_t = 200, value_parser = clap::value_parser!(u32).range(10..=100_000))]
    states: u32,
    /// Measured samples, CSV with a header naming the columns `q1`…`qN`, `qd1`…, `qdd1`…,
    /// `tau1`… (any order; other columns ignored), one sample a row, SI units: estimate the
    /// base parameters by least squares.
    #[arg(long, value_name = "SAMPLES.csv")]
    data: Option<std::path::PathBuf>,
    /// Write the identified description as YAML: the description with every link's inertial
    /// fields (and the joint terms it gives) set to standard parameters that reproduce the
    /// estimated base parameters and are physically consistent (positive masses, inertias within
    /// the triangle inequalities, non-negative joint terms), the closest such to the
    /// description's; parameters that enter no base parameter keep the description's values
    /// where they can. Refused, with nothing written and the base parameter named, where no
    /// consistent body reproduces the estimates. Not the --data file, nor a folder.
    #[arg(long, value_name = "OUT.yaml", requires = "data")]
    write: Option<std::path::PathBuf>,
}

/// At most 60 characters of a field for an error message, then `…`.
fn quoted(text: &str) -> String {
    const MAX: usize = 60;
    if text.chars().count() <= MAX {
        text.to_owned()
    } else {
        format!("{}…", text.chars().take(MAX).collect::<String>())
    }
}

/// The least-squares estimate from the samples of a CSV file for `n` joints, read as it
/// streams: one record at a time into the accumulator ([`identification::LeastSquares`]).
fn estimate_from(
    path: &Path,
    y: &regressor::NumericRegressor,
    base: &BaseParameters,
) -> anyhow::Result<identification::Estimate> {
    let n = y.dof;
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
            let mut at = header.iter().enumerate().filter(|(_, h)| *h == name);
            let Some((c, _)) = at.next() else {
                let expected: Vec<String> = ["q", "qd", "qdd", "tau"]
                    .iter()
                    .map(|g| format!("{g}1…{g}{n}"))
                    .collect();
                bail!(
                    "{file}:1: no column `{name}`; the header must name {} ({n} joints)",
                    expected.join(", ")
                );
            };
            if let Some((again, _)) = at.next() {
                bail!(
                    "{file}:1: the header names `{name}` twice, as columns {} and {}: keep one",
                    c + 1,
                    again + 1
                );
            }
            columns.push(c);
        }
    }
    let mut ls = identification::LeastSquares::new(base, n);
    let mut record = csv::StringRecord::new();
    let mut sample = Sample {
        q: vec![0.0; n],
        qd: vec![0.0; n],
        qdd: vec![0.0; n],
        tau: vec![0.0; n],
    };
    while reader
        .read_record(&mut record)
        .with_context(|| format!("{file}: malformed CSV"))?
    {
        let line = record.position().map_or(0, csv::Position::line) as usize;
        for (k, &c) in columns.iter().enumerate() {
            let text = record.get(c).unwrap_or("");
            let x: f64 = text
                .parse()
                .ok()
                .filter(|x: &f64| x.is_finite())
                .ok_or_else(|| {
                    anyhow::anyhow!(
                        "{file}:{line}: `{}` in column `{}` is not a finite number",
                        quoted(text),
                        &header[c]
                    )
                })?;
            let group = match k / n {
                0 => &mut sample.q,
                1 => &mut sample.qd,
                2 => &mut sample.qdd,
                _ => &mut sample.tau,
            };
            group[k % n] = x;
        }
        ls.add(y, &sample, line).map_err(|e| located(path, &e))?;
    }
    if ls.samples() == 0 {
        bail!("{file}: no samples after the header");
    }
    ls.finish().map_err(|e| located(path, &e))
}

/// An identification error with the file, and the line where it is about one.
fn located(path: &Path, e: &identification::IdentifyError) -> anyhow::Error {
    match e.line() {
        Some(line) => anyhow::anyhow!("{}:{line}: {e}", path.display()),
        None => anyhow::anyhow!("{}: {e}", path.display()),
    }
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
            "Of the standard parameters that reproduce the estimated base parameters, those of the physically consistent bodies closest to the description (positive masses, inertias within the triangle inequalities, non-negative joint terms; the distance of the links' pseudo-inertias); those that enter no base parameter keep the description's centre of mass and inertia where consistency allows; the geometry is the description's.".into(),
        ],
        links: Vec::new(),
    };
    let text = yaml_write::to_yaml(&identified, &comments);
    let shown = target.display().to_string();
    dynsym_core::robot::yaml::parse(&text, &shown).map_err(|e| refuse(e.to_string()))?;
    Ok(text)
}

/// The write-back's refusal: the base parameter no physically consistent body reproduces.
fn inconsistent(
    target: &Path,
    base: &BaseParameters,
    e: &identification::Inconsistent,
) -> anyhow::Error {
    anyhow::anyhow!(
        "{}: not written: {e}; b{} = {}\n  help: no rigid bodies with positive masses, inertias within the triangle inequalities and non-negative joint terms give these torques: the estimates are printed without --write; check the samples' signs and units, or excite the trajectory more",
        target.display(),
        e.base + 1,
        base.text[e.base]
    )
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

/// Refuses a `--write` target that is a folder or the `--data` file itself (by another path,
/// a symlink or a hard link), before any work.
fn check_target(target: &Path, data: &Path) -> anyhow::Result<()> {
    let shown = target.display();
    if target.is_dir() {
        bail!(
            "{shown} is a folder; --write names the YAML file to write, such as {}",
            target.join("identified.yaml").display()
        );
    }
    if same_file::is_same_file(target, data).unwrap_or(false) {
        let size = std::fs::metadata(data).map_or(0, |m| m.len());
        bail!(
            "{shown} is the samples file that --data reads ({}, {size} bytes), by this or another path or link: writing the description there would destroy the samples; give --write another file name",
            data.display()
        );
    }
    Ok(())
}

pub(crate) fn run(args: &Args) -> anyhow::Result<()> {
    if let (Some(target), Some(data)) = (&args.write, &args.data) {
        check_target(target, data)?;
    }
    let robot = args.input.load()?;
    regressor::check_rank_size(&robot)
        .map_err(|e| anyhow::anyhow!("{}: {e}", args.input.file.display()))?;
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
        base.states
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
    let counts = dynsym_core::codegen::model_counts(&robot, &base);
    out.push_str(&format!(
        "inverse dynamics with the inertial parameters symbolic, per call: standard {} ({} with the parameter products prepared); regrouped over the base parameters {} ({})\n",
        counts.standard_raw, counts.standard_prepared, counts.base_raw, counts.base_prepared
    ));
    let mut wrote = None;
    if let Some(path) = &args.data {
        let y = regressor::NumericRegressor::regrouped(&robot);
        let estimate = estimate_from(path, &y, &base)?;
        out.push_str(&format!(
            "least squares over {} samples ({} equations): condition number {}, residual {} N·m (rms)\n",
            estimate.samples,
            estimate.samples * n,
            number(estimate.condition),
            number(estimate.residual_rms)
        ));
        if let Some(target) = &args.write {
            let standard = regressor::standard_numbers(&robot);
            let pi = identification::consistent_standard(&base, &estimate.values, &standard)
                .map_err(|e| inconsistent(target, &base, &e))?;
            let text = identified_yaml(&robot, &pi, path, target, estimate.samples)?;
            crate::output::write_file(target, text.as_bytes())?;
            wrote = Some(target);
        }
        out.push_str(&table(&values, &estimate));
        if let Some(o) = &estimate.outlier {
            crate::output::note(&format!(
                "note: {}:{}: {o}: an outlier? the fit includes it",
                path.display(),
                o.line
            ));
        }
    }
    if !base.exact {
        out.push_str(
            "note: where the rank analysis regrouped beyond the closed-form rules, the coefficients are numbers at the description's parameter values\n",
        );
    }
    crate::output::print(out.as_bytes())?;
    if let Some(target) = wrote {
        crate::output::note(&format!(
            "wrote the identified description to {}",
            target.display()
        ));
    }
    Ok(())
}

/// An estimate and its standard deviation as text: the estimate to the digits its deviation
/// justifies plus one (rounded to a tenth of the deviation's leading digit), the deviation to
/// the same place (two significant digits); twelve significant digits where the deviation is
/// zero or below 1e-12 of the estimate.
fn with_deviation(e: f64, s: f64) -> (String, String) {
    if s.is_nan() || s <= 0.0 || s < 1e-12 * e.abs() {
        return (number(e), format!("{s:.1e}"));
    }
    // The place of the last digit shown: a tenth of the deviation's leading digit.
    let place = s.log10().floor() as i32 - 1;
    let big = e.abs().max(s);
    if (-15..=6).contains(&place) && big < 1e7 {
        let decimals = (-place).max(0) as usize;
        let round = |x: f64| {
            let unit = 10f64.powi(place);
            let r = (x / unit).round() * unit;
            if r == 0.0 { 0.0 } else { r }
        };
        (
            format!("{:.decimals$}", round(e)),
            format!("{:.decimals$}", round(s)),
        )
    } else {
        let digits = (big.log10().floor() as i32 - place).clamp(0, 16) as usize;
        (format!("{e:.digits$e}"), format!("{s:.1e}"))
    }
}

/// The estimates' table: per base parameter its description value, estimate and standard
/// deviation, in right-aligned columns.
fn table(values: &[f64], estimate: &identification::Estimate) -> String {
    let mut rows = vec![[
        "base".to_owned(),
        "description".to_owned(),
        "estimate".to_owned(),
        "std. deviation".to_owned(),
    ]];
    for (k, ((v, e), s)) in values
        .iter()
        .zip(&estimate.values)
        .zip(&estimate.std_dev)
        .enumerate()
    {
        let (e, s) = with_deviation(*e, *s);
        rows.push([format!("b{}", k + 1), number(*v), e, s]);
    }
    let width: Vec<usize> = (0..4)
        .map(|c| rows.iter().map(|r| r[c].chars().count()).max().unwrap_or(0))
        .collect();
    let mut out = String::new();
    for row in &rows {
        out.push_str(&format!("  {:<w$}", row[0], w = width[0]));
        for c in 1..4 {
            out.push_str(&format!("  {:>w$}", row[c], w = width[c]));
        }
        out.push('\n');
    }
    out
}
