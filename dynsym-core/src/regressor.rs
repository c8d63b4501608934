//! The dynamics are linear in the inertial parameters: `tau = Y(q, qd, qdd) π`. Per link `j`
//! the ten *standard parameters*, in Pinocchio's order, are
//!
//! ```text
//! π_j = (m, m·cx, m·cy, m·cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz)
//! ```
//!
//! the mass, the first moment and the inertia tensor about the link frame's origin, all in the
//! link frame's axes (`Ixy` the tensor's entry, `−∫xy dm`). The regressor `Y` is `∂tau/∂π` of
//! the symbolic Newton–Euler ([`Chain::inverse_dynamics`]) run with the standard parameters as
//! symbols, moved into the joint frames linearly (so `tau` stays linear in them and each
//! derivative is free of them); `standard_values` gives the description's `π`.
//!
//! After the links' `10N` come the joint terms the description gives
//! ([`crate::robot::JointDynamics`]), joint by joint in the order armature, viscous, Coulomb
//! (`ia{i}`, `fv{i}`, `fc{i}`): their columns are `qdd_i`, `qd_i` and `sgn(qd_i)` in row `i`.

use crate::chain::Chain;
use crate::expr::{ExprId, Pool, Symbol};
use crate::kinematics::Lowered;
use crate::linalg::{Algebra, M3, V3, dot, mat_mul, mat_vec, transpose, vadd};

/// The names of a link's standard parameters, in order (suffixed with the 1-based link index
/// in the generated documentation: `m1`, `mx1`, …).
pub(crate) const STANDARD_NAMES: [&str; 10] = [
    "m", "mx", "my", "mz", "ixx", "ixy", "iyy", "ixz", "iyz", "izz",
];

/// The standard parameters of one link in [`STANDARD_NAMES`]' order, from its mass `m`, first
/// moment `h` and inertia `k` about the link frame's origin.
fn ordered(m: ExprId, h: &V3, k: &M3) -> [ExprId; 10] {
    [
        m, h[0], h[1], h[2], k[0][0], k[0][1], k[1][1], k[0][2], k[1][2], k[2][2],
    ]
}

/// The description's standard parameters, link by link ([`STANDARD_NAMES`]' order): `m`,
/// `m c` and `I_c + m (|c|² 1 − c cᵀ)` in the link frame; then the joint terms it gives.
pub(crate) fn standard_values(pool: &mut Pool, low: &Lowered) -> Vec<ExprId> {
    let mut out = Vec::with_capacity(10 * low.dof);
    for j in 0..low.dof {
        let m = low.mass[j];
        let c = low.com[j];
        let h: V3 = std::array::from_fn(|r| pool.mul_expanded(m, c[r]));
        let k = crate::chain::about_origin(pool, m, &c, &low.inertia[j]);
        out.extend(ordered(m, &h, &k));
    }
    out.extend(low.joint_terms.iter().flatten().flatten());
    out
}

/// The names of a robot's standard parameters, in order: `m1`, `mx1`, … `izz{N}`, then the
/// joint terms it gives (`ia{i}`, `fv{i}`, `fc{i}`).
#[cfg(feature = "base-parameters")]
pub(crate) fn standard_names(robot: &crate::robot::Robot) -> Vec<String> {
    let n = robot.dof();
    let mut names: Vec<String> = (0..10 * n)
        .map(|i| format!("{}{}", STANDARD_NAMES[i % 10], i / 10 + 1))
        .collect();
    for (j, k) in robot.joint_terms() {
        names.push(format!("{}{}", crate::robot::JOINT_TERMS[k].1, j + 1));
    }
    names
}

/// The inverse dynamics over symbolic standard parameters: a chain whose inertial data are
/// the links' standard parameters (`standard_chain`) and the joint terms as symbols.
#[derive(Clone, Debug)]
pub struct Standard {
    /// The chain, its armatures removed (they are joint terms here).
    pub chain: Chain,
    /// The standard parameters' symbols, in order.
    pub symbols: Vec<Symbol>,
    /// The joint terms: joint, kind (index into [`crate::robot::JOINT_TERMS`]) and the value
    /// (its symbol, or zero where not kept).
    joint: Vec<(usize, usize, ExprId)>,
}

impl Standard {
    /// `tau = Y π` at `qd`, `qdd` and gravity `g`, with the joint terms.
    pub fn inverse_dynamics(
        &self,
        pool: &mut Pool,
        qd: &[ExprId],
        qdd: &[ExprId],
        gravity: &V3,
    ) -> Vec<ExprId> {
        let mut tau = self.chain.inverse_dynamics(pool, qd, qdd, gravity);
        for &(i, kind, x) in &self.joint {
            let by = match kind {
                0 => qdd[i],
                1 => qd[i],
                _ => pool.sign(qd[i]),
            };
            let t = pool.mul(x, by);
            tau[i] = pool.add(tau[i], t);
        }
        tau
    }
}

/// [`Standard`] of `chain` with the joint terms `joint_terms` (per joint, armature, viscous,
/// Coulomb, where given: [`Lowered::joint_terms`]).
pub(crate) fn standard_model(
    pool: &mut Pool,
    chain: &Chain,
    joint_terms: &[[Option<ExprId>; 3]],
) -> Standard {
    let (mut chain, mut symbols) = standard_chain(pool, chain);
    chain.armature = vec![None; chain.armature.len()];
    let mut joint = Vec::new();
    for (i, terms) in joint_terms.iter().enumerate() {
        for (k, t) in terms.iter().enumerate() {
            if t.is_none() {
                continue;
            }
            let s = pool.fresh_symbol(&format!("pi{}_{}", i + 1, crate::robot::JOINT_TERMS[k].1));
            symbols.push(s);
            joint.push((i, k, pool.sym(s)));
        }
    }
    Standard {
        chain,
        symbols,
        joint,
    }
}

/// `standard_values` of `robot` as numbers, its parameters at their defaults.
pub fn standard_numbers(robot: &crate::robot::Robot) -> Vec<f64> {
    let mut pool = Pool::new();
    let low = Lowered::new(&mut pool, robot, crate::kinematics::Mode::Numeric);
    standard_values(&mut pool, &low)
        .iter()
        .map(|e| pool.as_number(*e).map_or(f64::NAN, |x| x.to_f64()))
        .collect()
}

/// `chain` with its inertial data replaced by the standard parameters as fresh symbols
/// (`pi{j}_{name}`, one per link and parameter, returned in [`STANDARD_NAMES`]' order), moved
/// from the link frames into the joint frames: with `x_J = R x_L + t`,
///
/// ```text
/// h_J = R h + m t,    K_J = R K Rᵀ + 2 (t·h') 1 − t h'ᵀ − h' tᵀ + m (|t|² 1 − t tᵀ),  h' = R h
/// ```
///
/// (the inertia about the joint frame's origin, `∫ (|r|² 1 − r rᵀ) dm` with `r = t + r'`).
pub(crate) fn standard_chain(pool: &mut Pool, chain: &Chain) -> (Chain, Vec<Symbol>) {
    let mut out = chain.clone();
    let mut symbols = Vec::with_capacity(10 * chain.mass.len());
    for j in 0..chain.mass.len() {
        let s: Vec<Symbol> = STANDARD_NAMES
            .iter()
            .map(|name| pool.fresh_symbol(&format!("pi{}_{name}", j + 1)))
            .collect();
        let v: Vec<ExprId> = s.iter().map(|s| pool.sym(*s)).collect();
        symbols.extend(&s);
        let m = v[0];
        let h = [v[1], v[2], v[3]];
        let k: M3 = [[v[4], v[5], v[7]], [v[5], v[6], v[8]], [v[7], v[8], v[9]]];
        let (m, h_joint, k_joint) = move_body(pool, &(m, h, k), &chain.links[j]);
        out.mass[j] = m;
        out.moment[j] = h_joint;
        out.inertia[j] = k_joint;
    }
    (out, symbols)
}

/// `Y = ∂tau/∂π`, `n × P` row-major, of the Newton–Euler at `qd`, `qdd` and gravity `g`
/// over the standard parameters (`standard_model`).
pub fn regressor(
    pool: &mut Pool,
    model: &Standard,
    qd: &[ExprId],
    qdd: &[ExprId],
    gravity: &V3,
) -> Vec<ExprId> {
    let tau = model.inverse_dynamics(pool, qd, qdd, gravity);
    let mut y = Vec::with_capacity(tau.len() * model.symbols.len());
    for t in &tau {
        for s in &model.symbols {
            y.push(pool.diff(*t, *s));
        }
    }
    y
}

/// The base parameters: the closed-form regrouping of Gautier and Khalil (each link's part that
/// its joint's motion cannot move, moved into its parent (the previous link in a chain) from the leaves to the base,
/// `regrouped_model`), then a numerical rank analysis of the regressor over the regrouped
/// parameters, which drops those that never enter the dynamics and regroups what the rules do
/// not cover (parallel axes). Each base parameter is a combination of the standard parameters
/// (`β = K π`), and `Y π = Y_b β` with `Y_b` the kept columns of the regrouped regressor.
#[derive(Clone, Debug, PartialEq)]
pub struct BaseParameters {
    /// Degrees of freedom.
    pub dof: usize,
    /// Per link, the joint-frame components the closed-form rules moved into its parent
    /// (`STANDARD_NAMES`' order): the regrouped parameters are the others, then the joint
    /// terms.
    pub removed: Vec<[bool; 10]>,
    /// Indices of the regrouped parameters kept, ascending (the base regressor's columns).
    pub kept: Vec<usize>,
    /// Per kept parameter, the regrouped parameters the rank analysis found to be combinations
    /// of the kept ones, with their coefficients (numbers at the description's defaults).
    pub regrouped: Vec<Vec<(usize, f64)>>,
    /// Each base parameter over the standard parameters: `(standard index, coefficient)`, the
    /// coefficients at the description's defaults.
    pub combos: Vec<Vec<(usize, f64)>>,
    /// Each base parameter as text over the standard parameters, its coefficients exact
    /// expressions of the description's parameters (`mx1 + a1·m1 + a1·m2`).
    pub text: Vec<String>,
    /// Whether every coefficient of [`BaseParameters::text`] is exact: not where the rank
    /// analysis regrouped further with a coefficient other than an integer (a number at the
    /// defaults) in a description with parameters.
    pub exact: bool,
    /// Standard parameters that enter no base parameter (they do not act on the torques).
    pub absent: Vec<usize>,
    /// The names of all standard parameters (`standard_names`).
    pub names: Vec<String>,
    /// The random states the regressor was stacked over ([`stacked_states`]).
    pub states: usize,
}

impl BaseParameters {
    /// The base parameters' values from the standard ones.
    pub fn values(&self, standard: &[f64]) -> Vec<f64> {
        self.combos
            .iter()
            .map(|c| c.iter().map(|(i, x)| x * standard[*i]).sum())
            .collect()
    }

    /// The name of standard parameter `i`: `izz2` for link 2's `Izz`, `fv3` for joint 3's
    /// viscous friction.
    pub fn name(&self, i: usize) -> &str {
        &self.names[i]
    }

    /// The number of base parameters.
    pub fn len(&self) -> usize {
        self.kept.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.kept.is_empty()
    }
}

/// A robot lowered with its numbers folded, its chain, and that chain over symbolic standard
/// parameters.
pub(crate) struct Folded {
    pub(crate) pool: Pool,
    pub(crate) low: Lowered,
    pub(crate) chain: Chain,
    pub(crate) standard: Standard,
    pub(crate) qd: Vec<ExprId>,
    pub(crate) qdd: Vec<ExprId>,
}

impl Folded {
    pub(crate) fn new(robot: &crate::robot::Robot) -> Folded {
        let mut pool = Pool::new();
        let low = Lowered::new(&mut pool, robot, crate::kinematics::Mode::Numeric);
        let chain = Chain::new(&mut pool, &low);
        let standard = standard_model(&mut pool, &chain, &low.joint_terms);
        let qd: Vec<ExprId> = low.qd.iter().map(|s| pool.sym(*s)).collect();
        let qdd: Vec<ExprId> = low.qdd.iter().map(|s| pool.sym(*s)).collect();
        Folded {
            pool,
            low,
            chain,
            standard,
            qd,
            qdd,
        }
    }
}

/// The regressor of a robot with its numbers folded (numeric mode), as an evaluator.
pub struct NumericRegressor {
    tape: crate::expr::Tape,
    /// Degrees of freedom.
    pub dof: usize,
    /// The number of standard parameters `P` (the columns).
    pub parameters: usize,
    q: Vec<Symbol>,
    qd: Vec<Symbol>,
    qdd: Vec<Symbol>,
    symbols: usize,
}

impl NumericRegressor {
    /// The regressor of `robot`, its parameters at their defaults.
    pub fn new(robot: &crate::robot::Robot) -> NumericRegressor {
        let Folded {
            mut pool,
            low,
            standard,
            qd,
            qdd,
            ..
        } = Folded::new(robot);
        NumericRegressor::of(&mut pool, &low, &standard, &qd, &qdd)
    }

    /// The regressor over the regrouped parameters (`regrouped_model`) of `robot`: its kept
    /// columns ([`BaseParameters::kept`]) are the base regressor.
    pub fn regrouped(robot: &crate::robot::Robot) -> NumericRegressor {
        let Folded {
            mut pool,
            low,
            chain,
            qd,
            qdd,
            ..
        } = Folded::new(robot);
        let removed = removed_of(&pool, &chain);
        let model = regrouped_model(&mut pool, &chain, &low.joint_terms, &removed, None);
        NumericRegressor::of(&mut pool, &low, &model, &qd, &qdd)
    }

    fn of(
        pool: &mut Pool,
        low: &Lowered,
        model: &Standard,
        qd: &[ExprId],
        qdd: &[ExprId],
    ) -> NumericRegressor {
        let y = regressor(pool, model, qd, qdd, &low.gravity);
        NumericRegressor {
            tape: crate::expr::Tape::new(pool, &y),
            dof: low.dof,
            parameters: model.symbols.len(),
            q: low.q.clone(),
            qd: low.qd.clone(),
            qdd: low.qdd.clone(),
            symbols: pool.symbol_count(),
        }
    }

    /// `Y(q, qd, qdd)`, row-major `n × P`.
    pub fn at(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
        let mut values = vec![0.0; self.symbols];
        for (symbols, v) in [(&self.q, q), (&self.qd, qd), (&self.qdd, qdd)] {
            for (s, x) in symbols.iter().zip(v) {
                values[s.index()] = *x;
            }
        }
        self.tape.eval(&values)
    }
}

/// The fewest rows of the stacked regressor [`stacked_states`] keeps, whatever the chain.
pub const MIN_STACKED_ROWS: usize = 2_400;

/// The rows per regrouped parameter (column) that [`stacked_states`] keeps past
/// [`MIN_STACKED_ROWS`]: the rank needs only more rows than columns, four times as many is the
/// margin.
pub(crate) const STACKED_ROWS_PER_PARAMETER: usize = 4;

/// The random states [`base_parameters`] stacks the regressor of a `dof`-joint chain with
/// `parameters` regrouped parameters over, of the `states` asked for: all of them while their
/// `states × dof` rows are at most [`MIN_STACKED_ROWS`] or `STACKED_ROWS_PER_PARAMETER` per
/// parameter (every chain of up to 12 joints at 200 states), else as many as give that many
/// rows. The rows must only exceed the columns; past that, each state adds `dof × parameters`
/// numbers and the Gram–Schmidt's work grows with the rows.
pub fn stacked_states(states: usize, dof: usize, parameters: usize) -> usize {
    let rows = (STACKED_ROWS_PER_PARAMETER * parameters).max(MIN_STACKED_ROWS);
    states.min(rows.div_ceil(dof.max(1)))
}

/// The largest rank analysis [`base_parameters`] takes on, in joints × standard parameters
/// ([`rank_size`]): its work grows as the cube of the joints (the symbolic regressor's
/// derivatives, `joints × parameters` of them, each over expressions that grow with the
/// joints; the Gram–Schmidt of a matrix of `4 × parameters` rows). The bound is 150 spatial
/// links (225,000), where the analysis still finishes within a minute and a gigabyte; past it
/// [`check_rank_size`] refuses at once.
pub const MAX_RANK_SIZE: usize = 225_000;

/// The size of `robot`'s rank analysis that [`MAX_RANK_SIZE`] bounds: its joints × its
/// standard parameters (ten per link and its joint terms), known before anything is derived.
pub fn rank_size(robot: &crate::robot::Robot) -> usize {
    let n = robot.dof();
    n.saturating_mul(10 * n + robot.joint_terms().len())
}

/// A rank analysis past [`MAX_RANK_SIZE`] ([`check_rank_size`]).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RankTooLarge {
    /// The robot's joints.
    pub dof: usize,
    /// Its standard parameters.
    pub parameters: usize,
    /// [`rank_size`].
    pub size: usize,
    /// The limit passed.
    pub limit: usize,
}

impl std::fmt::Display for RankTooLarge {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "the base parameters of this {}-joint chain are out of reach: their rank analysis (the regressor over {} standard parameters, stacked over random states) is {} joints × {} parameters = {}, more than the {} it takes on\n  help: find the base parameters of a chain of at most {} links (from a URDF, an earlier `--tip`); `dynsym eval --rnea` (the numeric Newton–Euler) works at any length",
            self.dof,
            self.parameters,
            self.dof,
            self.parameters,
            self.size,
            self.limit,
            (self.limit as f64 / 10.0).sqrt().floor()
        )
    }
}

impl std::error::Error for RankTooLarge {}

/// [`RankTooLarge`] where `robot`'s [`rank_size`] passes [`MAX_RANK_SIZE`]: the check
/// [`base_parameters`]' callers make before it.
pub fn check_rank_size(robot: &crate::robot::Robot) -> Result<(), RankTooLarge> {
    let size = rank_size(robot);
    if size <= MAX_RANK_SIZE {
        return Ok(());
    }
    let n = robot.dof();
    Err(RankTooLarge {
        dof: n,
        parameters: 10 * n + robot.joint_terms().len(),
        size,
        limit: MAX_RANK_SIZE,
    })
}

/// The base parameters of `robot` ([`BaseParameters`]): the closed-form regrouping, then the
/// rank of the regrouped regressor stacked over `states` pseudo-random states ([`stacked_states`]
/// of them) (`q` in ±π, `qd`
/// in ±2, `qdd` in ±3; a fixed seed, so the result is deterministic): a column is kept when what
/// Gram–Schmidt leaves of it against the kept ones (link by link from the base, each link's mass
/// last, the joint terms after) exceeds `1e-8` of its norm; the coefficients of the others by
/// least squares on the kept columns. The count is the regressor's rank.
#[cfg(feature = "base-parameters")]
pub fn base_parameters(robot: &crate::robot::Robot, states: usize) -> BaseParameters {
    let Folded {
        mut pool,
        low,
        chain,
        standard,
        qd,
        qdd,
    } = Folded::new(robot);
    let removed = removed_of(&pool, &chain);
    let model = regrouped_model(&mut pool, &chain, &low.joint_terms, &removed, None);
    let y = NumericRegressor::of(&mut pool, &low, &model, &qd, &qdd);
    let n = y.dof;
    let p = y.parameters;
    let states = stacked_states(states, n, p);
    let mut seed = 0x9e37_79b9_7f4a_7c15u64;
    let mut uniform = |scale: f64| {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 * scale - scale
    };
    // Filled in place (column-major), one state's rows at a time.
    let mut a = nalgebra::DMatrix::<f64>::zeros(states * n, p);
    for k in 0..states {
        let q: Vec<f64> = (0..n).map(|_| uniform(std::f64::consts::PI)).collect();
        let qd: Vec<f64> = (0..n).map(|_| uniform(2.0)).collect();
        let qdd: Vec<f64> = (0..n).map(|_| uniform(3.0)).collect();
        for (i, row) in y.at(&q, &qd, &qdd).chunks(p).enumerate() {
            for (j, x) in row.iter().enumerate() {
                a[(k * n + i, j)] = *x;
            }
        }
    }
    let norms: Vec<f64> = (0..p).map(|j| a.column(j).norm()).collect();
    let top = norms.iter().fold(0.0f64, |m, x| m.max(*x));
    // The regrouped parameters' (link, component): link by link from the base, each link's
    // mass last; the joint terms after.
    let mut index = Vec::new();
    for (j, r) in removed.iter().enumerate() {
        for (i, gone) in r.iter().enumerate() {
            if !gone {
                index.push((j, i));
            }
        }
    }
    let mut order: Vec<usize> = (0..index.len()).collect();
    order.sort_by_key(|&r| (index[r].0, index[r].1 == 0, index[r].1));
    order.extend(index.len()..p);
    let mut basis: Vec<nalgebra::DVector<f64>> = Vec::new();
    let (mut kept, mut dependent) = (Vec::new(), Vec::new());
    for j in order {
        if norms[j] <= 1e-12 * top {
            continue;
        }
        let mut v = a.column(j).into_owned();
        for _ in 0..2 {
            for b in &basis {
                let c = b.dot(&v);
                v -= b * c;
            }
        }
        let left = v.norm();
        if left > 1e-8 * norms[j] {
            basis.push(v / left);
            kept.push(j);
        } else {
            dependent.push(j);
        }
    }
    kept.sort_unstable();
    let mut regrouped = vec![Vec::new(); kept.len()];
    if !dependent.is_empty() {
        let ak = a.select_columns(&kept);
        let qr = ak.clone().qr();
        for &d in &dependent {
            let rhs = qr.q().transpose() * a.column(d);
            let c = qr
                .r()
                .solve_upper_triangular(&rhs)
                .expect("independent kept columns");
            let scale = c.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            for (k, x) in c.iter().enumerate() {
                if x.abs() > 1e-10 * scale.max(1.0) {
                    // An integer to rounding (an armature beside the first link's inertia, a
                    // sum of two moments) is that integer: the identity is structural.
                    let r = x.round();
                    let x = if (x - r).abs() <= 1e-9 * r.abs().max(1.0) {
                        r
                    } else {
                        *x
                    };
                    regrouped[k].push((d, x));
                }
            }
        }
    }
    // The regrouped parameters over the standard ones, numbers at the defaults.
    let std_terms = standard_joint_terms(&pool, &standard, n);
    let rho = regrouped_values(&mut pool, &standard.chain, &low.q, &std_terms, &removed);
    let combos: Vec<Vec<(usize, f64)>> = kept
        .iter()
        .zip(&regrouped)
        .map(|(k, group)| {
            let mut terms = vec![rho[*k]];
            for (d, c) in group {
                terms.push(pool.scale(rho[*d], crate::expr::Number::float(*c)));
            }
            let beta = pool.add_all(&terms);
            standard
                .symbols
                .iter()
                .enumerate()
                .filter_map(|(i, s)| {
                    let c = pool.diff(beta, *s);
                    let c = pool.as_number(c).map_or(f64::NAN, |x| x.to_f64());
                    (c != 0.0).then_some((i, c))
                })
                .collect()
        })
        .collect();
    let names = standard_names(robot);
    let absent = (0..names.len())
        .filter(|i| combos.iter().all(|c| c.iter().all(|(j, _)| j != i)))
        .collect();
    let exact =
        robot.parameters.is_empty() || regrouped.iter().flatten().all(|(_, c)| c.fract() == 0.0);
    let text = base_texts(robot, &removed, &kept, &regrouped, &names);
    BaseParameters {
        dof: n,
        removed,
        kept,
        regrouped,
        combos,
        text,
        exact,
        absent,
        names,
        states,
    }
}

/// A standard model's joint terms as [`Lowered::joint_terms`] would hold them: its symbols.
#[cfg(feature = "base-parameters")]
fn standard_joint_terms(pool: &Pool, standard: &Standard, n: usize) -> Vec<[Option<ExprId>; 3]> {
    let _ = pool;
    let mut out = vec![[None; 3]; n];
    for &(i, k, x) in &standard.joint {
        out[i][k] = Some(x);
    }
    out
}

/// The base parameters as text over the standard parameters, derived with the description's
/// parameters as symbols (so that the coefficients are exact expressions of its geometry) where
/// it has some, folded otherwise.
#[cfg(feature = "base-parameters")]
fn base_texts(
    robot: &crate::robot::Robot,
    removed: &[[bool; 10]],
    kept: &[usize],
    regrouped: &[Vec<(usize, f64)>],
    names: &[String],
) -> Vec<String> {
    let mode = if robot.parameters.is_empty() {
        crate::kinematics::Mode::Numeric
    } else {
        crate::kinematics::Mode::Symbolic
    };
    let mut pool = Pool::new();
    let low = Lowered::new(&mut pool, robot, mode);
    let chain = Chain::new(&mut pool, &low);
    let standard = standard_model(&mut pool, &chain, &low.joint_terms);
    let terms = standard_joint_terms(&pool, &standard, low.dof);
    let rho = regrouped_values(&mut pool, &standard.chain, &low.q, &terms, removed);
    kept.iter()
        .zip(regrouped)
        .map(|(k, group)| {
            let mut parts = vec![rho[*k]];
            for (d, c) in group {
                parts.push(pool.scale(rho[*d], crate::expr::Number::float(*c)));
            }
            let beta = pool.add_all(&parts);
            let mut text = String::new();
            for (i, s) in standard.symbols.iter().enumerate() {
                let c = pool.diff(beta, *s);
                let c = pool.simplify(c);
                if pool.is_zero(c) {
                    continue;
                }
                let (negative, magnitude) = match pool.as_number(c) {
                    Some(x) if x.to_f64() < 0.0 => (true, pool.neg(c)),
                    None if pool.reads_negative(c) => (true, pool.neg(c)),
                    _ => (false, c),
                };
                let sign = match (text.is_empty(), negative) {
                    (true, false) => "",
                    (true, true) => "−",
                    (false, false) => " + ",
                    (false, true) => " − ",
                };
                text.push_str(sign);
                if pool.as_number(magnitude).is_some_and(|x| x.to_f64() == 1.0) {
                    text.push_str(&names[i]);
                } else {
                    let coefficient = match pool.as_number(magnitude) {
                        Some(x) => number_text(x.to_f64()),
                        None => {
                            let t = pool.to_text(magnitude).replace('*', "·");
                            if pool.terms(magnitude).len() > 1 {
                                format!("({t})")
                            } else {
                                t
                            }
                        }
                    };
                    text.push_str(&format!("{coefficient}·{}", names[i]));
                }
            }
            if text.is_empty() {
                text.push('0');
            }
            text
        })
        .collect()
}

/// A number for printing: twelve significant digits, trailing zeros dropped; five in
/// scientific notation below 1e-4 or from 1e7.
pub fn number_text(x: f64) -> String {
    let a = x.abs();
    if a != 0.0 && !(1e-4..1e7).contains(&a) {
        return format!("{x:.4e}");
    }
    let text = format!("{x:.11e}");
    let value: f64 = text.parse().unwrap_or(x);
    format!("{value}")
}

/// `robot` with every link's mass, centre of mass and inertia, and every joint term it gives,
/// set from standard parameter values `pi` (`standard_names`' order) as numbers: `m`,
/// `c = (m c) / m`, `I_c = I_o − m (|c|² 1 − c cᵀ)`. Fails, naming the link, where a mass is
/// negative, or zero with a non-zero first moment (no centre of mass), or a joint term is
/// negative.
pub fn with_standard(
    robot: &crate::robot::Robot,
    pi: &[f64],
) -> Result<crate::robot::Robot, String> {
    use crate::robot::Quantity;
    let n = robot.dof();
    let mut out = robot.clone();
    let num = |x: f64| Quantity::Number(if x == 0.0 { 0.0 } else { x });
    for (j, link) in out.links.iter_mut().enumerate() {
        let p = &pi[10 * j..10 * j + 10];
        let m = p[0];
        let h = [p[1], p[2], p[3]];
        let scale = p.iter().fold(0.0f64, |a, x| a.max(x.abs())).max(1e-300);
        if m < 0.0 {
            return Err(format!(
                "link `{}`: the mass comes out negative ({m})",
                link.name
            ));
        }
        let c = if m > 1e-12 * scale {
            h.map(|x| x / m)
        } else if h.iter().all(|x| x.abs() <= 1e-12 * scale) {
            [0.0; 3]
        } else {
            return Err(format!(
                "link `{}`: a first moment ({}, {}, {}) without mass has no centre of mass",
                link.name, h[0], h[1], h[2]
            ));
        };
        let cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        // I_o in Pinocchio's order: ixx, ixy, iyy, ixz, iyz, izz.
        let shift = |r: usize, s: usize| m * (if r == s { cc } else { 0.0 } - c[r] * c[s]);
        link.mass = num(m);
        link.com = c.map(num);
        link.inertia = crate::robot::Inertia {
            ixx: num(p[4] - shift(0, 0)),
            ixy: num(p[5] - shift(0, 1)),
            iyy: num(p[6] - shift(1, 1)),
            ixz: num(p[7] - shift(0, 2)),
            iyz: num(p[8] - shift(1, 2)),
            izz: num(p[9] - shift(2, 2)),
        };
    }
    for (k, (j, term)) in robot.joint_terms().into_iter().enumerate() {
        let v = pi[10 * n + k];
        let (key, _) = crate::robot::JOINT_TERMS[term];
        if v < 0.0 {
            return Err(format!(
                "joint of link `{}`: the {key} comes out negative ({v})",
                out.links[j].name
            ));
        }
        *out.links[j].joint.dynamics.fields_mut()[term] = Some(num(v));
    }
    Ok(out)
}

// ----- the closed-form regrouping (Gautier and Khalil) -----

/// One body's inertial data about a frame's origin, in its axes: mass, first moment, inertia.
type Body = (ExprId, V3, M3);

/// `body` given in frame `B`, expressed in frame `A` with `x_A = R x_B + t`:
///
/// ```text
/// h_A = R h + m t,    K_A = R K Rᵀ + 2 (t·h') 1 − t h'ᵀ − h' tᵀ + m (|t|² 1 − t tᵀ),  h' = R h
/// ```
fn move_body(pool: &mut Pool, body: &Body, (r, t): &(M3, V3)) -> Body {
    let e = Algebra::Expanded;
    let (m, h, k) = body;
    let hp = mat_vec(pool, e, r, h);
    let mt: V3 = std::array::from_fn(|a| pool.mul_expanded(*m, t[a]));
    let h_a = vadd(pool, &hp, &mt);
    let rk = mat_mul(pool, e, r, k);
    let k_rot = mat_mul(pool, e, &rk, &transpose(r));
    let th = dot(pool, e, t, &hp);
    let tt = dot(pool, e, t, t);
    let k_a: M3 = std::array::from_fn(|a| {
        std::array::from_fn(|b| {
            let mut terms = vec![k_rot[a][b]];
            let x = pool.mul_expanded(t[a], hp[b]);
            terms.push(pool.neg(x));
            let y = pool.mul_expanded(hp[a], t[b]);
            terms.push(pool.neg(y));
            let ttab = pool.mul_expanded(t[a], t[b]);
            let mut shift = pool.neg(ttab);
            if a == b {
                let two_th = pool.scale(th, crate::expr::Number::int(2));
                terms.push(two_th);
                shift = pool.add(shift, tt);
            }
            terms.push(pool.mul_expanded(*m, shift));
            pool.add_all(&terms)
        })
    });
    (*m, h_a, k_a)
}

/// The index in [`STANDARD_NAMES`] of the diagonal inertia entry about axis `a` (0 x, 1 y, 2 z).
const DIAGONAL: [usize; 3] = [4, 6, 9];

/// What the closed-form rules move out of a link, by its joint: revolute about a coordinate axis
/// `a` of its joint frame, the mass, the first moment along `a` and the inertia about the larger
/// of the other two axes `c` (Khalil's `M`, `MZ`, `YY` for `a = z`), which with `I_cc (1 − e_a
/// e_aᵀ)` make a body symmetric about the axis that the joint's motion cannot move; prismatic,
/// the inertia (massless, it does not change as the joint slides). Anything else: nothing.
/// Indices into [`STANDARD_NAMES`].
fn removable(kind: crate::robot::JointKind, axis: Option<usize>) -> [bool; 10] {
    let mut out = [false; 10];
    match (kind, axis) {
        (crate::robot::JointKind::Revolute, Some(a)) => {
            let c = if a == 2 { 1 } else { 2 };
            out[0] = true;
            out[1 + a] = true;
            out[DIAGONAL[c]] = true;
        }
        (crate::robot::JointKind::Prismatic, _) => {
            out[4..10].fill(true);
        }
        _ => {}
    }
    out
}

/// The coordinate axis of the joint frame a joint moves about or along, if its axis is one
/// (`±x`, `±y`, `±z`, as numbers).
fn coordinate_axis(pool: &Pool, axis: &V3) -> Option<usize> {
    let v: Vec<f64> = axis
        .iter()
        .map(|x| pool.as_number(*x).map(|n| n.to_f64()))
        .collect::<Option<_>>()?;
    let ones: Vec<usize> = (0..3).filter(|&i| v[i].abs() == 1.0).collect();
    (ones.len() == 1 && v.iter().filter(|x| **x == 0.0).count() == 2).then(|| ones[0])
}

/// The joint transforms `X_j` at `q_j = 0` (the joint's motion is their last factor, so a body
/// that motion cannot move sits the same in the previous frame at any `q_j`).
fn transforms_at_zero(pool: &mut Pool, chain: &Chain, q: &[Symbol]) -> Vec<(M3, V3)> {
    let zero = pool.zero();
    chain
        .transforms
        .iter()
        .zip(q)
        .map(|((r, t), s)| {
            let map: rustc_hash::FxHashMap<Symbol, ExprId> = [(*s, zero)].into_iter().collect();
            let mut sub = |x: ExprId| {
                let y = pool.substitute(x, &map);
                pool.simplify(y)
            };
            (r.map(|row| row.map(&mut sub)), t.map(&mut sub))
        })
        .collect()
}

/// The links' inertial data (joint frames) after the closed-form regrouping, from the leaves to
/// the base: each link's [`removable`] part moved into its parent (the previous link in a chain;
/// for a link on the base, into the immobile base, where it plays no part). Per link its ten components in [`STANDARD_NAMES`]'
/// order, the removed ones zero.
fn regroup(
    pool: &mut Pool,
    bodies: Vec<Body>,
    parent: &[Option<usize>],
    at_zero: &[(M3, V3)],
    removed: &[[bool; 10]],
) -> Vec<[ExprId; 10]> {
    let n = bodies.len();
    let z = pool.zero();
    let mut bodies = bodies;
    let mut out = vec![[z; 10]; n];
    for j in (0..n).rev() {
        let (m, h, k) = bodies[j];
        let r = &removed[j];
        let mut own = ordered(m, &h, &k);
        let mut piece: Option<Body> = None;
        if r[0] {
            // Revolute about axis a: λ = K_cc; the piece (m, h_a e_a, λ (1 − e_a e_aᵀ)).
            let a = (0..3).find(|a| r[1 + a]).expect("the axis's first moment");
            let c = if a == 2 { 1 } else { 2 };
            let b = 3 - a - c;
            let lambda = k[c][c];
            let mut ph = [z; 3];
            ph[a] = h[a];
            let mut pk = [[z; 3]; 3];
            pk[b][b] = lambda;
            pk[c][c] = lambda;
            piece = Some((m, ph, pk));
            own[0] = z;
            own[1 + a] = z;
            own[DIAGONAL[b]] = pool.sub(k[b][b], lambda);
            own[DIAGONAL[c]] = z;
        } else if r[4] {
            // Prismatic: the inertia, massless.
            piece = Some((z, [z; 3], k));
            for x in &mut own[4..10] {
                *x = z;
            }
        }
        out[j] = own;
        if let (Some(p), Some(into)) = (piece, parent[j]) {
            let (pm, ph, pk) = move_body(pool, &p, &at_zero[j]);
            let (m0, h0, k0) = bodies[into];
            let m1 = pool.add(m0, pm);
            let h1: V3 = std::array::from_fn(|i| pool.add(h0[i], ph[i]));
            let k1: M3 =
                std::array::from_fn(|i| std::array::from_fn(|l| pool.add(k0[i][l], pk[i][l])));
            bodies[into] = (m1, h1, k1);
        }
    }
    out
}

/// The chain's own inertial data, per link (joint frames).
fn bodies_of(chain: &Chain) -> Vec<Body> {
    (0..chain.mass.len())
        .map(|j| (chain.mass[j], chain.moment[j], chain.inertia[j]))
        .collect()
}

/// What the closed-form rules remove per link of a chain ([`removable`]).
fn removed_of(pool: &Pool, chain: &Chain) -> Vec<[bool; 10]> {
    chain
        .kinds
        .iter()
        .zip(&chain.axes)
        .map(|(kind, axis)| removable(*kind, coordinate_axis(pool, axis)))
        .collect()
}

/// The regrouped parameters of a chain as expressions of its own inertial data, then its joint
/// terms: the values the base parameters are combinations of (in the order of
/// [`regrouped_model`]'s symbols).
pub(crate) fn regrouped_values(
    pool: &mut Pool,
    chain: &Chain,
    q: &[Symbol],
    joint_terms: &[[Option<ExprId>; 3]],
    removed: &[[bool; 10]],
) -> Vec<ExprId> {
    let at_zero = transforms_at_zero(pool, chain, q);
    let rho = regroup(pool, bodies_of(chain), &chain.parent, &at_zero, removed);
    let mut out = Vec::new();
    for (j, comps) in rho.iter().enumerate() {
        for (i, x) in comps.iter().enumerate() {
            if !removed[j][i] {
                out.push(*x);
            }
        }
    }
    out.extend(joint_terms.iter().flatten().flatten());
    out
}

/// The inverse dynamics over the regrouped parameters as symbols (`rho{j}_{name}`, joint-frame
/// components, the removed ones absent), then the joint terms ([`Standard`]); only those of
/// indices `keep` as symbols, the others zero, with `Some`.
pub(crate) fn regrouped_model(
    pool: &mut Pool,
    chain: &Chain,
    joint_terms: &[[Option<ExprId>; 3]],
    removed: &[[bool; 10]],
    keep: Option<&[usize]>,
) -> Standard {
    regrouped_model_with(pool, chain, joint_terms, removed, &mut |pool, index, s| {
        if keep.is_none_or(|keep| keep.contains(&index)) {
            pool.sym(s)
        } else {
            pool.zero()
        }
    })
}

/// [`regrouped_model`] with the kept regrouped parameters `kept` taking the values `beta` (the
/// base parameters as the arguments of a generated function), the others zero: the regrouped
/// model `tau = Y_b beta`.
pub(crate) fn regrouped_model_over(
    pool: &mut Pool,
    chain: &Chain,
    joint_terms: &[[Option<ExprId>; 3]],
    removed: &[[bool; 10]],
    kept: &[usize],
    beta: &[ExprId],
) -> Standard {
    regrouped_model_with(pool, chain, joint_terms, removed, &mut |pool, index, _| {
        kept.iter()
            .position(|k| *k == index)
            .map_or_else(|| pool.zero(), |at| beta[at])
    })
}

fn regrouped_model_with(
    pool: &mut Pool,
    chain: &Chain,
    joint_terms: &[[Option<ExprId>; 3]],
    removed: &[[bool; 10]],
    value: &mut dyn FnMut(&mut Pool, usize, Symbol) -> ExprId,
) -> Standard {
    let mut out = chain.clone();
    out.armature = vec![None; out.armature.len()];
    let mut symbols = Vec::new();
    let z = pool.zero();
    for (j, gone) in removed.iter().enumerate().take(chain.mass.len()) {
        let mut v = [z; 10];
        for (i, name) in STANDARD_NAMES.iter().enumerate() {
            if gone[i] {
                continue;
            }
            let s = pool.fresh_symbol(&format!("rho{}_{name}", j + 1));
            let index = symbols.len();
            symbols.push(s);
            v[i] = value(pool, index, s);
        }
        out.mass[j] = v[0];
        out.moment[j] = [v[1], v[2], v[3]];
        out.inertia[j] = [[v[4], v[5], v[7]], [v[5], v[6], v[8]], [v[7], v[8], v[9]]];
    }
    let mut joint = Vec::new();
    for (i, terms) in joint_terms.iter().enumerate() {
        for (k, t) in terms.iter().enumerate() {
            if t.is_none() {
                continue;
            }
            let index = symbols.len();
            let s = pool.fresh_symbol(&format!("rho{}_{}", i + 1, crate::robot::JOINT_TERMS[k].1));
            symbols.push(s);
            let x = value(pool, index, s);
            joint.push((i, k, x));
        }
    }
    Standard {
        chain: out,
        symbols,
        joint,
    }
}
