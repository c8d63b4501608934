//! From the tree to the chain's bodies: the locks (which joints are held at a value, which are
//! free), the cut (the free joints on the path root → tip become the coordinates), the values
//! of the joints off the chain, the merge (every link into the body of the coordinate before
//! it, or the base, through fixed and locked joints), and each moving body's inertia combined
//! by the parallel-axis theorem and checked.

use super::pose::{Pose, axis_angle};
use super::read::Kind;
use super::tree::{Inertial, Tree};
use super::{INERTIA_TOLERANCE, MAX_LOCK_VALUE, Pos, Source, list};
use crate::robot::LoadOptions;
use crate::robot::error::{Diagnostic, Error};
use crate::vecmath::{Mat3, Vec3};
use std::collections::HashMap;

/// The locks: the file's `<dynsym><lock>`s, then the command line's (which override them).
pub(super) struct Locks {
    /// The value of each joint locked by name.
    pub(super) explicit: HashMap<usize, f64>,
    /// For each joint, whether it is free: movable, and neither locked nor the mimic of a
    /// locked joint (a coordinate wherever it is on the chain).
    pub(super) free: Vec<bool>,
}

impl Locks {
    /// The locks of `tree`, refusing a joint locked twice on the command line, a lock of a
    /// joint that is not there or fixed, and a value beyond [`MAX_LOCK_VALUE`].
    pub(super) fn new(
        src: &Source<'_>,
        tree: &Tree<'_>,
        options: &LoadOptions,
    ) -> Result<Locks, Error> {
        let joints = &tree.joints;
        let name = &tree.name;
        let mut explicit: HashMap<usize, f64> = HashMap::new();
        let mut cli_seen: HashMap<&str, f64> = HashMap::new();
        for (joint, value) in &options.lock {
            if let Some(first) = cli_seen.insert(joint.as_str(), *value) {
                return Err(src.invalid(
                    Pos::NONE,
                    format!("--lock names joint `{joint}` twice (={first} and ={value})"),
                    Some(format!("give --lock {joint}=VALUE once")),
                ));
            }
        }
        let file_locks = tree
            .urdf
            .locks
            .iter()
            .map(|(n, v, p)| (n.as_str(), *v, *p, "<dynsym><lock>"));
        let cli_locks = options
            .lock
            .iter()
            .map(|(n, v)| (n.as_str(), *v, Pos::NONE, "--lock"));
        for (joint, value, pos, source) in file_locks.chain(cli_locks) {
            let Some(&j) = tree.joint_index.get(joint) else {
                let movable: Vec<&str> = joints
                    .iter()
                    .filter(|j| j.kind.movable())
                    .map(|j| j.urdf.name.as_str())
                    .collect();
                return Err(src.invalid(
                    pos,
                    format!("{source} names joint `{joint}`, which `{name}` does not have"),
                    Some(format!("its movable joints are {}", list(&movable))),
                ));
            };
            if !joints[j].kind.movable() {
                return Err(src.invalid(
                    pos,
                    format!(
                        "{source}: joint `{joint}` is fixed; only movable joints can be locked"
                    ),
                    Some("remove the lock".into()),
                ));
            }
            if !value.is_finite() || value.abs() > MAX_LOCK_VALUE {
                return Err(src.invalid(
                    pos,
                    format!("{source}: the value of joint `{joint}` is {value:e}, beyond ±{MAX_LOCK_VALUE:e} (rad or m)"),
                    Some(format!("give a finite value between -{MAX_LOCK_VALUE:e} and {MAX_LOCK_VALUE:e}: an angle beyond that has lost all precision")),
                ));
            }
            explicit.insert(j, value);
        }
        let free: Vec<bool> = joints
            .iter()
            .enumerate()
            .map(|(j, data)| {
                data.kind.movable()
                    && !explicit.contains_key(&j)
                    && !data.urdf.mimic.as_ref().is_some_and(|m| {
                        tree.joint_index
                            .get(m.joint.as_str())
                            .is_some_and(|master| explicit.contains_key(master))
                    })
            })
            .collect();
        Ok(Locks { explicit, free })
    }
}

/// The cut: the serial chain root → tip that the tree is reduced to.
pub(super) struct Chain {
    pub(super) tip: usize,
    /// The coordinates' joints, root first: the free joints on the path root → tip.
    pub(super) joints: Vec<usize>,
    /// Each coordinate's index, by its joint.
    pub(super) coordinate: HashMap<usize, usize>,
}

impl Chain {
    /// The chain root → `tip`, refusing one without coordinates or with a mimic joint.
    pub(super) fn cut(
        src: &Source<'_>,
        tree: &Tree<'_>,
        locks: &Locks,
        tip: usize,
    ) -> Result<Chain, Error> {
        let joints = &tree.joints;
        let chain: Vec<usize> = tree
            .path(tip)
            .into_iter()
            .filter(|&j| locks.free[j])
            .collect();
        if chain.is_empty() {
            return Err(src.invalid(
                tree.link_pos(tip),
                format!(
                    "no movable joint between the root `{}` and the tip `{}` (none that is not locked): the chain has no coordinates",
                    tree.link_names[tree.root], tree.link_names[tip]
                ),
                Some("choose a tip further from the root, past at least one revolute, continuous or prismatic joint that is not locked".into()),
            ));
        }
        let coordinate: HashMap<usize, usize> =
            chain.iter().enumerate().map(|(i, &j)| (j, i)).collect();
        for &j in &chain {
            if let Some(of) = &joints[j].urdf.mimic {
                return Err(src.invalid(
                    joints[j].urdf.pos,
                    format!(
                        "joint `{}` on the chain mimics joint `{}`: mimic joints are not supported yet",
                        joints[j].urdf.name, of.joint
                    ),
                    Some("choose a tip before it with --tip, lock it with --lock, or make it an independent joint by removing <mimic>".into()),
                ));
            }
        }
        Ok(Chain {
            tip,
            joints: chain,
            coordinate,
        })
    }
}

impl Chain {
    /// The whole tree: every free joint a coordinate, in Pinocchio's order (depth first from
    /// the root, a link's child joints by name, as urdfdom's map holds them), refusing a tree
    /// without coordinates or with a free mimic joint. `tip` is the last coordinate's child
    /// link (a tree has no one tip; only messages name it).
    pub(super) fn whole(src: &Source<'_>, tree: &Tree<'_>, locks: &Locks) -> Result<Chain, Error> {
        let joints = &tree.joints;
        let mut order = Vec::new();
        let mut stack = vec![tree.root];
        while let Some(l) = stack.pop() {
            let mut children = tree.children[l].clone();
            children.sort_by(|&a, &b| joints[a].urdf.name.cmp(&joints[b].urdf.name));
            for &j in children.iter().rev() {
                stack.push(joints[j].child);
            }
            if let Some(j) = tree.parent_joint[l].filter(|&j| locks.free[j]) {
                order.push(j);
            }
        }
        let Some(&last) = order.last() else {
            return Err(src.invalid(
                tree.link_pos(tree.root),
                format!(
                    "`{}` has no movable joint that is not locked: the tree has no coordinates",
                    tree.name
                ),
                Some("unlock a revolute, continuous or prismatic joint".into()),
            ));
        };
        for &j in &order {
            if let Some(of) = &joints[j].urdf.mimic {
                return Err(src.invalid(
                    joints[j].urdf.pos,
                    format!(
                        "joint `{}` mimics joint `{}`: mimic joints are not supported yet",
                        joints[j].urdf.name, of.joint
                    ),
                    Some(
                        "lock it with --lock, or make it an independent joint by removing <mimic>"
                            .into(),
                    ),
                ));
            }
        }
        Ok(Chain {
            tip: joints[last].child,
            coordinate: order.iter().enumerate().map(|(i, &j)| (j, i)).collect(),
            joints: order,
        })
    }
}

/// The joints off the chain, held at their values.
pub(super) struct Locked {
    /// Each movable joint off the chain's value, by joint.
    pub(super) value: HashMap<usize, f64>,
    /// The same with the joints' names, in file order.
    pub(super) list: Vec<(String, f64)>,
    /// Mimics of undefined joints, ignored.
    pub(super) warnings: Vec<Diagnostic>,
}

/// Every movable joint off the chain at its lock value, else (a mimic joint of a locked joint)
/// `multiplier · value + offset`, else 0; refusing a mimic of a chain joint, of a fixed joint or
/// of a mimic joint.
pub(super) fn locked(
    src: &Source<'_>,
    tree: &Tree<'_>,
    locks: &Locks,
    chain: &Chain,
) -> Result<Locked, Error> {
    let joints = &tree.joints;
    let explicit = &locks.explicit;
    let mut locked_value: HashMap<usize, f64> = HashMap::new();
    let mut locked = Vec::new();
    let mut warnings = Vec::new();
    for (j, data) in joints.iter().enumerate() {
        if !data.kind.movable() || chain.coordinate.contains_key(&j) {
            continue;
        }
        let value = match (explicit.get(&j), &data.urdf.mimic) {
            (Some(&v), _) => v,
            (None, None) => 0.0,
            (None, Some(m)) => {
                let pos = data.urdf.pos;
                let Some(&master) = tree.joint_index.get(m.joint.as_str()) else {
                    // Off the chain, where it only places rigidly attached links: as
                    // Pinocchio does by default, the mimic is ignored.
                    warnings.push(src.diagnostic(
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
                if chain.coordinate.contains_key(&master) {
                    return Err(src.invalid(
                        pos,
                        format!("joint `{}` mimics joint `{}` of the chain: mimic joints are not supported yet", data.urdf.name, m.joint),
                        Some(format!("choose a tip before the mimicked joint with --tip, lock it with --lock {}=VALUE, or remove <mimic>", m.joint)),
                    ));
                }
                if !joints[master].kind.movable() || joints[master].urdf.mimic.is_some() {
                    return Err(src.invalid(
                        pos,
                        format!(
                            "joint `{}` mimics joint `{}`, which is fixed or a mimic joint itself",
                            data.urdf.name, m.joint
                        ),
                        Some(format!(
                            "give its value with --lock {}=VALUE",
                            data.urdf.name
                        )),
                    ));
                }
                let master_value = explicit.get(&master).copied().unwrap_or(0.0);
                m.multiplier * master_value + m.offset
            }
        };
        locked_value.insert(j, value);
        locked.push((data.urdf.name.clone(), value));
    }
    Ok(Locked {
        value: locked_value,
        list: locked,
        warnings,
    })
}

/// One body's share of a merged link: mass, com and tensor in the body frame.
#[derive(Clone, Debug)]
pub(super) struct Part {
    /// The URDF link it comes from.
    pub(super) link: usize,
    pub(super) mass: f64,
    pub(super) com: [f64; 3],
    pub(super) tensor: Mat3,
}

/// A link merged away, placed in its body's frame.
pub(super) struct Frame {
    pub(super) link: usize,
    /// The body: 0 the base, `i + 1` the link of coordinate `i`.
    pub(super) body: usize,
    pub(super) pose: Pose,
}

/// The tree merged into the chain's bodies: 0 is the base, `i + 1` the link of coordinate `i`.
pub(super) struct Bodies {
    /// Each body's parts (its links with inertial data).
    pub(super) parts: Vec<Vec<Part>>,
    /// Each body's links, its own first.
    pub(super) links: Vec<Vec<usize>>,
    /// Each coordinate's joint origin in the frame of the body before it: the fixed and locked
    /// joints on the chain composed into it.
    pub(super) pre: Vec<Pose>,
    /// Each coordinate's parent: the coordinate whose body its joint hangs from, `None` for the
    /// base.
    pub(super) parent: Vec<Option<usize>>,
    /// Every link but the chain's own, in the order they were reached.
    pub(super) frames: Vec<Frame>,
}

/// Merges every link into the body of the coordinate before it (the base before the first):
/// fixed joints as they are, locked joints moved to their values.
pub(super) fn merge(tree: &Tree<'_>, chain: &Chain, locked: &Locked) -> Bodies {
    let joints = &tree.joints;
    let n = chain.joints.len();
    let mut parts: Vec<Vec<Part>> = vec![Vec::new(); n + 1];
    let mut links: Vec<Vec<usize>> = vec![Vec::new(); n + 1];
    let mut pre: Vec<Pose> = vec![Pose::identity(); n];
    let mut parent: Vec<Option<usize>> = vec![None; n];
    let mut frames = Vec::new();
    let chain_child = |body: usize| body.checked_sub(1).map(|i| joints[chain.joints[i]].child);
    let mut stack = vec![(tree.root, 0usize, Pose::identity())];
    while let Some((l, body, pose)) = stack.pop() {
        links[body].push(l);
        if chain_child(body) != Some(l) {
            frames.push(Frame {
                link: l,
                body,
                pose: pose.clone(),
            });
        }
        if let Some(inertial) = &tree.inertials[l] {
            parts[body].push(part(l, &pose, inertial));
        }
        for &j in tree.children[l].iter().rev() {
            let data = &joints[j];
            let at = pose.then(&data.origin);
            if let Some(&i) = chain.coordinate.get(&j) {
                pre[i] = at;
                parent[i] = body.checked_sub(1);
                stack.push((data.child, i + 1, Pose::identity()));
            } else {
                let motion = match locked.value.get(&j) {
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
    Bodies {
        parts,
        links,
        pre,
        parent,
        frames,
    }
}

/// A moving body's combined inertia, in its link frame.
pub(super) struct Body {
    pub(super) mass: f64,
    pub(super) com: [f64; 3],
    /// About the centre of mass.
    pub(super) tensor: Mat3,
}

/// The moving bodies' inertias, coordinate by coordinate.
pub(super) struct Inertias {
    pub(super) bodies: Vec<Body>,
    /// With `lenient_inertia`: the bodies whose inertia is not physically consistent.
    pub(super) warnings: Vec<Diagnostic>,
}

/// Each moving body's parts combined, refusing a negative mass, a physically inconsistent
/// tensor (a warning with `lenient_inertia`), and a chain without mass.
pub(super) fn inertias(
    src: &Source<'_>,
    tree: &Tree<'_>,
    chain: &Chain,
    bodies: &Bodies,
    lenient_inertia: bool,
) -> Result<Inertias, Error> {
    let link_names = &tree.link_names;
    let mut out = Vec::with_capacity(chain.joints.len());
    let mut warnings = Vec::new();
    let mut total = 0.0;
    for (i, &j) in chain.joints.iter().enumerate() {
        let body = &bodies.parts[i + 1];
        for p in body {
            if p.mass < 0.0 {
                let at = tree.urdf.links[p.link]
                    .inertial
                    .as_ref()
                    .map_or(tree.link_pos(p.link), |x| x.mass_pos);
                return Err(src.invalid(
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
            let (at, message) = inconsistent(tree, j, body, &f);
            if lenient_inertia {
                warnings.push(src.diagnostic(
                    at,
                    message,
                    Some("loaded anyway, as --lenient-inertia asks: no rigid body has this inertia, so the dynamics are not those of a real one".into()),
                ));
            } else {
                return Err(src.invalid(
                    at,
                    message,
                    Some("check the inertia values (kg m², about the centre of mass, ixy = −∫xy dm); to load a published file as it is, pass --lenient-inertia (the derive's `lenient_inertia`, LoadOptions::lenient_inertia), which makes this a warning".into()),
                ));
            }
        }
        total += mass;
        out.push(Body { mass, com, tensor });
    }
    if total <= 0.0 {
        return Err(src.invalid(
            tree.urdf.robot,
            format!(
                "the chain from `{}` to `{}` has total mass {total}: it must be positive",
                link_names[tree.root], link_names[chain.tip]
            ),
            Some(
                "give the links after the first movable joint an <inertial> with a positive <mass>"
                    .into(),
            ),
        ));
    }
    Ok(Inertias {
        bodies: out,
        warnings,
    })
}

/// Where and how the body moved by joint `j` breaks physical consistency: located at the
/// merged link whose own tensor is worst, else the body's link.
fn inconsistent(tree: &Tree<'_>, j: usize, body: &[Part], f: &Flaw) -> (Pos, String) {
    let data = &tree.joints[j];
    let link_names = &tree.link_names;
    let culprit = body
        .iter()
        .filter_map(|p| flaw(&p.tensor, p.mass).map(|f| (p.link, f.excess)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map_or(data.child, |(l, _)| l);
    let at = tree.urdf.links[culprit]
        .inertial
        .as_ref()
        .map_or(tree.link_pos(culprit), |x| x.pos);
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
    (at, message)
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
fn flaw(tensor: &Mat3, mass: f64) -> Option<Flaw> {
    let mut p = crate::vecmath::symmetric_eigenvalues(tensor);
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
fn combine(parts: &[Part]) -> (f64, [f64; 3], Mat3) {
    let parts: Vec<&Part> = parts
        .iter()
        .filter(|p| p.mass != 0.0 || p.tensor != Mat3::zeros())
        .collect();
    match parts.as_slice() {
        [] => (0.0, [0.0; 3], Mat3::zeros()),
        [p] => (p.mass, p.com, symmetric(p.tensor)),
        _ => {
            let mass: f64 = parts.iter().map(|p| p.mass).sum();
            let com = if mass > 0.0 {
                let s = parts
                    .iter()
                    .fold(Vec3::zeros(), |s, p| s + Vec3::from(p.com) * p.mass);
                (s / mass).into()
            } else {
                [0.0; 3]
            };
            let c = Vec3::from(com);
            let tensor = parts.iter().fold(Mat3::zeros(), |s, p| {
                let d = Vec3::from(p.com) - c;
                s + p.tensor + (Mat3::identity() * d.dot(&d) - d.outer(&d)) * p.mass
            });
            (mass, com, symmetric(tensor))
        }
    }
}

/// The tensor with its lower triangle taken from the upper one.
fn symmetric(t: Mat3) -> Mat3 {
    Mat3::from_fn(|r, c| if r <= c { t[(r, c)] } else { t[(c, r)] })
}
