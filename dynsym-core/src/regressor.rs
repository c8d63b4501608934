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
//! derivative is free of them); [`standard_values`] gives the description's `π`.
//!
//! After the links' `10N` come the joint terms the description gives
//! ([`crate::robot::JointDynamics`]), joint by joint in the order armature, viscous, Coulomb
//! (`ia{i}`, `fv{i}`, `fc{i}`): their columns are `qdd_i`, `qd_i` and `sgn(qd_i)` in row `i`.

use crate::expr::{ExprId, Pool, Symbol};
use crate::kinematics::{Algebra, Lowered, M3, V3, dot, mat_mul, mat_vec, transpose, vadd};
use crate::newton_euler::Chain;

/// The names of a link's standard parameters, in order (suffixed with the 1-based link index
/// in the generated documentation: `m1`, `mx1`, …).
pub const STANDARD_NAMES: [&str; 10] = [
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
pub fn standard_values(pool: &mut Pool, low: &Lowered) -> Vec<ExprId> {
    let mut out = Vec::with_capacity(10 * low.dof);
    for j in 0..low.dof {
        let m = low.mass[j];
        let c = low.com[j];
        let h: V3 = std::array::from_fn(|r| pool.mul_expanded(m, c[r]));
        let k = crate::newton_euler::about_origin(pool, m, &c, &low.inertia[j]);
        out.extend(ordered(m, &h, &k));
    }
    out.extend(low.joint_terms.iter().flatten().flatten());
    out
}

/// The names of a robot's standard parameters, in order: `m1`, `mx1`, … `izz{N}`, then the
/// joint terms it gives (`ia{i}`, `fv{i}`, `fc{i}`).
pub fn standard_names(robot: &crate::robot::Robot) -> Vec<String> {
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
/// the links' standard parameters ([`standard_chain`]) and the joint terms as symbols.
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
/// Coulomb, where given: [`Lowered::joint_terms`]); only the standard parameters of indices
/// `keep` as symbols, the others zero (the regrouped model); every one with `None`.
pub fn standard_model(
    pool: &mut Pool,
    chain: &Chain,
    joint_terms: &[[Option<ExprId>; 3]],
    keep: Option<&[usize]>,
) -> Standard {
    let (mut chain, mut symbols) = standard_chain_keeping(pool, chain, keep);
    chain.armature = vec![None; chain.armature.len()];
    let mut joint = Vec::new();
    for (i, terms) in joint_terms.iter().enumerate() {
        for (k, t) in terms.iter().enumerate() {
            if t.is_none() {
                continue;
            }
            let index = symbols.len();
            let s = pool.symbol(&format!("pi{}_{}", i + 1, crate::robot::JOINT_TERMS[k].1));
            symbols.push(s);
            let x = if keep.is_none_or(|keep| keep.contains(&index)) {
                pool.sym(s)
            } else {
                pool.zero()
            };
            joint.push((i, k, x));
        }
    }
    Standard {
        chain,
        symbols,
        joint,
    }
}

/// [`standard_values`] of `robot` as numbers, its parameters at their defaults.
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
pub fn standard_chain(pool: &mut Pool, chain: &Chain) -> (Chain, Vec<Symbol>) {
    standard_chain_keeping(pool, chain, None)
}

/// [`standard_chain`] with only the standard parameters of indices `keep` as symbols, the
/// others zero (the regrouped model over base parameters); every parameter with `None`.
pub fn standard_chain_keeping(
    pool: &mut Pool,
    chain: &Chain,
    keep: Option<&[usize]>,
) -> (Chain, Vec<Symbol>) {
    let e = Algebra::Expanded;
    let mut out = chain.clone();
    let mut symbols = Vec::with_capacity(10 * chain.mass.len());
    for j in 0..chain.mass.len() {
        let s: Vec<Symbol> = STANDARD_NAMES
            .iter()
            .map(|name| pool.symbol(&format!("pi{}_{name}", j + 1)))
            .collect();
        let v: Vec<ExprId> = s
            .iter()
            .enumerate()
            .map(|(k, s)| {
                if keep.is_none_or(|keep| keep.contains(&(10 * j + k))) {
                    pool.sym(*s)
                } else {
                    pool.zero()
                }
            })
            .collect();
        symbols.extend(&s);
        let m = v[0];
        let h = [v[1], v[2], v[3]];
        let k: M3 = [[v[4], v[5], v[7]], [v[5], v[6], v[8]], [v[7], v[8], v[9]]];
        let (r, t) = chain.links[j];
        let hp = mat_vec(pool, e, &r, &h);
        let mt: V3 = std::array::from_fn(|a| pool.mul_expanded(m, t[a]));
        let h_joint = vadd(pool, &hp, &mt);
        let rk = mat_mul(pool, e, &r, &k);
        let k_rot = mat_mul(pool, e, &rk, &transpose(&r));
        let th = dot(pool, e, &t, &hp);
        let tt = dot(pool, e, &t, &t);
        let k_joint: M3 = std::array::from_fn(|a| {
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
                terms.push(pool.mul_expanded(m, shift));
                pool.add_all(&terms)
            })
        });
        out.mass[j] = m;
        out.moment[j] = h_joint;
        out.inertia[j] = k_joint;
    }
    (out, symbols)
}

/// `Y = ∂tau/∂π`, `n × P` row-major, of the Newton–Euler at `qd`, `qdd` and gravity `g`
/// over the standard parameters ([`standard_model`]).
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

/// The base parameters found by a numerical rank analysis of the regressor: the standard
/// parameters kept (the columns of `Y` independent of the ones before them, in standard
/// order), and for each the standard parameters whose columns are combinations of the kept
/// ones, regrouped into it: `β_b = π_b + Σ c·π_d`, so that `Y π = Y_b β`.
#[derive(Clone, Debug, PartialEq)]
pub struct BaseParameters {
    /// Degrees of freedom.
    pub dof: usize,
    /// Indices of the kept standard parameters, ascending (the base regressor's columns).
    pub kept: Vec<usize>,
    /// Per kept parameter, the dependent parameters regrouped into it with their coefficients.
    pub regrouped: Vec<Vec<(usize, f64)>>,
    /// Standard parameters that do not enter the dynamics at all (zero columns).
    pub absent: Vec<usize>,
    /// The names of all standard parameters ([`standard_names`]).
    pub names: Vec<String>,
}

impl BaseParameters {
    /// The base parameters' values from the standard ones.
    pub fn values(&self, standard: &[f64]) -> Vec<f64> {
        self.kept
            .iter()
            .zip(&self.regrouped)
            .map(|(&b, group)| {
                standard[b] + group.iter().map(|(d, c)| c * standard[*d]).sum::<f64>()
            })
            .collect()
    }

    /// The name of standard parameter `i`: `izz2` for link 2's `Izz`, `fv3` for joint 3's
    /// viscous friction.
    pub fn name(&self, i: usize) -> &str {
        &self.names[i]
    }
}

/// A robot lowered with its numbers folded, its chain, and that chain over symbolic standard
/// parameters.
struct Folded {
    pool: Pool,
    low: Lowered,
    chain: Chain,
    standard: Standard,
    qd: Vec<ExprId>,
    qdd: Vec<ExprId>,
}

impl Folded {
    fn new(robot: &crate::robot::Robot) -> Folded {
        let mut pool = Pool::new();
        let low = Lowered::new(&mut pool, robot, crate::kinematics::Mode::Numeric);
        let chain = Chain::new(&mut pool, &low);
        let standard = standard_model(&mut pool, &chain, &low.joint_terms, None);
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
        let y = regressor(&mut pool, &standard, &qd, &qdd, &low.gravity);
        NumericRegressor {
            tape: crate::expr::Tape::new(&pool, &y),
            dof: low.dof,
            parameters: standard.symbols.len(),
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

/// The base parameters of `robot` by a numerical rank analysis of its regressor stacked over
/// `states` pseudo-random states (`q` in ±π, `qd` in ±2, `qdd` in ±3; a fixed seed, so the
/// result is deterministic): a column is kept when what Gram–Schmidt leaves of it against the
/// kept ones exceeds `1e-8` of its norm; the coefficients of the others by least squares on
/// the kept columns. The count is the regressor's rank; the coefficients are numbers (exact
/// to rounding for a numeric description, valid at the parameters' defaults for a symbolic
/// one whose geometry uses parameters).
pub fn base_parameters(robot: &crate::robot::Robot, states: usize) -> BaseParameters {
    rank_analysis(robot, states, false)
}

/// [`base_parameters`] with the links taken from the tip to the base: each base parameter is
/// then a standard parameter of the most distal link it involves, the others regrouped into it
/// (the same base parameters as combinations, another basis). [`BaseParameters::standard_from`]
/// over it puts what the data say about each combination on that distal link, where a payload
/// or a tool changes the arm.
pub fn base_parameters_tip_first(robot: &crate::robot::Robot, states: usize) -> BaseParameters {
    rank_analysis(robot, states, true)
}

fn rank_analysis(robot: &crate::robot::Robot, states: usize, tip_first: bool) -> BaseParameters {
    let y = NumericRegressor::new(robot);
    let n = y.dof;
    let p = y.parameters;
    let mut seed = 0x9e37_79b9_7f4a_7c15u64;
    let mut uniform = |scale: f64| {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 * scale - scale
    };
    let mut rows: Vec<f64> = Vec::with_capacity(states * n * p);
    for _ in 0..states {
        let q: Vec<f64> = (0..n).map(|_| uniform(std::f64::consts::PI)).collect();
        let qd: Vec<f64> = (0..n).map(|_| uniform(2.0)).collect();
        let qdd: Vec<f64> = (0..n).map(|_| uniform(3.0)).collect();
        rows.extend(y.at(&q, &qd, &qdd));
    }
    let a = nalgebra::DMatrix::from_row_slice(states * n, p, &rows);
    let norms: Vec<f64> = (0..p).map(|j| a.column(j).norm()).collect();
    let top = norms.iter().fold(0.0f64, |m, x| m.max(*x));
    let mut basis: Vec<nalgebra::DVector<f64>> = Vec::new();
    let (mut kept, mut absent, mut dependent) = (Vec::new(), Vec::new(), Vec::new());
    // Link by link, base to tip, each link's mass last: a later link's mass and first moment
    // along its axis then regroup into the earlier links' parameters, as in the closed-form
    // rules (Gautier and Khalil), rather than the other way round. The joint terms come last:
    // an armature whose column is a link's (the first joint's, beside its Izz) regroups into it.
    let links: Vec<usize> = if tip_first {
        (0..n).rev().collect()
    } else {
        (0..n).collect()
    };
    let order: Vec<usize> = links
        .into_iter()
        .flat_map(|link| {
            (1..10)
                .chain(std::iter::once(0))
                .map(move |k| 10 * link + k)
        })
        .chain(10 * n..p)
        .collect();
    for j in order {
        if norms[j] <= 1e-12 * top {
            absent.push(j);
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
    absent.sort_unstable();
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
                    regrouped[k].push((d, *x));
                }
            }
        }
    }
    BaseParameters {
        dof: n,
        kept,
        regrouped,
        absent,
        names: standard_names(robot),
    }
}

/// One measured state: joint positions, velocities, accelerations and torques.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// `q`.
    pub q: Vec<f64>,
    /// `qd`.
    pub qd: Vec<f64>,
    /// `qdd`.
    pub qdd: Vec<f64>,
    /// `tau`.
    pub tau: Vec<f64>,
}

/// The least-squares estimate of the base parameters from samples.
#[derive(Clone, Debug, PartialEq)]
pub struct Estimate {
    /// The estimates, one per base parameter.
    pub values: Vec<f64>,
    /// Their standard deviations, `σ √((WᵀW)⁻¹)_kk` with `σ²` the residual variance.
    pub std_dev: Vec<f64>,
    /// The condition number of the stacked base regressor `W` (its largest singular value over
    /// its smallest): how well the trajectory excites the parameters.
    pub condition: f64,
    /// The root-mean-square torque residual.
    pub residual_rms: f64,
}

/// Why an identification cannot be solved.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum IdentifyError {
    /// Fewer equations than base parameters.
    #[error(
        "{rows} torque equations ({samples} samples × {dof} joints) cannot determine {base} base parameters: give at least {needed} samples, more for an estimate of the noise"
    )]
    TooFewSamples {
        /// Samples given.
        samples: usize,
        /// Degrees of freedom.
        dof: usize,
        /// Equations.
        rows: usize,
        /// Base parameters.
        base: usize,
        /// The fewest samples that could work.
        needed: usize,
    },
    /// The samples do not excite every base parameter.
    #[error(
        "the samples do not excite every base parameter (the stacked regressor's condition number is {condition}): use a trajectory that moves every joint with varied velocities and accelerations"
    )]
    NotExciting {
        /// The condition number, as text.
        condition: String,
    },
}

/// The least-squares estimate (by singular value decomposition) of `base`'s parameters from
/// `samples` of a robot whose regressor is `y`.
pub fn identify(
    y: &NumericRegressor,
    base: &BaseParameters,
    samples: &[Sample],
) -> Result<Estimate, IdentifyError> {
    let n = y.dof;
    let b = base.kept.len();
    let rows = samples.len() * n;
    if rows <= b {
        return Err(IdentifyError::TooFewSamples {
            samples: samples.len(),
            dof: n,
            rows,
            base: b,
            needed: b / n + 1,
        });
    }
    let mut w = nalgebra::DMatrix::<f64>::zeros(rows, b);
    let mut t = nalgebra::DVector::<f64>::zeros(rows);
    for (s, sample) in samples.iter().enumerate() {
        let full = y.at(&sample.q, &sample.qd, &sample.qdd);
        for i in 0..n {
            for (k, col) in base.kept.iter().enumerate() {
                w[(s * n + i, k)] = full[i * y.parameters + col];
            }
            t[s * n + i] = sample.tau[i];
        }
    }
    let svd = w.clone().svd(true, true);
    let sv = &svd.singular_values;
    let top = sv.iter().fold(0.0f64, |m, x| m.max(*x));
    let low = sv.iter().fold(f64::INFINITY, |m, x| m.min(*x));
    let condition = top / low;
    if condition.is_nan() || condition >= 1e12 {
        return Err(IdentifyError::NotExciting {
            condition: format!("{condition:.3e}"),
        });
    }
    let x = svd.solve(&t, 0.0).expect("a full decomposition");
    let r = &t - &w * &x;
    let dof_residual = (rows - b) as f64;
    let variance = r.norm_squared() / dof_residual;
    // (WᵀW)⁻¹ = V Σ⁻² Vᵀ.
    let v_t = svd.v_t.as_ref().expect("V computed");
    let std_dev = (0..b)
        .map(|k| {
            let c: f64 = (0..sv.len()).map(|j| (v_t[(j, k)] / sv[j]).powi(2)).sum();
            (variance * c).sqrt()
        })
        .collect();
    Ok(Estimate {
        values: x.iter().copied().collect(),
        std_dev,
        condition,
        residual_rms: (r.norm_squared() / rows as f64).sqrt(),
    })
}

/// Operation counts per call of the inverse dynamics with the inertial parameters symbolic:
/// over the ten standard parameters of every link (`standard`), and over the base parameters
/// alone (`base`: the regrouped model, every other standard parameter zero), each as emitted —
/// with what depends on the parameters alone prepared once (`prepared`) — and without that
/// (`raw`, every parameter product computed on every call, as a model with parameters as
/// plain symbols would).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ModelCounts {
    /// Standard parameters, raw.
    pub standard_raw: crate::codegen::OpCounts,
    /// Standard parameters, prepared.
    pub standard_prepared: crate::codegen::OpCounts,
    /// Base parameters, raw.
    pub base_raw: crate::codegen::OpCounts,
    /// Base parameters, prepared.
    pub base_prepared: crate::codegen::OpCounts,
}

/// [`ModelCounts`] of `robot`'s inverse dynamics (its geometry folded).
pub fn model_counts(robot: &crate::robot::Robot, base: &BaseParameters) -> ModelCounts {
    use crate::codegen::prepare::Hoisted;
    use crate::codegen::{Arg, Frame, Function, Functions, Param, Program, Shape};
    let Folded {
        mut pool,
        low,
        chain,
        standard,
        qd,
        qdd,
    } = Folded::new(robot);
    let tau = standard.inverse_dynamics(&mut pool, &qd, &qdd, &low.gravity);
    let regrouped = standard_model(&mut pool, &chain, &low.joint_terms, Some(&base.kept));
    let tau_base = regrouped.inverse_dynamics(&mut pool, &qd, &qdd, &low.gravity);
    let symbols = &standard.symbols;
    let args = vec![
        (Arg::Q, low.q.clone()),
        (Arg::Qd, low.qd.clone()),
        (Arg::Qdd, low.qdd.clone()),
    ];
    let inputs: rustc_hash::FxHashSet<Symbol> =
        args.iter().flat_map(|(_, s)| s.iter().copied()).collect();
    let mut counts = |roots: &[ExprId], prepared: bool| {
        let hoisted = if prepared {
            Hoisted::new(&mut pool, roots, &inputs)
        } else {
            Hoisted::none()
        };
        let functions = Functions {
            robot: robot.name.clone(),
            dof: low.dof,
            params: symbols
                .iter()
                .enumerate()
                .map(|(i, s)| Param {
                    name: base.name(i).to_owned(),
                    value: 0.0,
                    symbol: *s,
                })
                .collect(),
            symbols: args.clone(),
            functions: vec![Function {
                name: "inverse_dynamics",
                doc: String::new(),
                args: vec![Arg::Q, Arg::Qd, Arg::Qdd],
                shape: Shape::VECTOR,
                trait_name: "",
                form: "",
                roots: roots.to_vec(),
            }],
            frame: Frame::tip(robot),
            hoisted,
            base: None,
            standard: symbols.len(),
        };
        Program::new(&pool, &functions, &functions.functions[0]).counts()
    };
    ModelCounts {
        standard_raw: counts(&tau, false),
        standard_prepared: counts(&tau, true),
        base_raw: counts(&tau_base, false),
        base_prepared: counts(&tau_base, true),
    }
}

impl BaseParameters {
    /// Standard parameters whose base parameters are `beta`: the description's `prior` for every
    /// parameter regrouped into another or absent, and each kept one set so that its base
    /// parameter is `beta`'s (`π_b = β_b − Σ c·π_d`). The split within a base parameter is not
    /// identifiable; this one keeps the description's values wherever the data say nothing.
    pub fn standard_from(&self, beta: &[f64], prior: &[f64]) -> Vec<f64> {
        let mut pi = prior.to_vec();
        for (k, &b) in self.kept.iter().enumerate() {
            let rest: f64 = self.regrouped[k].iter().map(|(d, c)| c * prior[*d]).sum();
            pi[b] = beta[k] - rest;
        }
        pi
    }
}

/// `robot` with every link's mass, centre of mass and inertia, and every joint term it gives,
/// set from standard parameter values `pi` ([`standard_names`]' order) as numbers: `m`,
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
