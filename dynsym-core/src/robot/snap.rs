//! Angles written to a few digits (`1.5708`, `3.1416`, `1.57079632679`) and the exact multiple
//! of π/2 they may stand for, as a loader step, so that every consumer (the closed forms, the
//! numeric Newton–Euler, `dynsym convert`) sees the same robot.
//!
//! By default the file's values are the model, as every other tool reads them: only an angle
//! within [`ROUNDING_TOLERANCE`] of a multiple of π/2 (how a decimal writes π/2) is taken as
//! that multiple. Snapping farther ([`SNAP_TOLERANCE`], or a tolerance of the user's) changes
//! the robot, and is an explicit choice ([`super::LoadOptions::snap_angles`]).

use super::model::{JointFrame, JointKind, Quantity, Robot};
use std::f64::consts::PI;

/// Angle fields within this distance (rad) of a multiple of π/2 are always taken as that
/// multiple: decimals of π/2 written to 10 or more digits (ROS's `1.57079632679` is 4.9e-12
/// off), far below what any URDF's numbers resolve.
pub const ROUNDING_TOLERANCE: f64 = 1e-9;

/// The default tolerance (rad) of the explicit snapping option
/// ([`super::LoadOptions::snap_angles`]), and the distance within which the loader reports
/// angles it keeps as written that the option would snap.
///
/// Published files round right angles to a few digits: Kinova's `1.5708` is 3.7e-6 off π/2 and
/// `3.1416` 7.3e-6 off π, `3.14159` 2.7e-6. 1e-5 rad catches all of them, while a calibrated
/// offset (1e-4 rad and more) or a three-digit `1.571` (2.0e-4 off) stays as written.
pub const SNAP_TOLERANCE: f64 = 1e-5;

/// The largest tolerance the snapping option takes (rad): beyond it a "rounded right angle"
/// is a different robot.
pub const MAX_SNAP_TOLERANCE: f64 = 1e-2;

/// One angle field near an exact multiple of π/2.
#[derive(Clone, Debug, PartialEq)]
pub struct Snap {
    /// The link whose field it is.
    pub link: String,
    /// The field: `rpy[1]`, `alpha`, `theta`, `offset`.
    pub field: String,
    /// The value in the description.
    pub written: f64,
    /// The multiple `k` of π/2 near it.
    pub quarter_turns: i64,
}

impl Snap {
    /// The exact value: the `f64` of `k·π/2` (which the derivation takes as exact).
    pub fn used(&self) -> f64 {
        self.quarter_turns as f64 * PI / 2.0
    }

    /// How far the written value is from the exact one (rad).
    pub fn off(&self) -> f64 {
        (self.written - self.used()).abs()
    }

    /// `π/2`, `-π`, `3π/2`, `0`.
    pub fn used_text(&self) -> String {
        let k = self.quarter_turns;
        let (num, den) = if k % 2 == 0 { (k / 2, 1) } else { (k, 2) };
        let num = match num {
            0 => return "0".into(),
            1 => "π".to_owned(),
            -1 => "-π".to_owned(),
            n => format!("{n}π"),
        };
        if den == 1 { num } else { format!("{num}/2") }
    }

    /// `link `l` rpy[0] = 1.5708` (3.7e-6 rad from π/2).
    pub fn describe_kept(&self) -> String {
        format!(
            "link `{}` {} = {} ({:.1e} rad from {})",
            self.link,
            self.field,
            super::yaml_write::number(self.written),
            self.off(),
            self.used_text()
        )
    }
}

impl std::fmt::Display for Snap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "link `{}` {} = {} taken as {} ({:.1e} rad off)",
            self.link,
            self.field,
            super::yaml_write::number(self.written),
            self.used_text(),
            self.off()
        )
    }
}

/// What the loader did with the angles near multiples of π/2.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Angles {
    /// Angles taken as exact multiples of π/2 beyond [`ROUNDING_TOLERANCE`]: only with the
    /// explicit snapping option.
    pub snapped: Vec<Snap>,
    /// Angles within [`ROUNDING_TOLERANCE`] taken as exact (decimals of π/2), silently.
    pub rounded: Vec<Snap>,
    /// Angles kept as written that lie within [`SNAP_TOLERANCE`] (or the option's tolerance)
    /// of a multiple of π/2: what the snapping option would change.
    pub kept: Vec<Snap>,
}

impl Angles {
    /// Applies the loader's angle rule of `options` to `robot`: every constant angle field
    /// within [`ROUNDING_TOLERANCE`] (or, with [`super::LoadOptions::snap_angles`] `=
    /// Some(tol)`, within `tol`; with [`super::LoadOptions::exact_angles`], none) of a multiple
    /// of π/2 becomes that multiple; without snapping, the fields within [`SNAP_TOLERANCE`] that
    /// stay as written are listed in [`Angles::kept`].
    pub fn apply(robot: &mut Robot, options: &super::LoadOptions) -> Angles {
        if options.exact_angles {
            return Angles {
                kept: near_right_angles(robot, SNAP_TOLERANCE),
                ..Angles::default()
            };
        }
        let snap = options.snap_angles;
        let tolerance = snap.map_or(ROUNDING_TOLERANCE, |t| t.max(ROUNDING_TOLERANCE));
        let (rounded, snapped) = snap_angles(robot, tolerance)
            .into_iter()
            .partition(|s| s.off() <= ROUNDING_TOLERANCE);
        let kept = if snap.is_none() {
            near_right_angles(robot, SNAP_TOLERANCE)
        } else {
            Vec::new()
        };
        Angles {
            snapped,
            rounded,
            kept,
        }
    }
}

/// Replaces every constant angle field of `robot` (origin rpy, DH twist and angle, a revolute
/// joint's offset) that lies within `tolerance` of a multiple of π/2 by that multiple, and
/// lists the replacements (a field already the `f64` of the multiple is not listed). Fields
/// over parameters are left alone.
pub fn snap_angles(robot: &mut Robot, tolerance: f64) -> Vec<Snap> {
    let mut snaps = Vec::new();
    visit_angles(robot, |q, link, field| {
        if let Some(snap) = near(q, link, field, tolerance) {
            *q = Quantity::Number(snap.used());
            snaps.push(snap);
        }
    });
    snaps
}

/// The constant angle fields of `robot` within `tolerance` of a multiple of π/2 but not equal
/// to its `f64`, unchanged.
pub(crate) fn near_right_angles(robot: &Robot, tolerance: f64) -> Vec<Snap> {
    let mut robot = robot.clone();
    let mut found = Vec::new();
    visit_angles(&mut robot, |q, link, field| {
        found.extend(near(q, link, field, tolerance));
    });
    found
}

/// Calls `f` on every constant-able angle field with its link and field name, in link order.
fn visit_angles(robot: &mut Robot, mut f: impl FnMut(&mut Quantity, &str, &str)) {
    for link in &mut robot.links {
        let name = link.name.clone();
        match &mut link.joint.frame {
            JointFrame::Dh(dh) | JointFrame::ModifiedDh(dh) => {
                f(&mut dh.alpha, &name, "alpha");
                f(&mut dh.theta, &name, "theta");
            }
            JointFrame::Origin { rpy, .. } => {
                for (k, q) in rpy.iter_mut().enumerate() {
                    f(q, &name, &format!("rpy[{k}]"));
                }
            }
        }
        if link.joint.kind == JointKind::Revolute {
            f(&mut link.joint.offset, &name, "offset");
        }
    }
}

fn near(q: &Quantity, link: &str, field: &str, tolerance: f64) -> Option<Snap> {
    if !is_constant(q) {
        return None;
    }
    let v = q.eval(&[]);
    if !v.is_finite() {
        return None;
    }
    let k = (v / (PI / 2.0)).round();
    let snap = Snap {
        link: link.to_owned(),
        field: field.to_owned(),
        written: v,
        quarter_turns: k as i64,
    };
    (snap.off() <= tolerance && v.to_bits() != snap.used().to_bits()).then_some(snap)
}

fn is_constant(q: &Quantity) -> bool {
    match q {
        Quantity::Number(_) | Quantity::Pi => true,
        Quantity::Param(_) => false,
        Quantity::Neg(x) | Quantity::Pow(x, _) | Quantity::Sin(x) | Quantity::Cos(x) => {
            is_constant(x)
        }
        Quantity::Add(x, y) | Quantity::Sub(x, y) | Quantity::Mul(x, y) | Quantity::Div(x, y) => {
            is_constant(x) && is_constant(y)
        }
    }
}

#[cfg(test)]
// The published approximations of π/2 and π are the point of these tests.
#[allow(clippy::approx_constant)]
mod tests {
    use super::*;

    #[test]
    fn texts() {
        let s = |k| Snap {
            link: "l".into(),
            field: "rpy[1]".into(),
            written: 1.5708,
            quarter_turns: k,
        };
        assert_eq!(s(1).used_text(), "π/2");
        assert_eq!(s(-1).used_text(), "-π/2");
        assert_eq!(s(2).used_text(), "π");
        assert_eq!(s(3).used_text(), "3π/2");
        assert_eq!(s(-4).used_text(), "-2π");
        assert_eq!(
            s(1).to_string(),
            "link `l` rpy[1] = 1.5708 taken as π/2 (3.7e-6 rad off)"
        );
    }
}
