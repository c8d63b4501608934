//! `dynsym`: a robot description in, its equations of motion out.

mod convert;
mod derive;
mod eval;
mod krate;
mod latex;
mod output;
mod rust;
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
    /// URDF: the last link of the serial chain (default: the file's <dynsym tip>, else the
    /// tree's only chain of movable joints).
    #[arg(long, value_name = "LINK")]
    tip: Option<String>,
    /// URDF: the value of a joint off the chain (rad or m); repeatable. Others are locked at 0.
    #[arg(long, value_name = "JOINT=VALUE", value_parser = parse_lock)]
    lock: Vec<(String, f64)>,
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
        let robot = if self.numeric {
            self.load()?
        } else {
            dynsym_core::robot::load_symbolic(&self.file, &self.load_options())?
        };
        let mut pool = dynsym_core::expr::Pool::new();
        let options = dynsym_core::lagrange::Options { mode: self.mode() };
        let dy = dynsym_core::lagrange::derive(&mut pool, &robot, options)
            .map_err(|e| anyhow::anyhow!("{}: {e}", self.file.display()))?;
        Ok((robot, pool, dy))
    }

    /// Loads the description with the tip and locks given.
    fn load(&self) -> Result<dynsym_core::robot::Robot, dynsym_core::robot::Error> {
        dynsym_core::robot::load_with(&self.file, &self.load_options())
    }

    /// The tip and locks given.
    fn load_options(&self) -> dynsym_core::robot::LoadOptions {
        dynsym_core::robot::LoadOptions {
            tip: self.tip.clone(),
            lock: self.lock.clone(),
        }
    }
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
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Derive(args) => derive::run(&args),
        Command::Eval(args) => eval::run(&args),
        Command::Latex(args) => latex::run(&args),
        Command::Text(args) => text::run(&args),
        Command::Convert(args) => convert::run(&args),
        Command::Rust(args) => rust::run(&args),
        Command::Program(args) => rust::run_program(&args),
        Command::Crate(args) => krate::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
