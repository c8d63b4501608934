//! The validated robot model: what every algorithm of dynsym reads.
//!
//! A [`Robot`] is only ever built by a loader (`robot::yaml`), which checks it once; everything
//! after takes a `&Robot` and cannot fail on it. Numeric fields are [`Quantity`] expressions over
//! the robot's named [`Parameter`]s, so the same model serves the symbolic derivation (parameters
//! kept as symbols), the numeric one (parameters folded) and the numeric Newton–Euler.
//!
//! Conventions are those of `MATH.md`: standard DH `A = Rz(θ) Tz(d) Tx(a) Rx(α)`, modified DH
//! `A = Rx(α) Tx(a) Rz(θ) Tz(d)`, a general origin `A = T(xyz) Rz(yaw) Ry(pitch) Rx(roll)` followed
//! by the joint's motion about or along `axis`. Revolute: `θ = q + offset`; prismatic:
//! `d = q + offset` (along `axis` for a general origin).

/// The largest magnitude any numeric field of a description may have (SI units): beyond it, derived quantities such as m·r² could overflow f64.
pub const MAX_MAGNITUDE: f64 = 1e12;

/// The largest length (m) a description may give (a DH `a` or `d`, an origin, a centre of mass):
/// the equations combine lengths into products such as m·r² whose rounding grows with r², and
/// at a kilometre a metre-sized arm's mass matrix still keeps ten digits.
pub const MAX_LENGTH: f64 = 1e3;

/// The largest angle (rad) a description may give (a DH twist or angle, roll, pitch, yaw, a
/// revolute offset, the argument of `sin`/`cos`): beyond it the angle's rounding alone passes
/// 1e-13 rad.
pub const MAX_ANGLE: f64 = 1e3;

/// The smallest magnitude a non-zero number of a description, or an intermediate result of a
/// field, may have: the algebra divides by coefficients (reciprocal pivots, common factors), and
/// the reciprocal of a subnormal number such as `1e-320` overflows f64.
pub(crate) const MIN_MAGNITUDE: f64 = 1e-100;

/// A robot: links from the base, each after its parent and carried by its joint (a serial chain,
/// or a kinematic tree).
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    /// The robot's name.
    pub name: String,
    /// Named parameters with their default values, in file order.
    pub parameters: Vec<Parameter>,
    /// Gravity acceleration vector in the base frame, for example `(0, 0, -9.81)`.
    pub gravity: [Quantity; 3],
    /// The links, base to tip; link `i` is moved by joint `i` (coordinate `q_{i+1}`).
    pub links: Vec<Link>,
    /// Named frames rigidly attached to a link or to the immobile base (a URDF's tool frames,
    /// `tool0`, `panda_hand_tcp`, and every other link merged away), in a deterministic order
    /// (a URDF's: the file order of its links; a YAML description's: as written). Their names
    /// are unique and never the name of a link of [`Robot::links`].
    pub frames: Vec<FixedFrame>,
}

/// A frame rigidly attached to a link of the chain, or to the immobile base.
///
/// Its pose is given in the frame of `link`: the frame that [`crate::rnea::Rnea::link_poses`]
/// and the kinematics use for that link (for a URDF, the joint's child link frame after the
/// joint's motion; for DH, the link frame of the convention), so that its pose in the base
/// frame is `link_poses(q)[link] · [rotation xyz; 0 1]`.
#[derive(Clone, Debug, PartialEq)]
pub struct FixedFrame {
    /// The frame's name (for a URDF, the merged link's name).
    pub name: String,
    /// The link of [`Robot::links`] it is attached to (0-based); `None`: the immobile base
    /// (the frame of the root link, the one gravity is given in).
    pub link: Option<usize>,
    /// The frame's origin in the link's frame (m).
    pub xyz: [f64; 3],
    /// The frame's axes in the link's frame: a row-major orthonormal rotation matrix
    /// (`x_link = rotation · x_frame + xyz`).
    pub rotation: [[f64; 3]; 3],
}

impl FixedFrame {
    /// The pose as a homogeneous transform, row-major: `[rotation xyz; 0 0 0 1]`.
    pub fn transform(&self) -> [[f64; 4]; 4] {
        let (r, p) = (&self.rotation, &self.xyz);
        [
            [r[0][0], r[0][1], r[0][2], p[0]],
            [r[1][0], r[1][1], r[1][2], p[1]],
            [r[2][0], r[2][1], r[2][2], p[2]],
            [0.0, 0.0, 0.0, 1.0],
        ]
    }

    /// Roll, pitch, yaw of [`FixedFrame::rotation`] (see [`rotation_rpy`]).
    pub fn rpy(&self) -> [f64; 3] {
        rotation_rpy(&self.rotation)
    }
}

/// The rotation `R = Rz(yaw) Ry(pitch) Rx(roll)` of `rpy = [roll, pitch, yaw]` (URDF's
/// fixed-axis roll, pitch, yaw), row-major.
pub fn rpy_rotation(rpy: [f64; 3]) -> [[f64; 3]; 3] {
    let (sr, cr) = rpy[0].sin_cos();
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

/// Roll, pitch, yaw (`R = Rz(yaw) Ry(pitch) Rx(roll)`, pitch in [−π/2, π/2]) of a rotation
/// matrix, such that [`rpy_rotation`] gives the matrix back to rounding, at gimbal lock too:
/// pitch and yaw are read off the matrix, and roll from what is left of it once they are
/// undone (`Rx(roll) = Ry(pitch)ᵀ Rz(yaw)ᵀ R`), so that an ill-determined yaw near pitch = ±π/2
/// is compensated by the roll. Within 1e-16 of pitch ±π/2 yaw is 0.
pub fn rotation_rpy(r: &[[f64; 3]; 3]) -> [f64; 3] {
    let cp = r[0][0].hypot(r[1][0]);
    // Below 1e-16 (pitch ±π/2 to within the rounding of the f64 of π/2) the yaw is rounding
    // noise: taking it as 0 changes the matrix by at most that much once the roll compensates.
    let yaw = if cp < 1e-16 {
        0.0
    } else {
        r[1][0].atan2(r[0][0])
    };
    rpy_with_yaw(r, yaw)
}

/// Roll, pitch, yaw of a rotation matrix for a given yaw: the pitch read off the matrix, the
/// roll from `Rx(roll) = Ry(pitch)ᵀ Rz(yaw)ᵀ R` (see [`rotation_rpy`]).
pub(crate) fn rpy_with_yaw(r: &[[f64; 3]; 3], yaw: f64) -> [f64; 3] {
    let pitch = (-r[2][0]).atan2(r[0][0].hypot(r[1][0]));
    let (sy, cy) = yaw.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    // Column 1 of M = Ry(p)ᵀ Rz(y)ᵀ R; for M = Rx(roll) it is (0, cos roll, sin roll).
    let (a, b, z) = (
        cy * r[0][1] + sy * r[1][1],
        -sy * r[0][1] + cy * r[1][1],
        r[2][1],
    );
    let roll = (sp * a + cp * z).atan2(b);
    [roll, pitch, yaw]
}

/// A named parameter and its default value.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    /// Its name, as written in the description (`m1`, `ac2`, `g`).
    pub name: String,
    /// Its default value.
    pub value: f64,
}

/// One rigid link and the joint that moves it relative to its parent link.
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    /// The link's name.
    pub name: String,
    /// The link its joint is attached to (Featherstone's λ): an earlier link's index, or `None`
    /// for the immobile base. A serial chain has `parent == i.checked_sub(1)`; a YAML link's
    /// `parent:` or a URDF's whole tree ([`crate::robot::LoadOptions::whole_tree`]) make trees.
    pub parent: Option<usize>,
    /// The joint between the parent link (or the base) and this one.
    pub joint: Joint,
    /// Mass, positive or zero.
    pub mass: Quantity,
    /// Centre of mass in the link frame.
    pub com: [Quantity; 3],
    /// Inertia tensor about the centre of mass, in the link frame.
    pub inertia: Inertia,
}

/// A joint: its kind, where its frame sits, and a constant offset added to its coordinate.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Revolute or prismatic.
    pub kind: JointKind,
    /// How the link frame is placed relative to the previous one.
    pub frame: JointFrame,
    /// Constant added to the joint coordinate: `θ = q + offset` or `d = q + offset`.
    pub offset: Quantity,
    /// The joint's own terms (rotor inertia, friction); all absent for a rigid-body model.
    pub dynamics: JointDynamics,
}

/// The terms a joint adds to the rigid-body dynamics, each absent (zero, and no column of the
/// regressor) unless the description gives it:
///
/// ```text
/// tau_i = (D(q) qdd + C(q, qd) qd + g(q))_i + Ia_i qdd_i + Fv_i qd_i + Fc_i sgn(qd_i)
/// ```
///
/// with `sgn(0) = 0`. The armature `Ia` is part of `D`'s diagonal (and of the kinetic energy);
/// the friction `Fv qd + Fc sgn(qd)` is a loss of power `qd · friction` and enters
/// `nonlinear_effects`, `inverse_dynamics` and `forward_dynamics`, not `C` or `g`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct JointDynamics {
    /// `Ia`: the reflected rotor inertia (kg m², or kg for a prismatic joint), zero or positive.
    pub armature: Option<Quantity>,
    /// `Fv`: the viscous friction coefficient (N m s/rad, or N s/m), zero or positive.
    pub viscous: Option<Quantity>,
    /// `Fc`: the Coulomb friction torque (N m, or N), zero or positive.
    pub coulomb: Option<Quantity>,
}

/// The names of the joint terms, in the order of the regressor's columns after the links'
/// ([`JointDynamics`]): the description's keys and the standard parameters' names.
pub(crate) const JOINT_TERMS: [(&str, &str); 3] =
    [("armature", "ia"), ("viscous", "fv"), ("coulomb", "fc")];

impl JointDynamics {
    /// The three fields in `JOINT_TERMS`' order.
    pub fn fields(&self) -> [&Option<Quantity>; 3] {
        [&self.armature, &self.viscous, &self.coulomb]
    }

    /// The three fields in [`JOINT_TERMS`]' order, mutable.
    pub(crate) fn fields_mut(&mut self) -> [&mut Option<Quantity>; 3] {
        [&mut self.armature, &mut self.viscous, &mut self.coulomb]
    }

    /// Whether any term is given.
    pub fn any(&self) -> bool {
        self.fields().iter().any(|f| f.is_some())
    }
}

/// The kind of a one-degree-of-freedom joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum JointKind {
    /// Rotation about the joint axis by `q + offset`.
    Revolute,
    /// Translation along the joint axis by `q + offset`.
    Prismatic,
}

/// Where the link frame sits relative to the previous link frame.
///
/// In the DH variants the entry that is the joint variable (`theta` of a revolute joint, `d` of a
/// prismatic one) is stored as zero: its value is `q + offset`.
#[derive(Clone, Debug, PartialEq)]
pub enum JointFrame {
    /// Standard DH: `A = Rz(θ) Tz(d) Tx(a) Rx(α)`, the joint axis is the previous frame's z.
    Dh(DhParams),
    /// Modified DH (Craig): `A = Rx(α) Tx(a) Rz(θ) Tz(d)`, the joint axis is this frame's z.
    ModifiedDh(DhParams),
    /// A general origin: `A = T(xyz) R(rpy) M(q)`, where `M` rotates about or translates along
    /// `axis` (a unit vector in the joint frame).
    Origin {
        /// Translation of the joint frame in the previous link frame.
        xyz: [Quantity; 3],
        /// Roll, pitch, yaw: `R = Rz(yaw) Ry(pitch) Rx(roll)`.
        rpy: [Quantity; 3],
        /// Unit joint axis in the joint frame.
        axis: [Quantity; 3],
    },
}

/// The four Denavit–Hartenberg numbers of one link.
#[derive(Clone, Debug, PartialEq)]
pub struct DhParams {
    /// Link length `a` (standard) or `a_{i-1}` (modified).
    pub a: Quantity,
    /// Link twist `α` (standard) or `α_{i-1}` (modified).
    pub alpha: Quantity,
    /// Link offset `d`; zero for a prismatic joint (its variable).
    pub d: Quantity,
    /// Joint angle `θ`; zero for a revolute joint (its variable).
    pub theta: Quantity,
}

/// An inertia tensor about the centre of mass, with `MATH.md`'s signs: the off-diagonal entries
/// are `Ixy = −∫xy dm` and so on (URDF's `ixy`).
#[derive(Clone, Debug, PartialEq)]
pub struct Inertia {
    /// `∫(y²+z²) dm`.
    pub ixx: Quantity,
    /// `∫(x²+z²) dm`.
    pub iyy: Quantity,
    /// `∫(x²+y²) dm`.
    pub izz: Quantity,
    /// `−∫xy dm`.
    pub ixy: Quantity,
    /// `−∫xz dm`.
    pub ixz: Quantity,
    /// `−∫yz dm`.
    pub iyz: Quantity,
}

impl Inertia {
    /// The zero tensor of a point mass.
    pub fn zero() -> Self {
        Inertia {
            ixx: Quantity::zero(),
            iyy: Quantity::zero(),
            izz: Quantity::zero(),
            ixy: Quantity::zero(),
            ixz: Quantity::zero(),
            iyz: Quantity::zero(),
        }
    }

    /// The tensor as a symmetric 3×3 array of its entries.
    pub fn matrix(&self) -> [[&Quantity; 3]; 3] {
        [
            [&self.ixx, &self.ixy, &self.ixz],
            [&self.ixy, &self.iyy, &self.iyz],
            [&self.ixz, &self.iyz, &self.izz],
        ]
    }
}

/// A numeric field of a description: a number, a parameter, or arithmetic of them.
///
/// `Number` holds the value as written; the derivation turns it into an exact decimal rational.
#[derive(Clone, Debug, PartialEq)]
pub enum Quantity {
    /// A literal number.
    Number(f64),
    /// The parameter of this index in [`Robot::parameters`].
    Param(usize),
    /// The constant π.
    Pi,
    /// `−x`.
    Neg(Box<Quantity>),
    /// `x + y`.
    Add(Box<Quantity>, Box<Quantity>),
    /// `x − y`.
    Sub(Box<Quantity>, Box<Quantity>),
    /// `x · y`.
    Mul(Box<Quantity>, Box<Quantity>),
    /// `x / y`.
    Div(Box<Quantity>, Box<Quantity>),
    /// `x ^ n` for an integer `n`.
    Pow(Box<Quantity>, i32),
    /// `sin x`.
    Sin(Box<Quantity>),
    /// `cos x`.
    Cos(Box<Quantity>),
}

impl Quantity {
    /// The number zero.
    pub fn zero() -> Self {
        Quantity::Number(0.0)
    }

    /// Whether this is the literal zero.
    pub fn is_zero(&self) -> bool {
        matches!(self, Quantity::Number(x) if *x == 0.0)
    }

    /// The value with the given parameter values (indexed like [`Robot::parameters`]).
    pub fn eval(&self, params: &[f64]) -> f64 {
        match self {
            Quantity::Number(x) => *x,
            Quantity::Param(i) => params[*i],
            Quantity::Pi => std::f64::consts::PI,
            Quantity::Neg(x) => -x.eval(params),
            Quantity::Add(x, y) => x.eval(params) + y.eval(params),
            Quantity::Sub(x, y) => x.eval(params) - y.eval(params),
            Quantity::Mul(x, y) => x.eval(params) * y.eval(params),
            Quantity::Div(x, y) => x.eval(params) / y.eval(params),
            Quantity::Pow(x, n) => x.eval(params).powi(*n),
            Quantity::Sin(x) => x.eval(params).sin(),
            Quantity::Cos(x) => x.eval(params).cos(),
        }
    }
}

impl Robot {
    /// Degrees of freedom: one per link.
    pub fn dof(&self) -> usize {
        self.links.len()
    }

    /// Whether every link's parent is the link before it (the first's the base): a serial
    /// chain.
    pub fn is_serial(&self) -> bool {
        self.links
            .iter()
            .enumerate()
            .all(|(i, l)| l.parent == i.checked_sub(1))
    }

    /// Whether any joint has friction (`viscous` or `coulomb`): then `friction` is generated.
    pub fn has_friction(&self) -> bool {
        self.links
            .iter()
            .any(|l| l.joint.dynamics.viscous.is_some() || l.joint.dynamics.coulomb.is_some())
    }

    /// The joint terms the description gives, in the order of the regressor's columns: per
    /// joint (0-based) the index into `JOINT_TERMS` of each field present.
    pub fn joint_terms(&self) -> Vec<(usize, usize)> {
        let mut out = Vec::new();
        for (i, l) in self.links.iter().enumerate() {
            for (k, f) in l.joint.dynamics.fields().iter().enumerate() {
                if f.is_some() {
                    out.push((i, k));
                }
            }
        }
        out
    }

    /// The same robot with every inertial field that is a number — per link `i` (1-based) its
    /// mass, centre of mass and inertia about it — made a parameter of that value, named
    /// `m{i}`, `cx{i}`, `cy{i}`, `cz{i}`, `ixx{i}`, `iyy{i}`, `izz{i}`, `ixy{i}`, `ixz{i}`,
    /// `iyz{i}` (with `_` appended while a name is taken): ten per link, and the joint terms the
    /// description gives (`ia{i}`, `fv{i}`, `fc{i}`, [`JointDynamics`]), for code whose
    /// controller changes them at run time or that identifies them. Fields that already use
    /// parameters are kept.
    pub fn with_symbolic_inertia(&self) -> Robot {
        self.symbolic_inertia_where(|_| true)
    }

    /// [`Robot::with_symbolic_inertia`] for the links of these names only (a payload carried
    /// by the last link, say), the others' values folded as before; an unknown name is an error
    /// that lists the chain's links.
    pub fn with_symbolic_inertia_of(&self, links: &[&str]) -> Result<Robot, String> {
        let mut chosen = vec![false; self.links.len()];
        for name in links {
            let Some(i) = self.links.iter().position(|l| l.name == *name) else {
                let all: Vec<&str> = self.links.iter().map(|l| l.name.as_str()).collect();
                return Err(format!(
                    "no link `{name}` in the chain to make symbolic; its links are {}",
                    super::error::name_list(&all)
                ));
            };
            chosen[i] = true;
        }
        Ok(self.symbolic_inertia_where(|i| chosen[i]))
    }

    fn symbolic_inertia_where(&self, pick: impl Fn(usize) -> bool) -> Robot {
        let mut robot = self.clone();
        let mut taken: std::collections::HashSet<String> =
            robot.parameters.iter().map(|p| p.name.clone()).collect();
        let mut parameters = std::mem::take(&mut robot.parameters);
        for (i, link) in robot.links.iter_mut().enumerate() {
            if !pick(i) {
                continue;
            }
            let inertia = &mut link.inertia;
            let [cx, cy, cz] = &mut link.com;
            let fields: [(&str, &mut Quantity); 10] = [
                ("m", &mut link.mass),
                ("cx", cx),
                ("cy", cy),
                ("cz", cz),
                ("ixx", &mut inertia.ixx),
                ("iyy", &mut inertia.iyy),
                ("izz", &mut inertia.izz),
                ("ixy", &mut inertia.ixy),
                ("ixz", &mut inertia.ixz),
                ("iyz", &mut inertia.iyz),
            ];
            let joint = link.joint.dynamics.fields_mut().into_iter();
            let joint = joint
                .zip(JOINT_TERMS)
                .filter_map(|(f, (_, name))| f.as_mut().map(|q| (name, q)));
            for (field, q) in fields.into_iter().chain(joint) {
                let Quantity::Number(value) = *q else {
                    continue;
                };
                let mut name = format!("{field}{}", i + 1);
                while taken.contains(&name) {
                    name.push('_');
                }
                taken.insert(name.clone());
                *q = Quantity::Param(parameters.len());
                parameters.push(Parameter { name, value });
            }
        }
        robot.parameters = parameters;
        robot
    }

    /// The parameters' default values, indexed like [`Robot::parameters`].
    pub fn parameter_values(&self) -> Vec<f64> {
        self.parameters.iter().map(|p| p.value).collect()
    }

    /// Evaluates a quantity at the parameters' default values.
    pub fn value(&self, q: &Quantity) -> f64 {
        q.eval(&self.parameter_values())
    }

    /// The fixed frame of this name ([`Robot::frames`]), if there is one.
    pub fn frame(&self, name: &str) -> Option<&FixedFrame> {
        self.frames.iter().find(|f| f.name == name)
    }
}

/// Whether a description's parameters stay symbols or are replaced by their values before
/// deriving (every derivation takes one; `kinematics` re-exports it).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Mode {
    /// Named parameters stay symbols (`m1`, `a1`); literal numbers are folded.
    #[default]
    Symbolic,
    /// Every parameter is replaced by its value: far smaller expressions.
    Numeric,
}
