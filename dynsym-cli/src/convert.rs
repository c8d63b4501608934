//! `dynsym convert FILE -o robot.yaml`: a description (a URDF, typically) written as the
//! equivalent YAML description, to read and edit.
//!
//! The output is written as `crate::output::write_file` does: a regular file through a temporary
//! sibling renamed into place, so an error never leaves a partial file.

use dynsym_core::robot::yaml_write::{self, Comments};
use dynsym_core::robot::{self, Format, LoadOptions};
use std::path::{Path, PathBuf};

/// Arguments of `dynsym convert`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    /// The description to convert (.urdf, or .yaml).
    file: PathBuf,
    /// Where to write the YAML description.
    #[arg(short, long, value_name = "FILE")]
    output: PathBuf,
    /// URDF: the last link of the serial chain (default: the file's <dynsym tip>, else the
    /// tree's only chain of movable joints).
    #[arg(long, value_name = "LINK")]
    tip: Option<String>,
    /// URDF: the value of a joint off the chain (rad or m); repeatable. Others are locked at 0.
    #[arg(long, value_name = "JOINT=VALUE", value_parser = crate::parse_lock)]
    lock: Vec<(String, f64)>,
    #[command(flatten)]
    angles: crate::AngleArgs,
    /// URDF: read each chain joint's <dynamics damping friction> as its viscous and Coulomb
    /// friction (default: a rigid-body model, as Pinocchio's; many URDFs carry simulator-tuning
    /// values there).
    #[arg(long)]
    urdf_friction: bool,
    #[command(flatten)]
    notes: crate::NoteArgs,
}

pub(crate) fn run(args: &Args) -> anyhow::Result<()> {
    let options = LoadOptions {
        tip: args.tip.clone(),
        lock: args.lock.clone(),
        snap_angles: args.angles.snap_angles,
        exact_angles: args.angles.exact_angles,
        joint_friction: args.urdf_friction,
        ..LoadOptions::default()
    };
    crate::notes::set_level(args.notes.quiet, args.notes.verbose);
    let (text, loaded) = yaml_text(&args.file, &options)?;
    crate::output::write_file(&args.output, text.as_bytes())?;
    crate::notes::loaded(&args.file, &loaded, dynsym_core::kinematics::Mode::Numeric);
    Ok(())
}

/// The YAML text of a description, with comments recording where it came from.
/// With the loaded robot, for the notes.
fn yaml_text(file: &Path, options: &LoadOptions) -> anyhow::Result<(String, robot::Loaded)> {
    let source = robot::read(file)?;
    let shown = file.display().to_string();
    if robot::format_of(file, &source) != Some(Format::Urdf) {
        let loaded = robot::load_reporting(file, options, false)?;
        let mut header = vec![format!("Converted by `dynsym convert` from {shown}.")];
        header.extend(snap_comments(&loaded.angles));
        let comments = Comments {
            header,
            links: Vec::new(),
        };
        return Ok((yaml_write::to_yaml(&loaded.robot, &comments), loaded));
    }
    let import = robot::urdf::import(&source, &shown, options)?;
    let name = file
        .file_name()
        .map_or(shown.clone(), |n| n.to_string_lossy().into_owned());
    let mut header = vec![
        format!(
            "Converted by `dynsym convert` from the URDF {name} (robot `{}`); see that file for the source and license of the numbers.",
            import.robot.name
        ),
        format!(
            "Serial chain from the root link `{}` to the tip `{}`: joints {}.",
            import.root,
            import.tip,
            import.joints.join(", ")
        ),
    ];
    if !import.dynamics_joints.is_empty() {
        header.push(if options.joint_friction {
            format!(
                "Joint friction from the URDF's <dynamics damping friction> (--urdf-friction) of {}: `viscous` and `coulomb`.",
                import.dynamics_joints.join(", ")
            )
        } else {
            format!(
                "Rigid-body model: the <dynamics damping friction> of {} are not read (as Pinocchio's RNEA ignores them; many are simulator-tuning values). Pass --urdf-friction to read them as viscous and Coulomb friction.",
                import.dynamics_joints.join(", ")
            )
        });
    }
    if import.base_links.len() > 1 {
        header.push(format!(
            "Immobile base (not part of the chain): {}.",
            import.base_links.join(", ")
        ));
    }
    if !import.locked.is_empty() {
        let locked: Vec<String> = import
            .locked
            .iter()
            .map(|(j, v)| format!("{j} = {}", yaml_write::number(*v)))
            .collect();
        header.push(format!(
            "Locked joints (off the chain, their subtrees merged rigidly): {}.",
            locked.join(", ")
        ));
    }
    header.extend(import.notes.iter().cloned());
    header.extend(snap_comments(&import.angles));
    header.push(
        "Each link: its joint's origin (xyz, rpy as R = Rz(yaw) Ry(pitch) Rx(roll)) and unit axis; mass, com and inertia (about the com, link axes) of everything rigidly attached to it. Gravity (0, 0, -9.81) in the root link's frame; units SI."
            .into(),
    );
    let links = import
        .joints
        .iter()
        .zip(&import.joint_types)
        .zip(&import.merged)
        .map(|((joint, kind), merged)| {
            let mut lines = vec![format!("URDF joint `{joint}` ({kind})")];
            if merged.len() > 1 {
                lines.push(format!("merged rigidly: {}", merged.join(", ")));
            }
            lines
        })
        .collect();
    let text = yaml_write::to_yaml(&import.robot, &Comments { header, links });
    let loaded = robot::Loaded {
        robot: import.robot,
        joints: import.joints,
        warnings: import.warnings,
        angles: import.angles,
    };
    Ok((text, loaded))
}

/// One comment line per angle taken as a multiple of π/2, or kept as written near one.
fn snap_comments(angles: &robot::Angles) -> Vec<String> {
    // Rounding of 0 (`2.7629e-18` for a zero angle) goes unsaid.
    let rounded = angles
        .rounded
        .iter()
        .filter(|s| s.quarter_turns != 0)
        .map(|s| {
            format!(
                "Exact: {s}, decimal rounding (within {:.0e} rad).",
                robot::ROUNDING_TOLERANCE
            )
        });
    let snapped = angles.snapped.iter().map(|s| {
        format!(
            "Snapped: {s} by --snap-angles; without it `dynsym convert` keeps the file's values."
        )
    });
    let kept = angles.kept.iter().map(|s| {
        format!(
            "Kept as written: {}; `dynsym convert --snap-angles` takes it as {}.",
            s.describe_kept(),
            s.used_text()
        )
    });
    rounded.chain(snapped).chain(kept).collect()
}
