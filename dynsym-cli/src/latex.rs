//! `dynsym latex FILE [--standalone] [-o OUT] [--digits N]`: the equations of motion as LaTeX.

use crate::Input;
use crate::summary::{Part, Printed, Summary};
use dynsym_core::expr::Pool;
use dynsym_core::lagrange;
use dynsym_core::latex;

/// Arguments of `dynsym latex`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    #[command(flatten)]
    input: Input,
    /// A compilable `article` document (amsmath) instead of a fragment of `align*` blocks.
    #[arg(long)]
    standalone: bool,
    #[command(flatten)]
    printed: Printed,
    /// Significant digits of rounded coefficients.
    #[arg(long, default_value_t = 4, value_parser = clap::value_parser!(u8).range(1..=17))]
    digits: u8,
}

/// Loads and derives a description as the shared input options say (a spinner on a terminal).
pub(crate) fn derive(input: &Input) -> anyhow::Result<(Pool, lagrange::Dynamics, String)> {
    let (robot, pool, dy) = crate::derive::derive_shown(input)?;
    Ok((pool, dy, robot.name))
}

/// The summary of a `latex` or `text` document: its sections split at `heading` lines, and the
/// closed forms' node counts (see [`crate::summary`]).
pub(crate) fn summary<'a>(
    input: &'a Input,
    command: String,
    extension: &'a str,
    (pool, dy, name): (&Pool, &lagrange::Dynamics, &'a str),
    text: &'a str,
    heading: impl Fn(&str) -> Option<String>,
) -> Summary<'a> {
    let parts: Vec<Part> = crate::summary::parts_by_headings(text, heading);
    Summary {
        heading: format!(
            "robot {}: {} joints",
            name.replace(char::is_control, " "),
            dy.dof
        ),
        text,
        parts,
        extra: vec![format!("  {}", crate::derive::node_counts(pool, dy))],
        command,
        file: &input.file,
        robot: name,
        extension,
    }
}

/// A section's heading in the LaTeX: `% title` in a fragment, `\paragraph{title}` in a
/// document.
fn heading(line: &str) -> Option<String> {
    if line.starts_with("% dynsym latex:") {
        return None;
    }
    let title = line.strip_prefix("% ").or_else(|| {
        line.strip_prefix("\\paragraph{")?
            .trim_end()
            .strip_suffix('}')
    })?;
    Some(crate::summary::short_title(title))
}

pub(crate) fn run(args: &Args) -> anyhow::Result<()> {
    let (pool, dy, name) = derive(&args.input)?;
    let options = latex::Options {
        digits: usize::from(args.digits),
        standalone: args.standalone,
    };
    let stage = crate::progress::stage("writing the LaTeX");
    let out = latex::latex(&pool, &dy, &name, &options)
        .map_err(|e| anyhow::anyhow!("{}: {e}", args.input.file.display()))?;
    drop(stage);
    args.printed.emit(&out, |written| {
        let mut command = crate::derive::command_line("latex", &args.input, false);
        if args.standalone {
            command.push_str(" --standalone");
        }
        if args.digits != 4 {
            command.push_str(&format!(" --digits {}", args.digits));
        }
        summary(
            &args.input,
            command,
            "tex",
            (&pool, &dy, &name),
            &out,
            heading,
        )
        .render(written)
    })
}
