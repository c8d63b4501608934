//! Spatial-vector algorithms on compact expressions, as methods of [`Chain`]: the Coriolis
//! matrix of the Christoffel symbols (`O(n²)` nodes), the derivatives of the inverse dynamics
//! (`O(n²)`), the articulated-body forward dynamics
//! (`O(n)`, one division per joint) and the kinetic energy (`O(n)`).
//!
//! A spatial motion is `(ω, v)` (angular part, linear part at a reference point), a spatial
//! force `(n, f)` (moment about the point, force), both as pairs of [`V3`]; the pairing of a
//! motion and a force is the plain dot product of the six coordinates. With `Ω = [ω]×`,
//!
//! ```text
//! (ω, v) × (ω', v')  = (ω × ω', ω × v' + v × ω')          (motion cross product)
//! (ω, v) ×* (n, f)   = (ω × n + v × f, ω × f)              (force cross product)
//! I (ω, v)           = (K ω + h × v, m v − h × ω)          (rigid inertia m, h = m c, K)
//! ```
//!
//! **Coriolis matrix** (Echeandia & Wensing 2021, the form of Pinocchio's
//! `computeCoriolisMatrix`). In the base frame at the base origin `C = Σ_b J_bᵀ (I_b J̇_b +
//! B_b J_b)` with `B(I, v) = ½ (v ×* I − I v× + (I v) ×̄*)`, `(f ×̄*) s = s ×* f`, is the matrix of
//! the Christoffel symbols of `D`. With joint `k`'s axis `s_k`, `ṡ_k = v_{k−1} × s_k`, and the
//! suffix sums over the links `b ≥ k` of the inertias `I^C_k`, their time derivatives
//! `İ^C_k = Σ (v_b ×* I_b − I_b v_b×)` (a rigid-inertia form with mass 0, first moment `ḣ` the
//! linear momentum, inertia `K̇ = 2 (h·v) 1 − v hᵀ − h vᵀ + Ω K − K Ω`) and the momenta
//! `μ_k = Σ I_b v_b`:
//!
//! ```text
//! C_jk = s_j · F_k                  (j ≤ k),   F_k = I^C_k ṡ_k + ½ İ^C_k s_k + ½ s_k ×* μ_k
//! C_jk = ṡ_k · (I^C_j s_j) + s_k · G_j   (j > k),   G_j = ½ İ^C_j s_j − ½ s_j ×* μ_j
//! ```
//!
//! (`İ^C` is symmetric, and `s_j · (s_k ×* μ) = −s_k · (s_j ×* μ)`), so every entry is `O(1)`.
//!
//! **Derivatives of the inverse dynamics** (the same suffix sums; derived in `MATH.md`). With
//! the accelerations `a_k = a_{k−1} + s_k q̈_k + ṡ_k q̇_k` (`a_{−1} = (0, −g⃗)`), the links'
//! forces' suffix sums `f^C_k = Σ_{b≥k} (I_b a_b + v_b ×* μ_b)`, `y_m = I^C_m s_m`,
//! `γ_m = İ^C_m s_m − s_m ×* μ^C_m` and `β_j = s_j × a_{j−1} + ṡ_j × v_{j−1}`:
//!
//! ```text
//! ∂τ_m/∂q_j  = γ_m · ṡ_j − y_m · β_j                    (m ≥ j)
//! ∂τ_m/∂q_j  = s_m · (s_j ×* f^C_j − I^C_j β_j + İ^C_j ṡ_j + ṡ_j ×* μ^C_j)   (m < j)
//! ∂τ_m/∂q̇_j = 2 ṡ_j · y_m + s_j · γ_m                  (m ≥ j)
//! ∂τ_m/∂q̇_j = s_m · (2 I^C_j ṡ_j + İ^C_j s_j + s_j ×* μ^C_j)                (m < j)
//! ```
//!
//! (`∂τ/∂q̇ = 2 C`): moving `q_j` moves links `j…` rigidly about `s_j`, under which every
//! pairing is invariant, so only what comes from before joint `j` (`v_{j−1}`, `a_{j−1}`)
//! contributes. Every entry is `O(1)`: a fixed-base arm's zero column (a vertical first axis
//! under gravity along it) folds away.
//!
//! **Forward dynamics**: Featherstone's articulated-body algorithm in the joint frames, gravity
//! as the base acceleration `−g⃗`. **Kinetic energy**: `Σ_b ½ m v·v + v·(ω × h) + ½ ω·K ω` by the
//! velocity recursion in the joint frames.

use crate::expr::{ExprId, Number, Pool};
use crate::kinematics::{Algebra, M3, V3, cross, dot, identity, mat_mul, mat_t_vec, mat_vec, vadd};
use crate::newton_euler::Chain;
use crate::robot::JointKind;

const C: Algebra = Algebra::Compact;

/// A spatial vector: angular part, linear part.
type S6 = (V3, V3);

fn zero3(pool: &Pool) -> V3 {
    let z = pool.zero();
    [z, z, z]
}

/// `fresh + old`, with a sum `old` kept as one term rather than flattened into the result: a
/// recursion's running sums (velocities, suffix sums of inertias) then cost `O(1)` per step
/// instead of growing by one term per joint. (Flattening only short sums was measured too: it
/// is cheaper on some robots and dearer on others, by a few percent.)
pub(crate) fn add_kept(pool: &mut Pool, fresh: ExprId, old: ExprId) -> ExprId {
    let minus_one = pool.int(-1);
    let negated = pool.mul(minus_one, old); // a sum of one term, `(old, −1)`
    pool.sub(fresh, negated)
}

/// [`add_kept`] by entries.
pub(crate) fn vadd_kept(pool: &mut Pool, fresh: &V3, old: &V3) -> V3 {
    std::array::from_fn(|i| add_kept(pool, fresh[i], old[i]))
}

/// [`add_kept`] of spatial vectors.
fn sadd_kept(pool: &mut Pool, fresh: &S6, old: &S6) -> S6 {
    (
        vadd_kept(pool, &fresh.0, &old.0),
        vadd_kept(pool, &fresh.1, &old.1),
    )
}

/// Suffix sums in place, each running sum kept ([`add_kept`]): `x_k ← x_k + x_{k+1} + …`.
fn suffix_sums(pool: &mut Pool, x: &mut [S6]) {
    for k in (0..x.len().saturating_sub(1)).rev() {
        x[k] = sadd_kept(pool, &x[k], &x[k + 1]);
    }
}

/// [`add_kept`] of matrices.
fn madd_kept(pool: &mut Pool, fresh: &M3, old: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| add_kept(pool, fresh[i][j], old[i][j])))
}

/// [`add_kept`] of symmetric matrices.
fn symadd_kept(pool: &mut Pool, fresh: &M3, old: &M3) -> M3 {
    symmetric(pool, |pool, i, j| add_kept(pool, fresh[i][j], old[i][j]))
}

fn vsub(pool: &mut Pool, a: &V3, b: &V3) -> V3 {
    std::array::from_fn(|i| pool.sub(a[i], b[i]))
}

fn vneg(pool: &mut Pool, a: &V3) -> V3 {
    a.map(|x| pool.neg(x))
}

fn vmul(pool: &mut Pool, s: ExprId, a: &V3) -> V3 {
    a.map(|x| pool.mul(s, x))
}

/// `c x` as one multiplication: a sum `x` is kept as one term (`Pool::scale` would multiply
/// each of its terms).
fn times(pool: &mut Pool, c: Number, x: ExprId) -> ExprId {
    let c = pool.num(c);
    pool.mul(c, x)
}

fn vhalf(pool: &mut Pool, a: &V3) -> V3 {
    a.map(|x| times(pool, Number::rational(1, 2), x))
}

fn sadd(pool: &mut Pool, a: &S6, b: &S6) -> S6 {
    (vadd(pool, &a.0, &b.0), vadd(pool, &a.1, &b.1))
}

fn ssub(pool: &mut Pool, a: &S6, b: &S6) -> S6 {
    (vsub(pool, &a.0, &b.0), vsub(pool, &a.1, &b.1))
}

fn shalf(pool: &mut Pool, a: &S6) -> S6 {
    (vhalf(pool, &a.0), vhalf(pool, &a.1))
}

fn smul(pool: &mut Pool, s: ExprId, a: &S6) -> S6 {
    (vmul(pool, s, &a.0), vmul(pool, s, &a.1))
}

/// The pairing `a · b` of six coordinates.
fn sdot(pool: &mut Pool, a: &S6, b: &S6) -> ExprId {
    let terms: Vec<ExprId> = (0..3)
        .flat_map(|i| [(a.0[i], b.0[i]), (a.1[i], b.1[i])])
        .map(|(x, y)| pool.mul(x, y))
        .collect();
    pool.add_all(&terms)
}

/// `v × m` of two motions.
fn mcross(pool: &mut Pool, v: &S6, m: &S6) -> S6 {
    let a = cross(pool, C, &v.0, &m.0);
    let b = cross(pool, C, &v.0, &m.1);
    let c = cross(pool, C, &v.1, &m.0);
    (a, vadd(pool, &b, &c))
}

/// `v ×* f` of a motion and a force.
fn fcross(pool: &mut Pool, v: &S6, f: &S6) -> S6 {
    let a = cross(pool, C, &v.0, &f.0);
    let b = cross(pool, C, &v.1, &f.1);
    let c = cross(pool, C, &v.0, &f.1);
    (vadd(pool, &a, &b), c)
}

/// A symmetric matrix from its entries `i ≤ j` (each built once, mirrored).
fn symmetric(pool: &mut Pool, mut f: impl FnMut(&mut Pool, usize, usize) -> ExprId) -> M3 {
    const UPPER: [(usize, usize); 6] = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)];
    let entries = UPPER.map(|(i, j)| f(pool, i, j));
    let at = |i: usize, j: usize| {
        let key = (i.min(j), i.max(j));
        entries[UPPER
            .iter()
            .position(|u| *u == key)
            .expect("an upper entry")]
    };
    std::array::from_fn(|i| std::array::from_fn(|j| at(i, j)))
}

/// `E S Eᵀ` for symmetric `S`.
fn congruence(pool: &mut Pool, e: &M3, s: &M3) -> M3 {
    let se: [V3; 3] = std::array::from_fn(|j| mat_vec(pool, C, s, &e[j])); // S (row j of E)
    symmetric(pool, |pool, i, j| dot(pool, C, &e[i], &se[j]))
}

/// `M + Mᵀ`, symmetric.
fn sym_part(pool: &mut Pool, m: &M3) -> M3 {
    symmetric(pool, |pool, i, j| pool.add(m[i][j], m[j][i]))
}

fn madd(pool: &mut Pool, a: &M3, b: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| pool.add(a[i][j], b[i][j])))
}

fn mtranspose(m: &M3) -> M3 {
    std::array::from_fn(|i| std::array::from_fn(|j| m[j][i]))
}

/// `[t]× M`, column by column.
fn skew_mul(pool: &mut Pool, t: &V3, m: &M3) -> M3 {
    let cols: [V3; 3] = std::array::from_fn(|j| {
        let col = [m[0][j], m[1][j], m[2][j]];
        cross(pool, C, t, &col)
    });
    std::array::from_fn(|i| std::array::from_fn(|j| cols[j][i]))
}

/// A rigid-inertia form `(m, h, K)`: `(ω, v) ↦ (K ω + h × v, m v − h × ω)`.
#[derive(Clone, Copy)]
struct Rigid {
    m: ExprId,
    h: V3,
    k: M3,
}

impl Rigid {
    fn apply(&self, pool: &mut Pool, x: &S6) -> S6 {
        let kw = mat_vec(pool, C, &self.k, &x.0);
        let hv = cross(pool, C, &self.h, &x.1);
        let mv = vmul(pool, self.m, &x.1);
        let hw = cross(pool, C, &self.h, &x.0);
        (vadd(pool, &kw, &hv), vsub(pool, &mv, &hw))
    }

    /// `fresh + self`, `self` a running sum ([`add_kept`]).
    fn add_to(&self, pool: &mut Pool, fresh: &Rigid) -> Rigid {
        Rigid {
            m: pool.add(self.m, fresh.m),
            h: vadd_kept(pool, &fresh.h, &self.h),
            k: symadd_kept(pool, &fresh.k, &self.k),
        }
    }
}

/// What [`Chain::base_dynamics`] computes, per joint.
#[derive(Default)]
struct BaseDynamics {
    axes: Vec<S6>,
    rates: Vec<S6>,
    vel: Vec<S6>,
    links: Vec<Rigid>,
    mu: Vec<S6>,
    ic: Vec<Rigid>,
    rc: Vec<Rigid>,
    muc: Vec<S6>,
    y: Vec<S6>,
    rs: Vec<S6>,
    sm: Vec<S6>,
}

/// A general symmetric spatial matrix `[[A, B], [Bᵀ, D]]` (an articulated inertia).
#[derive(Clone, Copy)]
struct Sym6 {
    a: M3,
    b: M3,
    d: M3,
}

impl Sym6 {
    fn of_rigid(pool: &mut Pool, r: &Rigid) -> Sym6 {
        let z = pool.zero();
        let [x, y, w] = r.h;
        let (nx, ny, nw) = (pool.neg(x), pool.neg(y), pool.neg(w));
        Sym6 {
            a: r.k,
            b: [[z, nw, y], [w, z, nx], [ny, x, z]],
            d: [[r.m, z, z], [z, r.m, z], [z, z, r.m]],
        }
    }

    fn apply(&self, pool: &mut Pool, x: &S6) -> S6 {
        let ax = mat_vec(pool, C, &self.a, &x.0);
        let bx = mat_vec(pool, C, &self.b, &x.1);
        let btx = mat_t_vec(pool, C, &self.b, &x.0);
        let dx = mat_vec(pool, C, &self.d, &x.1);
        (vadd(pool, &ax, &bx), vadd(pool, &btx, &dx))
    }

    /// `self − u wᵀ` for `u wᵀ` symmetric (`w` a multiple of `u`).
    fn minus_outer(&self, pool: &mut Pool, u: &S6, w: &S6) -> Sym6 {
        let (u0, u1, w0, w1) = (u.0, u.1, w.0, w.1);
        let a = symmetric(pool, |pool, i, j| {
            let p = pool.mul(u0[i], w0[j]);
            pool.sub(self.a[i][j], p)
        });
        let d = symmetric(pool, |pool, i, j| {
            let p = pool.mul(u1[i], w1[j]);
            pool.sub(self.d[i][j], p)
        });
        let b = std::array::from_fn(|i| {
            std::array::from_fn(|j| {
                let p = pool.mul(u0[i], w1[j]);
                pool.sub(self.b[i][j], p)
            })
        });
        Sym6 { a, b, d }
    }

    /// `self + kept`, `kept` a running sum ([`add_kept`]).
    fn add_kept(&self, pool: &mut Pool, kept: &Sym6) -> Sym6 {
        Sym6 {
            a: symadd_kept(pool, &self.a, &kept.a),
            b: madd_kept(pool, &self.b, &kept.b),
            d: symadd_kept(pool, &self.d, &kept.d),
        }
    }

    /// `Xᵀ S X` for the motion transform `X` of `(R, t)` (parent to child): the matrix in the
    /// parent frame at the parent's origin.
    fn in_parent(&self, pool: &mut Pool, r: &M3, t: &V3) -> Sym6 {
        let a = congruence(pool, r, &self.a);
        let d = congruence(pool, r, &self.d);
        let rb = mat_mul(pool, C, r, &self.b);
        let b = mat_mul(pool, C, &rb, &mtranspose(r));
        // Shift from the child's origin by T = [t]×: A + T Bᵀ − B T − T D T, B + T D, D.
        let w = skew_mul(pool, t, &mtranspose(&b)); // T Bᵀ
        let q = skew_mul(pool, t, &d); // T D
        // (T D T)_ij = −(t × (row j of Q))_i, symmetric.
        let qt = skew_mul(pool, t, &mtranspose(&q)); // T Qᵀ = −(Q T)ᵀ
        let wsym = sym_part(pool, &w);
        let a = symmetric(pool, |pool, i, j| {
            let s = pool.add(a[i][j], wsym[i][j]);
            pool.add(s, qt[j][i])
        });
        let b = madd(pool, &b, &q);
        Sym6 { a, b, d }
    }
}

/// A motion of the parent frame in the child frame of `(R, t)`.
fn motion_to_child(pool: &mut Pool, r: &M3, t: &V3, m: &S6) -> S6 {
    let wt = cross(pool, C, &m.0, t);
    let v = vadd(pool, &m.1, &wt);
    (mat_t_vec(pool, C, r, &m.0), mat_t_vec(pool, C, r, &v))
}

/// A force of the child frame in the parent frame of `(R, t)`.
fn force_to_parent(pool: &mut Pool, r: &M3, t: &V3, f: &S6) -> S6 {
    let rn = mat_vec(pool, C, r, &f.0);
    let rf = mat_vec(pool, C, r, &f.1);
    let tf = cross(pool, C, t, &rf);
    (vadd(pool, &rn, &tf), rf)
}

impl Chain {
    /// Joint `j`'s unit motion in its own frame.
    fn local_axis(&self, pool: &Pool, j: usize) -> S6 {
        let z = zero3(pool);
        match self.kinds[j] {
            JointKind::Revolute => (self.axes[j], z),
            JointKind::Prismatic => (z, self.axes[j]),
        }
    }

    fn local_inertia(&self, j: usize) -> Rigid {
        Rigid {
            m: self.mass[j],
            h: self.moment[j],
            k: self.inertia[j],
        }
    }

    /// Joint `j`'s spatial axis and link `j`'s inertia in the base frame at the base origin,
    /// advancing the rotation `e` and origin `o` of joint frame `j − 1` to those of frame `j`.
    fn world_link(&self, pool: &mut Pool, j: usize, e: &mut M3, o: &mut V3) -> (S6, Rigid) {
        let (r, t) = &self.transforms[j];
        let et = mat_vec(pool, C, e, t);
        *o = vadd_kept(pool, &et, o);
        *e = mat_mul(pool, C, e, r);
        let u = mat_vec(pool, C, e, &self.axes[j]);
        let s: S6 = match self.kinds[j] {
            JointKind::Revolute => {
                let ou = cross(pool, C, o, &u);
                (u, ou)
            }
            JointKind::Prismatic => (zero3(pool), u),
        };
        // The link's inertia about the base origin: h' = E h, K' = E K Eᵀ about o, then
        // h_O = h' + m o, K_O = K' + (o·(h_O + h')) 1 − o h_Oᵀ − h' oᵀ.
        let o = *o;
        let m = self.mass[j];
        let hp = mat_vec(pool, C, e, &self.moment[j]);
        let kp = congruence(pool, e, &self.inertia[j]);
        let mo = vmul(pool, m, &o);
        let h = vadd(pool, &hp, &mo);
        let hh = vadd(pool, &h, &hp);
        let ohh = dot(pool, C, &o, &hh);
        let k = symmetric(pool, |pool, a, b| {
            let x = pool.mul(o[a], h[b]);
            let y = pool.mul(hp[a], o[b]);
            let mut s = pool.sub(kp[a][b], x);
            s = pool.sub(s, y);
            if a == b {
                s = pool.add(s, ohh);
            }
            s
        });
        (s, Rigid { m, h, k })
    }

    /// The potential energy `−g⃗ · Σ_b m_b c_b` (`c_b` the centre of mass in the base frame),
    /// with the positions' running sums kept: `O(n)` nodes.
    pub fn potential_energy(&self, pool: &mut Pool, gravity: &V3) -> ExprId {
        let n = self.axes.len();
        let mut e = identity(pool);
        let mut o = zero3(pool);
        let mut moment = zero3(pool);
        for j in 0..n {
            let (_, inertia) = self.world_link(pool, j, &mut e, &mut o);
            moment = vadd_kept(pool, &inertia.h, &moment);
        }
        let gh = dot(pool, C, gravity, &moment);
        pool.neg(gh)
    }

    /// The mass matrix by the composite-rigid-body algorithm in the base frame:
    /// `D_jk = s_j · (I^C_k s_k)` for `j ≤ k`, with `I^C_k` the suffix sum of the links' inertias
    /// about the base origin (plain sums there), row-major `n × n`, `O(n²)` nodes.
    pub fn mass_matrix(&self, pool: &mut Pool) -> Vec<ExprId> {
        let n = self.axes.len();
        let mut e = identity(pool);
        let mut o = zero3(pool);
        let mut axes = Vec::with_capacity(n);
        let mut links = Vec::with_capacity(n);
        for j in 0..n {
            let (s, inertia) = self.world_link(pool, j, &mut e, &mut o);
            axes.push(s);
            links.push(inertia);
        }
        let z = pool.zero();
        let mut d = vec![z; n * n];
        let mut acc: Option<Rigid> = None;
        for k in (0..n).rev() {
            let sum = match &acc {
                None => links[k],
                Some(a) => a.add_to(pool, &links[k]),
            };
            let y = sum.apply(pool, &axes[k]);
            for j in 0..=k {
                let x = sdot(pool, &axes[j], &y);
                d[j * n + k] = x;
                d[k * n + j] = x;
            }
            acc = Some(sum);
        }
        for (k, ia) in self.armature.iter().enumerate() {
            if let Some(ia) = ia {
                d[k * n + k] = pool.add(d[k * n + k], *ia);
            }
        }
        d
    }

    /// The base-frame quantities that the Coriolis matrix and the derivatives of the inverse
    /// dynamics share (see the module documentation): per joint its axis `s_k`, `ṡ_k`, the
    /// link's velocity `v_k`, inertia `I_k` and momentum `μ_k`, the suffix sums `I^C_k`, `İ^C_k`,
    /// `μ^C_k`, and `I^C_k s_k`, `İ^C_k s_k`, `s_k ×* μ^C_k`.
    fn base_dynamics(&self, pool: &mut Pool, qd: &[ExprId]) -> BaseDynamics {
        let n = self.axes.len();
        assert_eq!(qd.len(), n, "one velocity per joint");
        let z = pool.zero();
        let mut e = identity(pool);
        let mut o = zero3(pool);
        let mut vel: S6 = (zero3(pool), zero3(pool));
        let mut w = BaseDynamics::default();
        let mut inertia_rates = Vec::with_capacity(n);
        for (j, &rate) in qd.iter().enumerate() {
            let (s, inertia) = self.world_link(pool, j, &mut e, &mut o);
            let k = inertia.k;
            let h = inertia.h;
            w.rates.push(mcross(pool, &vel, &s));
            let sq = smul(pool, rate, &s);
            vel = sadd_kept(pool, &sq, &vel);
            w.axes.push(s);
            w.vel.push(vel);
            // The momentum I v, and İ = v ×* I − I v×: mass 0, first moment the linear
            // momentum, K̇ = 2 (h·v) 1 − v hᵀ − h vᵀ + Ω K + (Ω K)ᵀ.
            let mu = inertia.apply(pool, &vel);
            let (om, v) = vel;
            let wk = skew_mul(pool, &om, &k);
            let hv = dot(pool, C, &h, &v);
            let hv2 = times(pool, Number::int(2), hv);
            let kd = symmetric(pool, |pool, a, b| {
                let x = pool.mul(v[a], h[b]);
                let y = pool.mul(h[a], v[b]);
                let mut s = pool.add(wk[a][b], wk[b][a]);
                s = pool.sub(s, x);
                s = pool.sub(s, y);
                if a == b {
                    s = pool.add(s, hv2);
                }
                s
            });
            inertia_rates.push(Rigid {
                m: z,
                h: mu.1,
                k: kd,
            });
            w.links.push(inertia);
            w.mu.push(mu);
        }
        let zero = (zero3(pool), zero3(pool));
        w.ic = vec![w.links[0]; n];
        w.rc = inertia_rates.clone();
        w.muc = vec![zero; n];
        w.y = vec![zero; n];
        w.rs = vec![zero; n];
        w.sm = vec![zero; n];
        for k in (0..n).rev() {
            if k + 1 < n {
                w.ic[k] = w.ic[k + 1].add_to(pool, &w.links[k]);
                w.rc[k] = w.rc[k + 1].add_to(pool, &inertia_rates[k]);
                w.muc[k] = sadd_kept(pool, &w.mu[k], &w.muc[k + 1]);
            } else {
                w.ic[k] = w.links[k];
                w.muc[k] = w.mu[k];
            }
            let s = &w.axes[k];
            w.y[k] = w.ic[k].apply(pool, s);
            w.rs[k] = w.rc[k].apply(pool, s);
            w.sm[k] = fcross(pool, s, &w.muc[k]);
        }
        w
    }

    /// The Coriolis matrix `C(q, qd)` of the Christoffel symbols of `D`
    /// (`C_kj = Σ_i c_ijk qd_i`, `MATH.md`), row-major `n × n`, in `O(n²)` nodes (see the
    /// module documentation). Pass [`Pool::zero`] for velocities that are zero.
    ///
    /// # Panics
    ///
    /// If `qd` does not have one entry per joint.
    pub fn coriolis_matrix(&self, pool: &mut Pool, qd: &[ExprId]) -> Vec<ExprId> {
        let n = self.axes.len();
        let w = self.base_dynamics(pool, qd);
        // Per joint F_k = I^C ṡ + ½ (İ^C s + s ×* μ), G_k = ½ (İ^C s − s ×* μ).
        let mut f = Vec::with_capacity(n);
        let mut g = Vec::with_capacity(n);
        for k in 0..n {
            let isd = w.ic[k].apply(pool, &w.rates[k]);
            let plus = sadd(pool, &w.rs[k], &w.sm[k]);
            let plus = shalf(pool, &plus);
            f.push(sadd(pool, &isd, &plus));
            let minus = ssub(pool, &w.rs[k], &w.sm[k]);
            g.push(shalf(pool, &minus));
        }
        let mut c = Vec::with_capacity(n * n);
        for (j, gj) in g.iter().enumerate() {
            for (k, fk) in f.iter().enumerate() {
                c.push(if j <= k {
                    sdot(pool, &w.axes[j], fk)
                } else {
                    let a = sdot(pool, &w.rates[k], &w.y[j]);
                    let b = sdot(pool, &w.axes[k], gj);
                    pool.add(a, b)
                });
            }
        }
        c
    }

    /// `(∂tau/∂q, ∂tau/∂qd)` of the rigid bodies' inverse dynamics, each row-major `n × n`, in
    /// `O(n²)` nodes by the base-frame formulas of the module documentation (no friction: add
    /// the viscous diagonal to `∂tau/∂qd`). `qdd` may be expressions (a forward dynamics'): the
    /// accelerations keep them as single terms.
    ///
    /// # Panics
    ///
    /// If `qd` or `qdd` does not have one entry per joint.
    pub fn inverse_dynamics_derivatives(
        &self,
        pool: &mut Pool,
        qd: &[ExprId],
        qdd: &[ExprId],
        gravity: &V3,
    ) -> Vec<ExprId> {
        let n = self.axes.len();
        assert_eq!(qdd.len(), n, "one acceleration per joint");
        let w = self.base_dynamics(pool, qd);
        // Accelerations a_k (gravity as the base's −g⃗), the links' forces f_k = I a + v ×* μ
        // and their suffix sums.
        let mut acc: S6 = (zero3(pool), vneg(pool, gravity));
        let mut before = Vec::with_capacity(n); // a_{k−1}
        let mut force = Vec::with_capacity(n);
        for k in 0..n {
            before.push(acc);
            let sdq = smul(pool, qd[k], &w.rates[k]);
            let a = sadd_kept(pool, &sdq, &acc);
            let sq = smul(pool, qdd[k], &w.axes[k]);
            acc = sadd_kept(pool, &a, &sq);
            let ia = w.links[k].apply(pool, &acc);
            let vm = fcross(pool, &w.vel[k], &w.mu[k]);
            force.push(sadd(pool, &ia, &vm));
        }
        suffix_sums(pool, &mut force);
        self.derivatives_from(pool, &w, &before, &force)
    }

    /// The derivatives of the inverse dynamics at the forward dynamics' accelerations, on one set of
    /// base-frame quantities: the bias torques `h = C qd + g` (no friction) as
    /// `s_m · f⁰^C_m` with `f⁰` the links' forces at `qdd = 0`, then `qdd = solve(h)`, then the
    /// forces `f = f⁰ + I_k Σ_{i≤k} s_i qdd_i` and [`Chain::inverse_dynamics_derivatives`]'s
    /// formulas at that `qdd`: `(∂tau/∂q, ∂tau/∂qd)`, each row-major `n × n`.
    pub fn forward_dynamics_and_derivatives(
        &self,
        pool: &mut Pool,
        qd: &[ExprId],
        gravity: &V3,
        solve: impl FnOnce(&mut Pool, &[ExprId]) -> Vec<ExprId>,
    ) -> Vec<ExprId> {
        let n = self.axes.len();
        let w = self.base_dynamics(pool, qd);
        let mut acc: S6 = (zero3(pool), vneg(pool, gravity));
        let mut bias_before = Vec::with_capacity(n);
        let mut rest = Vec::with_capacity(n); // f⁰_k
        for (k, &rate) in qd.iter().enumerate() {
            bias_before.push(acc);
            let sdq = smul(pool, rate, &w.rates[k]);
            acc = sadd_kept(pool, &sdq, &acc);
            let ia = w.links[k].apply(pool, &acc);
            let vm = fcross(pool, &w.vel[k], &w.mu[k]);
            rest.push(sadd(pool, &ia, &vm));
        }
        let mut rest_sums = rest.clone();
        suffix_sums(pool, &mut rest_sums);
        let h: Vec<ExprId> = (0..n)
            .map(|m| sdot(pool, &w.axes[m], &rest_sums[m]))
            .collect();
        let qdd = solve(pool, &h);
        assert_eq!(qdd.len(), n, "one acceleration per joint");
        // α_k = Σ_{i≤k} s_i qdd_i; a_k = a⁰_k + α_k.
        let zero: S6 = (zero3(pool), zero3(pool));
        let mut alpha = zero;
        let mut before = Vec::with_capacity(n);
        let mut force = Vec::with_capacity(n);
        for k in 0..n {
            before.push(sadd(pool, &bias_before[k], &alpha));
            let sq = smul(pool, qdd[k], &w.axes[k]);
            alpha = sadd_kept(pool, &sq, &alpha);
            let ia = w.links[k].apply(pool, &alpha);
            force.push(sadd_kept(pool, &ia, &rest[k]));
        }
        suffix_sums(pool, &mut force);
        self.derivatives_from(pool, &w, &before, &force)
    }

    /// The formulas of [`Chain::inverse_dynamics_derivatives`] from the base-frame quantities,
    /// the accelerations before each joint `a_{k−1}` and the forces' suffix sums `f^C_k`.
    fn derivatives_from(
        &self,
        pool: &mut Pool,
        w: &BaseDynamics,
        before: &[S6],
        force: &[S6],
    ) -> Vec<ExprId> {
        let n = self.axes.len();
        let z = pool.zero();
        let zero: S6 = (zero3(pool), zero3(pool));
        let mut dq = vec![z; n * n];
        let mut dqd = vec![z; n * n];
        // Per row m: İ^C s − s ×* μ^C, paired with ṡ_j (by q) and s_j (by qd).
        let g2: Vec<S6> = (0..n).map(|m| ssub(pool, &w.rs[m], &w.sm[m])).collect();
        for j in 0..n {
            let (s, sd) = (w.axes[j], w.rates[j]);
            let v_before = if j == 0 { zero } else { w.vel[j - 1] };
            // β_j = s_j × a_{j−1} + ṡ_j × v_{j−1}.
            let sa = mcross(pool, &s, &before[j]);
            let sv = mcross(pool, &sd, &v_before);
            let beta = sadd(pool, &sa, &sv);
            let two_sd = (
                sd.0.map(|x| times(pool, Number::int(2), x)),
                sd.1.map(|x| times(pool, Number::int(2), x)),
            );
            for m in j..n {
                // ∂tau_m/∂q_j = −y_m·β_j + (İ^C s − s ×* μ^C)_m·ṡ_j,
                // ∂tau_m/∂qd_j = 2 ṡ_j·y_m + s_j·(İ^C s − s ×* μ^C)_m.
                let a = sdot(pool, &w.y[m], &beta);
                let b = sdot(pool, &g2[m], &sd);
                dq[m * n + j] = pool.sub(b, a);
                let a = sdot(pool, &two_sd, &w.y[m]);
                let b = sdot(pool, &s, &g2[m]);
                dqd[m * n + j] = pool.add(a, b);
            }
            if j > 0 {
                // Rows m < j: s_m·Φ_j with Φ_j = s_j ×* f^C_j − I^C_j β_j + İ^C_j ṡ_j
                // + ṡ_j ×* μ^C_j, and s_m·(2 I^C_j ṡ_j + İ^C_j s_j + s_j ×* μ^C_j).
                let sf = fcross(pool, &s, &force[j]);
                let ib = w.ic[j].apply(pool, &beta);
                let rsd = w.rc[j].apply(pool, &sd);
                let sdm = fcross(pool, &sd, &w.muc[j]);
                let phi = ssub(pool, &sf, &ib);
                let phi = sadd(pool, &phi, &rsd);
                let phi = sadd(pool, &phi, &sdm);
                let isd = w.ic[j].apply(pool, &two_sd);
                let psi = sadd(pool, &isd, &w.rs[j]);
                let psi = sadd(pool, &psi, &w.sm[j]);
                for m in 0..j {
                    dq[m * n + j] = sdot(pool, &w.axes[m], &phi);
                    dqd[m * n + j] = sdot(pool, &w.axes[m], &psi);
                }
            }
        }
        dq.extend(dqd);
        dq
    }

    /// Forward dynamics `qdd = D⁻¹ (tau − C qd − g)` by the articulated-body algorithm, in
    /// `O(n)` nodes with one division per joint. Pass [`Pool::zero`] for velocities, torques
    /// or gravity that are zero.
    ///
    /// # Panics
    ///
    /// If `qd` or `tau` does not have one entry per joint.
    pub fn forward_dynamics(
        &self,
        pool: &mut Pool,
        qd: &[ExprId],
        tau: &[ExprId],
        gravity: &V3,
    ) -> Vec<ExprId> {
        let n = self.axes.len();
        assert_eq!(qd.len(), n, "one velocity per joint");
        assert_eq!(tau.len(), n, "one torque per joint");
        let zero: S6 = (zero3(pool), zero3(pool));
        // Velocities, bias accelerations c = v × s qd, articulated inertias and bias forces.
        let mut vel = zero;
        let mut bias_acc = Vec::with_capacity(n);
        let mut inertia = Vec::with_capacity(n);
        let mut bias = Vec::with_capacity(n);
        for (j, &rate) in qd.iter().enumerate() {
            let (r, t) = &self.transforms[j];
            let v = motion_to_child(pool, r, t, &vel);
            let s = self.local_axis(pool, j);
            let sq = smul(pool, rate, &s);
            bias_acc.push(mcross(pool, &v, &sq));
            vel = sadd_kept(pool, &sq, &v);
            let rigid = self.local_inertia(j);
            let iv = rigid.apply(pool, &vel);
            bias.push(fcross(pool, &vel, &iv));
            inertia.push(Sym6::of_rigid(pool, &rigid));
        }
        let mut us = vec![zero; n];
        let mut inv_d = vec![pool.zero(); n];
        let mut u = vec![pool.zero(); n];
        for j in (0..n).rev() {
            let s = self.local_axis(pool, j);
            let uj = inertia[j].apply(pool, &s);
            let mut d = sdot(pool, &s, &uj);
            if let Some(ia) = self.armature[j] {
                d = pool.add(d, ia);
            }
            let sp = sdot(pool, &s, &bias[j]);
            u[j] = pool.sub(tau[j], sp);
            inv_d[j] = pool.pow(d, -1);
            us[j] = uj;
            if j > 0 {
                let w = smul(pool, inv_d[j], &uj);
                let ia = inertia[j].minus_outer(pool, &uj, &w);
                let ic = ia.apply(pool, &bias_acc[j]);
                let uu = smul(pool, u[j], &w);
                let pa = sadd(pool, &bias[j], &ic);
                let pa = sadd(pool, &pa, &uu);
                let (r, t) = &self.transforms[j];
                let ip = ia.in_parent(pool, r, t);
                inertia[j - 1] = inertia[j - 1].add_kept(pool, &ip);
                let pp = force_to_parent(pool, r, t, &pa);
                bias[j - 1] = sadd_kept(pool, &bias[j - 1], &pp);
            }
        }
        let mut acc: S6 = (zero3(pool), vneg(pool, gravity));
        let mut qdd = Vec::with_capacity(n);
        for j in 0..n {
            let (r, t) = &self.transforms[j];
            let a = motion_to_child(pool, r, t, &acc);
            let a = sadd_kept(pool, &bias_acc[j], &a);
            let ua = sdot(pool, &us[j], &a);
            let x = pool.sub(u[j], ua);
            let x = pool.mul(x, inv_d[j]);
            let s = self.local_axis(pool, j);
            let sx = smul(pool, x, &s);
            acc = sadd_kept(pool, &sx, &a);
            qdd.push(x);
        }
        qdd
    }

    /// The kinetic energy `½ qdᵀ D qd = Σ_b ½ m v·v + v·(ω × h) + ½ ω·K ω`, by the velocity
    /// recursion in the joint frames: `O(n)` nodes.
    ///
    /// # Panics
    ///
    /// If `qd` does not have one entry per joint.
    pub fn kinetic_energy(&self, pool: &mut Pool, qd: &[ExprId]) -> ExprId {
        let n = self.axes.len();
        assert_eq!(qd.len(), n, "one velocity per joint");
        let mut vel: S6 = (zero3(pool), zero3(pool));
        let mut terms = Vec::with_capacity(3 * n);
        for (j, &rate) in qd.iter().enumerate() {
            let (r, t) = &self.transforms[j];
            let v = motion_to_child(pool, r, t, &vel);
            let s = self.local_axis(pool, j);
            let sq = smul(pool, rate, &s);
            vel = sadd_kept(pool, &sq, &v);
            let (w, v) = vel;
            // ½ (m v·v + ω·K ω) + v·(ω × h)
            let vv = dot(pool, C, &v, &v);
            let mvv = pool.mul(self.mass[j], vv);
            let kw = mat_vec(pool, C, &self.inertia[j], &w);
            let wkw = dot(pool, C, &w, &kw);
            let quad = pool.add(mvv, wkw);
            terms.push(pool.scale(quad, Number::rational(1, 2)));
            let wh = cross(pool, C, &w, &self.moment[j]);
            terms.push(dot(pool, C, &v, &wh));
            if let Some(ia) = self.armature[j] {
                // The rotor's ½ Ia qd².
                let t = pool.mul_all(&[ia, rate, rate]);
                terms.push(pool.scale(t, Number::rational(1, 2)));
            }
        }
        pool.add_all(&terms)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn add_kept_keeps_the_running_sum_as_one_term() {
        use crate::expr::{Node, Tape};
        let mut pool = Pool::new();
        let xs: Vec<ExprId> = (0..5).map(|i| pool.var(&format!("x{i}"))).collect();
        let old = pool.add_all(&xs);
        let y = pool.var("y");
        let two = pool.int(2);
        let fresh = pool.mul(two, y);
        let kept = add_kept(&mut pool, fresh, old);
        match pool.node(kept) {
            Node::Add(k, ts) => assert!(pool.number(*k).is_zero() && ts.len() == 2, "{ts:?}"),
            other => panic!("{other:?}"),
        }
        let values: Vec<f64> = (0..pool.symbol_count()).map(|i| i as f64 + 1.0).collect();
        let plain = pool.add(fresh, old);
        let got = Tape::new(&pool, &[kept, plain]).eval(&values);
        assert_eq!(got[0], got[1]);
        // Nothing to keep: a plain sum.
        let z = pool.zero();
        assert_eq!(add_kept(&mut pool, fresh, z), fresh);
        assert_eq!(add_kept(&mut pool, z, old), old);
    }

    #[test]
    fn skew_mul_is_the_cross_product_by_columns() {
        let mut pool = Pool::new();
        let t = [pool.int(1), pool.int(2), pool.int(3)];
        let m: M3 = std::array::from_fn(|i| std::array::from_fn(|j| pool.int((3 * i + j) as i64)));
        let got = skew_mul(&mut pool, &t, &m);
        for j in 0..3 {
            let col = [m[0][j], m[1][j], m[2][j]];
            let want = cross(&mut pool, C, &t, &col);
            for i in 0..3 {
                assert_eq!(got[i][j], want[i]);
            }
        }
    }
}
