//! `dynsym rust FILE [-o OUT]`: the Rust module of one robot; `dynsym program FILE`: its
//! straight-line programs as text, with operation counts.

use crate::Input;
use dynsym_core::codegen::{Frame, Functions, Selection, rust};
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
    #[command(flatten)]
    functions: FunctionsArg,
    #[command(flatten)]
    libm: LibmArg,
}

/// `--libm` and `--trig`, shared by `rust` and `crate`.
#[derive(Debug, clap::Args)]
pub(crate) struct LibmArg {
    /// Code for `#![no_std]`: no std calls (`a·b + c` for the fused multiply–adds). The
    /// default batched trigonometry is plain arithmetic and needs nothing; with `--trig std`,
    /// `sin` and `cos` come from the `libm` crate (`libm::sincos`), and then only does the code
    /// need a `libm` dependency (`dynsym crate` adds it just then).
    #[arg(long)]
    libm: bool,
    /// How the sines and cosines are computed.
    #[arg(long, value_enum, default_value_t = TrigChoice::Batched)]
    trig: TrigChoice,
}

impl LibmArg {
    /// Where `sin` and `cos` come from, and whether the angles are batched.
    pub(crate) fn math(&self) -> rust::Emit {
        rust::Emit {
            math: if self.libm {
                rust::Math::Libm
            } else {
                rust::Math::Std
            },
            trig: match self.trig {
                TrigChoice::Batched => rust::Trig::Batched,
                TrigChoice::Std => rust::Trig::Platform,
            },
        }
    }
}

/// `--trig`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub(crate) enum TrigChoice {
    /// Every angle of a function by one vectorised, branch-free `sin_cos` emitted into the
    /// module (pure arithmetic: within 1 ulp of std's for |angle| ≤ 2^20 rad, NaN beyond).
    #[default]
    Batched,
    /// One call per angle: `f64::sin_cos` (with `--libm`, `libm::sincos`).
    Std,
}

/// `--functions`, shared by `rust`, `program` and `crate`.
#[derive(Debug, clap::Args)]
pub(crate) struct FunctionsArg {
    #[arg(
        long,
        value_name = "NAMES",
        alias = "function",
        value_parser = parse_selection,
        help = functions_help()
    )]
    functions: Option<Selection>,
    #[command(flatten)]
    pub(crate) frame: FrameArg,
}

/// `--functions`' help, from the catalogue.
fn functions_help() -> String {
    use dynsym_core::codegen::catalogue::{CATALOGUE, OnlyIf};
    let names = |keep: &dyn Fn(&dynsym_core::codegen::Spec) -> bool| {
        let chosen: Vec<&str> = CATALOGUE
            .iter()
            .filter(|s| keep(s))
            .map(|s| s.name)
            .collect();
        chosen.join(", ")
    };
    format!(
        "Generate only these functions, comma-separated, or `all` (default: all but the opt-in ones): {}; opt-in: {}. {} generated only for a robot with joint friction (named for one without, it is an error; `all` skips it)",
        names(&|s| !s.opt_in),
        names(&|s| s.opt_in),
        ticked(&names(&|s| s.only_if == OnlyIf::RobotHasFriction)),
    )
}

/// The functions of the frame (`frame_pose`, …), from the catalogue: `a, b and c`.
fn frame_functions() -> String {
    frame_functions_as(|name| name.to_owned())
}

/// [`frame_functions`], each name as `show` writes it.
fn frame_functions_as(show: impl Fn(&str) -> String) -> String {
    let names: Vec<String> = dynsym_core::codegen::CATALOGUE
        .iter()
        .filter(|s| s.of_frame)
        .map(|s| show(s.name))
        .collect();
    match names.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} and {last}", rest.join(", ")),
        _ => names.join(""),
    }
}

/// A comma-separated list of names, each in backticks, with `is` or `are` after it.
fn ticked(list: &str) -> String {
    let names: Vec<String> = list.split(", ").map(|n| format!("`{n}`")).collect();
    let verb = if names.len() == 1 { "is" } else { "are" };
    format!("{} {verb}", names.join(", "))
}

/// `--frame`'s help, from the catalogue.
fn frame_help() -> String {
    format!(
        "The link whose frame {} are of (default: the chain's last link; for a URDF, the child link of the last moving joint)",
        frame_functions_as(|name| format!("`{name}`"))
    )
}

impl FunctionsArg {
    /// The functions asked for.
    pub(crate) fn selection(&self) -> Selection {
        self.functions.clone().unwrap_or_default()
    }
}

/// `--frame` and `--frame-point`: the frame of the functions of one frame ([`Spec::of_frame`]).
///
/// [`Spec::of_frame`]: dynsym_core::codegen::Spec::of_frame
#[derive(Debug, clap::Args)]
pub(crate) struct FrameArg {
    // The link (help: `frame_help`).
    #[arg(long, value_name = "LINK", help = frame_help())]
    frame: Option<String>,
    /// A point of that frame instead of its origin, in its coordinates (metres).
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true, value_parser = parse_point)]
    frame_point: Option<[f64; 3]>,
}

impl FrameArg {
    /// An error unless `--frame` and `--frame-point` are absent or some function of `selection`
    /// is of the frame ([`frame_functions`]): a flag that would change
    /// nothing is refused rather than ignored.
    pub(crate) fn check_used(&self, selection: &Selection) -> anyhow::Result<()> {
        if (self.frame.is_some() || self.frame_point.is_some())
            && !selection.specs().any(|s| s.of_frame)
        {
            anyhow::bail!(
                "--frame and --frame-point choose the frame of {}, and none of them is asked for\n  help: add them to --functions (or, for eval, pass --with kinematics), or drop the flag",
                frame_functions()
            );
        }
        Ok(())
    }

    /// The frame asked for (`None`: the default), or an error naming the file and the links.
    pub(crate) fn resolve(
        &self,
        file: &std::path::Path,
        robot: &dynsym_core::robot::Robot,
    ) -> anyhow::Result<Option<Frame>> {
        let point = self.frame_point.unwrap_or([0.0; 3]);
        Ok(match &self.frame {
            Some(name) => Some(
                Frame::named(robot, name, point)
                    .map_err(|e| anyhow::anyhow!("{}: --frame {name}: {e}", file.display()))?,
            ),
            None => self.frame_point.map(|_| Frame {
                point,
                ..Frame::tip(robot)
            }),
        })
    }
}

/// `X,Y,Z` of `--frame-point`.
fn parse_point(text: &str) -> Result<[f64; 3], String> {
    dynsym_core::codegen::parse_point(text)
}

/// A `--functions` list; an unknown name is an error listing the valid ones.
pub(crate) fn parse_selection(text: &str) -> Result<Selection, String> {
    dynsym_core::codegen::select(text).map_err(|e| e.to_string())
}

/// Arguments of `dynsym program`.
#[derive(Debug, clap::Args)]
pub(crate) struct ProgramArgs {
    #[command(flatten)]
    input: Input,
    #[command(flatten)]
    functions: FunctionsArg,
    /// Print only the operation counts.
    #[arg(long)]
    counts: bool,
}

/// The robot's generated functions, in the mode the flags ask for; `emitted`: for code (a
/// selection whose results alone are past what is emitted is refused before it is built).
pub(crate) fn functions(
    input: &Input,
    wanted: &FunctionsArg,
    emitted: bool,
) -> anyhow::Result<(Pool, Functions, String)> {
    wanted.frame.check_used(&wanted.selection())?;
    let robot = input.load()?;
    let options = dynsym_core::codegen::Options {
        selection: wanted.selection(),
        frame: wanted.frame.resolve(&input.file, &robot)?,
        emitted,
        ..dynsym_core::codegen::Options::new(input.mode())
    };
    let mut pool = Pool::new();
    let _stage = crate::progress::stage(&format!(
        "generating the functions of `{}` ({} joints)",
        robot.name,
        robot.dof()
    ));
    let functions = Functions::with(&mut pool, &robot, &options)
        .map_err(|e| anyhow::anyhow!("{}: {e}", input.file.display()))?;
    // `Functions::new` has already refused a non-finite constant (`codegen::Error::NonFinite`).
    let source = input.file.file_name().map_or_else(
        || rust::md_code(&input.file.display().to_string()),
        |n| rust::md_code(&n.to_string_lossy()),
    );
    Ok((pool, functions, source))
}

pub(crate) fn run(args: &Args) -> anyhow::Result<()> {
    let (pool, functions, source) = functions(&args.input, &args.functions, true)?;
    let stage = crate::progress::stage("writing the Rust module");
    let text = rust::module_source_with(
        &pool,
        &functions,
        &rust::Options {
            source: Some(source),
        },
        args.libm.math(),
    )
    .map_err(|e| anyhow::anyhow!("{}: {e}", args.input.file.display()))?;
    drop(stage);
    match &args.output {
        Some(path) => crate::output::write_file(path, text.as_bytes()),
        None => crate::output::print(text.as_bytes()),
    }
}

pub(crate) fn run_program(args: &ProgramArgs) -> anyhow::Result<()> {
    let (pool, functions, _) = functions(&args.input, &args.functions, !args.counts)?;
    let mut out = String::new();
    // In symbolic mode, first what `Params::new` computes once from the parameters (the
    // functions read it as k0, k1, …).
    let prepare = functions.prepare_program(&pool).map(|mut p| {
        p.name = "Params::new";
        p
    });
    let programs = functions.programs(&pool);
    if !args.counts {
        dynsym_core::codegen::check_emitted_size(functions.dof, &programs)
            .map_err(|e| anyhow::anyhow!("{}: {e}", args.input.file.display()))?;
    }
    for p in prepare.into_iter().chain(programs) {
        if args.counts {
            out.push_str(&format!(
                "{:18} {:6} statements  {}{}\n",
                p.name,
                p.stmts.len(),
                p.counts(),
                if p.form.is_empty() {
                    String::new()
                } else {
                    format!("  form: {}", p.form)
                }
            ));
        } else {
            out.push_str(&p.to_string());
            out.push('\n');
        }
    }
    crate::output::print(out.as_bytes())
}
