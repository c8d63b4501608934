//! The Euler–Lagrange derivation: `D(q)`, the Christoffel symbols `c_ijk`, `C(q, qd)` and
//! `g(q)` in closed form (`MATH.md`).
//!
//! **Mass matrix.** `D` is the Hessian of the kinetic energy in the joint velocities,
//! `D = Σ_k m_k J_vc,kᵀ J_vc,k + J_ω,kᵀ R_k I_k R_kᵀ J_ω,k`. Its entries are dot products, so each
//! is evaluated in the frame where it is smallest: `d_ij` (`i ≤ j`) in joint frame `J_j`, where
//! joint `j`'s axis is constant, joint `i`'s motion depends only on `q_{i+1..j}` and the links
//! `k ≥ j` (the only ones both joints move) depend only on `q_{j+1..n}`. The sum over `k` is
//! taken once per `j` as the links' combined mass `M`, first moment `h` and inertia `K` about
//! `J_j`'s origin, so that for joint motions `(ω, v)` (angular velocity, velocity of the origin)
//!
//! ```text
//! d_ij = M vᵢ·vⱼ + vᵢ·(ωⱼ × h) + vⱼ·(ωᵢ × h) + ωᵢᵀ K ωⱼ
//! ```
//!
//! which is the Jacobian sum above, term by term, with the dependence on `q_1..q_i` already gone.
//!
//! **Gravity.** `P = −Σ_k m_k g⃗ · r_c,k` in the base frame, with rotations about parallel axes
//! composed into one (the lecture's `c12`), and `g_i = ∂P/∂q_i`.
//!
//! **Coriolis.** `c_ijk = ½ (∂d_kj/∂q_i + ∂d_ki/∂q_j − ∂d_ij/∂q_k)`, `C_kj = Σ_i c_ijk qd_i`,
//! `(C qd)_k = Σ_ij c_ijk qd_i qd_j`.
//!
//! Every entry is an expanded sum simplified by `Pool::simplify_trig`.

use crate::expr::{Budget, Exceeded, ExprId, Number, Pool, Symbol};
use crate::kinematics::{Composer, Lowered, Mode, compose};
use crate::linalg::{
    Algebra, M3, V3, cross, dot, mat_mul, mat_t_vec, mat_vec, transpose, vadd, vscale,
};
use crate::robot::{JointKind, Robot};

/// The derived equations of motion of one robot, as expressions of one pool.
///
/// Indices are 0-based: `mass_matrix[i][j]` is `MATH.md`'s `d_{i+1, j+1}`.
#[derive(Clone, Debug)]
pub struct Dynamics {
    /// The mode the parameters were lowered in.
    pub mode: Mode,
    /// Degrees of freedom.
    pub dof: usize,
    /// Joint coordinates `q1..qn`.
    pub q: Vec<Symbol>,
    /// Joint velocities `qd1..qdn`.
    pub qd: Vec<Symbol>,
    /// Joint accelerations `qdd1..qddn`.
    pub qdd: Vec<Symbol>,
    /// Parameter symbols (symbolic mode; empty in numeric mode), in the description's order.
    pub parameters: Vec<Symbol>,
    /// `D(q)`, symmetric (`mass_matrix[i][j] == mass_matrix[j][i]`), the joints' armatures on
    /// its diagonal.
    pub mass_matrix: Vec<Vec<ExprId>>,
    /// `christoffel[i][j][k] = c_ijk`, symmetric in `i` and `j`.
    pub christoffel: Vec<Vec<Vec<ExprId>>>,
    /// `coriolis[k][j] = C_kj = Σ_i c_ijk qd_i`.
    pub coriolis: Vec<Vec<ExprId>>,
    /// `(C qd)_k = Σ_ij c_ijk qd_i qd_j`.
    pub coriolis_torque: Vec<ExprId>,
    /// `g(q) = ∂P/∂q`.
    pub gravity: Vec<ExprId>,
    /// `K = ½ qdᵀ D qd`.
    pub kinetic_energy: ExprId,
    /// `P = −Σ m_i g⃗ · r_c,i`.
    pub potential_energy: ExprId,
    /// The joints' friction `Fv qd + Fc sgn(qd)`, if any joint has some
    /// ([`crate::robot::JointDynamics`]).
    pub friction: Option<Vec<ExprId>>,
    /// `tau = D qdd + C qd + g` (plus the friction, if any).
    pub tau: Vec<ExprId>,
}

/// Options of a derivation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Options {
    /// Keep parameters symbolic or fold their values in.
    pub mode: Mode,
}

/// The budget of one derivation's expansion, in terms and units of work, never time: it bounds
/// the pool to about a gigabyte. Every bundled robot fits, as do long planar chains (their
/// closed forms have `O(n²)` nodes in `D`); spatial chains grow exponentially and stop at about
/// a dozen joints, and what does not fit (a long chain, or a centre of mass such as
/// `(a + b + c + d + e)^16`) ends in [`Error`] before the memory runs out. The tests of
/// `tests/tests/suite/budget.rs` hold which robots fit; `tests/benches/scale.rs` measures the
/// time and memory.
pub const DERIVE_BUDGET: Budget = Budget {
    max_terms: 200_000,
    max_work: 13_000_000,
};

/// Why a derivation stopped: the expanded closed forms would not fit the budget.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Error {
    /// A field of the description expands to more terms than `crate::robot::MAX_FIELD_TERMS`.
    Field {
        /// The field, as `link `link1` mass`.
        field: String,
        /// The mode of the derivation.
        mode: Mode,
    },
    /// The expansion of an output passed the budget.
    Output {
        /// The output being derived, as `the mass matrix D`.
        output: &'static str,
        /// The limit it ran into.
        exceeded: Exceeded,
        /// The mode of the derivation.
        mode: Mode,
    },
}

impl Error {
    /// What to do instead: `--numeric` if the parameters are symbolic, and in either mode the
    /// compact forms, which are not built from the expansion.
    fn help(mode: Mode) -> &'static str {
        match mode {
            Mode::Symbolic => {
                "derive with --numeric (the parameters' values are folded in first, which keeps \
                 the expressions far smaller), or use the compact forms, which do not expand and \
                 work on long chains: `dynsym program` or `dynsym rust` (straight-line code with \
                 operation counts), `dynsym crate`, and `dynsym eval` for numbers at one state"
            }
            Mode::Numeric => {
                "the closed forms of this robot are too large to print; use the compact forms, \
                 which do not expand and work on long chains: `dynsym program` or `dynsym rust` \
                 (straight-line code with operation counts), `dynsym crate`, and `dynsym eval` \
                 for numbers at one state"
            }
        }
    }
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Error::Field { field, mode } => write!(
                f,
                "{field} expands to more than {} terms, too many for the symbolic closed forms; \
                 {}",
                crate::robot::MAX_FIELD_TERMS,
                Error::help(*mode)
            ),
            Error::Output {
                output,
                exceeded,
                mode,
            } => write!(
                f,
                "the expanded closed form of {output} grows too large: {exceeded}; {}",
                Error::help(*mode)
            ),
        }
    }
}

impl std::error::Error for Error {}

/// Derives the equations of motion of a robot within [`DERIVE_BUDGET`].
pub fn derive(pool: &mut Pool, robot: &Robot, options: Options) -> Result<Dynamics, Error> {
    derive_within(pool, robot, options, DERIVE_BUDGET)
}

/// Derives the equations of motion of a robot; an error, quickly, if the expansion would pass
/// `budget` or a field passes `crate::kinematics::FIELD_BUDGET`. After an error the pool holds
/// nodes no result refers to, and is otherwise as good as before.
pub fn derive_within(
    pool: &mut Pool,
    robot: &Robot,
    options: Options,
    budget: Budget,
) -> Result<Dynamics, Error> {
    let mode = options.mode;
    let (result, exceeded) = pool.with_budget(budget, |pool| derive_stages(pool, robot, options));
    match (result, exceeded) {
        (Ok(dynamics), None) => Ok(dynamics),
        (Err(Stop::Field(field)), _) => Err(Error::Field { field, mode }),
        (Err(Stop::Output(output, exceeded)), _) => Err(Error::Output {
            output,
            exceeded,
            mode,
        }),
        (Ok(_), Some(exceeded)) => Err(Error::Output {
            output: "the equations of motion",
            exceeded,
            mode,
        }),
    }
}

/// Where [`derive_stages`] stopped.
enum Stop {
    /// At an oversized field.
    Field(String),
    /// Over budget while deriving this output.
    Output(&'static str, Exceeded),
}

fn derive_stages(pool: &mut Pool, robot: &Robot, options: Options) -> Result<Dynamics, Stop> {
    let low = Lowered::new(pool, robot, options.mode);
    if let Some(field) = &low.oversized {
        return Err(Stop::Field(field.clone()));
    }
    let check = |pool: &Pool, output: &'static str| match pool.budget_exceeded() {
        Some(exceeded) => Err(Stop::Output(output, exceeded)),
        None => Ok(()),
    };
    let n = low.dof;
    let mass_matrix = mass_matrix(pool, Algebra::Expanded, &low);
    check(pool, "the mass matrix D")?;
    let potential_energy = potential_energy(pool, Algebra::Expanded, &low);
    check(pool, "the potential energy P")?;
    let gravity: Vec<ExprId> = (0..n)
        .map(|i| {
            if pool.over_budget() {
                return pool.zero();
            }
            let d = pool.diff(potential_energy, low.q[i]);
            pool.simplify(d)
        })
        .collect();
    check(pool, "the gravity vector g")?;
    let christoffel = christoffel(pool, &low, &mass_matrix);
    check(pool, "the Christoffel symbols c_ijk")?;
    let qd: Vec<ExprId> = low.qd.iter().map(|s| pool.sym(*s)).collect();
    let qdd: Vec<ExprId> = low.qdd.iter().map(|s| pool.sym(*s)).collect();
    // C, C·qd, K and tau are sums of products of the simplified entries with velocities and
    // accelerations, kept unexpanded: they share the entries instead of copying their terms.
    let coriolis: Vec<Vec<ExprId>> = (0..n)
        .map(|k| {
            (0..n)
                .map(|j| {
                    let terms: Vec<ExprId> = (0..n)
                        .map(|i| pool.mul(christoffel[i][j][k], qd[i]))
                        .collect();
                    pool.add_all(&terms)
                })
                .collect()
        })
        .collect();
    let coriolis_torque: Vec<ExprId> = (0..n)
        .map(|k| {
            let terms = symmetric_form(pool, |i, j| christoffel[i][j][k], &qd);
            pool.add_all(&terms)
        })
        .collect();
    let kinetic_energy = {
        let terms = symmetric_form(pool, |i, j| mass_matrix[i][j], &qd);
        let twice = pool.add_all(&terms);
        pool.scale(twice, Number::rational(1, 2))
    };
    let friction = low.friction(pool, &qd);
    let tau = (0..n)
        .map(|k| {
            let mut terms: Vec<ExprId> = (0..n)
                .map(|j| pool.mul(mass_matrix[k][j], qdd[j]))
                .collect();
            terms.push(coriolis_torque[k]);
            terms.push(gravity[k]);
            if let Some(f) = &friction {
                terms.push(f[k]);
            }
            pool.add_all(&terms)
        })
        .collect();
    let parameters = match options.mode {
        Mode::Symbolic => robot
            .parameters
            .iter()
            .filter_map(|p| pool.find_symbol(&p.name))
            .collect(),
        Mode::Numeric => Vec::new(),
    };
    Ok(Dynamics {
        mode: options.mode,
        dof: n,
        q: low.q.clone(),
        qd: low.qd.clone(),
        qdd: low.qdd.clone(),
        parameters,
        mass_matrix,
        christoffel,
        coriolis,
        coriolis_torque,
        gravity,
        kinetic_energy,
        potential_energy,
        friction,
        tau,
    })
}

/// The terms of `Σ_ij a_ij x_i x_j` for a symmetric `a`: `Σ_{i≤j} (2 − δ_ij) a_ij x_i x_j`.
fn symmetric_form(
    pool: &mut Pool,
    a: impl Fn(usize, usize) -> ExprId,
    x: &[ExprId],
) -> Vec<ExprId> {
    let n = x.len();
    let mut terms = Vec::with_capacity(n * (n + 1) / 2);
    for i in 0..n {
        for j in i..n {
            let t = pool.mul_all(&[a(i, j), x[i], x[j]]);
            terms.push(if i == j {
                t
            } else {
                pool.scale(t, Number::int(2))
            });
        }
    }
    terms
}

fn simplify3(pool: &mut Pool, alg: Algebra, v: V3) -> V3 {
    v.map(|x| alg.tidy(pool, x))
}

fn simplify33(pool: &mut Pool, alg: Algebra, m: M3) -> M3 {
    m.map(|row| row.map(|x| alg.tidy(pool, x)))
}

/// The mass, first moment and inertia (about the origin) of a set of links, in one frame.
struct Composite {
    mass: ExprId,
    moment: V3,
    inertia: M3,
}

/// `|c|² E − c cᵀ`, the inertia about the origin of a unit point mass at `c`.
fn point_inertia(pool: &mut Pool, alg: Algebra, c: &V3) -> M3 {
    let cc = dot(pool, alg, c, c);
    std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let p = alg.mul(pool, c[i], c[j]);
            let p = pool.neg(p);
            if i == j { pool.add(cc, p) } else { p }
        })
    })
}

fn mat_add(pool: &mut Pool, a: &M3, b: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| pool.add(a[i][j], b[i][j])))
}

/// `s · M` for an expression `s`.
fn mat_scale(pool: &mut Pool, alg: Algebra, s: ExprId, m: &M3) -> M3 {
    m.map(|row| row.map(|x| alg.mul(pool, s, x)))
}

/// `D(q)`, entry by entry in joint frames (see the module docs).
pub(crate) fn mass_matrix(pool: &mut Pool, alg: Algebra, low: &Lowered) -> Vec<Vec<ExprId>> {
    let n = low.dof;
    let zero = pool.zero();
    // X_j: joint frame λ(j) (the base for a body on it) to joint frame j.
    let mut xf: Vec<(M3, V3)> = Vec::with_capacity(n);
    for j in 0..n {
        let (r, t) = low.joint_transform(pool, alg, j);
        xf.push((simplify33(pool, alg, r), simplify3(pool, alg, t)));
    }
    // Each link's own inertia in its joint frame.
    let own: Vec<Composite> = (0..n)
        .map(|j| {
            let (rp, tp) = compose(pool, alg, &low.joints[j].post);
            let c = mat_vec(pool, alg, &rp, &low.com[j]);
            let c = vadd(pool, &c, &tp);
            let c = simplify3(pool, alg, c);
            let ri = mat_mul(pool, alg, &rp, &low.inertia[j]);
            let i_j = mat_mul(pool, alg, &ri, &transpose(&rp));
            let m = low.mass[j];
            let pi = point_inertia(pool, alg, &c);
            let pi = mat_scale(pool, alg, m, &pi);
            let inertia = mat_add(pool, &i_j, &pi);
            let inertia = simplify33(pool, alg, inertia);
            Composite {
                mass: m,
                moment: vscale(pool, alg, m, &c),
                inertia,
            }
        })
        .collect();
    let composite = match alg {
        Algebra::Expanded => composites_expanded(pool, low, &own),
        Algebra::Compact => composites_compact(pool, alg, &xf, &low.parent, own),
    };
    // Joint motions (ω, v at the origin) carried into later joint frames.
    let own_motion = |j: usize| -> (V3, V3) {
        let a = low.joints[j].axis;
        match low.joints[j].kind {
            JointKind::Revolute => (a, [zero; 3]),
            JointKind::Prismatic => ([zero; 3], a),
        }
    };
    let mut d = vec![vec![zero; n]; n];
    // Per body j, the motions of the joints on its path (base first, its own last) in joint
    // frame j: its parent's moved by X_j, then its own. Entries of joints on different
    // branches stay zero.
    let mut carried_at: Vec<Vec<(usize, (V3, V3))>> = Vec::with_capacity(n);
    for j in 0..n {
        if alg == Algebra::Expanded && pool.over_budget() {
            // The caller discards the result: stop instead of multiplying out the rest.
            break;
        }
        let (r, t) = xf[j];
        let mut carried = low.parent[j].map_or_else(Vec::new, |p| carried_at[p].clone());
        for (_, m) in carried.iter_mut() {
            let (w, v) = *m;
            let wt = cross(pool, alg, &w, &t);
            let v_at = vadd(pool, &v, &wt);
            let w2 = mat_t_vec(pool, alg, &r, &w);
            let w2 = simplify3(pool, alg, w2);
            let v2 = mat_t_vec(pool, alg, &r, &v_at);
            let v2 = simplify3(pool, alg, v2);
            *m = (w2, v2);
        }
        carried.push((j, own_motion(j)));
        let (wj, vj) = carried.last().expect("its own").1;
        let c = &composite[j];
        for &(i, (wi, vi)) in &carried {
            let vv = dot(pool, alg, &vi, &vj);
            let mut terms = vec![alg.mul(pool, c.mass, vv)];
            let wjh = cross(pool, alg, &wj, &c.moment);
            terms.push(dot(pool, alg, &vi, &wjh));
            let wih = cross(pool, alg, &wi, &c.moment);
            terms.push(dot(pool, alg, &vj, &wih));
            let kw = mat_vec(pool, alg, &c.inertia, &wj);
            terms.push(dot(pool, alg, &wi, &kw));
            let e = pool.add_all(&terms);
            let e = alg.tidy(pool, e);
            d[i][j] = e;
            d[j][i] = e;
        }
        carried_at.push(carried);
    }
    low.add_armature(pool, &mut d);
    d
}

/// The composites of each link's subtree about its joint frame `j`, from the leaves back: each
/// the link's own plus its children's composites moved by their `X_c` (in a chain the next
/// one's; shared, linear in the links; for the compact algebra, where nothing is multiplied
/// out).
fn composites_compact(
    pool: &mut Pool,
    alg: Algebra,
    xf: &[(M3, V3)],
    parent: &[Option<usize>],
    own: Vec<Composite>,
) -> Vec<Composite> {
    let n = own.len();
    let children = crate::kinematics::children(parent);
    let mut composite: Vec<Option<Composite>> = (0..n).map(|_| None).collect();
    for j in (0..n).rev() {
        // The children's composites moved into frame j (in a chain, the next link's), summed.
        let mut moved: Option<Composite> = None;
        for &c in &children[j] {
            let outer = composite[c]
                .as_ref()
                .expect("a child's composite comes first");
            let (r, t) = &xf[c];
            let m = transform_composite(pool, alg, outer, r, t);
            moved = Some(match moved {
                None => m,
                Some(a) => Composite {
                    mass: pool.add(a.mass, m.mass),
                    moment: vadd(pool, &a.moment, &m.moment),
                    inertia: mat_add(pool, &a.inertia, &m.inertia),
                },
            });
        }
        let c = match moved {
            None => Composite {
                mass: own[j].mass,
                moment: own[j].moment,
                inertia: own[j].inertia,
            },
            Some(moved) => {
                let mass = pool.add(own[j].mass, moved.mass);
                let moment = vadd(pool, &own[j].moment, &moved.moment);
                let inertia = mat_add(pool, &own[j].inertia, &moved.inertia);
                Composite {
                    mass,
                    moment: simplify3(pool, alg, moment),
                    inertia: simplify33(pool, alg, inertia),
                }
            }
        };
        composite[j] = Some(c);
    }
    composite
        .into_iter()
        .map(|c| c.expect("every composite"))
        .collect()
}

/// The composites of link `j`'s subtree (links `j..n` in a chain) about joint frame `j`, for the
/// expanded algebra. Moving the next composite by `X_{j+1}` multiplies out `R K Rᵀ` of a sum over every later link by the
/// sines and cosines of `q_{j+1}` alone, which the trigonometric rules cannot fold back into
/// summed angles: a planar chain's composites then grow exponentially with the links. So the
/// links are moved one by one, each by the transform composed from `J_j` to `J_k` with merged
/// rotations (`Rz(q_{j+1} + … + q_k)` for a planar chain, whose composites stay polynomial,
/// `O(n²)` terms each), as long as that transform is one rotation about one axis; the first
/// joint frame past that takes the composite already built there (as in the recursion, which
/// is smaller where consecutive axes are not parallel).
///
/// After each composite but the base's, the work the derivation will need is predicted
/// ([`predicted_work`]) and, if that is past the budget, the derivation stops there
/// ([`Pool::predict_work`]).
fn composites_expanded(pool: &mut Pool, low: &Lowered, own: &[Composite]) -> Vec<Composite> {
    let alg = Algebra::Expanded;
    let n = own.len();
    let zero = pool.zero();
    let mut composite: Vec<Option<Composite>> = (0..n).map(|_| None).collect();
    let children = crate::kinematics::children(&low.parent);
    let mut before = pool.work_spent();
    for j in (0..n).rev() {
        if j + 1 < n {
            // Composite j + 1 is built: predict from what it cost.
            let spent = pool.work_spent();
            pool.predict_work(predicted_work(spent, spent - before, j + 1));
            before = spent;
        }
        if pool.over_budget() {
            // The caller discards the result: stop instead of moving the rest.
            return (0..n)
                .map(|_| Composite {
                    mass: zero,
                    moment: [zero; 3],
                    inertia: [[zero; 3]; 3],
                })
                .collect();
        }
        let mut parts: Vec<Composite> = vec![Composite {
            mass: own[j].mass,
            moment: own[j].moment,
            inertia: own[j].inertia,
        }];
        // Depth first through j's subtree (children in index order; in a chain, j + 1, j + 2,
        // …), each body's transform from J_j composed from its parent's; a branch stops at
        // its first body past one rotation about one axis, taking that body's composite.
        let mut stack: Vec<(usize, Composer)> = children[j]
            .iter()
            .rev()
            .copied()
            .map(|c| (c, Composer::new(pool, alg)))
            .collect();
        while let Some((k, mut frame)) = stack.pop() {
            let joint = &low.joints[k];
            let p = low.parent[k].expect("a body of j's subtree has a parent");
            for e in low.joints[p]
                .post
                .iter()
                .chain(&joint.pre)
                .chain(std::iter::once(&joint.motion))
            {
                frame.apply(pool, e);
            }
            let single = frame.is_single_rotation(pool);
            let r = frame.rotation(pool);
            let t = simplify3(pool, alg, frame.position);
            let source = if single {
                &own[k]
            } else {
                composite[k].as_ref().expect("built from the leaves back")
            };
            let moved = transform_composite(pool, alg, source, &r, &t);
            parts.push(Composite {
                mass: moved.mass,
                moment: simplify3(pool, alg, moved.moment),
                inertia: simplify33(pool, alg, moved.inertia),
            });
            if single {
                for &c in children[k].iter().rev() {
                    stack.push((c, frame.clone()));
                }
            }
        }
        let masses: Vec<ExprId> = parts.iter().map(|p| p.mass).collect();
        let mass = pool.add_all(&masses);
        let moment = std::array::from_fn(|a| {
            let xs: Vec<ExprId> = parts.iter().map(|p| p.moment[a]).collect();
            let x = pool.add_all(&xs);
            alg.tidy(pool, x)
        });
        let inertia = std::array::from_fn(|a| {
            std::array::from_fn(|b| {
                let xs: Vec<ExprId> = parts.iter().map(|p| p.inertia[a][b]).collect();
                let x = pool.add_all(&xs);
                alg.tidy(pool, x)
            })
        });
        composite[j] = Some(Composite {
            mass,
            moment,
            inertia,
        });
    }
    composite
        .into_iter()
        .map(|c| c.expect("every composite is built"))
        .collect()
}

/// How many times the work up to the composites' end the whole derivation is predicted to
/// need, at least ([`predicted_work`]).
const PREDICTION_FACTOR: u64 = 2;

/// The work the expanded derivation is predicted to need once `spent` units have gone into the
/// composites from the tip back to the one just built, which cost `last`, with `remaining`
/// composites left to build: `PREDICTION_FACTOR · (spent + remaining · last)`.
///
/// An estimate, not a bound (the trigonometric rules can cancel what a product multiplies
/// out), made low on purpose, from two regularities of every chain measured: each composite
/// costs at least the one after it (on spatial chains a composite costs 1–5 times the one
/// before; on planar chains, where the composites grow polynomially, slightly more); and the
/// rest of the derivation, the joint frames' entries of `D`, the potential energy and the
/// Christoffel symbols, costs at least as much as the composites (1.4–3 times as much: Gen3
/// 3.5 M units in composites of 9.5 M in all, a spatial 11-joint chain 1.4 M of 5.9 M, a
/// symbolic planar 30-link chain 2.0 M of 4.9 M). For every description that derives within
/// [`DERIVE_BUDGET`] that was measured the prediction stays well below the budget (the Gen3
/// at most 2.5 M, a spatial 11-joint chain 1.6 M, a symbolic planar 30-link chain 4.0 M; a
/// numeric planar 40-link chain of the sweep, which does not fit, reaches 12.1 M), so nothing
/// that fits is refused; a 14-joint spatial chain is predicted at 13.5 M after 2.3 M (before
/// the composites of its first three joint frames, which cost 8.6 M), and refused in about a
/// quarter of the time it took to run out of the budget.
fn predicted_work(spent: u64, last: u64, remaining: usize) -> u64 {
    let rest = last.saturating_mul(remaining as u64);
    spent.saturating_add(rest).saturating_mul(PREDICTION_FACTOR)
}

/// A composite given in frame `b` expressed in frame `a`, where `x_a = R x_b + t`.
fn transform_composite(pool: &mut Pool, alg: Algebra, c: &Composite, r: &M3, t: &V3) -> Composite {
    let h_r = mat_vec(pool, alg, r, &c.moment);
    let mt = vscale(pool, alg, c.mass, t);
    let moment = vadd(pool, &h_r, &mt);
    let rk = mat_mul(pool, alg, r, &c.inertia);
    let rkr = mat_mul(pool, alg, &rk, &transpose(r));
    // K_a = R K Rᵀ + (2 t·h_r + M |t|²) E − (h_r tᵀ + t h_rᵀ) − M t tᵀ
    let th = dot(pool, alg, t, &h_r);
    let tt = dot(pool, alg, t, t);
    let mtt = alg.mul(pool, c.mass, tt);
    let two_th = pool.scale(th, Number::int(2));
    let diag = pool.add(two_th, mtt);
    let inertia = std::array::from_fn(|i| {
        std::array::from_fn(|j| {
            let a = alg.mul(pool, h_r[i], t[j]);
            let b = alg.mul(pool, t[i], h_r[j]);
            let tij = alg.mul(pool, t[i], t[j]);
            let m = alg.mul(pool, c.mass, tij);
            let mut e = pool.sub(rkr[i][j], a);
            e = pool.sub(e, b);
            e = pool.sub(e, m);
            if i == j {
                e = pool.add(e, diag);
            }
            e
        })
    });
    Composite {
        mass: c.mass,
        moment,
        inertia,
    }
}

/// `P = −Σ m_k g⃗ · r_c,k` with world kinematics composed through merged rotations.
pub(crate) fn potential_energy(pool: &mut Pool, alg: Algebra, low: &Lowered) -> ExprId {
    // Each link's frame composed from its parent's (in a chain, one running composition).
    let mut frames: Vec<Composer> = Vec::with_capacity(low.dof);
    let mut terms = Vec::with_capacity(low.dof);
    for j in 0..low.dof {
        let mut frame = match low.parent[j] {
            Some(p) => frames[p].clone(),
            None => Composer::new(pool, alg),
        };
        let joint = &low.joints[j];
        for e in joint
            .pre
            .iter()
            .chain(std::iter::once(&joint.motion))
            .chain(joint.post.iter())
        {
            frame.apply(pool, e);
        }
        let r = frame.point(pool, &low.com[j]);
        let gr = dot(pool, alg, &low.gravity, &r);
        let mgr = alg.mul(pool, low.mass[j], gr);
        terms.push(pool.neg(mgr));
        frames.push(frame);
    }
    let p = pool.add_all(&terms);
    alg.tidy(pool, p)
}

/// `c_ijk = ½ (∂d_kj/∂q_i + ∂d_ki/∂q_j − ∂d_ij/∂q_k)`.
fn christoffel(pool: &mut Pool, low: &Lowered, d: &[Vec<ExprId>]) -> Vec<Vec<Vec<ExprId>>> {
    let n = low.dof;
    // dd[a][b][c] = ∂d_ab/∂q_c for a ≤ b.
    let mut dd = vec![vec![vec![pool.zero(); n]; n]; n];
    for a in 0..n {
        for b in a..n {
            for (c, &qc) in low.q.iter().enumerate() {
                if pool.over_budget() {
                    // The caller discards the result: stop instead of differentiating the rest.
                    return dd;
                }
                let x = pool.diff(d[a][b], qc);
                let x = pool.expand(x);
                dd[a][b][c] = x;
                dd[b][a][c] = x;
            }
        }
    }
    let half = Number::rational(1, 2);
    let mut out = vec![vec![vec![pool.zero(); n]; n]; n];
    for i in 0..n {
        if pool.over_budget() {
            break;
        }
        for j in i..n {
            for k in 0..n {
                let s = pool.add(dd[k][j][i], dd[k][i][j]);
                let s = pool.sub(s, dd[i][j][k]);
                let s = pool.scale(s, half);
                let s = pool.simplify_trig(s);
                out[i][j][k] = s;
                out[j][i][k] = s;
            }
        }
    }
    out
}

/// Numbers of the derived expressions at one state.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluated {
    /// `D(q)`.
    pub mass_matrix: Vec<Vec<f64>>,
    /// `C(q, qd)`.
    pub coriolis: Vec<Vec<f64>>,
    /// `C(q, qd) qd`.
    pub coriolis_torque: Vec<f64>,
    /// `g(q)`.
    pub gravity: Vec<f64>,
    /// `D qdd + C qd + g` (plus the friction, if any).
    pub tau: Vec<f64>,
    /// Kinetic energy.
    pub kinetic_energy: f64,
    /// Potential energy.
    pub potential_energy: f64,
}

/// Evaluates a [`Dynamics`] at states, with parameters at the description's values.
#[derive(Clone, Debug)]
pub struct Evaluator {
    tape: crate::expr::Tape,
    dof: usize,
    values: Vec<f64>,
    q: Vec<usize>,
    qd: Vec<usize>,
    qdd: Vec<usize>,
}

impl Dynamics {
    /// Every root expression, in the order D (row-major), C (row-major), C·qd, g, tau, K, P.
    pub fn roots(&self) -> Vec<ExprId> {
        let mut roots: Vec<ExprId> = self.mass_matrix.iter().flatten().copied().collect();
        roots.extend(self.coriolis.iter().flatten());
        roots.extend(&self.coriolis_torque);
        roots.extend(&self.gravity);
        roots.extend(&self.tau);
        roots.push(self.kinetic_energy);
        roots.push(self.potential_energy);
        roots
    }

    /// A compiled evaluator of every derived expression.
    pub fn evaluator(&self, pool: &Pool, robot: &Robot) -> Evaluator {
        let tape = crate::expr::Tape::new(pool, &self.roots());
        let mut values = vec![f64::NAN; pool.symbol_count()];
        for p in &robot.parameters {
            if let Some(s) = pool.find_symbol(&p.name) {
                values[s.index()] = p.value;
            }
        }
        let idx = |v: &[Symbol]| v.iter().map(|s| s.index()).collect();
        Evaluator {
            tape,
            dof: self.dof,
            values,
            q: idx(&self.q),
            qd: idx(&self.qd),
            qdd: idx(&self.qdd),
        }
    }
}

impl Evaluator {
    /// The value of every symbol of the pool at `(q, qd, qdd)`, parameters at the
    /// description's values, indexed by [`Symbol::index`] (for evaluating other expressions
    /// of the same pool with a [`crate::expr::Tape`]).
    ///
    /// # Panics
    /// If a slice does not have one entry per joint.
    pub fn symbol_values(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Vec<f64> {
        let n = self.dof;
        assert!(
            q.len() == n && qd.len() == n && qdd.len() == n,
            "a state needs {n} entries per vector"
        );
        let mut values = self.values.clone();
        for i in 0..n {
            values[self.q[i]] = q[i];
            values[self.qd[i]] = qd[i];
            values[self.qdd[i]] = qdd[i];
        }
        values
    }

    /// Every derived quantity at `(q, qd, qdd)`.
    ///
    /// # Panics
    /// If a slice does not have one entry per joint.
    pub fn eval(&self, q: &[f64], qd: &[f64], qdd: &[f64]) -> Evaluated {
        let n = self.dof;
        let values = self.symbol_values(q, qd, qdd);
        let v = self.tape.eval(&values);
        let mut it = v.into_iter();
        let mut take = |k: usize| -> Vec<f64> { it.by_ref().take(k).collect() };
        let mass_matrix = take(n * n).chunks(n).map(<[f64]>::to_vec).collect();
        let coriolis = take(n * n).chunks(n).map(<[f64]>::to_vec).collect();
        let coriolis_torque = take(n);
        let gravity = take(n);
        let tau = take(n);
        let energies = take(2);
        Evaluated {
            mass_matrix,
            coriolis,
            coriolis_torque,
            gravity,
            tau,
            kinetic_energy: energies[0],
            potential_energy: energies[1],
        }
    }
}
