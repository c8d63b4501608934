//! `dynsym text FILE [--digits N]`: the equations of motion as plain text, grouped as in
//! `dynsym latex`, with ASCII names.

use crate::Input;
use dynsym_core::latex;

/// Arguments of `dynsym text`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    #[command(flatten)]
    input: Input,
    /// Significant digits of rounded coefficients.
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u8).range(1..=17))]
    digits: u8,
}

pub(crate) fn run(args: &Args) -> anyhow::Result<()> {
    let (pool, dy, name) = crate::latex::derive(&args.input)?;
    let options = latex::Options {
        digits: usize::from(args.digits),
        standalone: false,
    };
    let out = latex::text(&pool, &dy, &name, &options)
        .map_err(|e| anyhow::anyhow!("{}: {e}", args.input.file.display()))?;
    crate::output::print(out.as_bytes())
}
