//! The kinematic tree: links and joints by index (each joint's parent and child link, each
//! link's parent joint and child joints), the axes of unit length, the one root, every link
//! reached from it; and the tree's queries for the chain: the tip (asked for, or found), the
//! path root → tip, the leaves a chain can end at.

use super::pose::Pose;
use super::read::{Kind, Urdf, UrdfJoint};
use super::{Pos, Source, list};
use crate::robot::LoadOptions;
use crate::robot::error::Error;
use crate::vecmath::Mat3;
use std::collections::HashMap;

/// One URDF link's inertial data, in the link frame.
#[derive(Clone, Debug)]
pub(super) struct Inertial {
    pub(super) mass: f64,
    /// Centre of mass.
    pub(super) com: [f64; 3],
    /// The inertial origin's rotation (tensor axes to link axes).
    pub(super) frame: Pose,
    /// The tensor about the centre of mass, in the inertial frame.
    pub(super) tensor: Mat3,
}

/// A joint of the tree: its ends as link indices, its origin as a pose, its axis of unit
/// length.
pub(super) struct TreeJoint<'u> {
    pub(super) urdf: &'u UrdfJoint,
    pub(super) kind: Kind,
    pub(super) parent: usize,
    pub(super) child: usize,
    pub(super) origin: Pose,
    /// The unit axis.
    pub(super) axis: [f64; 3],
}

/// The URDF's links and joints as a tree: link `l` is `urdf.links[l]`, joint `j` is
/// `urdf.joints[j]`; every link but the root has one parent joint, and every link is reached
/// from the root.
pub(super) struct Tree<'u> {
    pub(super) urdf: &'u Urdf,
    /// The robot's name (not empty).
    pub(super) name: String,
    pub(super) link_names: Vec<&'u str>,
    pub(super) link_index: HashMap<&'u str, usize>,
    /// Each link's inertial data; `None` for a massless link.
    pub(super) inertials: Vec<Option<Inertial>>,
    pub(super) joints: Vec<TreeJoint<'u>>,
    pub(super) joint_index: HashMap<&'u str, usize>,
    /// Each link's parent joint; `None` for the root.
    pub(super) parent_joint: Vec<Option<usize>>,
    /// Each link's child joints, in file order.
    pub(super) children: Vec<Vec<usize>>,
    pub(super) root: usize,
    /// The links depth first from the root, each before its children.
    pub(super) order: Vec<usize>,
    /// Defaults applied and quirks noticed (massless links, default and normalised axes).
    pub(super) notes: Vec<String>,
}

impl<'u> Tree<'u> {
    /// The tree of `urdf`, refusing a robot without a name or links, joints naming links that
    /// are not defined, loops, several roots and a robot without a movable joint.
    pub(super) fn new(src: &Source<'_>, urdf: &'u Urdf) -> Result<Tree<'u>, Error> {
        let name = robot_name(src, urdf)?;
        let link_index: HashMap<&str, usize> = urdf
            .links
            .iter()
            .enumerate()
            .map(|(i, l)| (l.name.as_str(), i))
            .collect();
        let link_names: Vec<&str> = urdf.links.iter().map(|l| l.name.as_str()).collect();
        let mut notes = Vec::new();
        // Inertial data (checked later, on the bodies that move).
        let inertials = inertials(urdf, &mut notes);
        let (joints, parent_joint, children) = joints(src, urdf, &link_index, &mut notes)?;
        let mut tree = Tree {
            urdf,
            name,
            link_names,
            link_index,
            inertials,
            joints,
            joint_index: HashMap::new(),
            parent_joint,
            children,
            root: 0,
            order: Vec::new(),
            notes,
        };
        (tree.root, tree.order) = tree.find_root(src)?;
        if !tree.joints.iter().any(|j| j.kind.movable()) {
            return Err(src.invalid(
                urdf.robot,
                format!("`{}` has no movable joint (its joints, if any, are all fixed): it is one rigid body", tree.name),
                Some("dynsym derives fixed-base serial chains with at least one revolute, continuous or prismatic joint; a free-flying body (a drone's base) is not such a chain".into()),
            ));
        }
        tree.joint_index = tree
            .joints
            .iter()
            .enumerate()
            .map(|(i, j)| (j.urdf.name.as_str(), i))
            .collect();
        Ok(tree)
    }

    /// Where link `l` is.
    pub(super) fn link_pos(&self, l: usize) -> Pos {
        self.urdf.links[l].pos
    }

    /// The one root and the links depth first from it, refusing several roots and loops.
    fn find_root(&self, src: &Source<'_>) -> Result<(usize, Vec<usize>), Error> {
        let n = self.link_names.len();
        let link_names = &self.link_names;
        let roots: Vec<usize> = (0..n).filter(|&l| self.parent_joint[l].is_none()).collect();
        if roots.is_empty() {
            return Err(src.invalid(
                self.urdf.robot,
                format!(
                    "every link is some joint's child, so the links form a loop: {}",
                    list(link_names)
                ),
                Some("a URDF is a tree with one root link; closed chains are not supported".into()),
            ));
        }
        if roots.len() > 1 {
            let names: Vec<&str> = roots.iter().map(|&l| link_names[l]).collect();
            return Err(src.invalid(
                self.link_pos(roots[1]),
                format!("the URDF has several root links (links that are no joint's child): {}", list(&names)),
                Some("connect them into one tree with joints (a fixed joint attaches a link rigidly), or remove the extra ones".into()),
            ));
        }
        let root = roots[0];
        // Reachability: a link that has a parent but is not reached from the root is on a loop.
        let mut depth_first = vec![root];
        let mut reached = vec![false; n];
        reached[root] = true;
        let mut order = Vec::new();
        while let Some(l) = depth_first.pop() {
            order.push(l);
            for &j in self.children[l].iter().rev() {
                let c = self.joints[j].child;
                reached[c] = true;
                depth_first.push(c);
            }
        }
        if let Some(lost) = (0..n).find(|&l| !reached[l]) {
            let on_loop: Vec<&str> = (0..n)
                .filter(|&l| !reached[l])
                .map(|l| link_names[l])
                .collect();
            return Err(src.invalid(
                self.link_pos(lost),
                format!("the joints form a loop through links {}, not connected to the root `{}`", list(&on_loop), link_names[root]),
                Some("a URDF is a tree: follow the parent joints from any link and you reach the root; closed chains are not supported".into()),
            ));
        }
        Ok((root, order))
    }

    /// The tip link: `options.tip`, else the file's `<dynsym tip>`, else found from the root by
    /// following the one child whose subtree holds a free joint, refusing a tree where free
    /// joints branch. `free[j]`: whether joint `j` is movable and not locked.
    pub(super) fn tip(
        &self,
        src: &Source<'_>,
        options: &LoadOptions,
        free: &[bool],
    ) -> Result<usize, Error> {
        let requested = options
            .tip
            .as_ref()
            .map(|t| (t.clone(), Pos::NONE, "--tip"))
            .or_else(|| {
                self.urdf
                    .tip
                    .as_ref()
                    .map(|(t, p)| (t.clone(), *p, "<dynsym tip>"))
            });
        if let Some((t, pos, source)) = requested {
            return match self.link_index.get(t.as_str()) {
                Some(&l) => Ok(l),
                None => Err(src.invalid(
                    pos,
                    format!("the tip `{t}` ({source}) is not a link of `{}`", self.name),
                    Some(match self.leaves(self.root, free).as_slice() {
                        [] => "the tip is a link name; no leaf link is past a movable joint that is not locked".to_owned(),
                        tips => format!(
                            "the tip is a link name; the leaf links past a movable joint are {}",
                            list(tips)
                        ),
                    }),
                )),
            };
        }
        // Whether a link's subtree holds a free joint.
        let mut has_free = vec![false; self.link_names.len()];
        for &l in self.order.iter().rev() {
            has_free[l] = self.children[l]
                .iter()
                .any(|&j| free[j] || has_free[self.joints[j].child]);
        }
        let mut l = self.root;
        loop {
            let next: Vec<usize> = self.children[l]
                .iter()
                .copied()
                .filter(|&j| free[j] || has_free[self.joints[j].child])
                .collect();
            match next.len() {
                0 => return Ok(l),
                1 => l = self.joints[next[0]].child,
                _ => {
                    let leaves = self.leaves(l, free);
                    return Err(src.invalid(
                        self.link_pos(l),
                        format!(
                            "the robot's tree branches at link `{}` into several chains of movable joints; its leaves past a movable joint are {}",
                            self.link_names[l],
                            list(&leaves)
                        ),
                        Some(format!(
                            "choose the serial chain's last link with --tip (for example --tip {}); the joints off the chain are then locked at 0, or at --lock JOINT=VALUE (`dynsym eval` takes the whole tree)",
                            leaves[0]
                        )),
                    ));
                }
            }
        }
    }

    /// The joints from the root to `tip`, in order.
    pub(super) fn path(&self, tip: usize) -> Vec<usize> {
        let mut path = Vec::new();
        let mut l = tip;
        while let Some(j) = self.parent_joint[l] {
            path.push(j);
            l = self.joints[j].parent;
        }
        path.reverse();
        path
    }

    /// The leaf links below `from` whose path from the root passes at least one free joint
    /// (movable and not locked), in file order: the tips a chain can end at. A leaf fixed to
    /// the root (a base's inertia link, a sensor frame) would give a chain without a
    /// coordinate.
    fn leaves(&self, from: usize, free: &[bool]) -> Vec<&'u str> {
        let mut out = Vec::new();
        // Whether the path from the root to `from` already passes a free joint.
        let mut moved = false;
        let mut l = from;
        while let Some(j) = self.parent_joint[l] {
            moved |= free[j];
            l = self.joints[j].parent;
        }
        let mut stack = vec![(from, moved)];
        while let Some((l, moved)) = stack.pop() {
            if self.children[l].is_empty() && moved {
                out.push(self.link_names[l]);
            }
            for &j in self.children[l].iter().rev() {
                stack.push((self.joints[j].child, moved || free[j]));
            }
        }
        out
    }
}

/// The robot's name, refusing a `<robot>` without links or without a name.
fn robot_name(src: &Source<'_>, urdf: &Urdf) -> Result<String, Error> {
    let name = urdf.name.as_deref().unwrap_or("").trim().to_owned();
    if urdf.links.is_empty() {
        return Err(src.invalid(
            urdf.robot,
            format!(
                "the <robot> element{} holds no links: the file describes no robot",
                if name.is_empty() { " has no name and" } else { "" }
            ),
            Some("a robot needs links connected by joints (a file generated by xacro may have lost them: run xacro again)".into()),
        ));
    }
    if name.is_empty() {
        return Err(src.invalid(
            urdf.robot,
            "the <robot> element has no name".into(),
            Some("add name=\"…\" to <robot>".into()),
        ));
    }
    Ok(name)
}

/// Each link's inertial data in its link frame, noting the massless links.
fn inertials(urdf: &Urdf, notes: &mut Vec<String>) -> Vec<Option<Inertial>> {
    let mut inertials = Vec::with_capacity(urdf.links.len());
    for link in &urdf.links {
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
            tensor: Mat3::new(t[0], t[1], t[2], t[1], t[3], t[4], t[2], t[4], t[5]),
        }));
    }
    inertials
}

/// A tree's joints, each link's parent joint and each link's child joints.
type Joints<'u> = (Vec<TreeJoint<'u>>, Vec<Option<usize>>, Vec<Vec<usize>>);

/// The joints with their ends found and their axes normalised, each link's parent joint and
/// child joints; refusing, joint by joint in file order, undefined or equal ends, a link with
/// two parents, an axis of length zero.
fn joints<'u>(
    src: &Source<'_>,
    urdf: &'u Urdf,
    link_index: &HashMap<&str, usize>,
    notes: &mut Vec<String>,
) -> Result<Joints<'u>, Error> {
    let mut joints: Vec<TreeJoint<'_>> = Vec::with_capacity(urdf.joints.len());
    let mut parent_joint: Vec<Option<usize>> = vec![None; urdf.links.len()];
    let mut children: Vec<Vec<usize>> = vec![Vec::new(); urdf.links.len()];
    for (ji, j) in urdf.joints.iter().enumerate() {
        let pos = j.pos;
        let end = |link: &str, role: &str| -> Result<usize, Error> {
            link_index.get(link).copied().ok_or_else(|| {
                src.invalid(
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
            return Err(src.invalid(
                pos,
                format!("joint `{}` connects link `{}` to itself", j.name, j.parent),
                Some("a joint's parent and child are different links".into()),
            ));
        }
        if let Some(other) = parent_joint[child] {
            return Err(src.invalid(
                pos,
                format!(
                    "link `{}` is the child of two joints, `{}` and `{}`: the links form a loop",
                    j.child, urdf.joints[other].name, j.name
                ),
                Some("a URDF is a tree: every link but the root has exactly one parent joint; closed chains are not supported".into()),
            ));
        }
        parent_joint[child] = Some(ji);
        children[parent].push(ji);
        joints.push(TreeJoint {
            urdf: j,
            kind: j.kind,
            parent,
            child,
            origin: Pose::origin(&j.origin),
            axis: unit_axis(src, j, notes)?,
        });
    }
    Ok((joints, parent_joint, children))
}

/// A joint's axis: x without `<axis>` (noted for a movable joint), a movable joint's scaled to
/// unit length (noted unless the length was 1 within rounding), refusing length zero.
fn unit_axis(src: &Source<'_>, j: &UrdfJoint, notes: &mut Vec<String>) -> Result<[f64; 3], Error> {
    let mut axis = j.axis.map_or([1.0, 0.0, 0.0], |(a, _)| a);
    if !j.kind.movable() {
        return Ok(axis);
    }
    let axis_pos = j.axis.map_or(j.pos, |(_, p)| p);
    if j.axis.is_none() {
        notes.push(format!(
            "joint `{}` has no <axis>: URDF's default, the x axis (1 0 0)",
            j.name
        ));
    }
    // Scaled by the largest component first: no square overflows or underflows.
    let scale = axis.iter().fold(0.0f64, |m, a| m.max(a.abs()));
    if scale < f64::MIN_POSITIVE {
        return Err(src.invalid(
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
        if !(len - 1.0).abs().le(&crate::robot::yaml::AXIS_TOLERANCE) {
            notes.push(format!(
                "joint `{}`: the axis ({} {} {}) has length {len:e}; it is normalised to unit length",
                j.name, axis[0], axis[1], axis[2]
            ));
        }
        axis = scaled.map(|a| a / norm);
    }
    Ok(axis)
}
