//! `dynsym rust FILE [-o OUT]`: the Rust module of one robot; `dynsym program FILE`: its
//! straight-line programs as text, with operation counts.

use crate::Input;
use dynsym_core::codegen::{Functions, rust};
use dynsym_core::expr::Pool;
use std::path::PathBuf;

/// Arguments of `dynsym rust`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    #[command(flatten)]
    input: Input,
    /// Write the module here instead of standard output.
    #[arg(short, long, value_name = "OUT")]
    output: Option<PathBuf>,
}

/// Arguments of `dynsym program`.
#[derive(Debug, clap::Args)]
pub(crate) struct ProgramArgs {
    #[command(flatten)]
    input: Input,
    /// Only this function (mass_matrix, coriolis_matrix, coriolis_torque, gravity,
    /// inverse_dynamics, forward_dynamics, kinetic_energy, potential_energy).
    #[arg(long, value_name = "NAME")]
    function: Option<String>,
    /// Print only the operation counts.
    #[arg(long)]
    counts: bool,
}

/// The robot's generated functions, in the mode the flags ask for.
pub(crate) fn functions(input: &Input) -> anyhow::Result<(Pool, Functions, String)> {
    let robot = input.load()?;
    let mode = input.mode();
    let mut pool = Pool::new();
    let functions = Functions::new(&mut pool, &robot, mode)
        .map_err(|e| anyhow::anyhow!("{}: {e}", input.file.display()))?;
    // `Functions::new` has already refused a non-finite constant (`codegen::Error::NonFinite`).
    let source = input.file.file_name().map_or_else(
        || rust::md_code(&input.file.display().to_string()),
        |n| rust::md_code(&n.to_string_lossy()),
    );
    Ok((pool, functions, source))
}

pub(crate) fn run(args: &Args) -> anyhow::Result<()> {
    let (pool, functions, source) = functions(&args.input)?;
    let text = rust::module_source(
        &pool,
        &functions,
        &rust::Options {
            source: Some(source),
        },
    )?;
    match &args.output {
        Some(path) => crate::output::write_file(path, text.as_bytes()),
        None => crate::output::print(text.as_bytes()),
    }
}

pub(crate) fn run_program(args: &ProgramArgs) -> anyhow::Result<()> {
    let (pool, functions, _) = functions(&args.input)?;
    let programs = functions.programs(&pool);
    if let Some(name) = &args.function
        && !programs.iter().any(|p| p.name == name)
    {
        let names: Vec<&str> = programs.iter().map(|p| p.name).collect();
        anyhow::bail!(
            "no function `{name}`; the functions are {}",
            names.join(", ")
        );
    }
    let mut out = String::new();
    for p in programs
        .iter()
        .filter(|p| args.function.as_deref().is_none_or(|n| n == p.name))
    {
        if args.counts {
            out.push_str(&format!(
                "{:18} {:6} statements  {}\n",
                p.name,
                p.stmts.len(),
                p.counts()
            ));
        } else {
            out.push_str(&p.to_string());
            out.push('\n');
        }
    }
    crate::output::print(out.as_bytes())
}
