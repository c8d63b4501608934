//! `dynsym text FILE [-o OUT] [--digits N]`: the equations of motion as plain text, grouped as
//! in `dynsym latex`, with ASCII names.

use crate::Input;
use crate::summary::Printed;
use dynsym_core::latex;

/// Arguments of `dynsym text`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    #[command(flatten)]
    input: Input,
    #[command(flatten)]
    printed: Printed,
    /// Significant digits of rounded coefficients.
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u8).range(1..=17))]
    digits: u8,
}

/// A section's heading in the text: a line that does not begin with a space, after the first
/// (the robot's); the abbreviations' line is a section of its own.
fn heading(line: &str) -> Option<String> {
    if line.starts_with("robot ") || line.starts_with(' ') || line.trim().is_empty() {
        return None;
    }
    Some(crate::summary::short_title(line))
}

pub(crate) fn run(args: &Args) -> anyhow::Result<()> {
    let (pool, dy, name) = crate::latex::derive(&args.input)?;
    let options = latex::Options {
        digits: usize::from(args.digits),
        standalone: false,
    };
    let stage = crate::progress::stage("writing the text");
    let out = latex::text(&pool, &dy, &name, &options)
        .map_err(|e| anyhow::anyhow!("{}: {e}", args.input.file.display()))?;
    drop(stage);
    args.printed.emit(&out, |written| {
        let mut command = crate::derive::command_line("text", &args.input, false);
        if args.digits != 4 {
            command.push_str(&format!(" --digits {}", args.digits));
        }
        crate::latex::summary(
            &args.input,
            command,
            "txt",
            (&pool, &dy, &name),
            &out,
            heading,
        )
        .render(written)
    })
}
