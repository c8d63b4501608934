//! `dynsym eval FILE --q … [--qd …] [--qdd …] [--rnea]`: one state in, one JSON object out.
//!
//! The keys are `dof`, `joints` (the coordinates' joint names, q order), `D` (rows), `C` (rows;
//! not with `--rnea`), `Cqd`, `g` and `tau` (`D qdd + C qd + g`), with the file's gravity.
//! A URDF tree given no tip is taken whole. Scripts depend on this shape: keep it stable.
//! With `--with kinematics`, `T_tip` (the pose of `--frame`, default the chain's last link, 4×4
//! rows), `J_tip` (its geometric Jacobian, 6 × N rows, base axes) and `Jdot_qd` (J̇ q̇) follow;
//! with `--with regressor`, `Y` (N × P rows), `parameters` (P = 10N and the joint terms given,
//! `tau = Y · parameters`) and `base_parameters` (their number); with `--with derivatives`,
//! `dtau_dq`, `dtau_dqd` (at q, qd, qdd), `dqdd_dq`, `dqdd_dqd` (at q, qd and tau = the inverse
//! dynamics at qdd: the same state) and `Minv`, each N × N rows, row the output, column the
//! input (from the generated expressions, also with `--rnea`). A description with joint
//! friction adds `friction` (`Fv qd + Fc sgn(qd)` at `qd`, part of `tau`).
//! With `--functions NAMES` the keys are instead `dof` and the named generated functions (rows
//! for a matrix, nested arrays for the poses), computed by the same expressions as `dynsym rust`
//! emits.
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
use dynsym_core::codegen::catalogue::FunctionId;
use dynsym_core::codegen::{Arg, Frame, Functions, Selection, Shape, Sizes};
use dynsym_core::expr::Pool;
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
    #[arg(
        long,
        value_name = "NAMES",
        value_parser = crate::rust::parse_selection,
        help = functions_help()
    )]
    functions: Option<Selection>,
    #[arg(
        long,
        value_name = "GROUPS",
        value_parser = parse_groups,
        conflicts_with = "functions",
        help = groups_help()
    )]
    with: Option<Groups>,
    #[command(flatten)]
    frame: crate::rust::FrameArg,
}

/// The groups of keys `--with` adds.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub(crate) struct Groups {
    kinematics: bool,
    regressor: bool,
    derivatives: bool,
}

/// The groups `--with` knows: each name, the keys it adds (in order) and what they are.
const GROUPS: &[(&str, &[&str], &str)] = &[
    (
        "kinematics",
        &["T_tip", "J_tip", "Jdot_qd"],
        "the pose of --frame (default the chain's last link, 4×4 rows), its geometric Jacobian (6 × N rows: linear then angular velocity, base axes) and J̇ q̇ (6)",
    ),
    (
        "regressor",
        &["Y", "parameters", "base_parameters"],
        "the joint-torque regressor at q, qd, qdd (N × P rows, from the symbolic Newton–Euler even with --rnea), the description's P standard parameters (per link m, mx, my, mz, ixx, ixy, iyy, ixz, iyz, izz, then its joint terms: tau = Y · parameters) and their number of base parameters (the rank of Y over random states)",
    ),
    (
        "derivatives",
        &["dtau_dq", "dtau_dqd", "dqdd_dq", "dqdd_dqd", "Minv"],
        "∂tau/∂q, ∂tau/∂qd at q, qd, qdd; ∂qdd/∂q, ∂qdd/∂qd at q, qd and tau = the inverse dynamics at qdd; D⁻¹; N × N rows each, from the generated expressions even with --rnea",
    ),
];

/// The names of [`GROUPS`], for messages.
fn group_names() -> String {
    GROUPS.iter().map(|g| g.0).collect::<Vec<_>>().join(", ")
}

/// `--with`'s help, from [`GROUPS`].
fn groups_help() -> String {
    let each: Vec<String> = GROUPS
        .iter()
        .map(|(name, keys, what)| format!("`{name}` adds {} ({what})", keys.join(", ")))
        .collect();
    format!(
        "Add groups of keys after the default ones, comma-separated; the groups are {} (group names, not key names): {}",
        group_names(),
        each.join("; ")
    )
}

/// `eval --functions`' help, from the catalogue.
fn functions_help() -> String {
    let names = dynsym_core::codegen::catalogue::names();
    let tau: Vec<&str> = dynsym_core::codegen::CATALOGUE
        .iter()
        .filter(|s| s.args.contains(&Arg::Tau))
        .map(|s| s.name)
        .collect();
    let friction: Vec<String> = dynsym_core::codegen::CATALOGUE
        .iter()
        .filter(|s| s.only_if == dynsym_core::codegen::catalogue::OnlyIf::RobotHasFriction)
        .map(|s| format!("`{}`", s.name))
        .collect();
    format!(
        "Print these generated functions instead, comma-separated, by name, or `all`: {} ({} only for a robot with joint friction; --tau gives the torques of {})",
        names.join(", "),
        friction.join(", "),
        tau.join(" and ")
    )
}

/// A `--with` list; an unknown name is an error listing the groups (and, for a key's name,
/// the group that adds it).
fn parse_groups(text: &str) -> Result<Groups, String> {
    let mut groups = Groups::default();
    for name in text.split(',').map(str::trim) {
        match name {
            "kinematics" => groups.kinematics = true,
            "regressor" => groups.regressor = true,
            "derivatives" => groups.derivatives = true,
            _ => {
                let key = GROUPS
                    .iter()
                    .find(|g| g.1.iter().any(|k| k.eq_ignore_ascii_case(name)));
                return Err(match key {
                    Some((group, keys, _)) => format!(
                        "`{name}` is a key, not a group: the group `{group}` adds it (with {}); the groups are {} (comma-separated)",
                        keys.join(", "),
                        group_names()
                    ),
                    None => format!(
                        "no group `{name}`; the groups are {} (comma-separated)",
                        group_names()
                    ),
                });
            }
        }
    }
    Ok(groups)
}

#[derive(Debug, Default, Serialize)]
struct Output {
    dof: usize,
    /// Each coordinate's joint name, in q order.
    joints: Vec<String>,
    #[serde(rename = "D")]
    d: Vec<Vec<f64>>,
    #[serde(rename = "C", skip_serializing_if = "Option::is_none")]
    c: Option<Vec<Vec<f64>>>,
    #[serde(rename = "Cqd")]
    cqd: Vec<f64>,
    g: Vec<f64>,
    tau: Vec<f64>,
    #[serde(rename = "T_tip", skip_serializing_if = "Option::is_none")]
    t_tip: Option<Vec<Vec<f64>>>,
    #[serde(rename = "J_tip", skip_serializing_if = "Option::is_none")]
    j_tip: Option<Vec<Vec<f64>>>,
    #[serde(rename = "Jdot_qd", skip_serializing_if = "Option::is_none")]
    jdot_qd: Option<Vec<f64>>,
    #[serde(rename = "Y", skip_serializing_if = "Option::is_none")]
    y: Option<Vec<Vec<f64>>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    parameters: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    base_parameters: Option<usize>,
    /// The joints' friction at `qd`, for a description that gives some (then part of `tau`).
    #[serde(skip_serializing_if = "Option::is_none")]
    friction: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    dtau_dq: Option<Vec<Vec<f64>>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    dtau_dqd: Option<Vec<Vec<f64>>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    dqdd_dq: Option<Vec<Vec<f64>>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    dqdd_dqd: Option<Vec<Vec<f64>>>,
    #[serde(rename = "Minv", skip_serializing_if = "Option::is_none")]
    minv: Option<Vec<Vec<f64>>>,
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

/// An error when `--tau` is given and no function asked for reads it: a flag that would change
/// nothing is refused rather than ignored.
fn check_tau_used(args: &Args) -> anyhow::Result<()> {
    let reads_tau = |s: &&dynsym_core::codegen::Spec| s.args.contains(&Arg::Tau);
    if args.tau.is_none()
        || args
            .functions
            .as_ref()
            .is_some_and(|sel| sel.specs().any(|s| reads_tau(&s)))
    {
        return Ok(());
    }
    let readers: Vec<String> = dynsym_core::codegen::CATALOGUE
        .iter()
        .filter(reads_tau)
        .map(|s| format!("`{}`", s.name))
        .collect();
    let why = match (&args.functions, args.rnea) {
        (Some(_), _) => "the functions named in --functions take no torques",
        (None, true) => "--rnea prints the inverse dynamics' `tau` at --qdd and takes no torques",
        (None, false) => {
            "without --functions, eval prints the inverse dynamics' `tau` at --qdd and takes no torques"
        }
    };
    bail!(
        "--tau is read only by {} (through --functions); {why}\n  help: drop --tau, or pass --functions {} (without --rnea)",
        readers.join(" and "),
        readers.first().map_or("", |r| r.trim_matches('`'))
    )
}

pub(crate) fn run(args: &Args) -> anyhow::Result<()> {
    check_tau_used(args)?;
    // A URDF's whole tree, by the generated expressions or the numeric Newton–Euler (the other
    // commands load one chain of a URDF tree yet).
    let (robot, joints) = args.input.load_named(false, true)?;
    let n = robot.dof();
    let q = vector(Some(&args.q), n, "q")?;
    let qd = vector(args.qd.as_deref(), n, "qd")?;
    let qdd = vector(args.qdd.as_deref(), n, "qdd")?;
    if args.with.as_ref().is_some_and(|g| g.regressor) {
        // Before any derivation: the group's count of base parameters is a rank analysis.
        dynsym_core::regressor::check_rank_size(&robot)
            .map_err(|e| anyhow::anyhow!("{}: {e}", args.input.file.display()))?;
    }
    let kinematics = args.with.as_ref().is_some_and(|g| g.kinematics);
    args.frame
        .check_used(&match (&args.functions, kinematics) {
            (Some(selection), _) => selection.clone(),
            (None, true) => Selection::default(),
            (None, false) => dynsym_core::codegen::Selection::of(&[FunctionId::MassMatrix]),
        })?;
    let frame = args
        .frame
        .resolve(&args.input.file, &robot)?
        .unwrap_or_else(|| Frame::tip(&robot));
    let output = if args.rnea {
        let rnea = Rnea::new(&robot, &robot.parameter_values());
        let (t_tip, j_tip, jdot_qd) = if kinematics {
            let pose = frame.pose_from_link(&rnea.link_poses(&q)[frame.link]);
            let t = pose.map(|r| r.to_vec()).to_vec();
            let j = rnea.jacobian(&q, frame.link, &frame.point);
            let jd = rnea.jacobian_dot_qd(&q, &qd, frame.link, &frame.point);
            (Some(t), Some(j), Some(jd.to_vec()))
        } else {
            (None, None, None)
        };
        Output {
            dof: n,
            joints: joints.clone(),
            d: rnea.mass_matrix(&q),
            c: None,
            cqd: rnea.coriolis_torque(&q, &qd),
            g: rnea.gravity_torque(&q),
            tau: rnea.torques(&q, &qd, &qdd),
            t_tip,
            j_tip,
            jdot_qd,
            y: None,
            parameters: None,
            base_parameters: None,
            friction: robot.has_friction().then(|| rnea.friction(&qd)),
            ..Output::default()
        }
    } else {
        let state = State {
            q: &q,
            qd: &qd,
            qdd: &qdd,
            tau: &vector(args.tau.as_deref(), n, "tau")?,
        };
        if let Some(selection) = &args.functions {
            return print_functions(args, &robot, &joints, selection, &state, &frame);
        }
        let mut names =
            "mass_matrix, coriolis_matrix, coriolis_torque, gravity, inverse_dynamics".to_owned();
        if kinematics {
            names.push_str(", frame_pose, jacobian, jacobian_dot_qd");
        }
        if robot.has_friction() {
            names.push_str(", friction");
        }
        let selection = dynsym_core::codegen::select(&names).expect("catalogue names");
        let values = evaluate(args, &robot, &selection, &state, &frame)?;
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
            joints: joints.clone(),
            d: rows(d),
            c: Some(rows(c)),
            cqd,
            g,
            tau,
            t_tip: get("frame_pose").map(|t| t.chunks(4).map(<[f64]>::to_vec).collect()),
            j_tip: get("jacobian").map(rows),
            jdot_qd: get("jacobian_dot_qd"),
            y: None,
            parameters: None,
            base_parameters: None,
            friction: get("friction"),
            ..Output::default()
        }
    };
    let mut output = output;
    if args.with.as_ref().is_some_and(|g| g.regressor) {
        let regressor = dynsym_core::regressor::NumericRegressor::new(&robot);
        let y = regressor.at(&q, &qd, &qdd);
        output.y = Some(
            y.chunks(regressor.parameters)
                .map(<[f64]>::to_vec)
                .collect(),
        );
        output.parameters = Some(dynsym_core::regressor::standard_numbers(&robot));
        output.base_parameters = Some(
            dynsym_core::regressor::base_parameters(&robot, 200)
                .kept
                .len(),
        );
    }
    if args.with.as_ref().is_some_and(|g| g.derivatives) {
        // At (q, qd, qdd), and forward dynamics at tau = the inverse dynamics there: one state.
        let tau = output.tau.clone();
        let state = State {
            q: &q,
            qd: &qd,
            qdd: &qdd,
            tau: &tau,
        };
        let selection = dynsym_core::codegen::select(
            "inverse_dynamics_derivatives, forward_dynamics_derivatives, inverse_mass_matrix",
        )
        .expect("catalogue names");
        let values = evaluate(args, &robot, &selection, &state, &frame)?;
        let get = |name: &str| values.iter().find(|v| v.0 == name).map(|v| v.1.clone());
        let rows = |x: &[f64]| x.chunks(n).map(<[f64]>::to_vec).collect::<Vec<_>>();
        let (Some(id), Some(fd), Some(minv)) = (
            get("inverse_dynamics_derivatives"),
            get("forward_dynamics_derivatives"),
            get("inverse_mass_matrix"),
        ) else {
            bail!("internal error: a generated function is missing");
        };
        output.dtau_dq = Some(rows(&id[..n * n]));
        output.dtau_dqd = Some(rows(&id[n * n..]));
        output.dqdd_dq = Some(rows(&fd[..n * n]));
        output.dqdd_dqd = Some(rows(&fd[n * n..2 * n * n]));
        output.minv = Some(rows(&minv));
    }
    output.check_finite()?;
    let mut text = serde_json::to_string(&output)?;
    text.push('\n');
    crate::output::print(text.as_bytes())
}

/// One function evaluated: its name, its values (row-major), its shape and what the shape's
/// dimensions stand for.
type Evaluated = (&'static str, Vec<f64>, Shape, Sizes);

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
    frame: &Frame,
) -> anyhow::Result<Vec<Evaluated>> {
    let mut pool = Pool::new();
    let _stage = crate::progress::stage(&format!(
        "evaluating `{}` ({} joints)",
        robot.name,
        robot.dof()
    ));
    let options = dynsym_core::codegen::Options {
        selection: selection.clone(),
        closed_forms: dynsym_core::codegen::ClosedForms::Never,
        frame: Some(frame.clone()),
        emitted: false,
        ..dynsym_core::codegen::Options::new(Mode::Numeric)
    };
    let functions = Functions::with(&mut pool, robot, &options)
        .map_err(|e| anyhow::anyhow!("{}: {e}", args.input.file.display()))?;
    // The base parameters (`beta` of `base_inverse_dynamics`) at the description's values.
    let beta = functions.base.as_ref().map_or_else(Vec::new, |b| {
        b.values(&dynsym_core::regressor::standard_numbers(robot))
    });
    let values = functions.inputs(
        &pool,
        &[
            (Arg::Q, state.q),
            (Arg::Qd, state.qd),
            (Arg::Qdd, state.qdd),
            (Arg::Tau, state.tau),
            (Arg::Beta, &beta),
        ],
    );
    // Every node once, in one pass (8 bytes a node: a tape per function would copy the pool).
    let all = pool.values(&values);
    Ok(functions
        .functions
        .iter()
        .map(|f| {
            (
                f.name,
                f.roots.iter().map(|r| all[r.index()]).collect(),
                f.shape,
                functions.sizes(),
            )
        })
        .collect())
}

/// `{"dof": n, "<function>": value, …}` for `--functions`.
fn print_functions(
    args: &Args,
    robot: &dynsym_core::robot::Robot,
    joints: &[String],
    selection: &Selection,
    state: &State<'_>,
    frame: &Frame,
) -> anyhow::Result<()> {
    let n = robot.dof();
    let mut map = serde_json::Map::new();
    map.insert("dof".into(), n.into());
    map.insert("joints".into(), joints.into());
    for (name, value, shape, sizes) in evaluate(args, robot, selection, state, frame)? {
        if let Some(k) = value.iter().position(|x| !x.is_finite()) {
            bail!(
                "`{name}` overflows at this state: entry {} is {}; pass a smaller state (--q of a prismatic joint, --qd, --qdd, --tau), or a state where D is not singular",
                k + 1,
                overflow(value[k])
            );
        }
        let json = nested_json(shape, sizes, &value);
        map.insert(name.into(), json);
    }
    let mut text = serde_json::to_string(&map)?;
    text.push('\n');
    crate::output::print(text.as_bytes())
}

/// `values` as `shape`'s nested JSON arrays.
fn nested_json(shape: Shape, sizes: Sizes, values: &[f64]) -> serde_json::Value {
    let leaves: Vec<serde_json::Value> = values.iter().map(|x| serde_json::json!(x)).collect();
    shape.nest(sizes, &leaves, &mut serde_json::Value::Array)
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
            (
                "dtau_dq",
                "a derivative",
                self.dtau_dq.as_ref(),
                "pass smaller --qd or --qdd",
            ),
            (
                "dtau_dqd",
                "a derivative",
                self.dtau_dqd.as_ref(),
                "pass smaller --qd",
            ),
            (
                "dqdd_dq",
                "a derivative",
                self.dqdd_dq.as_ref(),
                "pass smaller --qd or --qdd",
            ),
            (
                "dqdd_dqd",
                "a derivative",
                self.dqdd_dqd.as_ref(),
                "pass smaller --qd",
            ),
            (
                "Minv",
                "the inverse mass matrix",
                self.minv.as_ref(),
                "the description's numbers are too large",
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
        let tip: Vec<f64> = [&self.t_tip, &self.j_tip, &self.y]
            .into_iter()
            .flatten()
            .flatten()
            .flatten()
            .copied()
            .chain(self.jdot_qd.iter().flatten().copied())
            .collect();
        let none = Vec::new();
        let vectors = vectors.into_iter().chain([
            (
                "T_tip, J_tip, Jdot_qd, Y",
                "the frame's kinematics or the regressor",
                &tip,
                "pass a smaller --q of a prismatic joint or --qd",
            ),
            (
                "friction",
                "the joints' friction",
                self.friction.as_ref().unwrap_or(&none),
                "pass smaller --qd",
            ),
        ]);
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
