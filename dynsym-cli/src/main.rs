//! `dynsym`: a robot description in, its equations of motion out.

mod derive;
mod eval;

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
}

/// The description file and how to derive it, shared by the subcommands.
#[derive(Debug, clap::Args)]
struct Input {
    /// A robot description (.yaml).
    file: PathBuf,
    /// Substitute the parameters' values before deriving (smaller expressions).
    #[arg(long)]
    numeric: bool,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Derive(args) => derive::run(&args),
        Command::Eval(args) => eval::run(&args),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e:#}");
            ExitCode::FAILURE
        }
    }
}
