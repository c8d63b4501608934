//! `dynsym latex FILE [--standalone] [-o OUT] [--digits N]`: the equations of motion as LaTeX.

use crate::Input;
use anyhow::Context as _;
use dynsym_core::expr::Pool;
use dynsym_core::lagrange;
use dynsym_core::latex;
use std::io::Write as _;
use std::path::{Path, PathBuf};

/// Arguments of `dynsym latex`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    #[command(flatten)]
    input: Input,
    /// A compilable `article` document (amsmath) instead of a fragment of `align*` blocks.
    #[arg(long)]
    standalone: bool,
    /// Write to this file (atomically: a temporary file beside it, renamed into place).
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
    let out = latex::latex(&pool, &dy, &name, &options);
    match &args.output {
        Some(path) => write_atomically(path, out.as_bytes()),
        None => Ok(std::io::stdout().lock().write_all(out.as_bytes())?),
    }
}

/// Writes a file through a temporary file in the same folder renamed into place, so a failure
/// never leaves a partial file at `path`.
pub(crate) fn write_atomically(path: &Path, bytes: &[u8]) -> anyhow::Result<()> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let file_name = path
        .file_name()
        .with_context(|| format!("{} is not a file name", path.display()))?;
    let tmp = dir.join(format!(
        ".{}.{}.tmp",
        file_name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| -> anyhow::Result<()> {
        let mut f = std::fs::File::create(&tmp)
            .with_context(|| format!("cannot create {}", tmp.display()))?;
        f.write_all(bytes)
            .with_context(|| format!("cannot write {}", tmp.display()))?;
        f.sync_all()
            .with_context(|| format!("cannot write {}", tmp.display()))?;
        std::fs::rename(&tmp, path)
            .with_context(|| format!("cannot move {} to {}", tmp.display(), path.display()))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}
