//! Snapping angles written to a few digits (`1.5708`, `3.1416`, `1.57079632679`) to the exact
//! multiple of π/2 they stand for, as a loader step, so that every consumer (the closed forms,
//! the numeric Newton–Euler, `dynsym convert`) sees the same robot.

use super::model::{JointFrame, JointKind, Quantity, Robot};
use std::f64::consts::PI;

/// Angle fields within this distance (rad) of a multiple of π/2 are taken as that multiple
/// (unless [`super::LoadOptions::exact_angles`]).
///
/// Published files round right angles to a few digits: ROS's `1.57079632679` is 4.9e-12 off
/// π/2, Kinova's `1.5708` 3.7e-6 and `3.1416` 7.3e-6 off, `3.14159` 2.7e-6. 1e-5 rad catches
/// all of them; an angle meant to differ from a right angle by less (a 10 µm error over a metre)
/// is below what a URDF's numbers resolve, while a calibrated offset (1e-4 rad and more) or a
/// three-digit `1.571` (2.0e-4 off) is kept as written.
pub const SNAP_TOLERANCE: f64 = 1e-5;

/// One angle field taken as an exact multiple of π/2.
#[derive(Clone, Debug, PartialEq)]
pub struct Snap {
    /// The link whose field it is.
    pub link: String,
    /// The field: `rpy[1]`, `alpha`, `theta`, `offset`.
    pub field: String,
    /// The value in the description.
    pub written: f64,
    /// The multiple `k` of π/2 used instead.
    pub quarter_turns: i64,
}

impl Snap {
    /// The value used: the `f64` of `k·π/2` (which the derivation takes as exact).
    pub fn used(&self) -> f64 {
        self.quarter_turns as f64 * PI / 2.0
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
            (self.written - self.used()).abs()
        )
    }
}

/// Replaces every constant angle field of `robot` (origin rpy, DH twist and angle, a revolute
/// joint's offset) that lies within [`SNAP_TOLERANCE`] of a multiple of π/2 by that multiple,
/// and lists the replacements, except those within [`crate::kinematics::RIGHT_ANGLE_SNAP`]
/// (rounding, which the derivation has always snapped silently). Fields over parameters are
/// left alone.
pub fn snap_angles(robot: &mut Robot) -> Vec<Snap> {
    let mut snaps = Vec::new();
    for link in &mut robot.links {
        let name = link.name.clone();
        let mut go = |q: &mut Quantity, field: &str| {
            if let Some(snap) = snap_field(q, &name, field) {
                snaps.push(snap);
            }
        };
        match &mut link.joint.frame {
            JointFrame::Dh(dh) | JointFrame::ModifiedDh(dh) => {
                go(&mut dh.alpha, "alpha");
                go(&mut dh.theta, "theta");
            }
            JointFrame::Origin { rpy, .. } => {
                for (k, q) in rpy.iter_mut().enumerate() {
                    go(q, &format!("rpy[{k}]"));
                }
            }
        }
        if link.joint.kind == JointKind::Revolute {
            go(&mut link.joint.offset, "offset");
        }
    }
    snaps
}

fn snap_field(q: &mut Quantity, link: &str, field: &str) -> Option<Snap> {
    if !is_constant(q) {
        return None;
    }
    let v = q.eval(&[]);
    if !v.is_finite() {
        return None;
    }
    let k = (v / (PI / 2.0)).round();
    let off = (v - k * (PI / 2.0)).abs();
    if off > SNAP_TOLERANCE {
        return None;
    }
    let snap = Snap {
        link: link.to_owned(),
        field: field.to_owned(),
        written: v,
        quarter_turns: k as i64,
    };
    if v.to_bits() == snap.used().to_bits() {
        return None;
    }
    *q = Quantity::Number(snap.used());
    // Rounding of the exact value (`3.14159265359`) is snapped silently, as the derivation
    // always has; the numeric Newton–Euler now reads the same value.
    (off > crate::kinematics::RIGHT_ANGLE_SNAP * v.abs().max(1.0)).then_some(snap)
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
