//! The URDF loader: a URDF robot tree in, the serial chain dynsym derives out.
//!
//! The file is read twice. A pass over the XML with `roxmltree` checks the raw text of every
//! attribute the dynamics depend on (joint origins and axes, inertial origins, masses,
//! inertias, mimic factors) and records where each link and joint sits, so that errors name the
//! line and column; `urdf-rs` then parses the robot, and its values are used. (urdf-rs alone
//! would read `xyz="0 0 abc 1"` as `[0, 0, 1]`.)
//!
//! From the tree to the chain (see `robots/README.md`):
//!
//! - The *root* is the one link that is no joint's child. It, and everything rigidly attached
//!   to it, is the immobile base and not part of the chain.
//! - The chain runs from the root to a *tip* link: [`LoadOptions::tip`], else the file's
//!   `<dynsym tip="…"/>`, else found: from the root, branches that hold only fixed joints are
//!   merged, and a tree whose movable joints form one path is taken whole; a tree whose movable
//!   joints branch is an error listing its leaves.
//! - Revolute, continuous and prismatic joints on the chain become the coordinates, in order.
//!   Fixed joints on the chain are composed into the next joint's origin.
//! - Every other movable joint is *locked*: at its [`LoadOptions::lock`] value, else the file's
//!   `<dynsym><lock joint="…" value="…"/></dynsym>`, else (a mimic joint of a locked joint)
//!   `multiplier · value + offset`, else 0. Its motion at that value is applied, and its subtree
//!   is merged like a fixed one.
//! - Each coordinate's link holds the merged inertia of everything rigidly attached to it: total
//!   mass, combined centre of mass, and the tensors rotated into the link frame (inertial rpy,
//!   fixed and locked joints) and combined about the combined centre of mass by the
//!   parallel-axis theorem.
//!
//! Defaults: a link without `<inertial>` is massless; a joint without `<axis>` turns about or
//! slides along x (URDF's default); an axis that is not of unit length is normalised (length
//! zero is an error); gravity is `(0, 0, −9.81)` in the root link's frame. Mimic joints on the
//! chain are not supported yet (an error).

use super::LoadOptions;
use super::error::{Diagnostic, Error};
use super::model::{Inertia, Joint, JointFrame, JointKind, Link, Quantity, Robot};
use super::yaml::INERTIA_TOLERANCE;
use nalgebra::{Matrix3, Vector3};
use std::collections::HashMap;

/// Standard gravity, along −z of the root link's frame.
pub const GRAVITY: f64 = 9.81;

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
    /// Every locked joint with its value, in file order.
    pub locked: Vec<(String, f64)>,
    /// For each coordinate, the URDF links merged into its link (its own first).
    pub merged: Vec<Vec<String>>,
    /// The links merged into the immobile base.
    pub base_links: Vec<String>,
    /// Defaults applied and quirks noticed (massless links, default axes, normalised axes).
    pub notes: Vec<String>,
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
    let scan = Scan::new(text, file)?;
    let parsed = urdf_rs::read_from_string(text).map_err(|e| {
        invalid(
            file,
            Pos::NONE,
            format!("the URDF parser refused the file: {e}"),
            Some("see http://wiki.ros.org/urdf/XML for the elements a URDF needs".into()),
        )
    })?;
    Builder {
        file,
        scan: &scan,
        options,
    }
    .build(&parsed)
}

fn invalid(file: &str, pos: Pos, message: String, help: Option<String>) -> Error {
    Error::Invalid(Box::new(Diagnostic {
        file: file.to_owned(),
        line: pos.line,
        column: pos.column,
        message,
        help,
    }))
}

// ----- the raw pass: positions, presence, and the text of every number -----

/// A 1-based line and column; 0 when unknown.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
struct Pos {
    line: u64,
    column: u64,
}

impl Pos {
    const NONE: Pos = Pos { line: 0, column: 0 };
}

#[derive(Debug)]
struct ScanLink {
    pos: Pos,
    /// Where `<inertial>` is, if the link has one.
    inertial: Option<Pos>,
    /// Where the mass's `value` is.
    mass: Pos,
}

#[derive(Debug)]
struct ScanJoint {
    pos: Pos,
    /// Where `<axis>` is, if the joint has one.
    axis: Option<Pos>,
}

/// What the raw pass found: positions by name (looked up, never iterated into output).
#[derive(Debug)]
struct Scan {
    links: HashMap<String, ScanLink>,
    joints: HashMap<String, ScanJoint>,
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
    file: &'a str,
    doc: &'a roxmltree::Document<'input>,
}

impl<'a, 'input> Scanner<'a, 'input> {
    fn pos(&self, at: usize) -> Pos {
        let p = self.doc.text_pos_at(at);
        Pos {
            line: u64::from(p.row),
            column: u64::from(p.col),
        }
    }

    fn node_pos(&self, node: roxmltree::Node<'_, '_>) -> Pos {
        self.pos(node.range().start)
    }

    fn err(&self, pos: Pos, message: String, help: Option<String>) -> Error {
        invalid(self.file, pos, message, help)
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

    /// Checks that an attribute, if present, is `n` finite numbers separated by spaces.
    fn numbers(
        &self,
        node: roxmltree::Node<'a, 'input>,
        attr: &str,
        n: usize,
        owner: &str,
    ) -> Result<Option<Vec<f64>>, Error> {
        let Some(a) = node.attribute_node(attr) else {
            return Ok(None);
        };
        let text = a.value();
        let pos = self.pos(a.range_value().start);
        let what = format!("{owner}: <{}> {attr}=\"{text}\"", node.tag_name().name());
        let expected = if n == 1 {
            "one number".to_owned()
        } else {
            format!("{n} numbers separated by spaces")
        };
        let mut values = Vec::with_capacity(n);
        for token in text.split_whitespace() {
            match token.parse::<f64>() {
                Ok(v) if v.is_finite() => values.push(v),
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
        if values.len() != n {
            let got = values.len();
            return Err(self.err(
                pos,
                format!(
                    "{what} has {got} number{}; it needs {n}",
                    if got == 1 { "" } else { "s" }
                ),
                Some(format!("write {expected}")),
            ));
        }
        Ok(Some(values))
    }

    /// Checks an `<origin>`'s `xyz`, `rpy` (or URDF 1.1's `quat_xyzw`).
    fn origin(&self, node: roxmltree::Node<'a, 'input>, owner: &str) -> Result<(), Error> {
        if let Some(origin) = self.single(node, "origin", owner)? {
            self.numbers(origin, "xyz", 3, owner)?;
            self.numbers(origin, "rpy", 3, owner)?;
            self.numbers(origin, "quat_xyzw", 4, owner)?;
        }
        Ok(())
    }

    fn link(&self, node: roxmltree::Node<'a, 'input>) -> Result<(String, ScanLink), Error> {
        let pos = self.node_pos(node);
        let name = self.required(node, "name", "a <link>")?.to_owned();
        let owner = format!("link `{name}`");
        let mut out = ScanLink {
            pos,
            inertial: None,
            mass: pos,
        };
        let Some(inertial) = self.single(node, "inertial", &owner)? else {
            return Ok((name, out));
        };
        out.inertial = Some(self.node_pos(inertial));
        self.origin(inertial, &owner)?;
        let Some(mass) = self.single(inertial, "mass", &owner)? else {
            return Err(self.err(
                self.node_pos(inertial),
                format!("{owner}: <inertial> has no <mass>"),
                Some("add <mass value=\"…\"/> in kilograms, or remove <inertial> for a massless link".into()),
            ));
        };
        self.required(mass, "value", &owner)?;
        self.numbers(mass, "value", 1, &owner)?;
        if let Some(a) = mass.attribute_node("value") {
            out.mass = self.pos(a.range_value().start);
        }
        let Some(inertia) = self.single(inertial, "inertia", &owner)? else {
            return Err(self.err(
                self.node_pos(inertial),
                format!("{owner}: <inertial> has no <inertia>"),
                Some("add <inertia ixx=\"…\" ixy=\"…\" ixz=\"…\" iyy=\"…\" iyz=\"…\" izz=\"…\"/> (all six)".into()),
            ));
        };
        for key in INERTIA_KEYS {
            self.required(inertia, key, &owner)?;
            self.numbers(inertia, key, 1, &owner)?;
        }
        Ok((name, out))
    }

    fn joint(&self, node: roxmltree::Node<'a, 'input>) -> Result<(String, ScanJoint), Error> {
        let pos = self.node_pos(node);
        let name = self.required(node, "name", "a <joint>")?.to_owned();
        let owner = format!("joint `{name}`");
        let kind = self.required(node, "type", &owner)?;
        match kind {
            "revolute" | "continuous" | "prismatic" | "fixed" => {}
            "floating" | "planar" | "spherical" => {
                return Err(self.err(
                    pos,
                    format!("{owner}: joint type `{kind}` has more than one degree of freedom, which dynsym does not support"),
                    Some("dynsym derives chains of revolute, continuous and prismatic joints; model it as one-degree-of-freedom joints with massless links in between".into()),
                ));
            }
            _ => {
                return Err(self.err(
                    pos,
                    format!("{owner}: unknown joint type `{kind}`"),
                    Some("URDF joint types are revolute, continuous, prismatic, fixed, floating and planar".into()),
                ));
            }
        }
        self.origin(node, &owner)?;
        for end in ["parent", "child"] {
            let Some(e) = self.single(node, end, &owner)? else {
                return Err(self.err(
                    pos,
                    format!("{owner} has no <{end}>"),
                    Some(format!("add <{end} link=\"…\"/>")),
                ));
            };
            self.required(e, "link", &owner)?;
        }
        let axis = match self.single(node, "axis", &owner)? {
            Some(axis) => {
                self.required(axis, "xyz", &owner)?;
                self.numbers(axis, "xyz", 3, &owner)?;
                Some(self.node_pos(axis))
            }
            None => None,
        };
        if let Some(m) = self.single(node, "mimic", &owner)? {
            self.required(m, "joint", &owner)?;
            self.numbers(m, "multiplier", 1, &owner)?;
            self.numbers(m, "offset", 1, &owner)?;
        }
        Ok((name, ScanJoint { pos, axis }))
    }
}

impl Scan {
    fn new(text: &str, file: &str) -> Result<Scan, Error> {
        let doc = roxmltree::Document::parse(text).map_err(|e| {
            let p = e.pos();
            let message = e.to_string();
            let message = match message.rfind(" at ") {
                Some(i) => message[..i].to_owned(),
                None => message,
            };
            invalid(
                file,
                Pos {
                    line: u64::from(p.row),
                    column: u64::from(p.col),
                },
                format!("not well-formed XML: {message}"),
                Some("a URDF is an XML document with one <robot> element".into()),
            )
        })?;
        let s = Scanner { file, doc: &doc };
        let robot = doc.root_element();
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
            links: HashMap::new(),
            joints: HashMap::new(),
            tip: None,
            locks: Vec::new(),
            robot: s.node_pos(robot),
        };
        for node in robot.children().filter(|n| n.is_element()) {
            match node.tag_name().name() {
                "link" => {
                    let (name, link) = s.link(node)?;
                    if let Some(prev) = scan.links.get(&name) {
                        return Err(s.err(
                            link.pos,
                            format!(
                                "a second link named `{name}` (the first is at line {})",
                                prev.pos.line
                            ),
                            Some("give every link a unique name".into()),
                        ));
                    }
                    scan.links.insert(name, link);
                }
                "joint" => {
                    let (name, joint) = s.joint(node)?;
                    if let Some(prev) = scan.joints.get(&name) {
                        return Err(s.err(
                            joint.pos,
                            format!(
                                "a second joint named `{name}` (the first is at line {})",
                                prev.pos.line
                            ),
                            Some("give every joint a unique name".into()),
                        ));
                    }
                    scan.joints.insert(name, joint);
                }
                "dynsym" => {
                    if scan.tip.is_some() || !scan.locks.is_empty() {
                        return Err(s.err(
                            s.node_pos(node),
                            "more than one <dynsym> element".into(),
                            Some("keep one <dynsym> element".into()),
                        ));
                    }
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
                        let value = s
                            .numbers(lock, "value", 1, &format!("<dynsym> lock of `{joint}`"))?
                            .map_or(0.0, |v| v[0]);
                        scan.locks.push((joint, value, s.node_pos(lock)));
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

    fn origin(o: &urdf_rs::Pose) -> Pose {
        let rpy = [o.rpy[0], o.rpy[1], o.rpy[2]];
        let no_rotation = rpy == [0.0; 3];
        Pose {
            xyz: [o.xyz[0], o.xyz[1], o.xyz[2]],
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
    urdf: &'r urdf_rs::Joint,
    kind: Kind,
    parent: usize,
    child: usize,
    origin: Pose,
    /// The unit axis.
    axis: [f64; 3],
}

struct Builder<'a> {
    file: &'a str,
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
    names
        .iter()
        .map(|n| format!("`{n}`"))
        .collect::<Vec<_>>()
        .join(", ")
}

impl Builder<'_> {
    fn err(&self, pos: Pos, message: String, help: Option<String>) -> Error {
        invalid(self.file, pos, message, help)
    }

    fn joint_pos(&self, name: &str) -> Pos {
        self.scan.joints.get(name).map_or(Pos::NONE, |j| j.pos)
    }

    fn link_pos(&self, name: &str) -> Pos {
        self.scan.links.get(name).map_or(Pos::NONE, |l| l.pos)
    }

    fn build(&self, urdf: &urdf_rs::Robot) -> Result<Import, Error> {
        let mut notes = Vec::new();
        let name = urdf.name.trim().to_owned();
        if name.is_empty() {
            return Err(self.err(
                self.scan.robot,
                "the <robot> element has no name".into(),
                Some("add name=\"…\" to <robot>".into()),
            ));
        }
        if urdf.links.is_empty() {
            return Err(self.err(
                self.scan.robot,
                "the URDF has no links".into(),
                Some("a robot needs links connected by joints".into()),
            ));
        }
        let link_index: HashMap<&str, usize> = urdf
            .links
            .iter()
            .enumerate()
            .map(|(i, l)| (l.name.as_str(), i))
            .collect();
        let link_names: Vec<&str> = urdf.links.iter().map(|l| l.name.as_str()).collect();

        // Inertial data, checked link by link.
        let mut inertials: Vec<Option<Inertial>> = Vec::with_capacity(urdf.links.len());
        for link in &urdf.links {
            inertials.push(self.inertial(link, &mut notes)?);
        }

        // Joints.
        let mut joints: Vec<JointData<'_>> = Vec::with_capacity(urdf.joints.len());
        let mut parent_joint: Vec<Option<usize>> = vec![None; urdf.links.len()];
        let mut children: Vec<Vec<usize>> = vec![Vec::new(); urdf.links.len()];
        for (ji, j) in urdf.joints.iter().enumerate() {
            let pos = self.joint_pos(&j.name);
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
            let parent = end(&j.parent.link, "the parent")?;
            let child = end(&j.child.link, "the child")?;
            if parent == child {
                return Err(self.err(
                    pos,
                    format!(
                        "joint `{}` connects link `{}` to itself",
                        j.name, j.parent.link
                    ),
                    Some("a joint's parent and child are different links".into()),
                ));
            }
            if let Some(other) = parent_joint[child] {
                return Err(self.err(
                    pos,
                    format!(
                        "link `{}` is the child of two joints, `{}` and `{}`: the links form a loop",
                        j.child.link, urdf.joints[other].name, j.name
                    ),
                    Some("a URDF is a tree: every link but the root has exactly one parent joint; closed chains are not supported".into()),
                ));
            }
            parent_joint[child] = Some(ji);
            children[parent].push(ji);
            let kind = match j.joint_type {
                urdf_rs::JointType::Revolute => Kind::Revolute,
                urdf_rs::JointType::Continuous => Kind::Continuous,
                urdf_rs::JointType::Prismatic => Kind::Prismatic,
                urdf_rs::JointType::Fixed => Kind::Fixed,
                _ => {
                    return Err(self.err(
                        pos,
                        format!("joint `{}`: its type has more than one degree of freedom, which dynsym does not support", j.name),
                        None,
                    ));
                }
            };
            let mut axis = [j.axis.xyz[0], j.axis.xyz[1], j.axis.xyz[2]];
            if kind.movable() {
                let scan = self.scan.joints.get(&j.name);
                let axis_pos = scan.and_then(|s| s.axis).unwrap_or(pos);
                if scan.is_some_and(|s| s.axis.is_none()) {
                    notes.push(format!(
                        "joint `{}` has no <axis>: URDF's default, the x axis (1 0 0)",
                        j.name
                    ));
                }
                let len = axis.iter().map(|a| a * a).sum::<f64>().sqrt();
                if len == 0.0 {
                    return Err(self.err(
                        axis_pos,
                        format!("joint `{}`: the axis has length zero", j.name),
                        Some("give the joint's direction of motion, for example <axis xyz=\"0 0 1\"/>".into()),
                    ));
                }
                if len != 1.0 {
                    if (len - 1.0).abs() > super::yaml::AXIS_TOLERANCE {
                        notes.push(format!(
                            "joint `{}`: the axis ({} {} {}) has length {len}; it is normalised to unit length",
                            j.name, axis[0], axis[1], axis[2]
                        ));
                    }
                    axis = axis.map(|a| a / len);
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
        let roots: Vec<usize> = (0..urdf.links.len())
            .filter(|&l| parent_joint[l].is_none())
            .collect();
        if roots.is_empty() {
            return Err(self.err(
                self.scan.robot,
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
                self.link_pos(names[1]),
                format!("the URDF has several root links (links that are no joint's child): {}", list(&names)),
                Some("connect them into one tree with joints (a fixed joint attaches a link rigidly), or remove the extra ones".into()),
            ));
        }
        let root = roots[0];
        // Reachability: a link that has a parent but is not reached from the root is on a loop.
        let mut depth_first = vec![root];
        let mut reached = vec![false; urdf.links.len()];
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
        if let Some(lost) = (0..urdf.links.len()).find(|&l| !reached[l]) {
            let on_loop: Vec<&str> = (0..urdf.links.len())
                .filter(|&l| !reached[l])
                .map(|l| link_names[l])
                .collect();
            return Err(self.err(
                self.link_pos(link_names[lost]),
                format!("the joints form a loop through links {}, not connected to the root `{}`", list(&on_loop), link_names[root]),
                Some("a URDF is a tree: follow the parent joints from any link and you reach the root; closed chains are not supported".into()),
            ));
        }

        // Whether a link's subtree holds a movable joint.
        let mut has_movable = vec![false; urdf.links.len()];
        for &l in order.iter().rev() {
            has_movable[l] = children[l]
                .iter()
                .any(|&j| joints[j].kind.movable() || has_movable[joints[j].child]);
        }

        // The tip and the path to it.
        let requested = self
            .options
            .tip
            .as_ref()
            .map(|t| (t.clone(), Pos::NONE, "--tip"))
            .or_else(|| {
                self.scan
                    .tip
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
                        Some(format!(
                            "the tip is a link name; the leaf links are {}",
                            list(&leaves(root, &children, &joints, &link_names))
                        )),
                    ));
                }
            },
            None => {
                let mut l = root;
                loop {
                    let next: Vec<usize> = children[l]
                        .iter()
                        .copied()
                        .filter(|&j| joints[j].kind.movable() || has_movable[joints[j].child])
                        .collect();
                    match next.len() {
                        0 => break l,
                        1 => l = joints[next[0]].child,
                        _ => {
                            let leaves = leaves(l, &children, &joints, &link_names);
                            return Err(self.err(
                                self.link_pos(link_names[l]),
                                format!(
                                    "the robot's tree branches at link `{}` into several chains of movable joints; its leaves are {}",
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
        let chain: Vec<usize> = path
            .iter()
            .copied()
            .filter(|&j| joints[j].kind.movable())
            .collect();
        if chain.is_empty() {
            return Err(self.err(
                self.link_pos(link_names[tip]),
                format!(
                    "no movable joint between the root `{}` and the tip `{}`: the chain has no coordinates",
                    link_names[root], link_names[tip]
                ),
                Some("choose a tip further from the root, past at least one revolute, continuous or prismatic joint".into()),
            ));
        }
        let joint_index: HashMap<&str, usize> = joints
            .iter()
            .enumerate()
            .map(|(i, j)| (j.urdf.name.as_str(), i))
            .collect();
        let coordinate: HashMap<usize, usize> =
            chain.iter().enumerate().map(|(i, &j)| (j, i)).collect();
        for &j in &chain {
            if let Some(of) = &joints[j].urdf.mimic {
                return Err(self.err(
                    self.joint_pos(&joints[j].urdf.name),
                    format!(
                        "joint `{}` on the chain mimics joint `{}`: mimic joints are not supported yet",
                        joints[j].urdf.name, of.joint
                    ),
                    Some("choose a tip before it with --tip (it is then locked), or make it an independent joint by removing <mimic>".into()),
                ));
            }
        }

        // Locked values.
        let mut explicit: HashMap<usize, f64> = HashMap::new();
        let file_locks = self
            .scan
            .locks
            .iter()
            .map(|(n, v, p)| (n.clone(), *v, *p, "<dynsym><lock>"));
        let cli_locks = self
            .options
            .lock
            .iter()
            .map(|(n, v)| (n.clone(), *v, Pos::NONE, "--lock"));
        for (joint, value, pos, source) in file_locks.chain(cli_locks) {
            let Some(&j) = joint_index.get(joint.as_str()) else {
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
            if coordinate.contains_key(&j) {
                return Err(self.err(
                    pos,
                    format!("{source}: joint `{joint}` is on the chain from `{}` to `{}`, so it is a coordinate and cannot be locked", link_names[root], link_names[tip]),
                    Some("to lock it, choose a tip before it with --tip".into()),
                ));
            }
            if !value.is_finite() {
                return Err(self.err(
                    pos,
                    format!("{source}: the value of joint `{joint}` is {value}"),
                    Some("give a finite number".into()),
                ));
            }
            // A later lock (the command line) overrides an earlier one (the file).
            explicit.insert(j, value);
        }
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
                    let pos = self.joint_pos(&data.urdf.name);
                    let Some(&master) = joint_index.get(m.joint.as_str()) else {
                        return Err(self.err(
                            pos,
                            format!(
                                "joint `{}` mimics joint `{}`, which is not defined",
                                data.urdf.name, m.joint
                            ),
                            Some("correct the name in <mimic joint=\"…\"/>".into()),
                        ));
                    };
                    if coordinate.contains_key(&master) {
                        return Err(self.err(
                            pos,
                            format!("joint `{}` mimics joint `{}` of the chain: mimic joints are not supported yet", data.urdf.name, m.joint),
                            Some("choose a tip before the mimicked joint with --tip, or remove <mimic>".into()),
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
                    m.multiplier.unwrap_or(1.0) * master_value + m.offset.unwrap_or(0.0)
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
        let mut stack = vec![(root, 0usize, Pose::identity())];
        while let Some((l, body, pose)) = stack.pop() {
            merged[body].push(link_names[l].to_owned());
            if let Some(inertial) = &inertials[l] {
                parts[body].push(part(&pose, inertial));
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

        // The links.
        let mut links = Vec::with_capacity(n);
        let mut total = 0.0;
        for (i, &j) in chain.iter().enumerate() {
            let data = &joints[j];
            let (mass, com, tensor) = combine(&parts[i + 1]);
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
                self.scan.robot,
                format!(
                    "the chain from `{}` to `{}` has total mass {total}: it must be positive",
                    link_names[root], link_names[tip]
                ),
                Some("give the links after the first movable joint an <inertial> with a positive <mass>".into()),
            ));
        }
        let base_links = merged.remove(0);
        Ok(Import {
            robot: Robot {
                name,
                parameters: Vec::new(),
                gravity: [number(0.0), number(0.0), number(-GRAVITY)],
                links,
            },
            root: link_names[root].to_owned(),
            tip: link_names[tip].to_owned(),
            joints: chain.iter().map(|&j| joints[j].urdf.name.clone()).collect(),
            joint_types: chain
                .iter()
                .map(|&j| joints[j].kind.name().to_owned())
                .collect(),
            locked,
            merged,
            base_links,
            notes,
        })
    }

    /// A link's inertial data, checked: mass not negative, tensor physical.
    fn inertial(
        &self,
        link: &urdf_rs::Link,
        notes: &mut Vec<String>,
    ) -> Result<Option<Inertial>, Error> {
        let scan = self.scan.links.get(&link.name);
        if scan.is_some_and(|s| s.inertial.is_none()) {
            notes.push(format!(
                "link `{}` has no <inertial>: it is massless",
                link.name
            ));
            return Ok(None);
        }
        let pos = scan.and_then(|s| s.inertial).unwrap_or(Pos::NONE);
        let i = &link.inertial;
        let mass = i.mass.value;
        if mass < 0.0 {
            return Err(self.err(
                scan.map_or(Pos::NONE, |s| s.mass),
                format!("link `{}` has a negative mass ({mass})", link.name),
                Some("a mass is zero or positive, in kilograms".into()),
            ));
        }
        let t = &i.inertia;
        let tensor = Matrix3::new(
            t.ixx, t.ixy, t.ixz, t.ixy, t.iyy, t.iyz, t.ixz, t.iyz, t.izz,
        );
        let eig = nalgebra::SymmetricEigen::new(tensor).eigenvalues;
        let mut p = [eig[0], eig[1], eig[2]];
        p.sort_by(f64::total_cmp);
        let scale = p[2].abs().max(f64::MIN_POSITIVE);
        if p[0] < -INERTIA_TOLERANCE * scale {
            return Err(self.err(
                pos,
                format!(
                    "link `{}`: the inertia tensor is not positive semi-definite (principal moments {:.6e}, {:.6e}, {:.6e})",
                    link.name, p[0], p[1], p[2]
                ),
                Some("check the signs: URDF's ixy, ixz, iyz are the tensor's off-diagonal entries (ixy = −∫xy dm), and ixx, iyy, izz are positive".into()),
            ));
        }
        if p[2] > (p[0] + p[1]) * (1.0 + INERTIA_TOLERANCE) + INERTIA_TOLERANCE * scale {
            return Err(self.err(
                pos,
                format!(
                    "link `{}`: the principal moments {:.6e}, {:.6e}, {:.6e} break the triangle inequality (the largest exceeds the sum of the others), which no rigid body can",
                    link.name, p[0], p[1], p[2]
                ),
                Some("check the inertia values (units kg m², about the centre of mass)".into()),
            ));
        }
        let origin = Pose::origin(&i.origin);
        Ok(Some(Inertial {
            mass,
            com: origin.xyz,
            frame: Pose {
                xyz: [0.0; 3],
                ..origin
            },
            tensor,
        }))
    }
}

/// The leaf links (no child joint) below `from`, in file order of the depth-first walk.
fn leaves<'n>(
    from: usize,
    children: &[Vec<usize>],
    joints: &[JointData<'_>],
    names: &[&'n str],
) -> Vec<&'n str> {
    let mut out = Vec::new();
    let mut stack = vec![from];
    while let Some(l) = stack.pop() {
        if children[l].is_empty() {
            out.push(names[l]);
        }
        for &j in children[l].iter().rev() {
            stack.push(joints[j].child);
        }
    }
    out
}

/// A link's inertial data placed in its body's frame by `pose`.
fn part(pose: &Pose, inertial: &Inertial) -> Part {
    let com = pose.apply(inertial.com);
    let frame = pose.then(&inertial.frame);
    let tensor = if frame.no_rotation {
        inertial.tensor
    } else {
        frame.rot * inertial.tensor * frame.rot.transpose()
    };
    Part {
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
}
