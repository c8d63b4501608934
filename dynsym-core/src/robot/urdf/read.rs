//! The XML pass: `roxmltree` parses the document, and [`read`] reads what the dynamics depend
//! on, checking the text of every number and recording where it sits. Everything else is not
//! read at all.

use super::{MAX_LOCK_VALUE, Pos, Source};
use crate::robot::error::Error;
use crate::robot::model::{MAX_ANGLE, MAX_LENGTH, MAX_MAGNITUDE, MIN_MAGNITUDE};
use std::collections::HashMap;

/// An `<origin>`: translation and roll, pitch, yaw.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Origin {
    pub(super) xyz: [f64; 3],
    pub(super) rpy: [f64; 3],
}

/// A link's `<inertial>`, as written.
#[derive(Clone, Debug)]
pub(super) struct UrdfInertial {
    pub(super) origin: Origin,
    pub(super) mass: f64,
    /// `ixx, ixy, ixz, iyy, iyz, izz`.
    pub(super) inertia: [f64; 6],
    /// Where `<inertial>` is.
    pub(super) pos: Pos,
    /// Where the mass's `value` is.
    pub(super) mass_pos: Pos,
}

/// A `<link>`: its name, where it is, and its `<inertial>` if it has one.
#[derive(Debug)]
pub(super) struct UrdfLink {
    pub(super) name: String,
    pub(super) pos: Pos,
    pub(super) inertial: Option<UrdfInertial>,
}

/// A joint's `<mimic>`: `value = multiplier · value(joint) + offset`.
#[derive(Debug)]
pub(super) struct Mimic {
    pub(super) joint: String,
    pub(super) multiplier: f64,
    pub(super) offset: f64,
}

/// A `<joint>`, as written: its ends are link names, its axis not yet normalised.
#[derive(Debug)]
pub(super) struct UrdfJoint {
    pub(super) name: String,
    pub(super) pos: Pos,
    pub(super) kind: Kind,
    pub(super) parent: String,
    pub(super) child: String,
    pub(super) origin: Origin,
    /// The axis as written, and where `<axis>` is; `None` without `<axis>`.
    pub(super) axis: Option<([f64; 3], Pos)>,
    pub(super) mimic: Option<Mimic>,
    /// `<dynamics damping="…" friction="…"/>` (each 0 where not given) and where it is.
    pub(super) dynamics: Option<([f64; 2], Pos)>,
}

/// What the XML pass found, in file order.
#[derive(Debug)]
pub(super) struct Urdf {
    /// `<robot name>`, if given.
    pub(super) name: Option<String>,
    pub(super) links: Vec<UrdfLink>,
    pub(super) joints: Vec<UrdfJoint>,
    /// The file's `<dynsym tip="…">`.
    pub(super) tip: Option<(String, Pos)>,
    /// The file's `<dynsym><lock joint="…" value="…"/>` entries.
    pub(super) locks: Vec<(String, f64, Pos)>,
    /// Where `<robot>` is.
    pub(super) robot: Pos,
}

/// The six inertia attributes, in URDF's order.
const INERTIA_KEYS: [&str; 6] = ["ixx", "ixy", "ixz", "iyy", "iyz", "izz"];

/// The reader of one document: each method reads one element, checking every number.
struct Reader<'a, 'input> {
    src: &'a Source<'a>,
    /// The document's nodes live as long as `'input`.
    input: std::marker::PhantomData<&'input str>,
    /// Whether `quat_xyzw` is read (`<robot version>` 1.1 or later).
    quaternions: bool,
    /// Whether `<dynamics damping friction>` is read ([`LoadOptions::joint_friction`](crate::robot::LoadOptions::joint_friction)).
    friction: bool,
}

impl<'a, 'input> Reader<'a, 'input> {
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

    fn link(&self, node: roxmltree::Node<'a, 'input>) -> Result<UrdfLink, Error> {
        let pos = self.node_pos(node);
        let name = self.required(node, "name", "a <link>")?.to_owned();
        let owner = format!("link `{name}`");
        let Some(inertial) = self.single(node, "inertial", &owner)? else {
            return Ok(UrdfLink {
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
        Ok(UrdfLink {
            name,
            pos,
            inertial: Some(UrdfInertial {
                origin,
                mass,
                inertia: entries,
                pos: self.node_pos(inertial),
                mass_pos,
            }),
        })
    }

    fn joint(&self, node: roxmltree::Node<'a, 'input>) -> Result<UrdfJoint, Error> {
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
        Ok(UrdfJoint {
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

/// Parses the document and reads it: the robot's name, its links and joints, and `<dynsym>`.
pub(super) fn read(src: &Source<'_>, friction: bool) -> Result<Urdf, Error> {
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
    let s = Reader {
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
    let mut urdf = Urdf {
        name: robot.attribute("name").map(str::to_owned),
        links: Vec::new(),
        joints: Vec::new(),
        tip: None,
        locks: Vec::new(),
        robot: s.node_pos(robot),
    };
    let mut link_places: HashMap<String, Pos> = HashMap::new();
    let mut joint_places: HashMap<String, Pos> = HashMap::new();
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
                urdf.links.push(link);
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
                urdf.joints.push(joint);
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
                s.dynsym(node, &mut urdf)?;
            }
            _ => {}
        }
    }
    Ok(urdf)
}

impl<'a, 'input> Reader<'a, 'input> {
    /// `<dynsym tip="…">` and its `<lock joint="…" value="…"/>` entries, into `urdf`.
    fn dynsym(&self, node: roxmltree::Node<'a, 'input>, urdf: &mut Urdf) -> Result<(), Error> {
        let s = self;
        let src = self.src;
        let mut lock_places: HashMap<String, Pos> = HashMap::new();
        if let Some(a) = node.attribute_node("tip") {
            urdf.tip = Some((a.value().to_owned(), s.pos(a.range_value().start)));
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
            urdf.locks.push((joint, value, pos));
        }
        Ok(())
    }
}

/// A URDF joint type dynsym reads (the others are refused as they are read).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Kind {
    Revolute,
    Continuous,
    Prismatic,
    Fixed,
}

impl Kind {
    pub(super) fn movable(self) -> bool {
        self != Kind::Fixed
    }

    pub(super) fn name(self) -> &'static str {
        match self {
            Kind::Revolute => "revolute",
            Kind::Continuous => "continuous",
            Kind::Prismatic => "prismatic",
            Kind::Fixed => "fixed",
        }
    }
}
