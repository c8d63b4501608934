//! The URDF loader: a URDF robot tree in, the serial chain dynsym derives out.
//!
//! Three passes, none of them recursive, so no input can overflow the stack:
//!
//! 1. A byte scan checks the XML declaration's version (1.0 or 1.1) and that elements nest at
//!    most [`MAX_DEPTH`] levels, before any XML parser sees the text.
//! 2. `roxmltree` parses the document, and our pass over it reads what the dynamics depend on —
//!    the robot's name; each link's `<inertial>` (origin, mass, inertia); each joint's type,
//!    parent, child, origin, axis and mimic (and `<dynamics>` with
//!    [`LoadOptions::joint_friction`]); `<dynsym>` — checking the text of every number
//!    (finite, at most [`MAX_MAGNITUDE`](super::model::MAX_MAGNITUDE) in magnitude) and
//!    recording where it sits, so that errors name the line and column. Everything else
//!    (`<visual>`, `<collision>`, `<limit>`, `<dynamics>` by default, `<safety_controller>`,
//!    `<calibration>`, meshes, materials, transmissions, `<gazebo>`, unknown elements) is not
//!    read at all and can never make a load fail. (No third-party URDF parser is used: once
//!    this pass has checked every value the dynamics read, it would add nothing but failures
//!    over elements dynsym ignores.)
//! 3. The tree becomes the chain.
//!
//! From the tree to the chain (see `robots/README.md`):
//!
//! - The *root* is the one link that is no joint's child. It, and everything rigidly attached
//!   to it, is the immobile base and not part of the chain.
//! - Every joint named in a lock ([`LoadOptions::lock`], or the file's
//!   `<dynsym><lock joint="…" value="…"/></dynsym>`), and every mimic joint of one, is
//!   *locked*: held at its value, it is rigid and never a coordinate.
//! - The chain runs from the root to a *tip* link: [`LoadOptions::tip`], else the file's
//!   `<dynsym tip="…"/>`, else found: from the root, branches that hold no unlocked movable
//!   joint are merged, and a tree whose unlocked movable joints form one path is taken whole;
//!   a tree whose unlocked movable joints branch is an error listing its leaves.
//! - Unlocked revolute, continuous and prismatic joints on the chain become the coordinates, in
//!   order. Fixed and locked joints on the chain are composed into the next joint's origin.
//! - Every other movable joint is locked too: at its lock value, else (a mimic joint of a locked
//!   joint) `multiplier · value + offset`, else 0. Its motion at that value is applied, and its
//!   subtree is merged like a fixed one.
//! - Each coordinate's link holds the merged inertia of everything rigidly attached to it: total
//!   mass, combined centre of mass, and the tensors rotated into the link frame (inertial rpy,
//!   fixed and locked joints) and combined about the combined centre of mass by the
//!   parallel-axis theorem.
//! - Every link merged away (into a coordinate's link or into the base, by fixed joints, locked
//!   joints or subtrees off the chain, the root included) stays a named frame of
//!   [`Robot::frames`]: the link it is attached to and its pose in that link's frame, the
//!   composed transform its inertia is merged by (locked joints at their values). Frames are
//!   not snapped: only the chain's own angles are.
//! - Physical consistency (a positive semi-definite tensor obeying the triangle inequality, to
//!   within [`INERTIA_TOLERANCE`] of the largest principal moment, or of `mass · (1 mm)²` for a
//!   point mass whose tensor is rounding noise) is checked on these merged
//!   bodies, the ones that move; the base's links play no part in the dynamics and are not
//!   checked. A moving body that breaks it is an error, or with
//!   [`LoadOptions::lenient_inertia`] a warning ([`Import::warnings`]).
//!
//! Defaults: a link without `<inertial>` is massless; a joint without `<axis>` turns about or
//! slides along x (URDF's default); an axis that is not of unit length is normalised (scaled by
//! its largest component first, so that `1e200 1e200 0` is the direction `1 1 0`; length zero
//! is an error); gravity is `(0, 0, −9.81)` in the root link's frame; `quat_xyzw` is read
//! where `<robot version>` is 1.1 or later, and ignored before (as urdfdom does). Mimic joints
//! on the chain are not supported yet (an error).

use super::LoadOptions;
use super::error::{Diagnostic, Error, TextIndex};
use super::model::{
    FixedFrame, Inertia, Joint, JointFrame, JointKind, Link, MAX_ANGLE, MAX_LENGTH, MAX_MAGNITUDE,
    MIN_MAGNITUDE, Quantity, Robot,
};
use nalgebra::{Matrix3, Vector3};
use std::collections::HashMap;

/// Standard gravity, along −z of the root link's frame.
pub const GRAVITY: f64 = 9.81;

/// How deep XML elements may nest in a URDF (a URDF needs 4 or 5 levels; `<gazebo>` plugin
/// blocks a few more).
pub const MAX_DEPTH: usize = 64;

/// The largest magnitude of a locked joint's value (rad or m): beyond it an angle has lost all
/// precision.
pub const MAX_LOCK_VALUE: f64 = 1e6;

/// How far a moving body's inertia may break physical consistency, relative to its largest
/// principal moment: published URDFs round their values to a few digits, and a tensor that is
/// consistent before rounding may miss by about this much after it.
pub const INERTIA_TOLERANCE: f64 = 1e-6;

/// A URDF turned into a [`Robot`], with what the conversion did.
#[derive(Clone, Debug, PartialEq)]
pub struct Import {
    /// The serial chain.
    pub robot: Robot,
    /// The root link (the immobile base).
    pub root: String,
    /// The tip link the chain ends at.
    pub tip: String,
    /// The chain's joints, in coordinate order (`q1` first).
    pub joints: Vec<String>,
    /// The URDF type of each chain joint (`revolute`, `continuous`, `prismatic`).
    pub joint_types: Vec<String>,
    /// The chain joints with a `<dynamics>` element (damping, friction), read as friction only
    /// with [`LoadOptions::joint_friction`].
    pub dynamics_joints: Vec<String>,
    /// Every locked joint with its value, in file order.
    pub locked: Vec<(String, f64)>,
    /// For each coordinate, the URDF links merged into its link (its own first).
    pub merged: Vec<Vec<String>>,
    /// The links merged into the immobile base.
    pub base_links: Vec<String>,
    /// Defaults applied and quirks noticed (massless links, default axes, normalised axes).
    pub notes: Vec<String>,
    /// What was accepted although it is suspect (with [`LoadOptions::lenient_inertia`]: the
    /// moving bodies whose inertia is not physically consistent), each located in the file.
    pub warnings: Vec<Diagnostic>,
    /// The angles of the chain near multiples of π/2: taken as exact, or kept as written
    /// ([`LoadOptions::snap_angles`]); see [`super::Angles::apply`].
    pub angles: super::Angles,
}

/// Whether `text` looks like a URDF document: its first element is `<robot`.
pub fn looks_like_urdf(text: &str) -> bool {
    let mut rest = text.trim_start_matches('\u{feff}').trim_start();
    loop {
        if let Some(r) = rest.strip_prefix("<?") {
            match r.find("?>") {
                Some(i) => rest = r[i + 2..].trim_start(),
                None => return false,
            }
        } else if let Some(r) = rest.strip_prefix("<!--") {
            match r.find("-->") {
                Some(i) => rest = r[i + 3..].trim_start(),
                None => return false,
            }
        } else if let Some(r) = rest.strip_prefix("<!") {
            match r.find('>') {
                Some(i) => rest = r[i + 1..].trim_start(),
                None => return false,
            }
        } else {
            break;
        }
    }
    rest.strip_prefix("<robot")
        .is_some_and(|r| r.starts_with(|c: char| c.is_whitespace() || c == '>' || c == '/'))
}

/// Parses a URDF into the serial chain that `options` select; `file` names it in errors.
pub fn parse(text: &str, file: &str, options: &LoadOptions) -> Result<Robot, Error> {
    import(text, file, options).map(|i| i.robot)
}

/// Parses a URDF into the serial chain that `options` select, with a record of the conversion.
pub fn import(text: &str, file: &str, options: &LoadOptions) -> Result<Import, Error> {
    super::check_snap_tolerance(file, options)?;
    let src = Source {
        file,
        text,
        index: std::cell::OnceCell::new(),
    };
    precheck(&src)?;
    let scan = Scan::new(&src, options.joint_friction)?;
    let mut import = Builder {
        src: &src,
        scan: &scan,
        options,
    }
    .build()?;
    import.angles = super::Angles::apply(&mut import.robot, options);
    Ok(import)
}

/// The text being loaded and its name. Places are kept as byte offsets ([`Pos`]) and turned
/// into lines and columns only for a diagnostic, through one [`TextIndex`] built on first use:
/// a load that reports nothing computes no position, and one that reports many (warnings)
/// costs time linear in the file.
struct Source<'t> {
    file: &'t str,
    text: &'t str,
    index: std::cell::OnceCell<TextIndex>,
}

impl Source<'_> {
    /// The 1-based line and column of `pos`; (0, 0) for [`Pos::NONE`].
    fn line_column(&self, pos: Pos) -> (u64, u64) {
        match pos {
            Pos::At(at) => self
                .index
                .get_or_init(|| TextIndex::new(self.text))
                .line_column(self.text, at),
            Pos::Known(line, column) => (line, column),
            Pos::None => (0, 0),
        }
    }

    /// The 1-based line of `pos`.
    fn line(&self, pos: Pos) -> u64 {
        self.line_column(pos).0
    }

    fn invalid(&self, pos: Pos, message: String, help: Option<String>) -> Error {
        Error::Invalid(Box::new(self.diagnostic(pos, message, help)))
    }

    fn diagnostic(&self, pos: Pos, message: String, help: Option<String>) -> Diagnostic {
        let (line, column) = self.line_column(pos);
        Diagnostic {
            file: self.file.to_owned(),
            line,
            column,
            message,
            help,
        }
    }
}

// ----- the byte scan: the XML declaration and the nesting depth -----

/// Checks, without parsing, the XML declaration's version and that elements nest at most
/// [`MAX_DEPTH`] levels. Malformed constructs are left to the parser, which locates them.
fn precheck(src: &Source<'_>) -> Result<(), Error> {
    let text = src.text;
    let bytes = text.as_bytes();
    let body = text.strip_prefix('\u{feff}').unwrap_or(text);
    let offset = text.len() - body.len();
    if let Some(decl) = body.strip_prefix("<?xml")
        && decl.starts_with(|c: char| c.is_ascii_whitespace())
        && let Some(end) = decl.find("?>")
    {
        let decl = &decl[..end];
        if let Some(v) = decl.find("version") {
            let rest = decl[v + "version".len()..].trim_start();
            if let Some(rest) = rest.strip_prefix('=') {
                let rest = rest.trim_start();
                if let Some(quote) = rest.chars().next().filter(|c| *c == '"' || *c == '\'')
                    && let Some(close) = rest[1..].find(quote)
                {
                    let value = &rest[1..1 + close];
                    if value != "1.0" && value != "1.1" {
                        let at = offset + "<?xml".len() + (decl.len() - rest.len()) + 1;
                        return Err(src.invalid(
                            Pos::At(at),
                            format!(
                                "the XML declaration's version is `{value}`; XML has versions 1.0 and 1.1"
                            ),
                            Some(
                                "write <?xml version=\"1.0\"?> (or leave the declaration out)"
                                    .into(),
                            ),
                        ));
                    }
                }
            }
        }
    }
    let find = |from: usize, pattern: &[u8]| -> Option<usize> {
        bytes[from..]
            .windows(pattern.len())
            .position(|w| w == pattern)
            .map(|i| from + i + pattern.len())
    };
    let mut depth = 0usize;
    let mut i = 0;
    while let Some(lt) = bytes[i..].iter().position(|&b| b == b'<').map(|p| i + p) {
        let rest = &bytes[lt..];
        let next = if rest.starts_with(b"<!--") {
            find(lt + 4, b"-->")
        } else if rest.starts_with(b"<![CDATA[") {
            find(lt + 9, b"]]>")
        } else if rest.starts_with(b"<?") {
            find(lt + 2, b"?>")
        } else if rest.starts_with(b"<!") {
            // A DOCTYPE: up to its `>`, past an internal subset in brackets and quoted text.
            let mut quote = None;
            let mut brackets = 0usize;
            let mut end = None;
            for (k, &b) in bytes.iter().enumerate().skip(lt + 2) {
                match (quote, b) {
                    (Some(q), _) if b == q => quote = None,
                    (Some(_), _) => {}
                    (None, b'"' | b'\'') => quote = Some(b),
                    (None, b'[') => brackets += 1,
                    (None, b']') => brackets = brackets.saturating_sub(1),
                    (None, b'>') if brackets == 0 => {
                        end = Some(k + 1);
                        break;
                    }
                    _ => {}
                }
            }
            end
        } else {
            // A start or end tag: up to its `>`, past quoted attribute values.
            let mut quote = None;
            let mut end = None;
            for (k, &b) in bytes.iter().enumerate().skip(lt + 1) {
                match (quote, b) {
                    (Some(q), _) if b == q => quote = None,
                    (Some(_), _) => {}
                    (None, b'"' | b'\'') => quote = Some(b),
                    (None, b'>') => {
                        end = Some(k + 1);
                        break;
                    }
                    _ => {}
                }
            }
            if let Some(e) = end {
                if rest.starts_with(b"</") {
                    depth = depth.saturating_sub(1);
                } else if bytes[e - 2] != b'/' {
                    depth += 1;
                    if depth > MAX_DEPTH {
                        return Err(src.invalid(
                            Pos::At(lt),
                            format!("elements nest more than {MAX_DEPTH} levels deep"),
                            Some("a URDF nests a few levels (<robot><link><inertial><mass/>); remove the extra nesting".into()),
                        ));
                    }
                }
            }
            end
        };
        match next {
            Some(n) => i = n,
            None => break,
        }
    }
    Ok(())
}

// ----- the XML pass: every value the dynamics read, checked, with its position -----

/// A place in the text: a byte offset, located by [`Source::line_column`] only when a
/// diagnostic names it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Pos {
    /// A byte offset.
    At(usize),
    /// A line and column found already (by the XML parser, for its error).
    Known(u64, u64),
    /// No place (a command-line option).
    None,
}

impl Pos {
    const NONE: Pos = Pos::None;
}

/// An `<origin>`: translation and roll, pitch, yaw.
#[derive(Clone, Copy, Debug, Default)]
struct Origin {
    xyz: [f64; 3],
    rpy: [f64; 3],
}

#[derive(Clone, Debug)]
struct ScanInertial {
    origin: Origin,
    mass: f64,
    /// `ixx, ixy, ixz, iyy, iyz, izz`.
    inertia: [f64; 6],
    /// Where `<inertial>` is.
    pos: Pos,
    /// Where the mass's `value` is.
    mass_pos: Pos,
}

#[derive(Debug)]
struct ScanLink {
    name: String,
    pos: Pos,
    inertial: Option<ScanInertial>,
}

#[derive(Debug)]
struct Mimic {
    joint: String,
    multiplier: f64,
    offset: f64,
}

#[derive(Debug)]
struct ScanJoint {
    name: String,
    pos: Pos,
    kind: Kind,
    parent: String,
    child: String,
    origin: Origin,
    /// The axis as written, and where `<axis>` is; `None` without `<axis>`.
    axis: Option<([f64; 3], Pos)>,
    mimic: Option<Mimic>,
    /// `<dynamics damping="…" friction="…"/>` (each 0 where not given) and where it is.
    dynamics: Option<([f64; 2], Pos)>,
}

/// What the XML pass found, in file order.
#[derive(Debug)]
struct Scan {
    /// `<robot name>`, if given.
    name: Option<String>,
    links: Vec<ScanLink>,
    joints: Vec<ScanJoint>,
    /// The file's `<dynsym tip="…">`.
    tip: Option<(String, Pos)>,
    /// The file's `<dynsym><lock joint="…" value="…"/>` entries.
    locks: Vec<(String, f64, Pos)>,
    /// Where `<robot>` is.
    robot: Pos,
}

/// The six inertia attributes, in URDF's order.
const INERTIA_KEYS: [&str; 6] = ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"];

struct Scanner<'a, 'input> {
    src: &'a Source<'a>,
    /// The document's nodes live as long as `'input`.
    input: std::marker::PhantomData<&'input str>,
    /// Whether `quat_xyzw` is read (`<robot version>` 1.1 or later).
    quaternions: bool,
    /// Whether `<dynamics damping friction>` is read ([`LoadOptions::joint_friction`]).
    friction: bool,
}

impl<'a, 'input> Scanner<'a, 'input> {
    fn pos(&self, at: usize) -> Pos {
        Pos::At(at)
    }

    fn node_pos(&self, node: roxmltree::Node<'_, '_>) -> Pos {
        self.pos(node.range().start)
    }

    fn err(&self, pos: Pos, message: String, help: Option<String>) -> Error {
        self.src.invalid(pos, message, help)
    }

    /// The element children of `node` named `name`, refusing more than one.
    fn single(
        &self,
        node: roxmltree::Node<'a, 'input>,
        name: &str,
        owner: &str,
    ) -> Result<Option<roxmltree::Node<'a, 'input>>, Error> {
        let mut found = node.children().filter(|c| c.has_tag_name(name));
        let first = found.next();
        if let Some(second) = found.next() {
            return Err(self.err(
                self.node_pos(second),
                format!("{owner} has more than one <{name}>"),
                Some(format!("keep one <{name}> element")),
            ));
        }
        Ok(first)
    }

    /// A required attribute's text.
    fn required(
        &self,
        node: roxmltree::Node<'a, 'input>,
        attr: &str,
        owner: &str,
    ) -> Result<&'a str, Error> {
        node.attribute(attr).ok_or_else(|| {
            self.err(
                self.node_pos(node),
                format!(
                    "{owner}: <{}> has no `{attr}` attribute",
                    node.tag_name().name()
                ),
                Some(format!("add {attr}=\"…\"")),
            )
        })
    }

    /// An attribute, if present, as `N` finite numbers separated by spaces, each at most
    /// `bound` in magnitude.
    fn numbers<const N: usize>(
        &self,
        node: roxmltree::Node<'a, 'input>,
        attr: &str,
        owner: &str,
        bound: f64,
    ) -> Result<Option<[f64; N]>, Error> {
        let Some(a) = node.attribute_node(attr) else {
            return Ok(None);
        };
        let text = a.value();
        let pos = self.pos(a.range_value().start);
        let what = format!("{owner}: <{}> {attr}=\"{text}\"", node.tag_name().name());
        let expected = if N == 1 {
            "one number".to_owned()
        } else {
            format!("{N} numbers separated by spaces")
        };
        let mut values = [0.0; N];
        let mut got = 0;
        for token in text.split_whitespace() {
            match token.parse::<f64>() {
                // A direction (unbounded: it is scaled before use) may have tiny entries.
                Ok(v) if bound < f64::MAX && v != 0.0 && v.abs() < MIN_MAGNITUDE => {
                    return Err(self.err(
                        pos,
                        format!("{what}: `{token}` is below {MIN_MAGNITUDE:e} in magnitude"),
                        Some("write 0 for a quantity that is not there".into()),
                    ));
                }
                Ok(v) if v.is_finite() && v.abs() <= bound => {
                    if got < N {
                        values[got] = v;
                    }
                    got += 1;
                }
                Ok(v) if v.is_finite() => {
                    return Err(self.err(
                        pos,
                        format!("{what}: `{token}` exceeds {bound:e} in magnitude"),
                        Some(format!(
                            "write a number between {:e} and {bound:e} (SI units)",
                            -bound
                        )),
                    ));
                }
                Ok(_) => {
                    return Err(self.err(
                        pos,
                        format!("{what}: `{token}` is not a finite number"),
                        Some(format!("write {expected}")),
                    ));
                }
                Err(_) => {
                    return Err(self.err(
                        pos,
                        format!("{what}: `{token}` is not a number"),
                        Some(format!("write {expected}, for example 0.1 or -2.5e-3")),
                    ));
                }
            }
        }
        if got != N {
            return Err(self.err(
                pos,
                format!(
                    "{what} has {got} number{}; it needs {N}",
                    if got == 1 { "" } else { "s" }
                ),
                Some(format!("write {expected}")),
            ));
        }
        Ok(Some(values))
    }

    /// An `<origin>`'s `xyz` and `rpy` (or URDF 1.1's `quat_xyzw`); identity without one.
    fn origin(&self, node: roxmltree::Node<'a, 'input>, owner: &str) -> Result<Origin, Error> {
        let mut out = Origin::default();
        if let Some(origin) = self.single(node, "origin", owner)? {
            if let Some(xyz) = self.numbers::<3>(origin, "xyz", owner, MAX_LENGTH)? {
                out.xyz = xyz;
            }
            if let Some(rpy) = self.numbers::<3>(origin, "rpy", owner, MAX_ANGLE)? {
                out.rpy = rpy;
            }
            if self.quaternions
                && let Some(q) = self.numbers::<4>(origin, "quat_xyzw", owner, MAX_MAGNITUDE)?
            {
                let pos = self.node_pos(origin);
                if origin.attribute("rpy").is_some() {
                    return Err(self.err(
                        pos,
                        format!("{owner}: <origin> gives both rpy and quat_xyzw"),
                        Some("keep one of them".into()),
                    ));
                }
                out.rpy = quaternion_rpy(q).ok_or_else(|| {
                    self.err(
                        pos,
                        format!(
                            "{owner}: <origin> quat_xyzw is zero (or too small to be a rotation)"
                        ),
                        Some("write a unit quaternion x y z w, for example 0 0 0 1".into()),
                    )
                })?;
            }
        }
        Ok(out)
    }

    fn link(&self, node: roxmltree::Node<'a, 'input>) -> Result<ScanLink, Error> {
        let pos = self.node_pos(node);
        let name = self.required(node, "name", "a <link>")?.to_owned();
        let owner = format!("link `{name}`");
        let Some(inertial) = self.single(node, "inertial", &owner)? else {
            return Ok(ScanLink {
                name,
                pos,
                inertial: None,
            });
        };
        let origin = self.origin(inertial, &owner)?;
        let Some(mass) = self.single(inertial, "mass", &owner)? else {
            return Err(self.err(
                self.node_pos(inertial),
                format!("{owner}: <inertial> has no <mass>"),
                Some("add <mass value=\"…\"/> in kilograms, or remove <inertial> for a massless link".into()),
            ));
        };
        self.required(mass, "value", &owner)?;
        let mass_pos = mass
            .attribute_node("value")
            .map_or(pos, |a| self.pos(a.range_value().start));
        let [mass] = self
            .numbers::<1>(mass, "value", &owner, MAX_MAGNITUDE)?
            .unwrap_or_default();
        let Some(inertia) = self.single(inertial, "inertia", &owner)? else {
            return Err(self.err(
                self.node_pos(inertial),
                format!("{owner}: <inertial> has no <inertia>"),
                Some("add <inertia ixx=\"…\" ixy=\"…\" ixz=\"…\" iyy=\"…\" iyz=\"…\" izz=\"…\"/> (all six)".into()),
            ));
        };
        let mut entries = [0.0; 6];
        for (key, entry) in INERTIA_KEYS.iter().zip(&mut entries) {
            self.required(inertia, key, &owner)?;
            [*entry] = self
                .numbers::<1>(inertia, key, &owner, MAX_MAGNITUDE)?
                .unwrap_or_default();
        }
        Ok(ScanLink {
            name,
            pos,
            inertial: Some(ScanInertial {
                origin,
                mass,
                inertia: entries,
                pos: self.node_pos(inertial),
                mass_pos,
            }),
        })
    }

    fn joint(&self, node: roxmltree::Node<'a, 'input>) -> Result<ScanJoint, Error> {
        let pos = self.node_pos(node);
        let name = self.required(node, "name", "a <joint>")?.to_owned();
        let owner = format!("joint `{name}`");
        let kind = match self.required(node, "type", &owner)? {
            "revolute" => Kind::Revolute,
            "continuous" => Kind::Continuous,
            "prismatic" => Kind::Prismatic,
            "fixed" => Kind::Fixed,
            kind @ ("floating" | "planar" | "spherical") => {
                return Err(self.err(
                    pos,
                    format!("{owner}: joint type `{kind}` has more than one degree of freedom, which dynsym does not support"),
                    Some("dynsym derives chains of revolute, continuous and prismatic joints; model it as one-degree-of-freedom joints with massless links in between".into()),
                ));
            }
            kind => {
                return Err(self.err(
                    pos,
                    format!("{owner}: unknown joint type `{kind}`"),
                    Some("URDF joint types are revolute, continuous, prismatic, fixed, floating and planar".into()),
                ));
            }
        };
        let origin = self.origin(node, &owner)?;
        let mut ends = Vec::with_capacity(2);
        for end in ["parent", "child"] {
            let Some(e) = self.single(node, end, &owner)? else {
                return Err(self.err(
                    pos,
                    format!("{owner} has no <{end}>"),
                    Some(format!("add <{end} link=\"…\"/>")),
                ));
            };
            ends.push(self.required(e, "link", &owner)?.to_owned());
        }
        let child = ends.pop().unwrap_or_default();
        let parent = ends.pop().unwrap_or_default();
        let axis = match self.single(node, "axis", &owner)? {
            Some(axis) => {
                self.required(axis, "xyz", &owner)?;
                // Any finite direction: it is normalised.
                let xyz = self
                    .numbers::<3>(axis, "xyz", &owner, f64::MAX)?
                    .unwrap_or_default();
                let at = axis
                    .attribute_node("xyz")
                    .map_or(self.node_pos(axis), |a| self.pos(a.range_value().start));
                Some((xyz, at))
            }
            None => None,
        };
        let mimic = match self.single(node, "mimic", &owner)? {
            Some(m) => Some(Mimic {
                joint: self.required(m, "joint", &owner)?.to_owned(),
                multiplier: self
                    .numbers::<1>(m, "multiplier", &owner, MAX_MAGNITUDE)?
                    .map_or(1.0, |[v]| v),
                offset: self
                    .numbers::<1>(m, "offset", &owner, MAX_MAGNITUDE)?
                    .map_or(0.0, |[v]| v),
            }),
            None => None,
        };
        let dynamics = match node.children().find(|c| c.has_tag_name("dynamics")) {
            // Not asked for: only noted, never read, so that it cannot fail a load.
            Some(d) if !self.friction => Some(([0.0; 2], self.node_pos(d))),
            Some(_) => {
                let d = self
                    .single(node, "dynamics", &owner)?
                    .expect("a <dynamics> child");
                let value = |key: &str| -> Result<f64, Error> {
                    let v = self
                        .numbers::<1>(d, key, &owner, MAX_MAGNITUDE)?
                        .map_or(0.0, |[v]| v);
                    if v < 0.0 {
                        let at = d
                            .attribute_node(key)
                            .map_or(self.node_pos(d), |a| self.pos(a.range_value().start));
                        return Err(self.err(
                            at,
                            format!("{owner}: <dynamics {key}> is negative ({v})"),
                            Some(format!(
                                "`{key}` is a friction coefficient, zero or positive"
                            )),
                        ));
                    }
                    Ok(v)
                };
                Some(([value("damping")?, value("friction")?], self.node_pos(d)))
            }
            None => None,
        };
        Ok(ScanJoint {
            name,
            pos,
            kind,
            parent,
            child,
            origin,
            axis,
            mimic,
            dynamics,
        })
    }
}

/// Roll, pitch, yaw of the quaternion `x y z w` (normalised), as urdfdom computes them;
/// `None` for a quaternion of length zero.
fn quaternion_rpy(q: [f64; 4]) -> Option<[f64; 3]> {
    let scale = q.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if scale < f64::MIN_POSITIVE {
        return None;
    }
    let q = q.map(|v| v / scale);
    let norm = q.iter().map(|v| v * v).sum::<f64>().sqrt();
    let [x, y, z, w] = q.map(|v| v / norm);
    let sin_pitch = -2.0 * (x * z - w * y);
    Some(if sin_pitch <= -0.99999 {
        [0.0, -std::f64::consts::FRAC_PI_2, 2.0 * x.atan2(-y)]
    } else if sin_pitch >= 0.99999 {
        [0.0, std::f64::consts::FRAC_PI_2, 2.0 * (-x).atan2(y)]
    } else {
        let (sqx, sqy, sqz, sqw) = (x * x, y * y, z * z, w * w);
        [
            (2.0 * (y * z + w * x)).atan2(sqw - sqx - sqy + sqz),
            sin_pitch.asin(),
            (2.0 * (x * y + w * z)).atan2(sqw + sqx - sqy - sqz),
        ]
    })
}

/// `<robot version="MAJOR.MINOR">`: whether it is 1.1 or later (a missing or malformed value
/// is 1.0, as in urdfdom).
fn reads_quaternions(robot: roxmltree::Node<'_, '_>) -> bool {
    robot
        .attribute("version")
        .and_then(|v| {
            let (major, minor) = v.trim().split_once('.')?;
            Some((major.parse::<u32>().ok()?, minor.parse::<u32>().ok()?))
        })
        .is_some_and(|v| v >= (1, 1))
}

impl Scan {
    fn new(src: &Source<'_>, friction: bool) -> Result<Scan, Error> {
        let doc = roxmltree::Document::parse(src.text).map_err(|e| {
            let p = e.pos();
            let message = e.to_string();
            let message = match message.rfind(" at ") {
                Some(i) => message[..i].to_owned(),
                None => message,
            };
            src.invalid(
                Pos::Known(u64::from(p.row), u64::from(p.col)),
                format!("not well-formed XML: {message}"),
                Some("a URDF is an XML document with one <robot> element".into()),
            )
        })?;
        let robot = doc.root_element();
        let s = Scanner {
            src,
            input: std::marker::PhantomData,
            quaternions: reads_quaternions(robot),
            friction,
        };
        if !robot.has_tag_name("robot") {
            return Err(s.err(
                s.node_pos(robot),
                format!(
                    "the document's element is <{}>; a URDF's is <robot>",
                    robot.tag_name().name()
                ),
                None,
            ));
        }
        let mut scan = Scan {
            name: robot.attribute("name").map(str::to_owned),
            links: Vec::new(),
            joints: Vec::new(),
            tip: None,
            locks: Vec::new(),
            robot: s.node_pos(robot),
        };
        let mut link_places: HashMap<String, Pos> = HashMap::new();
        let mut joint_places: HashMap<String, Pos> = HashMap::new();
        let mut lock_places: HashMap<String, Pos> = HashMap::new();
        let mut dynsym_seen = false;
        for node in robot.children().filter(|n| n.is_element()) {
            match node.tag_name().name() {
                "link" => {
                    let link = s.link(node)?;
                    if let Some(&prev) = link_places.get(&link.name) {
                        return Err(s.err(
                            link.pos,
                            format!(
                                "a second link named `{}` (the first is at line {})",
                                link.name,
                                src.line(prev)
                            ),
                            Some("give every link a unique name".into()),
                        ));
                    }
                    link_places.insert(link.name.clone(), link.pos);
                    scan.links.push(link);
                }
                "joint" => {
                    let joint = s.joint(node)?;
                    if let Some(&prev) = joint_places.get(&joint.name) {
                        return Err(s.err(
                            joint.pos,
                            format!(
                                "a second joint named `{}` (the first is at line {})",
                                joint.name,
                                src.line(prev)
                            ),
                            Some("give every joint a unique name".into()),
                        ));
                    }
                    joint_places.insert(joint.name.clone(), joint.pos);
                    scan.joints.push(joint);
                }
                "dynsym" => {
                    if dynsym_seen {
                        return Err(s.err(
                            s.node_pos(node),
                            "more than one <dynsym> element".into(),
                            Some("keep one <dynsym> element".into()),
                        ));
                    }
                    dynsym_seen = true;
                    if let Some(a) = node.attribute_node("tip") {
                        scan.tip = Some((a.value().to_owned(), s.pos(a.range_value().start)));
                    }
                    for lock in node.children().filter(|n| n.is_element()) {
                        if !lock.has_tag_name("lock") {
                            return Err(s.err(
                                s.node_pos(lock),
                                format!(
                                    "<dynsym> holds an unknown element <{}>",
                                    lock.tag_name().name()
                                ),
                                Some("<dynsym tip=\"LINK\"> may hold <lock joint=\"NAME\" value=\"NUMBER\"/> elements".into()),
                            ));
                        }
                        let joint = s.required(lock, "joint", "<dynsym>")?.to_owned();
                        s.required(lock, "value", "<dynsym>")?;
                        let [value] = s
                            .numbers::<1>(
                                lock,
                                "value",
                                &format!("<dynsym> lock of `{joint}`"),
                                MAX_LOCK_VALUE,
                            )?
                            .unwrap_or_default();
                        let pos = s.node_pos(lock);
                        if let Some(&first) = lock_places.get(&joint) {
                            return Err(s.err(
                                pos,
                                format!(
                                    "<dynsym> locks joint `{joint}` twice (the first at line {})",
                                    src.line(first)
                                ),
                                Some("keep one <lock> per joint".into()),
                            ));
                        }
                        lock_places.insert(joint.clone(), pos);
                        scan.locks.push((joint, value, pos));
                    }
                }
                _ => {}
            }
        }
        Ok(scan)
    }
}

// ----- rigid transforms -----

fn rot_x(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

fn rot_y(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

fn rot_z(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// `R = Rz(yaw) Ry(pitch) Rx(roll)`.
fn rpy_matrix(rpy: [f64; 3]) -> Matrix3<f64> {
    rot_z(rpy[2]) * rot_y(rpy[1]) * rot_x(rpy[0])
}

/// Roll, pitch, yaw of a rotation matrix (`R = Rz(yaw) Ry(pitch) Rx(roll)`); at pitch ±π/2,
/// yaw is 0.
fn matrix_rpy(r: &Matrix3<f64>) -> [f64; 3] {
    let cp = (r[(0, 0)] * r[(0, 0)] + r[(1, 0)] * r[(1, 0)]).sqrt();
    let pitch = (-r[(2, 0)]).atan2(cp);
    if cp > 1e-12 {
        [
            r[(2, 1)].atan2(r[(2, 2)]),
            pitch,
            r[(1, 0)].atan2(r[(0, 0)]),
        ]
    } else {
        [(-r[(1, 2)]).atan2(r[(1, 1)]), pitch, 0.0]
    }
}

/// Rotation by `angle` about the unit vector `axis` (Rodrigues).
fn axis_angle(axis: [f64; 3], angle: f64) -> Matrix3<f64> {
    let k = Vector3::from(axis);
    let kx = k.cross_matrix();
    let (s, c) = angle.sin_cos();
    Matrix3::identity() + kx * s + kx * kx * (1.0 - c)
}

/// A rigid transform `x_parent = R x_child + p`. `rpy` is kept exactly as written where it is
/// known (a URDF origin, or a composition in which one rotation is the identity).
#[derive(Clone, Debug)]
struct Pose {
    xyz: [f64; 3],
    rpy: Option<[f64; 3]>,
    rot: Matrix3<f64>,
    /// Whether `rot` is exactly the identity.
    no_rotation: bool,
}

impl Pose {
    fn identity() -> Pose {
        Pose {
            xyz: [0.0; 3],
            rpy: Some([0.0; 3]),
            rot: Matrix3::identity(),
            no_rotation: true,
        }
    }

    fn origin(o: &Origin) -> Pose {
        let rpy = o.rpy;
        let no_rotation = rpy == [0.0; 3];
        Pose {
            xyz: o.xyz,
            rpy: Some(rpy),
            rot: if no_rotation {
                Matrix3::identity()
            } else {
                rpy_matrix(rpy)
            },
            no_rotation,
        }
    }

    fn rotation(rot: Matrix3<f64>) -> Pose {
        Pose {
            xyz: [0.0; 3],
            rpy: None,
            rot,
            no_rotation: false,
        }
    }

    fn translation(xyz: [f64; 3]) -> Pose {
        Pose {
            xyz,
            ..Pose::identity()
        }
    }

    /// `self · v` for a point `v`; exact where `self` does not rotate.
    fn apply(&self, v: [f64; 3]) -> [f64; 3] {
        if v == [0.0; 3] {
            return self.xyz;
        }
        let w = if self.no_rotation {
            v
        } else {
            (self.rot * Vector3::from(v)).into()
        };
        if self.xyz == [0.0; 3] {
            return w;
        }
        [self.xyz[0] + w[0], self.xyz[1] + w[1], self.xyz[2] + w[2]]
    }

    /// `self · other`.
    fn then(&self, other: &Pose) -> Pose {
        let xyz = self.apply(other.xyz);
        let (rot, rpy, no_rotation) = if self.no_rotation {
            (other.rot, other.rpy, other.no_rotation)
        } else if other.no_rotation {
            (self.rot, self.rpy, false)
        } else {
            (self.rot * other.rot, None, false)
        };
        Pose {
            xyz,
            rpy,
            rot,
            no_rotation,
        }
    }

    fn rpy(&self) -> [f64; 3] {
        self.rpy.unwrap_or_else(|| matrix_rpy(&self.rot))
    }
}

// ----- building the chain -----

/// One URDF link's inertial data, in the link frame.
#[derive(Clone, Debug)]
struct Inertial {
    mass: f64,
    /// Centre of mass.
    com: [f64; 3],
    /// The inertial origin's rotation (tensor axes to link axes).
    frame: Pose,
    /// The tensor about the centre of mass, in the inertial frame.
    tensor: Matrix3<f64>,
}

/// One body's share of a merged link: mass, com and tensor in the body frame.
#[derive(Clone, Debug)]
struct Part {
    /// The URDF link it comes from.
    link: usize,
    mass: f64,
    com: [f64; 3],
    tensor: Matrix3<f64>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
}

impl Kind {
    fn movable(self) -> bool {
        self != Kind::Fixed
    }

    fn name(self) -> &'static str {
        match self {
            Kind::Revolute => "revolute",
            Kind::Continuous => "continuous",
            Kind::Prismatic => "prismatic",
            Kind::Fixed => "fixed",
        }
    }
}

struct JointData<'r> {
    urdf: &'r ScanJoint,
    kind: Kind,
    parent: usize,
    child: usize,
    origin: Pose,
    /// The unit axis.
    axis: [f64; 3],
}

struct Builder<'a> {
    src: &'a Source<'a>,
    scan: &'a Scan,
    options: &'a LoadOptions,
}

/// Removes a negative zero, which would print as `-0.0`.
fn clean(x: f64) -> f64 {
    if x == 0.0 { 0.0 } else { x }
}

fn number(x: f64) -> Quantity {
    Quantity::Number(clean(x))
}

fn vector(v: [f64; 3]) -> [Quantity; 3] {
    v.map(number)
}

fn list(names: &[&str]) -> String {
    super::error::name_list(names)
}

/// How a tensor breaks physical consistency beyond [`INERTIA_TOLERANCE`].
struct Flaw {
    /// What is wrong, for a message.
    what: String,
    /// By how much, relative to the largest principal moment.
    excess: f64,
}

/// Whether a symmetric tensor of a body of mass `mass` is positive semi-definite and obeys the
/// triangle inequality, to within [`INERTIA_TOLERANCE`] of its largest principal moment, or of
/// `mass · (1 mm)²` for a (nearly) point mass, whose tensor is rounding noise (`-5.4e-20`).
fn flaw(tensor: &Matrix3<f64>, mass: f64) -> Option<Flaw> {
    let eig = nalgebra::SymmetricEigen::new(*tensor).eigenvalues;
    let mut p = [eig[0], eig[1], eig[2]];
    p.sort_by(f64::total_cmp);
    let scale = p[2].abs().max(mass.abs() * 1e-6).max(f64::MIN_POSITIVE);
    let moments = format!("{:.6e}, {:.6e}, {:.6e}", p[0], p[1], p[2]);
    if p[0] < -INERTIA_TOLERANCE * scale {
        return Some(Flaw {
            what: format!(
                "the inertia tensor is not positive semi-definite (principal moments {moments})"
            ),
            excess: -p[0] / scale,
        });
    }
    let excess = (p[2] - (p[0] + p[1])) / scale;
    (excess > INERTIA_TOLERANCE).then(|| Flaw {
        what: format!(
            "the principal moments {moments} break the triangle inequality (the largest exceeds the sum of the others by {:.1e} of itself), which no rigid body can",
            excess
        ),
        excess,
    })
}

impl Builder<'_> {
    fn err(&self, pos: Pos, message: String, help: Option<String>) -> Error {
        self.src.invalid(pos, message, help)
    }

    fn build(&self) -> Result<Import, Error> {
        let scan = self.scan;
        let mut notes = Vec::new();
        let mut warnings = Vec::new();
        let name = scan.name.as_deref().unwrap_or("").trim().to_owned();
        if scan.links.is_empty() {
            return Err(self.err(
                scan.robot,
                format!(
                    "the <robot> element{} holds no links: the file describes no robot",
                    if name.is_empty() { " has no name and" } else { "" }
                ),
                Some("a robot needs links connected by joints (a file generated by xacro may have lost them: run xacro again)".into()),
            ));
        }
        if name.is_empty() {
            return Err(self.err(
                scan.robot,
                "the <robot> element has no name".into(),
                Some("add name=\"…\" to <robot>".into()),
            ));
        }
        let link_index: HashMap<&str, usize> = scan
            .links
            .iter()
            .enumerate()
            .map(|(i, l)| (l.name.as_str(), i))
            .collect();
        let link_names: Vec<&str> = scan.links.iter().map(|l| l.name.as_str()).collect();
        let link_pos = |l: usize| scan.links[l].pos;

        // Inertial data (checked below, on the bodies that move).
        let mut inertials: Vec<Option<Inertial>> = Vec::with_capacity(scan.links.len());
        for link in &scan.links {
            let Some(i) = &link.inertial else {
                notes.push(format!(
                    "link `{}` has no <inertial>: it is massless",
                    link.name
                ));
                inertials.push(None);
                continue;
            };
            let t = &i.inertia;
            let origin = Pose::origin(&i.origin);
            inertials.push(Some(Inertial {
                mass: i.mass,
                com: origin.xyz,
                frame: Pose {
                    xyz: [0.0; 3],
                    ..origin
                },
                tensor: Matrix3::new(t[0], t[1], t[2], t[1], t[3], t[4], t[2], t[4], t[5]),
            }));
        }

        // Joints.
        let mut joints: Vec<JointData<'_>> = Vec::with_capacity(scan.joints.len());
        let mut parent_joint: Vec<Option<usize>> = vec![None; scan.links.len()];
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); scan.links.len()];
        for (ji, j) in scan.joints.iter().enumerate() {
            let pos = j.pos;
            let end = |link: &str, role: &str| -> Result<usize, Error> {
                link_index.get(link).copied().ok_or_else(|| {
                    self.err(
                        pos,
                        format!(
                            "joint `{}` names {role} link `{link}`, which is not defined",
                            j.name
                        ),
                        Some("define the link with <link name=\"…\">, or correct the name".into()),
                    )
                })
            };
            let parent = end(&j.parent, "the parent")?;
            let child = end(&j.child, "the child")?;
            if parent == child {
                return Err(self.err(
                    pos,
                    format!("joint `{}` connects link `{}` to itself", j.name, j.parent),
                    Some("a joint's parent and child are different links".into()),
                ));
            }
            if let Some(other) = parent_joint[child] {
                return Err(self.err(
                    pos,
                    format!(
                        "link `{}` is the child of two joints, `{}` and `{}`: the links form a loop",
                        j.child, scan.joints[other].name, j.name
                    ),
                    Some("a URDF is a tree: every link but the root has exactly one parent joint; closed chains are not supported".into()),
                ));
            }
            parent_joint[child] = Some(ji);
            children[parent].push(ji);
            let kind = j.kind;
            let mut axis = j.axis.map_or([1.0, 0.0, 0.0], |(a, _)| a);
            if kind.movable() {
                let axis_pos = j.axis.map_or(pos, |(_, p)| p);
                if j.axis.is_none() {
                    notes.push(format!(
                        "joint `{}` has no <axis>: URDF's default, the x axis (1 0 0)",
                        j.name
                    ));
                }
                // Scaled by the largest component first: no square overflows or underflows.
                let scale = axis.iter().fold(0.0f64, |m, a| m.max(a.abs()));
                if scale < f64::MIN_POSITIVE {
                    return Err(self.err(
                        axis_pos,
                        format!(
                            "joint `{}`: the axis has length zero{}",
                            j.name,
                            if scale > 0.0 {
                                " (its components are too small to give a direction)"
                            } else {
                                ""
                            }
                        ),
                        Some("give the joint's direction of motion, for example <axis xyz=\"0 0 1\"/>".into()),
                    ));
                }
                let scaled = axis.map(|a| a / scale);
                let norm = scaled.iter().map(|a| a * a).sum::<f64>().sqrt();
                let len = scale * norm;
                if len != 1.0 {
                    if !(len - 1.0).abs().le(&super::yaml::AXIS_TOLERANCE) {
                        notes.push(format!(
                            "joint `{}`: the axis ({} {} {}) has length {len:e}; it is normalised to unit length",
                            j.name, axis[0], axis[1], axis[2]
                        ));
                    }
                    axis = scaled.map(|a| a / norm);
                }
            }
            joints.push(JointData {
                urdf: j,
                kind,
                parent,
                child,
                origin: Pose::origin(&j.origin),
                axis,
            });
        }

        // The root.
        let roots: Vec<usize> = (0..scan.links.len())
            .filter(|&l| parent_joint[l].is_none())
            .collect();
        if roots.is_empty() {
            return Err(self.err(
                scan.robot,
                format!(
                    "every link is some joint's child, so the links form a loop: {}",
                    list(&link_names)
                ),
                Some("a URDF is a tree with one root link; closed chains are not supported".into()),
            ));
        }
        if roots.len() > 1 {
            let names: Vec<&str> = roots.iter().map(|&l| link_names[l]).collect();
            return Err(self.err(
                link_pos(roots[1]),
                format!("the URDF has several root links (links that are no joint's child): {}", list(&names)),
                Some("connect them into one tree with joints (a fixed joint attaches a link rigidly), or remove the extra ones".into()),
            ));
        }
        let root = roots[0];
        // Reachability: a link that has a parent but is not reached from the root is on a loop.
        let mut depth_first = vec![root];
        let mut reached = vec![false; scan.links.len()];
        reached[root] = true;
        let mut order = Vec::new();
        while let Some(l) = depth_first.pop() {
            order.push(l);
            for &j in children[l].iter().rev() {
                let c = joints[j].child;
                reached[c] = true;
                depth_first.push(c);
            }
        }
        if let Some(lost) = (0..scan.links.len()).find(|&l| !reached[l]) {
            let on_loop: Vec<&str> = (0..scan.links.len())
                .filter(|&l| !reached[l])
                .map(|l| link_names[l])
                .collect();
            return Err(self.err(
                link_pos(lost),
                format!("the joints form a loop through links {}, not connected to the root `{}`", list(&on_loop), link_names[root]),
                Some("a URDF is a tree: follow the parent joints from any link and you reach the root; closed chains are not supported".into()),
            ));
        }
        if !joints.iter().any(|j| j.kind.movable()) {
            return Err(self.err(
                scan.robot,
                format!("`{name}` has no movable joint (its joints, if any, are all fixed): it is one rigid body"),
                Some("dynsym derives fixed-base serial chains with at least one revolute, continuous or prismatic joint; a free-flying body (a drone's base) is not such a chain".into()),
            ));
        }

        // Locks: the file's, then the command line's (which override them).
        let joint_index: HashMap<&str, usize> = joints
            .iter()
            .enumerate()
            .map(|(i, j)| (j.urdf.name.as_str(), i))
            .collect();
        let mut explicit: HashMap<usize, f64> = HashMap::new();
        let mut cli_seen: HashMap<&str, f64> = HashMap::new();
        for (joint, value) in &self.options.lock {
            if let Some(first) = cli_seen.insert(joint.as_str(), *value) {
                return Err(self.err(
                    Pos::NONE,
                    format!("--lock names joint `{joint}` twice (={first} and ={value})"),
                    Some(format!("give --lock {joint}=VALUE once")),
                ));
            }
        }
        let file_locks = scan
            .locks
            .iter()
            .map(|(n, v, p)| (n.as_str(), *v, *p, "<dynsym><lock>"));
        let cli_locks = self
            .options
            .lock
            .iter()
            .map(|(n, v)| (n.as_str(), *v, Pos::NONE, "--lock"));
        for (joint, value, pos, source) in file_locks.chain(cli_locks) {
            let Some(&j) = joint_index.get(joint) else {
                let movable: Vec<&str> = joints
                    .iter()
                    .filter(|j| j.kind.movable())
                    .map(|j| j.urdf.name.as_str())
                    .collect();
                return Err(self.err(
                    pos,
                    format!("{source} names joint `{joint}`, which `{name}` does not have"),
                    Some(format!("its movable joints are {}", list(&movable))),
                ));
            };
            if !joints[j].kind.movable() {
                return Err(self.err(
                    pos,
                    format!(
                        "{source}: joint `{joint}` is fixed; only movable joints can be locked"
                    ),
                    Some("remove the lock".into()),
                ));
            }
            if !value.is_finite() || value.abs() > MAX_LOCK_VALUE {
                return Err(self.err(
                    pos,
                    format!("{source}: the value of joint `{joint}` is {value:e}, beyond ±{MAX_LOCK_VALUE:e} (rad or m)"),
                    Some(format!("give a finite value between -{MAX_LOCK_VALUE:e} and {MAX_LOCK_VALUE:e}: an angle beyond that has lost all precision")),
                ));
            }
            explicit.insert(j, value);
        }
        // A joint is free (a coordinate wherever it is on the chain) unless it is locked or the
        // mimic of a locked joint.
        let free: Vec<bool> = joints
            .iter()
            .enumerate()
            .map(|(j, data)| {
                data.kind.movable()
                    && !explicit.contains_key(&j)
                    && !data.urdf.mimic.as_ref().is_some_and(|m| {
                        joint_index
                            .get(m.joint.as_str())
                            .is_some_and(|master| explicit.contains_key(master))
                    })
            })
            .collect();

        // Whether a link's subtree holds a free joint.
        let mut has_free = vec![false; scan.links.len()];
        for &l in order.iter().rev() {
            has_free[l] = children[l]
                .iter()
                .any(|&j| free[j] || has_free[joints[j].child]);
        }

        // The tip and the path to it.
        let requested = self
            .options
            .tip
            .as_ref()
            .map(|t| (t.clone(), Pos::NONE, "--tip"))
            .or_else(|| {
                scan.tip
                    .as_ref()
                    .map(|(t, p)| (t.clone(), *p, "<dynsym tip>"))
            });
        let tip = match requested {
            Some((t, pos, source)) => match link_index.get(t.as_str()) {
                Some(&l) => l,
                None => {
                    return Err(self.err(
                        pos,
                        format!("the tip `{t}` ({source}) is not a link of `{name}`"),
                        Some(
                            match leaves(root, &parent_joint, &children, &joints, &free, &link_names)
                                .as_slice()
                            {
                                [] => "the tip is a link name; no leaf link is past a movable joint that is not locked".to_owned(),
                                tips => format!(
                                    "the tip is a link name; the leaf links past a movable joint are {}",
                                    list(tips)
                                ),
                            },
                        ),
                    ));
                }
            },
            None => {
                let mut l = root;
                loop {
                    let next: Vec<usize> = children[l]
                        .iter()
                        .copied()
                        .filter(|&j| free[j] || has_free[joints[j].child])
                        .collect();
                    match next.len() {
                        0 => break l,
                        1 => l = joints[next[0]].child,
                        _ => {
                            let leaves =
                                leaves(l, &parent_joint, &children, &joints, &free, &link_names);
                            return Err(self.err(
                                link_pos(l),
                                format!(
                                    "the robot's tree branches at link `{}` into several chains of movable joints; its leaves past a movable joint are {}",
                                    link_names[l],
                                    list(&leaves)
                                ),
                                Some(format!(
                                    "choose the serial chain's last link with --tip (for example --tip {}); the joints off the chain are then locked at 0, or at --lock JOINT=VALUE",
                                    leaves[0]
                                )),
                            ));
                        }
                    }
                }
            }
        };
        let mut path = Vec::new();
        let mut l = tip;
        while let Some(j) = parent_joint[l] {
            path.push(j);
            l = joints[j].parent;
        }
        path.reverse();
        let chain: Vec<usize> = path.iter().copied().filter(|&j| free[j]).collect();
        if chain.is_empty() {
            return Err(self.err(
                link_pos(tip),
                format!(
                    "no movable joint between the root `{}` and the tip `{}` (none that is not locked): the chain has no coordinates",
                    link_names[root], link_names[tip]
                ),
                Some("choose a tip further from the root, past at least one revolute, continuous or prismatic joint that is not locked".into()),
            ));
        }
        let coordinate: HashMap<usize, usize> =
            chain.iter().enumerate().map(|(i, &j)| (j, i)).collect();
        for &j in &chain {
            if let Some(of) = &joints[j].urdf.mimic {
                return Err(self.err(
                    joints[j].urdf.pos,
                    format!(
                        "joint `{}` on the chain mimics joint `{}`: mimic joints are not supported yet",
                        joints[j].urdf.name, of.joint
                    ),
                    Some("choose a tip before it with --tip, lock it with --lock, or make it an independent joint by removing <mimic>".into()),
                ));
            }
        }

        // Locked values.
        let mut locked_value: HashMap<usize, f64> = HashMap::new();
        let mut locked = Vec::new();
        for (j, data) in joints.iter().enumerate() {
            if !data.kind.movable() || coordinate.contains_key(&j) {
                continue;
            }
            let value = match (explicit.get(&j), &data.urdf.mimic) {
                (Some(&v), _) => v,
                (None, None) => 0.0,
                (None, Some(m)) => {
                    let pos = data.urdf.pos;
                    let Some(&master) = joint_index.get(m.joint.as_str()) else {
                        // Off the chain, where it only places rigidly attached links: as
                        // Pinocchio does by default, the mimic is ignored.
                        warnings.push(self.src.diagnostic(
                            pos,
                            format!(
                                "joint `{}` mimics joint `{}`, which is not defined: the mimic is ignored, and the joint is locked at 0",
                                data.urdf.name, m.joint
                            ),
                            Some(format!("correct the name in <mimic joint=\"…\"/>, or give the joint's value with --lock {}=VALUE", data.urdf.name)),
                        ));
                        locked_value.insert(j, 0.0);
                        locked.push((data.urdf.name.clone(), 0.0));
                        continue;
                    };
                    if coordinate.contains_key(&master) {
                        return Err(self.err(
                            pos,
                            format!("joint `{}` mimics joint `{}` of the chain: mimic joints are not supported yet", data.urdf.name, m.joint),
                            Some(format!("choose a tip before the mimicked joint with --tip, lock it with --lock {}=VALUE, or remove <mimic>", m.joint)),
                        ));
                    }
                    if !joints[master].kind.movable() || joints[master].urdf.mimic.is_some() {
                        return Err(self.err(
                            pos,
                            format!("joint `{}` mimics joint `{}`, which is fixed or a mimic joint itself", data.urdf.name, m.joint),
                            Some(format!("give its value with --lock {}=VALUE", data.urdf.name)),
                        ));
                    }
                    let master_value = explicit.get(&master).copied().unwrap_or(0.0);
                    m.multiplier * master_value + m.offset
                }
            };
            locked_value.insert(j, value);
            locked.push((data.urdf.name.clone(), value));
        }

        // Bodies: 0 is the base, i + 1 the link of coordinate i.
        let n = chain.len();
        let mut parts: Vec<Vec<Part>> = vec![Vec::new(); n + 1];
        let mut merged: Vec<Vec<String>> = vec![Vec::new(); n + 1];
        let mut pre: Vec<Pose> = vec![Pose::identity(); n];
        // Every link but the chain's own becomes a fixed frame, at its pose in the body frame.
        let mut frames: Vec<(usize, FixedFrame)> = Vec::new();
        let chain_child = |body: usize| body.checked_sub(1).map(|i| joints[chain[i]].child);
        let mut stack = vec![(root, 0usize, Pose::identity())];
        while let Some((l, body, pose)) = stack.pop() {
            merged[body].push(link_names[l].to_owned());
            if chain_child(body) != Some(l) {
                frames.push((
                    l,
                    FixedFrame {
                        name: link_names[l].to_owned(),
                        link: body.checked_sub(1),
                        xyz: pose.xyz.map(clean),
                        rotation: std::array::from_fn(|r| {
                            std::array::from_fn(|c| clean(pose.rot[(r, c)]))
                        }),
                    },
                ));
            }
            if let Some(inertial) = &inertials[l] {
                parts[body].push(part(l, &pose, inertial));
            }
            for &j in children[l].iter().rev() {
                let data = &joints[j];
                let at = pose.then(&data.origin);
                if let Some(&i) = coordinate.get(&j) {
                    pre[i] = at;
                    stack.push((data.child, i + 1, Pose::identity()));
                } else {
                    let motion = match locked_value.get(&j) {
                        Some(&v) if v != 0.0 => match data.kind {
                            Kind::Prismatic => Pose::translation(data.axis.map(|a| a * v)),
                            _ => Pose::rotation(axis_angle(data.axis, v)),
                        },
                        _ => Pose::identity(),
                    };
                    stack.push((data.child, body, at.then(&motion)));
                }
            }
        }

        // The links, each checked: no negative mass, a physically consistent merged tensor.
        let mut links = Vec::with_capacity(n);
        let mut total = 0.0;
        for (i, &j) in chain.iter().enumerate() {
            let data = &joints[j];
            let body = &parts[i + 1];
            for p in body {
                if p.mass < 0.0 {
                    let at = scan.links[p.link]
                        .inertial
                        .as_ref()
                        .map_or(link_pos(p.link), |x| x.mass_pos);
                    return Err(self.err(
                        at,
                        format!(
                            "link `{}` has a negative mass ({})",
                            link_names[p.link], p.mass
                        ),
                        Some("a mass is zero or positive, in kilograms".into()),
                    ));
                }
            }
            let (mass, com, tensor) = combine(body);
            if let Some(f) = flaw(&tensor, mass) {
                // Located at the merged link whose own tensor is worst, else the body's link.
                let culprit = body
                    .iter()
                    .filter_map(|p| flaw(&p.tensor, p.mass).map(|f| (p.link, f.excess)))
                    .max_by(|a, b| a.1.total_cmp(&b.1))
                    .map_or(data.child, |(l, _)| l);
                let at = scan.links[culprit]
                    .inertial
                    .as_ref()
                    .map_or(link_pos(culprit), |x| x.pos);
                let names: Vec<&str> = body.iter().map(|p| link_names[p.link]).collect();
                let message = if names.len() > 1 {
                    format!(
                        "the body moved by joint `{}` (links {} merged; `{}` first in doubt): {}",
                        data.urdf.name,
                        list(&names),
                        link_names[culprit],
                        f.what
                    )
                } else {
                    format!("link `{}`: {}", link_names[culprit], f.what)
                };
                if self.options.lenient_inertia {
                    warnings.push(self.src.diagnostic(
                        at,
                        message,
                        Some("loaded anyway, as --lenient-inertia asks: no rigid body has this inertia, so the dynamics are not those of a real one".into()),
                    ));
                } else {
                    return Err(self.err(
                        at,
                        message,
                        Some("check the inertia values (kg m², about the centre of mass, ixy = −∫xy dm); to load a published file as it is, pass --lenient-inertia (the derive's `lenient_inertia`, LoadOptions::lenient_inertia), which makes this a warning".into()),
                    ));
                }
            }
            total += mass;
            let kind = match data.kind {
                Kind::Prismatic => JointKind::Prismatic,
                _ => JointKind::Revolute,
            };
            let t = |r: usize, c: usize| number(tensor[(r, c)]);
            links.push(Link {
                name: link_names[data.child].to_owned(),
                joint: Joint {
                    kind,
                    frame: JointFrame::Origin {
                        xyz: vector(pre[i].xyz),
                        rpy: vector(pre[i].rpy()),
                        axis: vector(data.axis),
                    },
                    offset: Quantity::zero(),
                    dynamics: match (&data.urdf.dynamics, self.options.joint_friction) {
                        (Some(([damping, friction], _)), true) => crate::robot::JointDynamics {
                            armature: None,
                            viscous: Some(number(*damping)),
                            coulomb: Some(number(*friction)),
                        },
                        _ => crate::robot::JointDynamics::default(),
                    },
                },
                mass: number(mass),
                com: vector(com),
                inertia: Inertia {
                    ixx: t(0, 0),
                    iyy: t(1, 1),
                    izz: t(2, 2),
                    ixy: t(0, 1),
                    ixz: t(0, 2),
                    iyz: t(1, 2),
                },
            });
        }
        if total <= 0.0 {
            return Err(self.err(
                scan.robot,
                format!(
                    "the chain from `{}` to `{}` has total mass {total}: it must be positive",
                    link_names[root], link_names[tip]
                ),
                Some("give the links after the first movable joint an <inertial> with a positive <mass>".into()),
            ));
        }
        let base_links = merged.remove(0);
        frames.sort_by_key(|(l, _)| *l);
        let frames = frames.into_iter().map(|(_, f)| f).collect();
        Ok(Import {
            robot: Robot {
                name,
                parameters: Vec::new(),
                gravity: [number(0.0), number(0.0), number(-GRAVITY)],
                links,
                frames,
            },
            root: link_names[root].to_owned(),
            tip: link_names[tip].to_owned(),
            joints: chain.iter().map(|&j| joints[j].urdf.name.clone()).collect(),
            joint_types: chain
                .iter()
                .map(|&j| joints[j].kind.name().to_owned())
                .collect(),
            dynamics_joints: chain
                .iter()
                .filter(|&&j| joints[j].urdf.dynamics.is_some())
                .map(|&j| joints[j].urdf.name.clone())
                .collect(),
            locked,
            merged,
            base_links,
            notes,
            warnings,
            angles: super::Angles::default(),
        })
    }
}

/// The leaf links below `from` whose path from the root passes at least one free joint
/// (movable and not locked), in file order: the tips a chain can end at. A leaf fixed to the
/// root (a base's inertia link, a sensor frame) would give a chain without a coordinate.
fn leaves<'n>(
    from: usize,
    parent_joint: &[Option<usize>],
    children: &[Vec<usize>],
    joints: &[JointData<'_>],
    free: &[bool],
    names: &[&'n str],
) -> Vec<&'n str> {
    let mut out = Vec::new();
    // Whether the path from the root to `from` already passes a free joint.
    let mut moved = false;
    let mut l = from;
    while let Some(j) = parent_joint[l] {
        moved |= free[j];
        l = joints[j].parent;
    }
    let mut stack = vec![(from, moved)];
    while let Some((l, moved)) = stack.pop() {
        if children[l].is_empty() && moved {
            out.push(names[l]);
        }
        for &j in children[l].iter().rev() {
            stack.push((joints[j].child, moved || free[j]));
        }
    }
    out
}

/// A link's inertial data placed in its body's frame by `pose`.
fn part(link: usize, pose: &Pose, inertial: &Inertial) -> Part {
    let com = pose.apply(inertial.com);
    let frame = pose.then(&inertial.frame);
    let tensor = if frame.no_rotation {
        inertial.tensor
    } else {
        frame.rot * inertial.tensor * frame.rot.transpose()
    };
    Part {
        link,
        mass: inertial.mass,
        com,
        tensor,
    }
}

/// The combined mass, centre of mass and tensor about it (parallel-axis theorem). A single
/// part is taken as it is, so an unmerged link keeps its numbers exactly.
fn combine(parts: &[Part]) -> (f64, [f64; 3], Matrix3<f64>) {
    let parts: Vec<&Part> = parts
        .iter()
        .filter(|p| p.mass != 0.0 || p.tensor != Matrix3::zeros())
        .collect();
    match parts.as_slice() {
        [] => (0.0, [0.0; 3], Matrix3::zeros()),
        [p] => (p.mass, p.com, symmetric(p.tensor)),
        _ => {
            let mass: f64 = parts.iter().map(|p| p.mass).sum();
            let com = if mass > 0.0 {
                let s = parts
                    .iter()
                    .fold(Vector3::zeros(), |s, p| s + Vector3::from(p.com) * p.mass);
                (s / mass).into()
            } else {
                [0.0; 3]
            };
            let c = Vector3::from(com);
            let tensor = parts.iter().fold(Matrix3::zeros(), |s, p| {
                let d = Vector3::from(p.com) - c;
                s + p.tensor + (Matrix3::identity() * d.dot(&d) - d * d.transpose()) * p.mass
            });
            (mass, com, symmetric(tensor))
        }
    }
}

/// The tensor with its lower triangle taken from the upper one.
fn symmetric(t: Matrix3<f64>) -> Matrix3<f64> {
    Matrix3::from_fn(|r, c| if r <= c { t[(r, c)] } else { t[(c, r)] })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rpy_round_trips_through_the_matrix() {
        for rpy in [
            [0.3, -0.2, 0.5],
            [-2.0, 1.2, 3.0],
            [0.0, std::f64::consts::FRAC_PI_2, 0.4],
            [0.7, -std::f64::consts::FRAC_PI_2, 0.0],
        ] {
            let r = rpy_matrix(rpy);
            let back = rpy_matrix(matrix_rpy(&r));
            assert!((r - back).abs().max() < 1e-14, "{rpy:?}");
        }
    }

    #[test]
    fn sniffs_urdf_content() {
        assert!(looks_like_urdf(
            "<?xml version=\"1.0\"?>\n<!-- c -->\n<robot name=\"x\">"
        ));
        assert!(looks_like_urdf("<robot>"));
        assert!(!looks_like_urdf("<robots>"));
        assert!(!looks_like_urdf("name: x\n"));
    }

    #[test]
    fn locating_is_linear_in_the_file() {
        // A chain of 10^4 moving bodies, each breaking the triangle inequality, loaded
        // leniently: 10^4 located warnings. Each position counted from the start of the file
        // made this quadratic (10^4 places · 1 MB on average); one index makes it the file once
        // plus at most a block per place.
        let n = 10_000;
        let mut text = String::from("<robot name=\"chain\">\n<link name=\"l0\"/>\n");
        for i in 1..=n {
            text.push_str(&format!(
                "<link name=\"l{i}\">\n  <inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"0.01\" iyz=\"0\" izz=\"0.01\"/></inertial>\n</link>\n<joint name=\"j{i}\" type=\"revolute\"><parent link=\"l{}\"/><child link=\"l{i}\"/></joint>\n",
                i - 1
            ));
        }
        text.push_str("</robot>\n");
        let scanned = || crate::robot::error::SCANNED.with(|s| s.get());
        // A load that reports nothing locates nothing.
        let fine = text.replace("ixx=\"1\"", "ixx=\"0.01\"");
        let before = scanned();
        assert_eq!(
            import(&fine, "chain.urdf", &LoadOptions::default())
                .unwrap()
                .robot
                .dof(),
            n
        );
        assert_eq!(scanned(), before);
        let lenient = LoadOptions {
            lenient_inertia: true,
            ..LoadOptions::default()
        };
        let before = scanned();
        let import = import(&text, "chain.urdf", &lenient).unwrap();
        let spent = scanned() - before;
        assert_eq!(import.warnings.len(), n);
        // Each warning at its link's <inertial>: line 4 + 4 (i - 1), column 3.
        for (i, w) in import.warnings.iter().enumerate() {
            assert_eq!((w.line, w.column), (4 + 4 * i as u64, 3), "{w}");
        }
        let bound = text.len() + crate::robot::error::BLOCK * n;
        assert!(
            spent <= bound as u64,
            "{spent} bytes looked at for a file of {} bytes",
            text.len()
        );
    }
}
