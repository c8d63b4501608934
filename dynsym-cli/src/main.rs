//! `dynsym`: a robot description in, its equations of motion out.

mod convert;
mod derive;
mod eval;
mod identify;
mod krate;
mod latex;
mod notes;
mod output;
mod progress;
mod rust;
mod summary;
mod text;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// Closed-form Euler–Lagrange dynamics of serial manipulators.
#[derive(Debug, Parser)]
#[command(name = "dynsym", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Print the derived D(q), Christoffel symbols, C(q, qd) and g(q) as plain text.
    Derive(derive::Args),
    /// Evaluate the derived expressions (or the numeric Newton–Euler) at one state, as JSON.
    Eval(eval::Args),
    /// Print D(q), the Christoffel symbols, g(q) and the equations of motion as LaTeX, in the
    /// lecture's notation (grouped terms, c_1/s_2/c_12 abbreviations).
    Latex(latex::Args),
    /// Print the same grouped equations as `latex` as plain text with ASCII names.
    Text(text::Args),
    /// Write a description (a URDF) as the equivalent YAML description.
    Convert(convert::Args),
    /// Print the base parameters: the combinations of the standard inertial parameters that
    /// the joint torques determine (the closed-form regrouping rules, then a numerical rank
    /// analysis of what they leave); with --data, their least-squares estimates from measured
    /// samples; with --write, the closest physically consistent description that has them.
    Identify(identify::Args),
    /// Print (or write) the robot's generated Rust module: flattened, branch-free functions.
    Rust(rust::Args),
    /// Print the generated functions as straight-line programs, with operation counts.
    Program(rust::ProgramArgs),
    /// Write a standalone crate of the generated functions, with its own tests.
    Crate(krate::Args),
}

/// The description file and how to derive it, shared by the subcommands.
#[derive(Debug, clap::Args)]
struct Input {
    /// A robot description (.yaml, or .urdf).
    file: PathBuf,
    /// Substitute the parameters' values before deriving (smaller expressions).
    #[arg(long)]
    numeric: bool,
    /// Make every inertial field that is a number a parameter of that value (per link `i`:
    /// `m{i}`, `cx{i}`, `cy{i}`, `cz{i}`, `ixx{i}` … `iyz{i}`), changeable at run time; with
    /// `=LINK,…`, only those links' (a payload on the last link, say).
    #[arg(
        long,
        conflicts_with = "numeric",
        value_name = "LINKS",
        num_args = 0..=1,
        require_equals = true,
        default_missing_value = ""
    )]
    symbolic_inertia: Option<String>,
    /// URDF: the last link of the serial chain (default: the file's <dynsym tip>, else the
    /// tree's only chain of movable joints).
    #[arg(long, value_name = "LINK")]
    tip: Option<String>,
    /// URDF: the value of a joint off the chain (rad or m); repeatable. Others are locked at 0.
    #[arg(long, value_name = "JOINT=VALUE", value_parser = parse_lock)]
    lock: Vec<(String, f64)>,
    /// URDF: load moving bodies whose inertia is not physically consistent (a published file's
    /// flaw), with a warning each, instead of refusing the file.
    #[arg(long)]
    lenient_inertia: bool,
    #[command(flatten)]
    angles: AngleArgs,
    #[command(flatten)]
    notes: NoteArgs,
    /// URDF: read each chain joint's <dynamics damping friction> as its viscous and Coulomb
    /// friction (default: a rigid-body model, as Pinocchio's RNEA; many URDFs carry
    /// simulator-tuning values there).
    #[arg(long)]
    urdf_friction: bool,
}

/// How the loader reads angles near multiples of π/2 (every command that loads a file).
#[derive(Debug, clap::Args)]
pub(crate) struct AngleArgs {
    /// Take every angle within TOL rad (default 1e-5) of a multiple of π/2 (`1.5708`,
    /// `3.1416`) as that multiple: a model that differs from the file, with smaller code. Without
    /// it the file's angles are the model, but for decimals of π/2 within 1e-9 rad
    /// (`1.57079632679`), which are taken as exact.
    #[arg(
        long,
        value_name = "TOL",
        num_args = 0..=1,
        require_equals = true,
        default_missing_value = "1e-5",
        value_parser = parse_snap_tolerance
    )]
    pub(crate) snap_angles: Option<f64>,
    /// Keep every angle bit for bit as written, even the decimals of π/2 within 1e-9 rad that
    /// the default takes as exact (`1.57079632679`).
    #[arg(long, conflicts_with = "snap_angles")]
    pub(crate) exact_angles: bool,
}

/// What a command notes on standard error besides its result.
#[derive(Debug, clap::Args)]
pub(crate) struct NoteArgs {
    /// Print no notes or warnings on standard error (errors still are).
    #[arg(short, long, conflicts_with = "verbose")]
    pub(crate) quiet: bool,
    /// Print every note and warning on a line of its own: each angle near a multiple of π/2
    /// (also the decimals of π/2 taken as exact), each warning.
    #[arg(short, long)]
    pub(crate) verbose: bool,
}

impl Input {
    /// The derivation mode the flags ask for.
    fn mode(&self) -> dynsym_core::kinematics::Mode {
        if self.numeric {
            dynsym_core::kinematics::Mode::Numeric
        } else {
            dynsym_core::kinematics::Mode::Symbolic
        }
    }

    /// Loads and derives the description.
    fn derive(
        &self,
    ) -> anyhow::Result<(
        dynsym_core::robot::Robot,
        dynsym_core::expr::Pool,
        dynsym_core::lagrange::Dynamics,
    )> {
        // The symbolic closed forms expand every field: an oversized one is refused at its line.
        let robot = self.load_as(!self.numeric)?;
        let mut pool = dynsym_core::expr::Pool::new();
        let options = dynsym_core::lagrange::Options { mode: self.mode() };
        let dy = dynsym_core::lagrange::derive(&mut pool, &robot, options)
            .map_err(|e| derive::derive_error(&self.file, &robot, &e))?;
        derive::check_dynamics(&pool, &dy)?;
        Ok((robot, pool, dy))
    }

    /// Loads the description with the tip and locks given.
    fn load(&self) -> Result<dynsym_core::robot::Robot, dynsym_core::robot::Error> {
        self.load_as(false)
    }

    /// Loads the description, for a symbolic derivation (every field's expansion checked) or
    /// not, and prints its warnings to standard error once per run (a subcommand may load the
    /// file twice).
    fn load_as(
        &self,
        symbolic: bool,
    ) -> Result<dynsym_core::robot::Robot, dynsym_core::robot::Error> {
        self.load_named(symbolic, false).map(|(robot, _)| robot)
    }

    /// [`Input::load_as`], with each coordinate's joint name (q order); with `whole_tree`, a
    /// URDF tree given no tip is loaded whole ([`dynsym_core::robot::LoadOptions::whole_tree`]).
    fn load_named(
        &self,
        symbolic: bool,
        whole_tree: bool,
    ) -> Result<(dynsym_core::robot::Robot, Vec<String>), dynsym_core::robot::Error> {
        let options = dynsym_core::robot::LoadOptions {
            whole_tree,
            ..self.load_options()
        };
        let loaded = dynsym_core::robot::load_reporting(&self.file, &options, symbolic)?;
        static WARNED: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);
        if !WARNED.swap(true, std::sync::atomic::Ordering::Relaxed) {
            notes::set_level(self.notes.quiet, self.notes.verbose);
            notes::loaded(&self.file, &loaded, self.mode());
        }
        let joints = loaded.joints;
        let robot = match self.symbolic_inertia.as_deref() {
            None => loaded.robot,
            Some("") => loaded.robot.with_symbolic_inertia(),
            Some(list) => {
                let names: Vec<&str> = list.split(',').map(str::trim).collect();
                loaded
                    .robot
                    .with_symbolic_inertia_of(&names)
                    .map_err(|message| {
                        dynsym_core::robot::Error::Invalid(Box::new(
                            dynsym_core::robot::Diagnostic {
                                file: self.file.display().to_string(),
                                line: 0,
                                column: 0,
                                message,
                                help: Some(
                                    "name links of the chain after --symbolic-inertia=, comma-separated (or none, for all)"
                                        .to_owned(),
                                ),
                            },
                        ))
                    })?
            }
        };
        Ok((robot, joints))
    }

    /// The tip and locks given.
    fn load_options(&self) -> dynsym_core::robot::LoadOptions {
        dynsym_core::robot::LoadOptions {
            tip: self.tip.clone(),
            lock: self.lock.clone(),
            lenient_inertia: self.lenient_inertia,
            snap_angles: self.angles.snap_angles,
            exact_angles: self.angles.exact_angles,
            joint_friction: self.urdf_friction,
            whole_tree: false,
        }
    }
}

/// `TOL` of `--snap-angles=TOL`: an angle in rad, above 0 and at most
/// [`dynsym_core::robot::MAX_SNAP_TOLERANCE`].
pub(crate) fn parse_snap_tolerance(text: &str) -> Result<f64, String> {
    let max = dynsym_core::robot::MAX_SNAP_TOLERANCE;
    text.trim()
        .parse::<f64>()
        .ok()
        .filter(|t| *t > 0.0 && *t <= max)
        .ok_or_else(|| {
            format!("`{text}` is not a tolerance in rad between 0 and {max} (such as 1e-5, the default of a bare --snap-angles)")
        })
}

/// `JOINT=VALUE` of `--lock`.
fn parse_lock(text: &str) -> Result<(String, f64), String> {
    let (joint, value) = text
        .split_once('=')
        .ok_or_else(|| format!("`{text}` is not JOINT=VALUE"))?;
    let joint = joint.trim();
    if joint.is_empty() {
        return Err(format!("`{text}` names no joint; write JOINT=VALUE"));
    }
    let value: f64 = value
        .trim()
        .parse()
        .ok()
        .filter(|v: &f64| v.is_finite())
        .ok_or_else(|| format!("`{}` in `{text}` is not a finite number", value.trim()))?;
    Ok((joint.to_owned(), value))
}

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        // --help and --version go through the same writer as every result.
        Err(e)
            if matches!(
                e.kind(),
                clap::error::ErrorKind::DisplayHelp | clap::error::ErrorKind::DisplayVersion
            ) =>
        {
            use std::io::IsTerminal as _;
            let text = if std::io::stdout().is_terminal() {
                e.render().ansi().to_string()
            } else {
                e.render().to_string()
            };
            return exit(output::print(text.as_bytes()));
        }
        Err(e) => e.exit(),
    };
    let result = match cli.command {
        Command::Derive(args) => derive::run(&args),
        Command::Eval(args) => eval::run(&args),
        Command::Latex(args) => latex::run(&args),
        Command::Text(args) => text::run(&args),
        Command::Convert(args) => convert::run(&args),
        Command::Identify(args) => identify::run(&args),
        Command::Rust(args) => rust::run(&args),
        Command::Program(args) => rust::run_program(&args),
        Command::Crate(args) => krate::run(&args),
    };
    exit(result)
}

/// The exit status of a command's result, with its error reported on standard error.
fn exit(result: anyhow::Result<()>) -> ExitCode {
    match result {
        Ok(()) => {
            notes::flush();
            ExitCode::SUCCESS
        }
        Err(e) if e.chain().any(|c| c.is::<output::BrokenPipe>()) => {
            ExitCode::from(output::BROKEN_PIPE_STATUS)
        }
        Err(e) => {
            output::note(&format!("error: {}", error_text(&e)));
            ExitCode::FAILURE
        }
    }
}

/// An error and its causes, `: `-separated, leaving out a cause whose text the message already
/// holds (an error that prints its source as well as returning it).
fn error_text(e: &anyhow::Error) -> String {
    let mut text = e.to_string();
    for cause in e.chain().skip(1) {
        let cause = cause.to_string();
        if !text.contains(&cause) {
            text.push_str(": ");
            text.push_str(&cause);
        }
    }
    text
}
