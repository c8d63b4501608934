//! `dynsym latex FILE [--standalone] [-o OUT] [--digits N]`: the equations of motion as LaTeX.

use crate::Input;
use dynsym_core::expr::Pool;
use dynsym_core::lagrange;
use dynsym_core::latex;
use std::path::PathBuf;

/// Arguments of `dynsym latex`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    #[command(flatten)]
    input: Input,
    /// A compilable `article` document (amsmath) instead of a fragment of `align*` blocks.
    #[arg(long)]
    standalone: bool,
    /// Write to this file (a regular file atomically: a temporary file beside it, renamed into
    /// place; a symlink's target the same way; a FIFO or device directly).
    #[arg(short = 'o', long = "output", value_name = "OUT")]
    output: Option<PathBuf>,
    /// Significant digits of rounded coefficients.
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u8).range(1..=17))]
    digits: u8,
}

/// Loads and derives a description as the shared input options say.
pub(crate) fn derive(input: &Input) -> anyhow::Result<(Pool, lagrange::Dynamics, String)> {
    let (robot, pool, dy) = input.derive()?;
    Ok((pool, dy, robot.name))
}

pub(crate) fn run(args: &Args) -> anyhow::Result<()> {
    let (pool, dy, name) = derive(&args.input)?;
    let options = latex::Options {
        digits: usize::from(args.digits),
        standalone: args.standalone,
    };
    let out = latex::latex(&pool, &dy, &name, &options)
        .map_err(|e| anyhow::anyhow!("{}: {e}", args.input.file.display()))?;
    match &args.output {
        Some(path) => crate::output::write_file(path, out.as_bytes()),
        None => crate::output::print(out.as_bytes()),
    }
}
