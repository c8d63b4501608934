//! Rigid transforms: rotations from roll, pitch, yaw and axis–angle, and [`Pose`].

use super::read::Origin;
use crate::vecmath::{Mat3, Vec3};

fn rot_x(a: f64) -> Mat3 {
    let (s, c) = a.sin_cos();
    Mat3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

fn rot_y(a: f64) -> Mat3 {
    let (s, c) = a.sin_cos();
    Mat3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
}

fn rot_z(a: f64) -> Mat3 {
    let (s, c) = a.sin_cos();
    Mat3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// `R = Rz(yaw) Ry(pitch) Rx(roll)`.
fn rpy_matrix(rpy: [f64; 3]) -> Mat3 {
    rot_z(rpy[2]) * rot_y(rpy[1]) * rot_x(rpy[0])
}

/// Roll, pitch, yaw of a rotation matrix (`R = Rz(yaw) Ry(pitch) Rx(roll)`); at pitch ±π/2,
/// yaw is 0.
fn matrix_rpy(r: &Mat3) -> [f64; 3] {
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
pub(super) fn axis_angle(axis: [f64; 3], angle: f64) -> Mat3 {
    let k = Vec3::from(axis);
    let kx = k.cross_matrix();
    let (s, c) = angle.sin_cos();
    Mat3::identity() + kx * s + kx * kx * (1.0 - c)
}

/// A rigid transform `x_parent = R x_child + p`. `rpy` is kept exactly as written where it is
/// known (a URDF origin, or a composition in which one rotation is the identity).
#[derive(Clone, Debug)]
pub(super) struct Pose {
    pub(super) xyz: [f64; 3],
    pub(super) rpy: Option<[f64; 3]>,
    pub(super) rot: Mat3,
    /// Whether `rot` is exactly the identity.
    pub(super) no_rotation: bool,
}

impl Pose {
    pub(super) fn identity() -> Pose {
        Pose {
            xyz: [0.0; 3],
            rpy: Some([0.0; 3]),
            rot: Mat3::identity(),
            no_rotation: true,
        }
    }

    pub(super) fn origin(o: &Origin) -> Pose {
        let rpy = o.rpy;
        let no_rotation = rpy == [0.0; 3];
        Pose {
            xyz: o.xyz,
            rpy: Some(rpy),
            rot: if no_rotation {
                Mat3::identity()
            } else {
                rpy_matrix(rpy)
            },
            no_rotation,
        }
    }

    pub(super) fn rotation(rot: Mat3) -> Pose {
        Pose {
            xyz: [0.0; 3],
            rpy: None,
            rot,
            no_rotation: false,
        }
    }

    pub(super) fn translation(xyz: [f64; 3]) -> Pose {
        Pose {
            xyz,
            ..Pose::identity()
        }
    }

    /// `self · v` for a point `v`; exact where `self` does not rotate.
    pub(super) fn apply(&self, v: [f64; 3]) -> [f64; 3] {
        if v == [0.0; 3] {
            return self.xyz;
        }
        let w = if self.no_rotation {
            v
        } else {
            (self.rot * Vec3::from(v)).into()
        };
        if self.xyz == [0.0; 3] {
            return w;
        }
        [self.xyz[0] + w[0], self.xyz[1] + w[1], self.xyz[2] + w[2]]
    }

    /// `self · other`.
    pub(super) fn then(&self, other: &Pose) -> Pose {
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

    pub(super) fn rpy(&self) -> [f64; 3] {
        self.rpy.unwrap_or_else(|| matrix_rpy(&self.rot))
    }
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
            assert!((r - back).max_abs() < 1e-14, "{rpy:?}");
        }
    }
}
