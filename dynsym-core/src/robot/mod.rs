//! Robot descriptions: the validated model and the loaders that build it.

mod error;
pub mod model;
mod quantity;
pub mod snap;
pub mod urdf;
pub mod yaml;
pub mod yaml_write;

pub(crate) use error::name_list;
pub use error::{Diagnostic, Error};
pub use model::*;
pub use quantity::MAX_FIELD_DEGREE;
pub(crate) use quantity::MAX_FIELD_TERMS;
pub use snap::{Angles, MAX_SNAP_TOLERANCE, ROUNDING_TOLERANCE, SNAP_TOLERANCE, Snap};

use std::path::Path;

/// How to turn a tree-shaped description (URDF) into a serial chain. YAML descriptions are
/// chains already and take the defaults only.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LoadOptions {
    /// The chain's last link; `None`: the file's `<dynsym tip="…">`, else the tree's only
    /// chain of movable joints.
    pub tip: Option<String>,
    /// Values of joints off the chain (joint name, value in rad or m); unnamed ones are locked
    /// at 0 (or, for a mimic joint, as it mimics).
    pub lock: Vec<(String, f64)>,
    /// Load a URDF whose moving bodies' inertia is not physically consistent (beyond
    /// `urdf::INERTIA_TOLERANCE`), with a warning for each, instead of refusing it.
    pub lenient_inertia: bool,
    /// `None` (the default): every angle as written, but for the decimals of π/2 within
    /// [`ROUNDING_TOLERANCE`] (`1.57079632679`), taken as exact. `Some(tol)`: constant angle
    /// fields within `tol` of a multiple of π/2 are taken as that multiple (the option
    /// `--snap-angles`, whose default tolerance is [`SNAP_TOLERANCE`]); see [`Angles::apply`].
    pub snap_angles: Option<f64>,
    /// Every angle bit for bit as written, even the decimals of π/2 within
    /// [`ROUNDING_TOLERANCE`] that the default takes as exact (`--exact-angles`); not with
    /// [`LoadOptions::snap_angles`].
    pub exact_angles: bool,
    /// Read each chain joint's `<dynamics damping="…" friction="…"/>` as its viscous and
    /// Coulomb friction ([`JointDynamics`]). Off by default: many URDFs carry simulator-tuning
    /// values there, and a rigid-body model (Pinocchio's RNEA, for one) ignores them.
    pub joint_friction: bool,
    /// URDF: with no tip asked for (`tip`, `<dynsym tip>`), the whole kinematic tree, every
    /// movable joint that is not locked a coordinate, in Pinocchio's order (depth first from the
    /// root, a link's child joints by name). `dynsym eval` asks for it; the other commands and
    /// the derive cut one chain of a URDF tree yet.
    pub whole_tree: bool,
}

/// A loaded description with what loading noticed.
#[derive(Clone, Debug, PartialEq)]
pub struct Loaded {
    /// The robot, its angles as [`LoadOptions::snap_angles`] says.
    pub robot: Robot,
    /// The name of each coordinate's joint, in q order: a URDF's joint names, a YAML
    /// description's link names (its joints have none of their own).
    pub joints: Vec<String>,
    /// What was accepted although it is suspect, each located in the file.
    pub warnings: Vec<Diagnostic>,
    /// The angles near multiples of π/2: taken as exact, or kept as written.
    pub angles: Angles,
}

/// The formats dynsym reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// dynsym's YAML (`robots/README.md`).
    Yaml,
    /// URDF.
    Urdf,
}

/// The format of a description: by the extension (`.yaml`, `.yml`, `.urdf`), else a URDF if the
/// text's first element is `<robot`.
pub fn format_of(path: &Path, text: &str) -> Option<Format> {
    match path.extension().and_then(|e| e.to_str()) {
        Some("yaml" | "yml") => Some(Format::Yaml),
        Some("urdf") => Some(Format::Urdf),
        _ if urdf::looks_like_urdf(text) => Some(Format::Urdf),
        _ => None,
    }
}

/// Reads and validates a robot description with the default [`LoadOptions`].
pub fn load(path: &Path) -> Result<Robot, Error> {
    load_with(path, &LoadOptions::default())
}

/// Reads and validates a robot description, choosing the format by [`format_of`]. Warnings
/// are dropped: [`load_with_warnings`] returns them.
pub fn load_with(path: &Path, options: &LoadOptions) -> Result<Robot, Error> {
    load_with_warnings(path, options).map(|(robot, _)| robot)
}

/// Reads and validates a robot description, with what was accepted although it is suspect
/// (see [`urdf::Import::warnings`]), each located in the file.
pub fn load_with_warnings(
    path: &Path,
    options: &LoadOptions,
) -> Result<(Robot, Vec<Diagnostic>), Error> {
    load_reporting(path, options, false).map(|l| (l.robot, l.warnings))
}

/// Reads and validates a robot description, with its warnings and the angles snapped. With
/// `symbolic` (a derivation that keeps parameters symbolic and expands every field), a YAML
/// field whose expanded form has more than `MAX_FIELD_TERMS` terms is an error at its line and
/// column, suggesting `--numeric`.
pub fn load_reporting(path: &Path, options: &LoadOptions, symbolic: bool) -> Result<Loaded, Error> {
    let text = read(path)?;
    let file = path.display().to_string();
    match format_of(path, &text) {
        Some(Format::Yaml) => {
            if options.lenient_inertia {
                return Err(Error::Invalid(Box::new(Diagnostic {
                    file,
                    line: 0,
                    column: 0,
                    message: "--lenient-inertia applies to URDF descriptions only".into(),
                    help: Some("remove it; a YAML link whose published inertia breaks the triangle inequality takes `check_triangle_inequality: false`".into()),
                })));
            }
            if options.tip.is_some() || !options.lock.is_empty() {
                return Err(Error::Invalid(Box::new(Diagnostic {
                    file,
                    line: 0,
                    column: 0,
                    message: "a tip and locked joints apply to URDF descriptions only; a YAML description is its links as written".into(),
                    help: Some("remove --tip and --lock".into()),
                })));
            }
            check_snap_tolerance(&file, options)?;
            let mut robot = yaml::parse_with(&text, &file, symbolic)?;
            let angles = Angles::apply(&mut robot, options);
            Ok(Loaded {
                joints: robot.links.iter().map(|l| l.name.clone()).collect(),
                robot,
                warnings: Vec::new(),
                angles,
            })
        }
        Some(Format::Urdf) => urdf::import(&text, &file, options).map(|i| Loaded {
            robot: i.robot,
            joints: i.joints,
            warnings: i.warnings,
            angles: i.angles,
        }),
        None => Err(Error::UnknownFormat {
            path: path.to_owned(),
        }),
    }
}

/// Refuses a snapping tolerance that is not a small positive angle, or one given with
/// [`LoadOptions::exact_angles`].
pub(crate) fn check_snap_tolerance(file: &str, options: &LoadOptions) -> Result<(), Error> {
    if options.exact_angles && options.snap_angles.is_some() {
        return Err(Error::Invalid(Box::new(Diagnostic {
            file: file.to_owned(),
            line: 0,
            column: 0,
            message:
                "exact angles (every angle as written) and snapping angles contradict each other"
                    .into(),
            help: Some("give --exact-angles or --snap-angles, not both".into()),
        })));
    }
    match options.snap_angles {
        Some(t) if !(t > 0.0 && t <= MAX_SNAP_TOLERANCE) => {
            Err(Error::Invalid(Box::new(Diagnostic {
                file: file.to_owned(),
                line: 0,
                column: 0,
                message: format!(
                    "the angle snapping tolerance {t} is not between 0 and {MAX_SNAP_TOLERANCE} rad"
                ),
                help: Some(format!(
                    "give a tolerance in rad, such as --snap-angles={SNAP_TOLERANCE:e} (the default of --snap-angles)"
                )),
            })))
        }
        _ => Ok(()),
    }
}

/// Reads a URDF file into its chain, with the record of the conversion.
pub fn import_urdf(path: &Path, options: &LoadOptions) -> Result<urdf::Import, Error> {
    let text = read(path)?;
    urdf::import(&text, &path.display().to_string(), options)
}

/// The largest description the loaders read, in bytes (256 MiB): several times a URDF of 10⁵
/// links. What is larger, or endless (`/dev/zero`), is an error naming this limit rather
/// than a read until memory runs out.
pub const MAX_FILE_BYTES: u64 = 256 << 20;

/// Reads a description's text: an [`Error::Io`] if the file cannot be read; an
/// [`Error::Invalid`] for what is not a regular file (a directory, a device, a pipe), for a file
/// of more than [`MAX_FILE_BYTES`], and at the line, column and byte offset of the first byte
/// that is not UTF-8.
pub fn read(path: &Path) -> Result<String, Error> {
    use std::io::Read;
    let io = |source| Error::Io {
        path: path.to_owned(),
        source,
    };
    let refuse = |message: String, help: &str| {
        Error::Invalid(Box::new(Diagnostic {
            file: path.display().to_string(),
            line: 0,
            column: 0,
            message,
            help: Some(help.into()),
        }))
    };
    let too_large = |size: String| {
        refuse(
            format!(
                "the file is {size}: a description may have at most {} MiB ({MAX_FILE_BYTES} bytes)",
                MAX_FILE_BYTES >> 20
            ),
            "a description is a text file of links and joints (a URDF of 10^5 links is about 35 MB): check that this is the file meant",
        )
    };
    // The type first, without opening: opening a pipe without a writer would wait forever.
    let kind = std::fs::metadata(path).map_err(io)?.file_type();
    if !kind.is_file() {
        let what = if kind.is_dir() {
            "a directory"
        } else {
            "not a regular file (a device, a pipe or a socket)"
        };
        return Err(refuse(
            format!("the path is {what}; a description is read from a regular file"),
            "give the path of a .yaml or .urdf file (save generated text, such as xacro's, to a file first)",
        ));
    }
    let file = std::fs::File::open(path).map_err(io)?;
    let len = file.metadata().map_err(io)?.len();
    if len > MAX_FILE_BYTES {
        return Err(too_large(format!("{len} bytes long")));
    }
    // The file may grow while it is read: never more than the limit and one byte.
    let mut bytes = Vec::with_capacity(usize::try_from(len).unwrap_or(0));
    file.take(MAX_FILE_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_FILE_BYTES {
        return Err(too_large("larger still (it grew while it was read)".into()));
    }
    String::from_utf8(bytes).map_err(|e| {
        let bytes = e.as_bytes();
        let at = e.utf8_error().valid_up_to();
        let valid = std::str::from_utf8(&bytes[..at]).unwrap_or_default();
        let line_start = valid.rfind('\n').map_or(0, |i| i + 1);
        let line = valid.matches('\n').count() as u64 + 1;
        let column = valid[line_start..].chars().count() as u64 + 1;
        Error::Invalid(Box::new(Diagnostic {
            file: path.display().to_string(),
            line,
            column,
            message: format!(
                "invalid UTF-8 at byte offset {at} (byte 0x{:02x}): a description is UTF-8 text",
                bytes[at]
            ),
            help: Some(
                "save the file as UTF-8 (from Latin-1: `iconv -f LATIN1 -t UTF-8 FILE`)".into(),
            ),
        }))
    })
}
