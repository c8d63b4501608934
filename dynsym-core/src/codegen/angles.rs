//! The note on angles a description keeps as written although they lie near multiples of π/2:
//! one line per robot, with what taking them as exact would save in the generated mass matrix.

use super::catalogue::FunctionId;
use super::{Functions, Options, Program};
use crate::expr::Pool;
use crate::kinematics::Mode;
use crate::robot::{Robot, SNAP_TOLERANCE, Snap, snap};

/// Robots up to this many joints get the saving measured (two derivations of the mass matrix,
/// a fraction of a second); larger ones get the note without it.
pub(crate) const MAX_NOTE_DOF: usize = 12;

/// The multiplications of the generated `mass_matrix` of `robot` in `mode`, if it derives.
pub fn mass_matrix_muls(robot: &Robot, mode: Mode) -> Option<usize> {
    let mut pool = Pool::new();
    let options = Options {
        selection: super::Selection::of(&[FunctionId::MassMatrix]),
        ..Options::new(mode)
    };
    let functions = Functions::with(&mut pool, robot, &options).ok()?;
    let f = functions.of(FunctionId::MassMatrix)?;
    Some(Program::new(&pool, &functions, f).counts().mul)
}

/// One line saying that `kept` (the angles of `robot`, loaded as written, within
/// [`SNAP_TOLERANCE`] of a multiple of π/2) are kept as written, which is the largest, what
/// `option` (`--snap-angles`, `snap_angles`) would do, and, for robots of at most
/// `MAX_NOTE_DOF` joints, the generated mass matrix's multiplications both ways in `mode`.
/// `None` when nothing is near.
pub fn kept_angles_note(robot: &Robot, kept: &[Snap], mode: Mode, option: &str) -> Option<String> {
    let largest = farthest(kept)?;
    let count = count(kept);
    let mut line = format!(
        "{count} within {SNAP_TOLERANCE:.0e} rad of a multiple of π/2 kept as written (the farthest: {}); {option} takes them as exact",
        largest.describe_kept()
    );
    if robot.dof() <= MAX_NOTE_DOF {
        let mut snapped = robot.clone();
        snap::snap_angles(&mut snapped, SNAP_TOLERANCE);
        if let (Some(written), Some(exact)) = (
            mass_matrix_muls(robot, mode),
            mass_matrix_muls(&snapped, mode),
        ) {
            line.push_str(&format!(
                ", a model that differs from the file (mass_matrix: {written} mul as written, {exact} snapped)"
            ));
            return Some(line);
        }
    }
    line.push_str(", a model that differs from the file");
    Some(line)
}

/// One line saying that `snapped` (the angles `option` took as exact multiples of π/2) differ
/// from the file, and which is the farthest. `None` when none was snapped.
pub fn snapped_angles_note(snapped: &[Snap], option: &str) -> Option<String> {
    let farthest = farthest(snapped)?;
    Some(format!(
        "{} taken as exact multiples of π/2 ({option}; the farthest: {farthest}): a model that differs from the file",
        count(snapped)
    ))
}

/// The angle farthest from its multiple of π/2.
fn farthest(snaps: &[Snap]) -> Option<&Snap> {
    snaps.iter().max_by(|a, b| a.off().total_cmp(&b.off()))
}

/// `1 angle`, `7 angles`.
fn count(snaps: &[Snap]) -> String {
    match snaps.len() {
        1 => "1 angle".to_owned(),
        n => format!("{n} angles"),
    }
}
