//! Writes a [`Robot`] as a YAML description in the format of `robots/README.md` (what
//! `dynsym convert` prints), so that reading it back gives the same robot.
//!
//! The text is deterministic. Numbers are printed in Rust's shortest round-trip form, so they
//! read back bit for bit; an angle that is exactly the `f64` of `k·π/2` is written `pi/2`,
//! `-pi/2`, `pi`, … (which reads back to the same value). Expressions over parameters are
//! written with the parentheses their tree needs. A tensor that breaks the triangle inequality
//! (published data sometimes do) gets `check_triangle_inequality: false`. Fixed frames are
//! written under `frames:`, their rotation as roll, pitch, yaw that read back to it (to a unit
//! in the last place, bit for bit where such angles are found within two units of the computed ones).

use super::model::{
    DhParams, Inertia, JointFrame, JointKind, Quantity, Robot, rotation_rpy, rpy_rotation,
    rpy_with_yaw,
};
use std::f64::consts::PI;
use std::fmt::Write as _;

/// Comments to place in the written file.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Comments {
    /// Lines at the top of the file (without the `# `).
    pub header: Vec<String>,
    /// Lines under each link's name, by link index.
    pub links: Vec<Vec<String>>,
}

/// The YAML text of a robot.
pub fn to_yaml(robot: &Robot, comments: &Comments) -> String {
    let names: Vec<&str> = robot.parameters.iter().map(|p| p.name.as_str()).collect();
    let q = |x: &Quantity| field(x, &names, false);
    let a = |x: &Quantity| field(x, &names, true);
    let v3 = |v: &[Quantity; 3], angle: bool| {
        format!(
            "[{}, {}, {}]",
            field(&v[0], &names, angle),
            field(&v[1], &names, angle),
            field(&v[2], &names, angle)
        )
    };
    let mut out = String::new();
    for line in &comments.header {
        comment(&mut out, "", line);
    }
    let _ = writeln!(out, "name: {}", string(&robot.name));
    if !robot.parameters.is_empty() {
        out.push_str("parameters:\n");
        for p in &robot.parameters {
            let _ = writeln!(out, "  {}: {}", p.name, number(p.value));
        }
    }
    let _ = writeln!(out, "gravity: {}", v3(&robot.gravity, false));
    out.push_str("links:\n");
    // `base` names the immobile base, unless a link is named so: then `~` does.
    let base = if robot.links.iter().any(|l| l.name == "base") {
        "~"
    } else {
        "base"
    };
    for (i, link) in robot.links.iter().enumerate() {
        let _ = writeln!(out, "  - name: {}", string(&link.name));
        for line in comments.links.get(i).into_iter().flatten() {
            comment(&mut out, "    ", line);
        }
        // Only where it is not the default (the link before), so a chain is written as before.
        if link.parent != i.checked_sub(1) {
            let parent = link
                .parent
                .map_or(base.to_owned(), |p| string(&robot.links[p].name));
            let _ = writeln!(out, "    parent: {parent}");
        }
        let kind = match link.joint.kind {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        };
        let _ = writeln!(out, "    joint: {kind}");
        match &link.joint.frame {
            JointFrame::Dh(dh) => {
                let _ = writeln!(out, "    dh: {}", dh_text(dh, link.joint.kind, &q, &a));
            }
            JointFrame::ModifiedDh(dh) => {
                let _ = writeln!(out, "    mdh: {}", dh_text(dh, link.joint.kind, &q, &a));
            }
            JointFrame::Origin { xyz, rpy, axis } => {
                let _ = writeln!(
                    out,
                    "    origin: {{ xyz: {}, rpy: {} }}",
                    v3(xyz, false),
                    v3(rpy, true)
                );
                let _ = writeln!(out, "    axis: {}", v3(axis, false));
            }
        }
        if !link.joint.offset.is_zero() {
            let offset = match link.joint.kind {
                JointKind::Revolute => a(&link.joint.offset),
                JointKind::Prismatic => q(&link.joint.offset),
            };
            let _ = writeln!(out, "    offset: {offset}");
        }
        let _ = writeln!(out, "    mass: {}", q(&link.mass));
        let _ = writeln!(out, "    com: {}", v3(&link.com, false));
        if link.inertia != Inertia::zero() {
            let i = &link.inertia;
            let _ = writeln!(
                out,
                "    inertia: {{ ixx: {}, iyy: {}, izz: {}, ixy: {}, ixz: {}, iyz: {} }}",
                q(&i.ixx),
                q(&i.iyy),
                q(&i.izz),
                q(&i.ixy),
                q(&i.ixz),
                q(&i.iyz)
            );
            if breaks_triangle_inequality(i, &robot.parameter_values()) {
                out.push_str("    check_triangle_inequality: false\n");
            }
        }
        let terms = link.joint.dynamics.fields();
        for (f, (key, _)) in terms.into_iter().zip(super::model::JOINT_TERMS) {
            if let Some(x) = f {
                let _ = writeln!(out, "    {key}: {}", q(x));
            }
        }
    }
    if !robot.frames.is_empty() {
        out.push_str("frames:\n");
        for f in &robot.frames {
            let link = f
                .link
                .map_or(base.to_owned(), |i| string(&robot.links[i].name));
            let rpy = frame_rpy(&f.rotation);
            let _ = writeln!(out, "  - name: {}", string(&f.name));
            let _ = writeln!(out, "    link: {link}");
            let _ = writeln!(
                out,
                "    xyz: [{}, {}, {}]",
                number(f.xyz[0]),
                number(f.xyz[1]),
                number(f.xyz[2])
            );
            let angle = |x: f64| right_angle(x).map_or_else(|| number(x), |t| format!("\"{t}\""));
            let _ = writeln!(
                out,
                "    rpy: [{}, {}, {}]",
                angle(rpy[0]),
                angle(rpy[1]),
                angle(rpy[2])
            );
        }
    }
    out
}

/// Roll, pitch, yaw for a frame's rotation ([`rotation_rpy`]), nudged by up to two units in the
/// last place where that makes [`rpy_rotation`] give the rotation back bit for bit (as it can
/// for a rotation read from `rpy`, so that a description converts to itself exactly; near
/// pitch ±π/2 the yaw the matrix still carries is tried too).
fn frame_rpy(rotation: &[[f64; 3]; 3]) -> [f64; 3] {
    let rpy = rotation_rpy(rotation);
    let r = rotation;
    let mut starts = vec![rpy];
    if r[0][0] != 0.0 || r[1][0] != 0.0 {
        starts.push(rpy_with_yaw(r, r[1][0].atan2(r[0][0])));
    }
    let nudge = |x: f64, k: i64| -> f64 {
        let mut y = x;
        for _ in 0..k.unsigned_abs() {
            y = if k > 0 { y.next_up() } else { y.next_down() };
        }
        y
    };
    // Nearest nudges first: by the total number of steps, then in a fixed order.
    let mut steps: Vec<[i64; 3]> = Vec::new();
    for a in -2..=2 {
        for b in -2..=2 {
            for c in -2..=2 {
                steps.push([a, b, c]);
            }
        }
    }
    steps.sort_by_key(|s| s.iter().map(|k| k.abs()).sum::<i64>());
    starts
        .iter()
        .flat_map(|start| {
            steps.iter().map(move |s| {
                [
                    nudge(start[0], s[0]),
                    nudge(start[1], s[1]),
                    nudge(start[2], s[2]),
                ]
            })
        })
        .find(|c| rpy_rotation(*c) == *rotation)
        .unwrap_or(rpy)
}

/// Whether the tensor's principal moments break the triangle inequality, by the YAML loader's
/// test (which a description then has to switch off to be read back).
fn breaks_triangle_inequality(inertia: &Inertia, params: &[f64]) -> bool {
    let m = inertia.matrix();
    let matrix = crate::vecmath::Mat3::from_fn(|i, j| m[i][j].eval(params));
    let mut p = crate::vecmath::symmetric_eigenvalues(&matrix);
    p.sort_by(f64::total_cmp);
    let tolerance = super::yaml::INERTIA_TOLERANCE;
    let scale = p[2].abs().max(f64::MIN_POSITIVE);
    p[2] > (p[0] + p[1]) * (1.0 + tolerance) + tolerance * scale
}

/// Writes `text` as comment lines of at most about 100 characters, broken at spaces.
fn comment(out: &mut String, indent: &str, text: &str) {
    const WIDTH: usize = 100;
    let mut line = String::new();
    // YAML allows no control characters in a comment: they are shown as `�`.
    let text: String = text
        .chars()
        .map(|c| {
            if c.is_control() && !c.is_whitespace() || c == '\u{feff}' {
                '\u{fffd}'
            } else {
                c
            }
        })
        .collect();
    for word in text.split_whitespace() {
        if !line.is_empty() && indent.len() + 2 + line.len() + 1 + word.len() > WIDTH {
            let _ = writeln!(out, "{indent}# {line}");
            line = "  ".into();
        } else if !line.is_empty() && line != "  " {
            line.push(' ');
        }
        line.push_str(word);
    }
    if line.trim().is_empty() {
        let _ = writeln!(out, "{indent}#");
    } else {
        let _ = writeln!(out, "{indent}# {line}");
    }
}

/// A DH entry map without the joint variable's entry.
fn dh_text(
    dh: &DhParams,
    kind: JointKind,
    q: &dyn Fn(&Quantity) -> String,
    a: &dyn Fn(&Quantity) -> String,
) -> String {
    let mut entries = vec![
        format!("a: {}", q(&dh.a)),
        format!("alpha: {}", a(&dh.alpha)),
    ];
    match kind {
        JointKind::Revolute => entries.push(format!("d: {}", q(&dh.d))),
        JointKind::Prismatic => entries.push(format!("theta: {}", a(&dh.theta))),
    }
    format!("{{ {} }}", entries.join(", "))
}

/// A number field: a plain YAML number, or a quoted expression.
fn field(x: &Quantity, names: &[&str], angle: bool) -> String {
    match x {
        Quantity::Number(v) => {
            if angle && let Some(text) = right_angle(*v) {
                return format!("\"{text}\"");
            }
            number(*v)
        }
        _ => format!("\"{}\"", expression(x, names).0),
    }
}

/// Rust's shortest text that reads back to the same `f64`; zero as `0`.
pub fn number(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else if x.fract() == 0.0 && x.abs() < 1e15 {
        format!("{x:.0}")
    } else {
        format!("{x:?}")
    }
}

/// `k·π/2` written out, where `x` is exactly the value that text evaluates to.
fn right_angle(x: f64) -> Option<&'static str> {
    let candidates: [(&str, f64); 8] = [
        ("pi/2", PI / 2.0),
        ("-pi/2", -(PI / 2.0)),
        ("pi", PI),
        ("-pi", -PI),
        ("3*pi/2", 3.0 * PI / 2.0),
        ("-3*pi/2", -3.0 * PI / 2.0),
        ("2*pi", 2.0 * PI),
        ("-2*pi", -2.0 * PI),
    ];
    candidates
        .iter()
        .find(|(_, v)| v.to_bits() == x.to_bits())
        .map(|(t, _)| *t)
}

/// Binding strength of each form, for parentheses: sums 1, products 2, negation 3, atoms 5.
fn expression(x: &Quantity, names: &[&str]) -> (String, u8) {
    let wrap = |x: &Quantity, min: u8| {
        let (t, p) = expression(x, names);
        if p < min { format!("({t})") } else { t }
    };
    match x {
        Quantity::Number(v) if *v < 0.0 => (format!("({})", number(*v)), 5),
        Quantity::Number(v) => (number(*v), 5),
        Quantity::Param(i) => (names.get(*i).copied().unwrap_or("?").to_owned(), 5),
        Quantity::Pi => ("pi".into(), 5),
        Quantity::Neg(a) => (format!("-{}", wrap(a, 3)), 3),
        Quantity::Add(a, b) => (format!("{} + {}", wrap(a, 1), wrap(b, 2)), 1),
        Quantity::Sub(a, b) => (format!("{} - {}", wrap(a, 1), wrap(b, 2)), 1),
        Quantity::Mul(a, b) => (format!("{} * {}", wrap(a, 2), wrap(b, 3)), 2),
        Quantity::Div(a, b) => (format!("{} / {}", wrap(a, 2), wrap(b, 3)), 2),
        Quantity::Pow(a, n) => (format!("{}^{n}", wrap(a, 5)), 4),
        Quantity::Sin(a) => (format!("sin({})", expression(a, names).0), 5),
        Quantity::Cos(a) => (format!("cos({})", expression(a, names).0), 5),
    }
}

/// A name as a YAML scalar: plain where that reads back as the same string, else quoted.
fn string(s: &str) -> String {
    let plain = s
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_')
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.' | '/'))
        && !matches!(
            s.to_ascii_lowercase().as_str(),
            "true" | "false" | "null" | "yes" | "no" | "on" | "off" | "y" | "n"
        );
    if plain {
        return s.to_owned();
    }
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            c if c.is_control() || matches!(c, '\u{2028}' | '\u{2029}' | '\u{feff}') => {
                let _ = write!(out, "\\u{:04x}", c as u32);
            }
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    #[allow(clippy::approx_constant)] // a rounded right angle, on purpose
    fn numbers_round_trip_and_angles_are_exact() {
        assert_eq!(number(0.0), "0");
        assert_eq!(number(-0.0), "0");
        assert_eq!(number(0.089159), "0.089159");
        assert_eq!(number(1e-7), "1e-7");
        assert_eq!(number(-9.0), "-9");
        assert_eq!(number(2.5e20), "2.5e20");
        assert_eq!(right_angle(std::f64::consts::FRAC_PI_2), Some("pi/2"));
        assert_eq!(right_angle(-std::f64::consts::FRAC_PI_2), Some("-pi/2"));
        assert_eq!(right_angle(1.57079632679), None);
        assert_eq!(string("panda_link1"), "panda_link1");
        assert_eq!(string("a: b"), "\"a: b\"");
        assert_eq!(string("yes"), "\"yes\"");
        assert_eq!(string("a\u{2028}b\u{1}"), "\"a\\u2028b\\u0001\"");
    }

    #[test]
    fn comments_stay_comments() {
        // A newline in a comment's text (a URDF joint name, a file name) cannot start a live
        // line, and control characters, which YAML forbids even in comments, are replaced.
        let mut out = String::new();
        comment(&mut out, "  ", "from a\nname: injected\u{1}\u{2028}x");
        assert_eq!(out, "  # from a name: injected\u{fffd} x\n");
    }
}
