//! The Panda's forward kinematics written out from `robots/panda.urdf`'s joint origins, for the
//! tests: an oracle for the derived `link_poses` and `link_origin_jacobians`.

/// `(xyz, roll)` of `<origin>` of `panda_joint1` … `panda_joint7` (pitch and yaw are 0).
const ORIGINS: [([f64; 3], f64); 7] = {
    use std::f64::consts::FRAC_PI_2 as H;
    [
        ([0.0, 0.0, 0.333], 0.0),
        ([0.0, 0.0, 0.0], -H),
        ([0.0, -0.316, 0.0], H),
        ([0.0825, 0.0, 0.0], H),
        ([-0.0825, 0.384, 0.0], -H),
        ([0.0, 0.0, 0.0], H),
        ([0.088, 0.0, 0.0], H),
    ]
};

fn mul(a: &[[f64; 4]; 4], b: &[[f64; 4]; 4]) -> [[f64; 4]; 4] {
    std::array::from_fn(|r| std::array::from_fn(|c| (0..4).map(|k| a[r][k] * b[k][c]).sum()))
}

/// Pose of each link frame: `T_i = T_{i−1} · Trans(xyz) · Rx(roll) · Rz(q_i)`.
pub(crate) fn link_poses(q: &[f64; 7]) -> [[[f64; 4]; 4]; 7] {
    let mut t = [
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    let mut out = [[[0.0; 4]; 4]; 7];
    for i in 0..7 {
        let ([x, y, z], roll) = ORIGINS[i];
        let (sr, cr) = roll.sin_cos();
        let joint = [
            [1.0, 0.0, 0.0, x],
            [0.0, cr, -sr, y],
            [0.0, sr, cr, z],
            [0.0, 0.0, 0.0, 1.0],
        ];
        let (s, c) = q[i].sin_cos();
        let rot = [
            [c, -s, 0.0, 0.0],
            [s, c, 0.0, 0.0],
            [0.0, 0.0, 1.0, 0.0],
            [0.0, 0.0, 0.0, 1.0],
        ];
        t = mul(&mul(&t, &joint), &rot);
        out[i] = t;
    }
    out
}

/// `[i][r][j]`: column `j` of link `i`'s origin Jacobian, `z_j × (o_i − o_j)` for `j ≤ i`.
pub(crate) fn link_origin_jacobians(q: &[f64; 7]) -> [[[f64; 7]; 3]; 7] {
    let t = link_poses(q);
    let mut jac = [[[0.0; 7]; 3]; 7];
    for i in 0..7 {
        for j in 0..=i {
            let z = [t[j][0][2], t[j][1][2], t[j][2][2]];
            let d = [0, 1, 2].map(|r| t[i][r][3] - t[j][r][3]);
            let c = [
                z[1] * d[2] - z[2] * d[1],
                z[2] * d[0] - z[0] * d[2],
                z[0] * d[1] - z[1] * d[0],
            ];
            for r in 0..3 {
                jac[i][r][j] = c[r];
            }
        }
    }
    jac
}
