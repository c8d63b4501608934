//! `dynsym crate FILE -o DIR`: a standalone crate of one robot's generated functions, with tests
//! against values recorded from the numeric Newton–Euler. Written to a temporary folder and
//! renamed into place.

use crate::Input;
use dynsym_core::codegen::krate;
use std::path::PathBuf;

/// Arguments of `dynsym crate`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    #[command(flatten)]
    input: Input,
    /// The crate's folder.
    #[arg(short, long, value_name = "DIR")]
    output: PathBuf,
    /// Replace the folder if it exists and `dynsym crate` wrote it (never a file or another
    /// folder).
    #[arg(long)]
    force: bool,
    #[command(flatten)]
    functions: crate::rust::FunctionsArg,
    #[command(flatten)]
    libm: crate::rust::LibmArg,
}

pub(crate) fn run(args: &Args) -> anyhow::Result<()> {
    let robot = args.input.load()?;
    let (pool, functions, source) = crate::rust::functions(&args.input, &args.functions, true)?;
    let stage = crate::progress::stage("writing the crate");
    let files = krate::files_with(&pool, &functions, &robot, &source, args.libm.math())?;
    drop(stage);
    crate::output::write_dir(&args.output, &files, args.force)?;
    crate::notes::defer(format!(
        "wrote crate `{}` to {}",
        krate::package_name(&functions.robot),
        args.output.display()
    ));
    Ok(())
}
