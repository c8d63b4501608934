//! The URDF loader: a URDF robot tree in, the serial chain dynsym derives out.
//!
//! Three passes, none of them recursive, so no input can overflow the stack:
//!
//! 1. A byte scan (`scan.rs`) checks the XML declaration's version (1.0 or 1.1) and that elements nest at
//!    most `MAX_DEPTH` levels, before any XML parser sees the text.
//! 2. `roxmltree` parses the document, and our pass over it (`read.rs`) reads what the dynamics depend on —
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
//! 3. The tree becomes the chain, in steps that each hand the next their result: the
//!    kinematic tree of links and joints by index (`tree.rs`: `tree::Tree`); the locks, the
//!    cut to the chain root → tip, the values of the joints off it, the merge into the chain's
//!    bodies and their combined inertias (`reduce.rs`); the [`Robot`] and the [`Import`]
//!    report (`emit.rs`). Rigid transforms are in `pose.rs`.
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
//!   within `INERTIA_TOLERANCE` of the largest principal moment, or of `mass · (1 mm)²` for a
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

mod emit;
mod pose;
mod read;
mod reduce;
mod scan;
mod tree;

use super::LoadOptions;
use super::error::{Diagnostic, Error, TextIndex};
use super::model::Robot;

/// Standard gravity, along −z of the root link's frame.
pub(crate) const GRAVITY: f64 = 9.81;

/// How deep XML elements may nest in a URDF (a URDF needs 4 or 5 levels; `<gazebo>` plugin
/// blocks a few more).
pub(crate) const MAX_DEPTH: usize = 64;

/// The largest magnitude of a locked joint's value (rad or m): beyond it an angle has lost all
/// precision.
pub(crate) const MAX_LOCK_VALUE: f64 = 1e6;

/// How far a moving body's inertia may break physical consistency, relative to its largest
/// principal moment: published URDFs round their values to a few digits, and a tensor that is
/// consistent before rounding may miss by about this much after it.
pub(crate) const INERTIA_TOLERANCE: f64 = 1e-6;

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
pub(crate) fn looks_like_urdf(text: &str) -> bool {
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
    load(text, file, options)
}

/// [`import`]: the chain to the tip, or the whole tree ([`LoadOptions::whole_tree`], no tip
/// asked for), every free joint a coordinate in Pinocchio's order (depth first, sibling joints
/// by name), each link's [`crate::robot::Link::parent`] its joint's parent body.
fn load(text: &str, file: &str, options: &LoadOptions) -> Result<Import, Error> {
    super::check_snap_tolerance(file, options)?;
    let src = Source {
        file,
        text,
        index: std::cell::OnceCell::new(),
    };
    scan::check(&src)?;
    let urdf = read::read(&src, options.joint_friction)?;
    let tree = tree::Tree::new(&src, &urdf)?;
    let locks = reduce::Locks::new(&src, &tree, options)?;
    let whole = options.whole_tree && options.tip.is_none() && urdf.tip.is_none();
    let chain = if whole {
        reduce::Chain::whole(&src, &tree, &locks)?
    } else {
        let tip = tree.tip(&src, options, &locks.free)?;
        reduce::Chain::cut(&src, &tree, &locks, tip)?
    };
    let locked = reduce::locked(&src, &tree, &locks, &chain)?;
    let bodies = reduce::merge(&tree, &chain, &locked);
    let inertias = reduce::inertias(&src, &tree, &chain, &bodies, options.lenient_inertia)?;
    let mut import = emit::import(
        &tree,
        &chain,
        locked,
        &bodies,
        inertias,
        options.joint_friction,
    );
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

/// A list of names for a message (see [`super::error::name_list`]).
fn list(names: &[&str]) -> String {
    super::error::name_list(names)
}

#[cfg(test)]
mod tests {
    use super::*;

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
