//! The bundled Franka Emika Panda (`robots/panda.urdf`, cut at `panda_hand`) as an [`Arm`] for
//! the planner, through the functions the derive generates.

use crate::planner::{Arm, Points};

/// The Panda's kinematics, generated at compile time from the bundled URDF (the path is
/// relative to this crate's directory, `dynsym/`).
#[derive(dynsym::Dynamics)]
#[dynsym(
    path = "../robots/panda.urdf",
    tip = "panda_hand",
    numeric,
    functions = "link_poses, link_origin_jacobians"
)]
struct Panda;

/// Joint limits (rad), copied from the `<limit lower=… upper=…>` of `panda_joint1` …
/// `panda_joint7` in `robots/panda.urdf` (the test `limits_are_the_urdfs` compares them).
pub(crate) const LIMITS: [(f64, f64); 7] = [
    (-2.8973, 2.8973),
    (-1.7628, 1.7628),
    (-2.8973, 2.8973),
    (-3.0718, -0.0698),
    (-2.8973, 2.8973),
    (-0.0175, 3.7525),
    (-2.8973, 2.8973),
];

/// Two points on the hand in `panda_link7`'s frame. The hand sits behind fixed joints: the
/// flange 0.107 m along z (`panda_joint8`), the hand turned by −π/4 about z
/// (`panda_hand_joint`), its TCP 0.1034 m further along z (`panda_hand_tcp_joint`).
/// - [`HAND_POINTS`]`[0]`: the TCP, between the fingertips, on joint 7's axis.
/// - [`HAND_POINTS`]`[1]`: the hand's side, 0.1 m along the hand's y axis (about half the
///   hand's width) and 0.06 m from the flange. The one control point off joint 7's axis: no
///   link origin moves with q₇; its 0.1 m lever makes the attraction turn q₇ to the goal.
pub(crate) const HAND_POINTS: [[f64; 3]; 2] = {
    // The hand's y axis in link-7 axes: Rz(−π/4) (0, 1, 0) = (sin π/4, cos π/4, 0).
    let s = std::f64::consts::FRAC_1_SQRT_2;
    [[0.0, 0.0, 0.107 + 0.1034], [0.1 * s, 0.1 * s, 0.107 + 0.06]]
};

/// The Panda: control points 0–6 the origins of `panda_link1` … `panda_link7`, 7 and 8 the
/// [`HAND_POINTS`].
pub(crate) struct PandaArm;

/// The planner's control points from the link poses and the origins' Jacobians.
///
/// A point `h` on link 7 has the Jacobian column `J₇[:, j] + z_j × (h − o₇)`, with `z_j` joint
/// `j`'s axis in the base frame, the z axis of link `j`'s pose (every Panda joint turns about
/// its child link's z, `<axis xyz="0 0 1"/>`).
pub(crate) fn control_points(
    poses: &[[[f64; 4]; 4]; 7],
    origin_jacobians: &[[[f64; 7]; 3]; 7],
) -> Points<7, 9> {
    let mut pos = [[0.0; 3]; 9];
    let mut jac = [[[0.0; 7]; 3]; 9];
    for i in 0..7 {
        pos[i] = [poses[i][0][3], poses[i][1][3], poses[i][2][3]];
        jac[i] = origin_jacobians[i];
    }
    let t7 = &poses[6];
    for (k, h) in HAND_POINTS.iter().enumerate() {
        let i = 7 + k;
        pos[i] = std::array::from_fn(|r| t7[r][3] + (0..3).map(|c| t7[r][c] * h[c]).sum::<f64>());
        let lever: [f64; 3] = std::array::from_fn(|r| pos[i][r] - pos[6][r]);
        for j in 0..7 {
            let z = [poses[j][0][2], poses[j][1][2], poses[j][2][2]];
            let zxl = [
                z[1] * lever[2] - z[2] * lever[1],
                z[2] * lever[0] - z[0] * lever[2],
                z[0] * lever[1] - z[1] * lever[0],
            ];
            for r in 0..3 {
                jac[i][r][j] = origin_jacobians[6][r][j] + zxl[r];
            }
        }
    }
    Points { pos, jac }
}

impl Arm<7, 9> for PandaArm {
    fn points(&self, q: &[f64; 7]) -> Points<7, 9> {
        let p = PandaParams::default();
        control_points(
            &Panda::link_poses(q, &p),
            &Panda::link_origin_jacobians(q, &p),
        )
    }

    fn limits(&self) -> [(f64, f64); 7] {
        LIMITS
    }

    /// The arm's skeleton between distinct points (links 1–2 and 5–6 share their origins).
    fn segments(&self) -> &[(usize, usize)] {
        &[(1, 2), (2, 3), (3, 4), (5, 6), (6, 7), (6, 8)]
    }

    fn point_names(&self) -> [&'static str; 9] {
        [
            "the origin of panda_link1",
            "the origin of panda_link2",
            "the origin of panda_link3",
            "the origin of panda_link4",
            "the origin of panda_link5",
            "the origin of panda_link6",
            "the origin of panda_link7",
            "the hand's TCP",
            "the hand's side",
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Configurations inside the limits, away from the Panda's singularities.
    const QS: [[f64; 7]; 3] = [
        [0.1, -0.4, 0.3, -2.0, 0.2, 1.8, 0.6],
        [-1.2, 0.7, -0.9, -1.1, 1.4, 0.5, -2.0],
        [2.0, 1.2, 1.5, -2.8, -2.1, 3.1, 2.5],
    ];

    #[test]
    fn limits_are_the_urdfs() {
        let urdf =
            std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/panda.urdf"))
                .unwrap();
        let attr = |tag: &str, name: &str| -> f64 {
            let at = tag.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
            tag[at..tag[at..].find('"').unwrap() + at].parse().unwrap()
        };
        for (j, &(lo, hi)) in LIMITS.iter().enumerate() {
            let joint = format!("<joint name=\"panda_joint{}\" type=\"revolute\">", j + 1);
            let from = urdf.find(&joint).unwrap();
            let limit = &urdf[from + urdf[from..].find("<limit ").unwrap()..];
            let limit = &limit[..limit.find("/>").unwrap()];
            assert_eq!(
                (attr(limit, "lower"), attr(limit, "upper")),
                (lo, hi),
                "joint {}",
                j + 1
            );
        }
    }

    #[test]
    fn derived_kinematics_are_the_urdfs_frames() {
        // The adapter's reading of the derived functions (link i is panda_link{i+1}, joint axes
        // along each link's z) against the URDF's chain written out by hand.
        let p = PandaParams::default();
        for q in &QS {
            let (t, tf) = (Panda::link_poses(q, &p), crate::urdf_fk::link_poses(q));
            let (j, jf) = (
                Panda::link_origin_jacobians(q, &p),
                crate::urdf_fk::link_origin_jacobians(q),
            );
            for i in 0..7 {
                for r in 0..3 {
                    for c in 0..4 {
                        assert!((t[i][r][c] - tf[i][r][c]).abs() < 1e-12, "T{i}[{r}][{c}]");
                    }
                    for c in 0..7 {
                        assert!((j[i][r][c] - jf[i][r][c]).abs() < 1e-12, "J{i}[{r}][{c}]");
                    }
                }
            }
        }
    }

    #[test]
    fn control_point_jacobians_are_the_derivatives_of_the_points() {
        // Central differences of the positions (the derived poses and the hand offsets) against
        // the derived origin Jacobians and the hand points' z_j × lever columns.
        let h = 1e-6;
        for q in &QS {
            let pts = PandaArm.points(q);
            for j in 0..7 {
                let (mut qp, mut qm) = (*q, *q);
                qp[j] += h;
                qm[j] -= h;
                let (a, b) = (PandaArm.points(&qp).pos, PandaArm.points(&qm).pos);
                for i in 0..9 {
                    for r in 0..3 {
                        let fd = (a[i][r] - b[i][r]) / (2.0 * h);
                        assert!(
                            (fd - pts.jac[i][r][j]).abs() < 1e-8,
                            "q {q:?} point {i} row {r} joint {j}: {} vs {fd}",
                            pts.jac[i][r][j]
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn q7_moves_only_the_hand_side() {
        let pts = PandaArm.points(&QS[0]);
        for i in 0..8 {
            assert!((0..3).all(|r| pts.jac[i][r][6].abs() < 1e-15), "point {i}");
        }
        assert!((0..3).map(|r| pts.jac[8][r][6].abs()).sum::<f64>() > 0.05);
    }
}
