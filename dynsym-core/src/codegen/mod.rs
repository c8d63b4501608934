//! Code generation: the functions a controller calls, as straight-line programs.
//!
//! [`CATALOGUE`] lists every generated function (name, documentation, arguments, result shape,
//! the forms its expressions may take); [`Functions::with`] derives the ones a [`Selection`]
//! names, each in the cheapest of its affordable forms, over compact expressions (products of
//! sums kept, every shared subexpression one node), which grow polynomially with the joints.
//! Each entry's forms are listed once, in its [`catalogue::Spec`]; `dynsym program` prints the
//! one chosen for a robot.
//!
//! The expanded closed forms are tried only for at most `catalogue::CLOSED_FORM_MAX_DOF`
//! joints and within `catalogue::CLOSED_FORM_BUDGET` (tens of milliseconds).
//!
//! [`Program::new`] schedules the expressions of one function as straight-line code (every node
//! once, sines and cosines of one angle together, in id order) and counts its operations;
//! [`rust`] emits it as Rust.

pub mod angles;
pub mod catalogue;
mod counts;
pub mod derive;
pub mod krate;
pub mod prepare;
mod program;
pub use counts::{ModelCounts, model_counts};
pub(crate) use krate::check_mass_matrix;
pub mod rust;
pub mod trig;

pub use catalogue::{CATALOGUE, ClosedForms, Selection, Spec, UnknownFunction, select};
pub use program::{OpCounts, Operand, Program, Rhs, Stmt, Var};

use catalogue::Builder;

use crate::expr::{ExprId, Pool, Symbol};
use crate::kinematics::Mode;
use crate::robot::Robot;
use rustc_hash::FxHashSet;

/// Why code cannot be generated for a robot that loaded: the description is valid (`derive`,
/// `eval` and `latex` work), but one of the generated functions would not be defined.
#[derive(Clone, Debug, PartialEq)]
pub enum Error {
    /// The mass matrix `D` is singular at the parameters' defaults (at configuration `q`), so
    /// `forward_dynamics` is undefined: joint `joint` (0-based; it moves link `link`) moves no
    /// mass or inertia that the joints before it do not.
    SingularMassMatrix {
        /// The joint's index, 0-based (coordinate `q{joint + 1}`).
        joint: usize,
        /// The link it moves.
        link: String,
        /// Where `D` was found singular.
        q: Vec<f64>,
    },
    /// A parameter's name cannot be a field of `Params` (a keyword or not an identifier); the
    /// loaders refuse such names at the description's line.
    ParameterName {
        /// The name.
        name: String,
    },
    /// A constant of a generated function overflowed `f64` (the description's values are too
    /// large; the loaders bound them by [`crate::robot::MAX_MAGNITUDE`]).
    NonFinite {
        /// The function.
        function: String,
    },
    /// The base parameters fitted to the numeric Newton–Euler's torques (for a generated
    /// crate's recorded values) leave a residual: the base regressor does not reproduce the
    /// dynamics, which no description should cause.
    BaseFit {
        /// The largest residual, relative to the largest torque.
        residual: f64,
    },
    /// A `base_*` function was asked for, and the robot's base parameters are past the rank
    /// analysis' limit ([`crate::regressor::check_rank_size`]).
    RankTooLarge(crate::regressor::RankTooLarge),
    /// A `base_*` function was asked for, and this build of the core leaves out the rank
    /// analysis that finds the base parameters (its `base-parameters` feature: the derive's
    /// default).
    NoBaseParameters {
        /// The function asked for.
        function: String,
    },
    /// `friction` was asked for by name, and the robot gives no joint friction.
    NoFriction {
        /// The robot's name.
        robot: String,
    },
    /// The selected functions return more numbers than code is emitted for (each is at least
    /// one assignment; `MAX_STATEMENTS_EMITTED`), known before anything is built.
    TooManyResults {
        /// The robot's joints.
        dof: usize,
        /// The numbers the functions return (at least).
        results: usize,
        /// The limit passed.
        limit: usize,
    },
    /// The generated functions outgrow a limit: their expressions while `function` is built
    /// ([`Options::pool_limit`], in bytes), or the straight-line statements of the functions
    /// while they are emitted (`MAX_STATEMENTS_EMITTED`).
    TooLarge {
        /// The robot's joints.
        dof: usize,
        /// The function being built, or `None` for the statements of all of them.
        function: Option<&'static str>,
        /// How large it had grown: bytes of expressions, or statements.
        size: usize,
        /// The limit passed.
        limit: usize,
    },
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Error::SingularMassMatrix { joint, link, q } => {
                let q: Vec<String> = q.iter().map(|x| format!("{x:.3}")).collect();
                write!(
                    f,
                    "the mass matrix D is singular (at q = [{}]): joint {} (q{}, moving link `{link}`) moves no mass or inertia that the joints before it do not, so `forward_dynamics` (D qdd = tau − C qd − g) is undefined\n  help: give link `{link}` (or a link after it) a mass and an inertia, or remove joint {} (in YAML, merge link `{link}` into the one before; from a URDF, `--lock` it or choose an earlier `--tip`); `dynsym derive`, `eval` and `latex` work as it is",
                    q.join(", "),
                    joint + 1,
                    joint + 1,
                    joint + 1
                )
            }
            Error::RankTooLarge(e) => write!(f, "{e}"),
            Error::NoBaseParameters { function } => write!(
                f,
                "`{function}` needs the robot's base parameters, which the derive finds only with dynsym's `base-parameters` feature (it builds nalgebra into the derive)\n  help: in Cargo.toml, `dynsym = {{ version = \"…\", features = [\"base-parameters\"] }}` (or the path you use, with `features = [\"base-parameters\"]`); or leave `{function}` out of `functions = \"…\"` (`all` includes it)"
            ),
            Error::BaseFit { residual } => write!(
                f,
                "the base regressor does not reproduce the Newton–Euler's torques: the base parameters' least-squares fit leaves {residual:.1e} of the torques, so the generated crate's recorded base parameters would be wrong\n  help: this is a defect of dynsym, not of the description; generate the crate without the `base_*` functions (`--functions` without them) and report the description"
            ),
            Error::ParameterName { name } => write!(
                f,
                "parameter `{name}` cannot name a field of the generated `Params` (a Rust keyword, or not an identifier)\n  help: rename the parameter"
            ),
            Error::NoFriction { robot } => write!(
                f,
                "`friction` was asked for, and robot `{robot}` has no joint friction (its friction torques would be zero): no such function is generated\n  help: give joints `viscous:` and/or `coulomb:` friction (YAML; robots/README.md, \"Joint terms\"), or for a URDF read its <dynamics damping friction> with --urdf-friction (the derive: `urdf_friction`); or leave `friction` out of the list (`all` includes it only for a robot with friction)"
            ),
            Error::NonFinite { function } => write!(
                f,
                "a constant of `{function}` overflows f64: the description's values are too large\n  help: keep every value within ±{:e} (SI units: m, kg, kg·m²)",
                crate::robot::MAX_MAGNITUDE
            ),
            Error::TooLarge {
                dof,
                function: Some(function),
                size,
                limit,
            } => write!(
                f,
                "the generated functions of this {dof}-joint chain grow too large: building `{function}` passed {} MB of expressions (the limit is {} MB)\n  help: ask for fewer functions (`--functions gravity,inverse_dynamics`: the Newton–Euler ones grow linearly with the joints, the matrices quadratically), or use `dynsym eval --rnea` (numeric Newton–Euler, any length)",
                size / 1_000_000,
                limit / 1_000_000
            ),
            Error::TooManyResults {
                dof,
                results,
                limit,
            } => write!(
                f,
                "the generated code of this {dof}-joint chain is too large: its functions return {results} numbers (an assignment each), more than the {limit} statements that are emitted; nothing was built\n  help: ask for fewer functions (`--functions gravity,inverse_dynamics`: the Newton–Euler ones return N numbers, the matrices N²), or use `dynsym eval` (the same expressions, evaluated without code) or `dynsym eval --rnea`"
            ),
            Error::TooLarge {
                dof,
                function: None,
                size,
                limit,
            } => write!(
                f,
                "the generated code of this {dof}-joint chain is too large: {size} statements, more than the {limit} that are emitted\n  help: ask for fewer functions (`--functions gravity,inverse_dynamics`: the Newton–Euler ones grow linearly with the joints, the matrices quadratically), or use `dynsym eval` (the same expressions, evaluated without code) or `dynsym eval --rnea`"
            ),
        }
    }
}

/// The most bytes of expressions ([`crate::expr::Pool::bytes`]) that [`Functions::with`] builds
/// by default ([`Options::pool_limit`]): a 1,000-link spatial chain's `dynsym eval` fits, its
/// default functions for `dynsym rust` pass it while building
/// `link_origin_jacobians`; past it the build stops at once with [`Error::TooLarge`] rather than
/// exhausting memory.
pub(crate) const POOL_LIMIT: usize = 4_000_000_000;

/// The most straight-line statements (over every function) that the module emitters turn into
/// Rust ([`rust::module_tokens`]; `dynsym program` prints as many): tokens and formatting take
/// a few kilobytes per statement, so this keeps an emission's memory to a few gigabytes.
pub(crate) const MAX_STATEMENTS_EMITTED: usize = 800_000;

/// [`Error::TooLarge`] if the programs have more than `MAX_STATEMENTS_EMITTED` statements.
pub fn check_emitted_size(dof: usize, programs: &[Program]) -> Result<(), Error> {
    check_emitted_size_within(dof, programs, MAX_STATEMENTS_EMITTED)
}

/// [`Error::TooLarge`] if the programs have more than `limit` statements.
pub(crate) fn check_emitted_size_within(
    dof: usize,
    programs: &[Program],
    limit: usize,
) -> Result<(), Error> {
    let size: usize = programs.iter().map(|p| p.stmts.len()).sum();
    if size > limit {
        return Err(Error::TooLarge {
            dof,
            function: None,
            size,
            limit,
        });
    }
    Ok(())
}

/// [`Error::TooManyResults`] if the selected functions return more than `limit` numbers: each
/// is an assignment of the emitted code, as costly as a statement, so past the limit the code
/// could never be emitted, and nothing is built. The count is a lower bound known from the
/// joints alone (the rigid-body parameters, `10 N`, and no base parameters).
pub(crate) fn check_results_emittable(
    robot: &Robot,
    selection: &Selection,
    limit: usize,
) -> Result<(), Error> {
    let dof = robot.dof();
    let results: usize = selection
        .specs()
        .filter(|s| s.applies_to(robot))
        .map(|s| s.shape.len(Sizes::from(dof)))
        .sum();
    if results > limit {
        return Err(Error::TooManyResults {
            dof,
            results,
            limit,
        });
    }
    Ok(())
}

impl std::error::Error for Error {}

/// Every constant of the programs is finite, or the function where one is not.
fn check_finite(pool: &Pool, roots: &[(&str, &[ExprId])]) -> Result<(), Error> {
    let bad = pool.non_finite();
    match roots
        .iter()
        .find(|(_, ids)| ids.iter().any(|id| bad[id.index()]))
    {
        Some((name, _)) => Err(Error::NonFinite {
            function: (*name).to_owned(),
        }),
        None => Ok(()),
    }
}

/// What each argument of a generated function is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Arg {
    /// Joint positions `q`.
    Q,
    /// Joint velocities `qd`.
    Qd,
    /// Joint accelerations `qdd`.
    Qdd,
    /// Joint forces and torques `tau`.
    Tau,
    /// The base parameters `beta` (`B` of them, [`crate::regressor::base_parameters`]).
    Beta,
}

impl Arg {
    /// Its length: `N`, or `B` for [`Arg::Beta`].
    pub fn len(self, sizes: Sizes) -> usize {
        match self {
            Arg::Beta => sizes.base,
            _ => sizes.dof,
        }
    }

    /// Its name in the generated code (`q`, `qd`, `qdd`, `tau`, `beta`).
    pub fn name(self) -> &'static str {
        match self {
            Arg::Q => "q",
            Arg::Qd => "qd",
            Arg::Qdd => "qdd",
            Arg::Tau => "tau",
            Arg::Beta => "beta",
        }
    }
}

/// One dimension of a result array.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dim {
    /// The degrees of freedom `N`.
    Dof,
    /// A fixed length (4 for a homogeneous transform, 6 for a twist, 3 for a point).
    Fixed(usize),
    /// The number of standard parameters `P`: ten per link and the joint terms the description
    /// gives (`crate::regressor::standard_names`).
    Standard,
    /// The number of base parameters `B` ([`crate::regressor::base_parameters`]).
    Base,
}

/// What a result's dimensions stand for: the degrees of freedom `N`, the number of standard
/// parameters `P` and the number of base parameters `B` (0 where no function needs it).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Sizes {
    /// `N`.
    pub dof: usize,
    /// `P`.
    pub standard: usize,
    /// `B`.
    pub base: usize,
}

impl From<usize> for Sizes {
    /// A rigid-body model's: `P = 10 N`, no base parameters.
    fn from(dof: usize) -> Sizes {
        Sizes {
            dof,
            standard: 10 * dof,
            base: 0,
        }
    }
}

/// The shape of a function's result: nested arrays of `f64`, outermost dimension first, filled
/// row-major from the function's roots; or a tuple of such arrays, filled one after the other.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// Nested arrays (no dimension: one number).
    Array(&'static [Dim]),
    /// A tuple of nested arrays.
    Tuple(&'static [&'static [Dim]]),
}

use Dim::{Dof, Fixed};

impl Shape {
    /// One number.
    pub(crate) const SCALAR: Shape = Shape::Array(&[]);
    /// `[f64; N]`.
    pub(crate) const VECTOR: Shape = Shape::Array(&[Dof]);
    /// `[[f64; N]; N]`, row-major.
    pub(crate) const MATRIX: Shape = Shape::Array(&[Dof, Dof]);
    /// `[[f64; 4]; 4]`: a homogeneous transform, row-major.
    pub(crate) const POSE: Shape = Shape::Array(&[Fixed(4), Fixed(4)]);
    /// `[[[f64; 4]; 4]; N]`: one homogeneous transform per link.
    pub(crate) const POSES: Shape = Shape::Array(&[Dof, Fixed(4), Fixed(4)]);
    /// `[[f64; N]; 6]`: a geometric Jacobian, rows linear then angular.
    pub(crate) const JACOBIAN: Shape = Shape::Array(&[Fixed(6), Dof]);
    /// `[f64; 6]`: linear then angular.
    pub(crate) const SIX: Shape = Shape::Array(&[Fixed(6)]);
    /// `[[[f64; N]; 3]; N]`: one `3 × N` position Jacobian per link.
    pub(crate) const POSITION_JACOBIANS: Shape = Shape::Array(&[Dof, Fixed(3), Dof]);
    /// `([[f64; N]; N], [f64; N])`: a matrix and a vector.
    pub(crate) const MATRIX_VECTOR: Shape = Shape::Tuple(&[&[Dof, Dof], &[Dof]]);
    /// `([[f64; N]; N], [[f64; N]; N])`: two matrices (derivatives by `q` and `qd`).
    pub(crate) const MATRIX_PAIR: Shape = Shape::Tuple(&[&[Dof, Dof], &[Dof, Dof]]);
    /// Three matrices (derivatives by `q`, `qd` and `tau`).
    pub(crate) const MATRIX_TRIPLE: Shape = Shape::Tuple(&[&[Dof, Dof], &[Dof, Dof], &[Dof, Dof]]);
    /// `[[f64; P]; N]`: the regressor, one row per joint, one column per standard parameter.
    pub(crate) const REGRESSOR: Shape = Shape::Array(&[Dof, Dim::Standard]);
    /// `[f64; P]`: the standard parameters.
    pub(crate) const STANDARD: Shape = Shape::Array(&[Dim::Standard]);
    /// `[[f64; B]; N]`: the base regressor.
    pub(crate) const BASE_REGRESSOR: Shape = Shape::Array(&[Dof, Dim::Base]);
    /// `[f64; B]`: the base parameters.
    pub const BASE: Shape = Shape::Array(&[Dim::Base]);

    /// How many numbers it holds for `n` degrees of freedom.
    pub fn len(self, n: impl Into<Sizes> + Copy) -> usize {
        match self {
            Shape::Array(dims) => lengths(dims, n).iter().product(),
            Shape::Tuple(parts) => parts
                .iter()
                .map(|d| lengths(d, n).iter().product::<usize>())
                .sum(),
        }
    }

    /// The Rust type, `f64`, nested arrays or a tuple of them, for `n` degrees of freedom.
    pub(crate) fn rust_type(self, n: impl Into<Sizes> + Copy) -> proc_macro2::TokenStream {
        match self {
            Shape::Array(dims) => array_type(dims, n),
            Shape::Tuple(parts) => {
                let parts = parts.iter().map(|d| array_type(d, n));
                quote::quote!((#(#parts),*))
            }
        }
    }

    /// `values` (row-major, [`Shape::len`] of them) nested as this shape's arrays, `group`
    /// making one array of its nested parts (a scalar is `values[0]`) and, for a tuple, the
    /// tuple of its arrays.
    pub fn nest<T: Clone>(
        self,
        n: impl Into<Sizes> + Copy,
        values: &[T],
        group: &mut impl FnMut(Vec<T>) -> T,
    ) -> T {
        match self {
            Shape::Array(dims) => nest_array(&lengths(dims, n), values, group),
            Shape::Tuple(parts) => {
                let parts = nest_parts(parts, n, values, group);
                group(parts)
            }
        }
    }

    /// [`Shape::nest`] with a tuple made by `tuple` rather than `group`.
    pub(crate) fn nest_with<T: Clone>(
        self,
        n: impl Into<Sizes> + Copy,
        values: &[T],
        group: &mut impl FnMut(Vec<T>) -> T,
        tuple: impl FnOnce(Vec<T>) -> T,
    ) -> T {
        match self {
            Shape::Array(dims) => nest_array(&lengths(dims, n), values, group),
            Shape::Tuple(parts) => tuple(nest_parts(parts, n, values, group)),
        }
    }
}

/// Each array of a tuple, nested, from its run of `values`.
fn nest_parts<T: Clone>(
    parts: &[&[Dim]],
    n: impl Into<Sizes> + Copy,
    values: &[T],
    group: &mut impl FnMut(Vec<T>) -> T,
) -> Vec<T> {
    let mut out = Vec::new();
    let mut at = 0;
    for d in parts {
        let dims = lengths(d, n);
        let size: usize = dims.iter().product();
        out.push(nest_array(&dims, &values[at..at + size], group));
        at += size;
    }
    out
}

/// The lengths of an array's dimensions, outermost first.
fn lengths(dims: &[Dim], sizes: impl Into<Sizes>) -> Vec<usize> {
    let sizes = sizes.into();
    dims.iter()
        .map(|d| match d {
            Dof => sizes.dof,
            Fixed(k) => *k,
            Dim::Standard => sizes.standard,
            Dim::Base => sizes.base,
        })
        .collect()
}

fn array_type(dims: &[Dim], n: impl Into<Sizes> + Copy) -> proc_macro2::TokenStream {
    let mut t = quote::quote!(f64);
    for d in lengths(dims, n).iter().rev() {
        let d = proc_macro2::Literal::usize_unsuffixed(*d);
        t = quote::quote!([#t; #d]);
    }
    t
}

fn nest_array<T: Clone>(dims: &[usize], values: &[T], group: &mut impl FnMut(Vec<T>) -> T) -> T {
    match dims.split_first() {
        None => values[0].clone(),
        Some((_, rest)) => {
            let size: usize = rest.iter().product();
            let parts = values
                .chunks(size.max(1))
                .map(|c| nest_array(rest, c, group))
                .collect();
            group(parts)
        }
    }
}

/// One function to generate: its name, arguments, result shape and root expressions.
#[derive(Clone, Debug)]
pub struct Function {
    /// The Rust name.
    pub name: &'static str,
    /// Its documentation (the catalogue's line, and the frame for a function of one frame).
    pub doc: String,
    /// The array arguments, in order (all `&[f64; N]`), before `p: &Params`.
    pub args: Vec<Arg>,
    /// The result shape.
    pub shape: Shape,
    /// Its trait in the `dynsym` crate ([`Spec::trait_name`]).
    pub trait_name: &'static str,
    /// The form its expressions were built in ([`catalogue::Form::name`]).
    pub form: &'static str,
    /// The results, row-major for a matrix.
    pub roots: Vec<ExprId>,
}

/// A parameter of the generated `Params` struct.
#[derive(Clone, Debug, PartialEq)]
pub struct Param {
    /// The field name.
    pub name: String,
    /// The default value (the description's).
    pub value: f64,
    /// Its symbol in the pool.
    pub symbol: Symbol,
}

/// Every generated function of one robot, as expressions of one pool.
#[derive(Clone, Debug)]
pub struct Functions {
    /// The robot's name.
    pub robot: String,
    /// Degrees of freedom.
    pub dof: usize,
    /// Symbolic parameters (fields of `Params`); empty in numeric mode.
    pub params: Vec<Param>,
    /// The symbols of each argument array, by [`Arg`].
    pub symbols: Vec<(Arg, Vec<Symbol>)>,
    /// The functions, in emission order.
    pub functions: Vec<Function>,
    /// The frame of the functions of one frame.
    pub frame: Frame,
    /// What the functions compute from the parameters alone, computed once per parameter set
    /// by the generated `Params::new` (symbolic mode; empty in numeric mode).
    pub hoisted: prepare::Hoisted,
    /// The base parameters, where a function needs them
    /// ([`crate::regressor::base_parameters`], found once by the builder).
    pub base: Option<crate::regressor::BaseParameters>,
    /// The number of standard parameters `P` (ten per link and the joint terms given).
    pub standard: usize,
}

impl Functions {
    /// The values of the pool's symbols for evaluating the functions on a
    /// [`crate::expr::Tape`]: each parameter at its default, the argument arrays as given
    /// (`(Arg::Q, &q)`, …), every other symbol 0.
    pub fn inputs(&self, pool: &Pool, args: &[(Arg, &[f64])]) -> Vec<f64> {
        let mut values = vec![0.0; pool.symbol_count()];
        for p in &self.params {
            values[p.symbol.index()] = p.value;
        }
        for (arg, symbols) in &self.symbols {
            if let Some((_, v)) = args.iter().find(|(a, _)| a == arg) {
                for (s, x) in symbols.iter().zip(v.iter()) {
                    values[s.index()] = *x;
                }
            }
        }
        values
    }

    /// The sizes its results' dimensions stand for.
    pub fn sizes(&self) -> Sizes {
        Sizes {
            dof: self.dof,
            standard: self.standard,
            base: self.base.as_ref().map_or(0, |b| b.kept.len()),
        }
    }
}

/// The frame of the functions of one frame (`frame_pose`, `jacobian`, `jacobian_dot_qd`): a
/// point fixed in one link's frame, and the frame's axes there.
#[derive(Clone, Debug, PartialEq)]
pub struct Frame {
    /// The link it moves with (0-based: link `i` is moved by joint `i`).
    pub link: usize,
    /// Its name: the link's, or a fixed frame's ([`crate::robot::FixedFrame`]).
    pub name: String,
    /// Its origin's coordinates in the link's frame (zeros: the link frame's origin).
    pub point: [f64; 3],
    /// Its axes in the link's frame, row-major (the identity for the link's own frame).
    pub rotation: [[f64; 3]; 3],
}

/// The identity rotation.
const IDENTITY: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

impl Frame {
    /// The frame of the chain's last link, at its origin: the default.
    pub fn tip(robot: &Robot) -> Frame {
        let link = robot.dof().saturating_sub(1);
        Frame {
            link,
            name: robot
                .links
                .get(link)
                .map_or_else(String::new, |l| l.name.clone()),
            point: [0.0; 3],
            rotation: IDENTITY,
        }
    }

    /// The frame of this name — a link of the chain, or a frame fixed to one (a URDF link
    /// merged by a fixed joint, a YAML `frames:` entry) — moved to `point` of its own axes.
    pub fn named(robot: &Robot, name: &str, point: [f64; 3]) -> Result<Frame, UnknownFrame> {
        if let Some(link) = robot.links.iter().position(|l| l.name == name) {
            return Ok(Frame {
                link,
                name: name.to_owned(),
                point,
                rotation: IDENTITY,
            });
        }
        let unknown = |base: bool| UnknownFrame {
            name: name.to_owned(),
            links: robot.links.iter().map(|l| l.name.clone()).collect(),
            frames: robot
                .frames
                .iter()
                .filter(|f| f.link.is_some())
                .map(|f| f.name.clone())
                .collect(),
            base,
        };
        let fixed = robot.frame(name).ok_or_else(|| unknown(false))?;
        let link = fixed.link.ok_or_else(|| unknown(true))?;
        let r = &fixed.rotation;
        let origin =
            std::array::from_fn(|i| fixed.xyz[i] + (0..3).map(|j| r[i][j] * point[j]).sum::<f64>());
        Ok(Frame {
            link,
            name: name.to_owned(),
            point: origin,
            rotation: fixed.rotation,
        })
    }

    /// Its description for the generated documentation.
    pub(crate) fn describe(&self, robot: &Robot) -> String {
        let link = robot.links.get(self.link).map_or("", |l| l.name.as_str());
        let [x, y, z] = self.point;
        let at = if self.point == [0.0; 3] {
            format!("the origin of link `{link}`'s frame")
        } else {
            format!("the point ({x:?}, {y:?}, {z:?}) of link `{link}`'s frame")
        };
        if self.name == link && self.rotation == IDENTITY {
            at
        } else {
            format!("`{}`, at {at}", self.name)
        }
    }

    /// Its pose in the base frame from that of its link, both homogeneous and row-major.
    pub fn pose_from_link(&self, link: &[[f64; 4]; 4]) -> [[f64; 4]; 4] {
        std::array::from_fn(|i| {
            std::array::from_fn(|j| match (i, j) {
                (3, 3) => 1.0,
                (3, _) => 0.0,
                (_, 3) => link[i][3] + (0..3).map(|k| link[i][k] * self.point[k]).sum::<f64>(),
                _ => (0..3).map(|k| link[i][k] * self.rotation[k][j]).sum(),
            })
        })
    }
}

/// A frame name that is not one of the chain's links or of the frames fixed to them.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownFrame {
    /// The name asked for.
    pub name: String,
    /// The chain's links, base to tip.
    pub links: Vec<String>,
    /// The frames fixed to them.
    pub frames: Vec<String>,
    /// Whether the name is a frame fixed to the immobile base.
    pub base: bool,
}

impl std::fmt::Display for UnknownFrame {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let list = crate::robot::name_list::<String>;
        if self.base {
            write!(
                f,
                "frame `{}` is fixed to the immobile base: its pose is constant and its Jacobian zero",
                self.name
            )?;
        } else {
            write!(f, "no link or frame `{}` in the chain", self.name)?;
        }
        write!(f, "; its links are {}", list(&self.links))?;
        if !self.frames.is_empty() {
            write!(f, ", and the frames fixed to them {}", list(&self.frames))?;
        }
        write!(
            f,
            "\n  help: name one of them, optionally with a point of its frame (`--frame-point X,Y,Z`, or `frame_point = \"X, Y, Z\"` in the derive)"
        )
    }
}

impl std::error::Error for UnknownFrame {}

/// A frame's point from text `X, Y, Z` (metres, in the link's frame): three finite numbers
/// within [`crate::robot::MAX_LENGTH`], separated by commas or spaces.
pub fn parse_point(text: &str) -> Result<[f64; 3], String> {
    let parts: Vec<&str> = text
        .split(|c: char| c == ',' || c.is_whitespace())
        .filter(|p| !p.is_empty())
        .collect();
    let bad = || {
        format!(
            "`{text}` is not a point: give three numbers X, Y, Z (metres, in the link's frame), for example `0, 0, 0.107`"
        )
    };
    if parts.len() != 3 {
        return Err(bad());
    }
    let mut point = [0.0; 3];
    for (x, p) in point.iter_mut().zip(&parts) {
        *x = p.parse::<f64>().map_err(|_| bad())?;
        if !x.is_finite() || x.abs() > crate::robot::MAX_LENGTH {
            return Err(format!(
                "`{p}` in the point `{text}` is not a length dynsym accepts: keep each coordinate finite and within ±{} m",
                crate::robot::MAX_LENGTH
            ));
        }
    }
    Ok(point)
}

/// What [`Functions::with`] generates.
#[derive(Clone, Debug)]
pub struct Options {
    /// Fold the parameters in ([`Mode::Numeric`]) or keep them as fields of `Params`.
    pub mode: Mode,
    /// Which functions.
    pub selection: Selection,
    /// Whether the expanded closed forms may be tried.
    pub closed_forms: ClosedForms,
    /// The frame of `frame_pose`, `jacobian` and `jacobian_dot_qd`; `None`: [`Frame::tip`].
    pub frame: Option<Frame>,
    /// The most bytes of expressions the functions may take (`POOL_LIMIT` by default).
    pub pool_limit: usize,
    /// Whether the functions are for emitting as code (`dynsym rust`, `program`, `crate`, the
    /// derive): then a selection whose results alone pass `MAX_STATEMENTS_EMITTED` is refused
    /// before anything is built ([`Error::TooManyResults`]); `false` for evaluation.
    pub emitted: bool,
}

impl Options {
    /// Every function but the opt-in ones ([`catalogue::Spec::opt_in`]), in this mode.
    pub fn new(mode: Mode) -> Options {
        Options {
            mode,
            selection: Selection::default(),
            closed_forms: ClosedForms::WithinBudget,
            frame: None,
            pool_limit: POOL_LIMIT,
            emitted: true,
        }
    }
}

impl Functions {
    /// Derives every generated function of a robot. In [`Mode::Symbolic`] the description's
    /// parameters stay symbols (fields of `Params`); in [`Mode::Numeric`] they are folded.
    ///
    /// Fails when `forward_dynamics` would be undefined (`check_mass_matrix`) or a constant
    /// overflows `f64`.
    pub fn new(pool: &mut Pool, robot: &Robot, mode: Mode) -> Result<Functions, Error> {
        Functions::with(pool, robot, &Options::new(mode))
    }

    /// Derives the functions of [`CATALOGUE`] that `options` selects, each in the cheapest of
    /// its affordable forms.
    ///
    /// Fails when a selected function divides by a singular `D` (`check_mass_matrix`) or a
    /// constant overflows `f64`.
    pub fn with(pool: &mut Pool, robot: &Robot, options: &Options) -> Result<Functions, Error> {
        let mode = options.mode;
        if mode == Mode::Symbolic
            && let Some(p) = robot.parameters.iter().find(|p| {
                crate::robot::yaml::is_rust_keyword(&p.name)
                    || syn::parse_str::<syn::Ident>(&p.name).is_err()
            })
        {
            return Err(Error::ParameterName {
                name: p.name.clone(),
            });
        }
        if let Some(spec) = options
            .selection
            .specs()
            .find(|s| options.selection.names(s.name) && !s.applies_to(robot))
        {
            return Err(match spec.only_if {
                catalogue::OnlyIf::Always => unreachable!("every robot"),
                catalogue::OnlyIf::RobotHasFriction => Error::NoFriction {
                    robot: robot.name.clone(),
                },
            });
        }
        if let Some(spec) = options.selection.specs().find(|s| s.needs_base_parameters) {
            if cfg!(not(feature = "base-parameters")) {
                return Err(Error::NoBaseParameters {
                    function: spec.name.to_owned(),
                });
            }
            crate::regressor::check_rank_size(robot).map_err(Error::RankTooLarge)?;
        }
        if options.emitted {
            check_results_emittable(robot, &options.selection, MAX_STATEMENTS_EMITTED)?;
        }
        if options
            .selection
            .specs()
            .any(|s| s.needs_regular_mass_matrix)
        {
            check_mass_matrix(robot)?;
        }
        let frame = options.frame.clone().unwrap_or_else(|| Frame::tip(robot));
        let mut building = "";
        let built = pool.within_size_limit(options.pool_limit, |pool| {
            let building = &mut building;
            let mut b = Builder::new(pool, robot, mode, options.closed_forms, frame.clone());
            let mut functions = Vec::new();
            let friction = robot.has_friction();
            let armature = b.low.has_armature();
            for spec in options.selection.specs() {
                if !spec.applies_to(robot) {
                    continue;
                }
                *building = spec.name;
                let (roots, form) = b.build(spec);
                let mut doc = if spec.of_frame {
                    format!("{} The frame: {}.", spec.doc, frame.describe(robot))
                } else {
                    spec.doc.to_owned()
                };
                let joint_terms = spec.joint_terms_doc(armature, friction);
                if !joint_terms.is_empty() {
                    doc.push(' ');
                    doc.push_str(joint_terms);
                }
                if spec.id == catalogue::FunctionId::BaseParameters {
                    let base = b.base();
                    let list: Vec<String> = base
                        .text
                        .iter()
                        .enumerate()
                        .map(|(k, t)| format!("`b{} = {t}`", k + 1))
                        .collect();
                    doc.push_str(&format!(
                        " Over the standard parameters (`standard_parameters`' names): {}.",
                        list.join(", ")
                    ));
                }
                doc.push_str(&format!(" Form: {form}."));
                functions.push(Function {
                    name: spec.name,
                    trait_name: spec.trait_name,
                    doc,
                    args: spec.args.to_vec(),
                    shape: spec.shape,
                    form,
                    roots,
                });
            }
            let symbols: Vec<(Arg, Vec<Symbol>)> = [Arg::Q, Arg::Qd, Arg::Qdd, Arg::Tau, Arg::Beta]
                .into_iter()
                .map(|a| (a, b.symbols(a).to_vec()))
                .collect();
            let n = b.n;
            let base = b.take_base();
            (functions, symbols, n, base)
        });
        let too_large = |full: crate::expr::PoolFull, function| Error::TooLarge {
            dof: robot.dof(),
            function: Some(function),
            size: full.bytes,
            limit: full.limit,
        };
        let (functions, symbols, n, base) = built.map_err(|full| too_large(full, building))?;
        let params = match mode {
            Mode::Numeric => Vec::new(),
            Mode::Symbolic => robot
                .parameters
                .iter()
                .map(|p| Param {
                    name: p.name.clone(),
                    value: p.value,
                    symbol: pool.symbol(&p.name),
                })
                .collect(),
        };
        let roots: Vec<(&str, &[ExprId])> = functions
            .iter()
            .map(|f| (f.name, f.roots.as_slice()))
            .collect();
        check_finite(pool, &roots)?;
        let hoisted = if params.is_empty() {
            prepare::Hoisted::none()
        } else {
            let inputs: rustc_hash::FxHashSet<Symbol> = symbols
                .iter()
                .flat_map(|(_, s)| s.iter().copied())
                .collect();
            let all: Vec<ExprId> = functions.iter().flat_map(|f| f.roots.clone()).collect();
            pool.within_size_limit(options.pool_limit, |pool| {
                prepare::Hoisted::new(pool, &all, &inputs)
            })
            .map_err(|full| too_large(full, "Params::new"))?
        };
        Ok(Functions {
            robot: robot.name.clone(),
            dof: n,
            params,
            symbols,
            functions,
            frame,
            hoisted,
            base,
            standard: 10 * n + robot.joint_terms().len(),
        })
    }

    /// What the functions are, for titles: "Equations of motion" unless every one is of the
    /// kinematics ([`catalogue::Group::Kinematics`]), then "Kinematics".
    pub fn title(&self) -> &'static str {
        if !self.functions.is_empty()
            && self.functions.iter().all(|f| {
                catalogue::spec(f.name).is_some_and(|s| s.group == catalogue::Group::Kinematics)
            })
        {
            "Kinematics"
        } else {
            "Equations of motion"
        }
    }

    /// The function of this name.
    pub fn get(&self, name: &str) -> Option<&Function> {
        self.functions.iter().find(|f| f.name == name)
    }

    /// The function of this catalogue entry, if generated.
    pub fn of(&self, id: catalogue::FunctionId) -> Option<&Function> {
        self.get(id.name())
    }

    /// The straight-line program that computes [`Functions::hoisted`]'s slots from the
    /// parameters (the generated `Params::new`), or `None` when nothing is hoisted.
    pub fn prepare_program(&self, pool: &Pool) -> Option<Program> {
        if self.hoisted.is_empty() {
            return None;
        }
        let f = Function {
            name: "prepare",
            doc: "What the functions compute from the parameters alone.".to_owned(),
            args: Vec::new(),
            shape: Shape::SCALAR,
            trait_name: "",
            form: "parameter-only subexpressions",
            roots: self.hoisted.slots.clone(),
        };
        Some(Program::with_hoisted(
            pool,
            self,
            &f,
            &prepare::Hoisted::none(),
        ))
    }

    /// The straight-line program of every function.
    pub fn programs(&self, pool: &Pool) -> Vec<Program> {
        self.functions
            .iter()
            .map(|f| Program::new(pool, self, f))
            .collect()
    }
}

/// The weight of one trigonometric call against one arithmetic operation, when choosing forms:
/// one `f64::sin_cos` costs about as much as 30 multiplications and additions of straight-line
/// code (the ratio `cargo bench -p dynsym-tests --bench trig` measures).
const TRIG_COST: usize = 30;

/// The cost of computing `roots` as straight-line code: arithmetic operations plus
/// `TRIG_COST` per angle (sine and cosine of one angle are one call).
pub fn cost(pool: &Pool, roots: &[ExprId]) -> usize {
    cost_with(pool, roots, None)
}

/// [`cost`], where with `inputs` (the argument arrays' symbols, symbolic mode) what depends on
/// the parameters alone is free: `Params::new` computes it once ([`prepare::Hoisted`]), so a
/// product or a sum costs only its varying factors or terms, and one more for its hoisted part.
pub(crate) fn cost_with(
    pool: &Pool,
    roots: &[ExprId],
    inputs: Option<&FxHashSet<Symbol>>,
) -> usize {
    use crate::expr::Node;
    let mut total = 0;
    let mut angles = rustc_hash::FxHashSet::default();
    let order = pool.reachable(roots);
    let mut varying: rustc_hash::FxHashMap<ExprId, bool> = rustc_hash::FxHashMap::default();
    for &id in &order {
        let node = pool.node(id);
        if let Some(inputs) = inputs {
            let v = match node {
                Node::Sym(s) => inputs.contains(s),
                Node::Num(_) | Node::Pi => false,
                node => pool.children(node).iter().any(|c| varying[c]),
            };
            varying.insert(id, v);
            if !v {
                continue;
            }
        }
        let fixed = |c: &ExprId| inputs.is_some() && !varying[c];
        total += match node {
            Node::Num(_) | Node::Sym(_) | Node::Pi => 0,
            Node::Sign(_) => 2,
            Node::Sin(x) | Node::Cos(x) => {
                if angles.insert(*x) {
                    TRIG_COST
                } else {
                    0
                }
            }
            Node::Add(k, ts) => {
                let ts = &pool.sum_terms(ts);
                let hoisted = !pool.number(*k).is_zero() || ts.iter().any(|t| fixed(&t.0));
                let live: Vec<_> = ts.iter().filter(|t| !fixed(&t.0)).collect();
                (live.len() + usize::from(hoisted)).saturating_sub(1)
                    + live
                        .iter()
                        .filter(|t| !t.1.is_one() && !(-t.1).is_one())
                        .count()
            }
            Node::Mul(fs) => {
                let hoisted = fs.iter().any(|f| fixed(&f.0));
                let live = fs.iter().filter(|f| !fixed(&f.0));
                let num: usize = live
                    .clone()
                    .filter(|f| f.1 > 0)
                    .map(|f| f.1 as usize)
                    .sum::<usize>()
                    + usize::from(hoisted);
                let den: usize = live
                    .filter(|f| f.1 < 0)
                    .map(|f| f.1.unsigned_abs() as usize)
                    .sum();
                num.saturating_sub(1) + den
            }
        };
    }
    total
}
