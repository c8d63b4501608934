//! The chain's bodies as a [`Robot`], with the [`Import`] report of what the conversion did.

use super::pose::Pose;
use super::read::Kind;
use super::reduce::{Bodies, Body, Chain, Frame, Inertias, Locked};
use super::tree::Tree;
use super::{GRAVITY, Import};
use crate::robot::model::{
    FixedFrame, Inertia, Joint, JointFrame, JointKind, Link, Quantity, Robot,
};

/// The robot and the report: one link per coordinate, the links merged away as fixed frames
/// (in file order), gravity along −z of the root link's frame.
pub(super) fn import(
    tree: &Tree<'_>,
    chain: &Chain,
    locked: Locked,
    bodies: &Bodies,
    inertias: Inertias,
    joint_friction: bool,
) -> Import {
    let joints = &tree.joints;
    let link_names = &tree.link_names;
    let links = chain
        .joints
        .iter()
        .zip(&bodies.pre)
        .zip(&inertias.bodies)
        .zip(&bodies.parent)
        .map(|(((&j, pre), body), &parent)| {
            let mut link = link(tree, j, pre, body, joint_friction);
            link.parent = parent;
            link
        })
        .collect();
    let frames = frames(tree, &bodies.frames);
    let names = |links: &[usize]| -> Vec<String> {
        links.iter().map(|&l| link_names[l].to_owned()).collect()
    };
    let mut merged: Vec<Vec<String>> = bodies.links.iter().map(|b| names(b)).collect();
    let base_links = merged.remove(0);
    let mut warnings = locked.warnings;
    warnings.extend(inertias.warnings);
    Import {
        robot: Robot {
            name: tree.name.clone(),
            parameters: Vec::new(),
            gravity: [number(0.0), number(0.0), number(-GRAVITY)],
            links,
            frames,
        },
        root: link_names[tree.root].to_owned(),
        tip: link_names[chain.tip].to_owned(),
        joints: chain
            .joints
            .iter()
            .map(|&j| joints[j].urdf.name.clone())
            .collect(),
        joint_types: chain
            .joints
            .iter()
            .map(|&j| joints[j].kind.name().to_owned())
            .collect(),
        dynamics_joints: chain
            .joints
            .iter()
            .filter(|&&j| joints[j].urdf.dynamics.is_some())
            .map(|&j| joints[j].urdf.name.clone())
            .collect(),
        locked: locked.list,
        merged,
        base_links,
        notes: tree.notes.clone(),
        warnings,
        angles: crate::robot::Angles::default(),
    }
}

/// The link of the coordinate of joint `j`: `pre`, its joint's origin; `body`, its inertia.
fn link(tree: &Tree<'_>, j: usize, pre: &Pose, body: &Body, joint_friction: bool) -> Link {
    let data = &tree.joints[j];
    let kind = match data.kind {
        Kind::Prismatic => JointKind::Prismatic,
        _ => JointKind::Revolute,
    };
    let t = |r: usize, c: usize| number(body.tensor[(r, c)]);
    Link {
        name: tree.link_names[data.child].to_owned(),
        // The caller's.
        parent: None,
        joint: Joint {
            kind,
            frame: JointFrame::Origin {
                xyz: vector(pre.xyz),
                rpy: vector(pre.rpy()),
                axis: vector(data.axis),
            },
            offset: Quantity::zero(),
            dynamics: match (&data.urdf.dynamics, joint_friction) {
                (Some(([damping, friction], _)), true) => crate::robot::JointDynamics {
                    armature: None,
                    viscous: Some(number(*damping)),
                    coulomb: Some(number(*friction)),
                },
                _ => crate::robot::JointDynamics::default(),
            },
        },
        mass: number(body.mass),
        com: vector(body.com),
        inertia: Inertia {
            ixx: t(0, 0),
            iyy: t(1, 1),
            izz: t(2, 2),
            ixy: t(0, 1),
            ixz: t(0, 2),
            iyz: t(1, 2),
        },
    }
}

/// The links merged away as fixed frames, in file order.
fn frames(tree: &Tree<'_>, frames: &[Frame]) -> Vec<FixedFrame> {
    let mut frames: Vec<&Frame> = frames.iter().collect();
    frames.sort_by_key(|f| f.link);
    frames
        .into_iter()
        .map(|f| FixedFrame {
            name: tree.link_names[f.link].to_owned(),
            link: f.body.checked_sub(1),
            xyz: f.pose.xyz.map(clean),
            rotation: std::array::from_fn(|r| std::array::from_fn(|c| clean(f.pose.rot[(r, c)]))),
        })
        .collect()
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
