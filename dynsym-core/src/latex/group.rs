//! The grouped, printed form of an expanded sum: a tree of [`Sum`]s, [`Term`]s and [`Item`]s
//! that only changes how an expression is written, never its value ([`Sum::eval`]).
//!
//! The grouping is the lecture's (`MATH.md`): first by the common trigonometric factor, then by
//! mass, so that for the planar RR
//!
//! ```text
//! d11 = m1 ac1² + m2 (a1² + ac2² + 2 a1 ac2 c2) + Izz1 + Izz2
//! g1  = (m1 ac1 + m2 a1) g c1 + m2 ac2 g c12
//! ```
//!
//! 1. **Trigonometric factor.** Terms whose `q`-dependent part (sines, cosines, prismatic joint
//!    variables) is the same non-trivial monomial `T` and which are at least two are written as
//!    one term `(Σ coefficients) · T`, the coefficients' common factor (numeric and symbolic) in
//!    front of the bracket: `(m1 ac1 + m2 a1) g c1`.
//! 2. **Mass.** Of the remaining single terms, those sharing a mass factor `m`, at least two, are
//!    written `m (…)`, the bracket holding the rest of each term unchanged:
//!    `m2 (a1² + ac2² + 2 a1 ac2 c2)`.
//!
//! Products are ordered numbers, masses, lengths, inertias, `g`, then joint variables,
//! trigonometric factors and velocities; a bracket stands where its first factor's kind would.
//! Sums are ordered by their smallest mass (terms without one last), then by the degree and
//! factors of their trigonometric part, then by their other factors.

use super::names::{self, Kind};
use crate::expr::{ExprId, Node, Number, Pool, Symbol};
use crate::lagrange::Dynamics;
use rustc_hash::FxHashMap;
use std::cmp::Ordering;

/// One factor of a printed product.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Factor {
    /// A base expression of the pool: a symbol, a sine or a cosine (or, rarely, another node).
    Expr(ExprId),
    /// The joint velocity `qd_j` (1-based).
    Qd(usize),
    /// The joint acceleration `qdd_j` (1-based).
    Qdd(usize),
    /// The mass-matrix entry `d_ij` by name (1-based).
    D(usize, usize),
    /// The Christoffel symbol `c_ijk` by name (1-based).
    C(usize, usize, usize),
    /// The gravity entry `g_i` by name (1-based).
    G(usize),
}

/// One item of a product: a factor to a power, or a bracketed sum.
#[derive(Clone, Debug, PartialEq)]
pub enum Item {
    /// `factor ^ power`.
    Power(Factor, i32),
    /// `( sum )`.
    Group(Sum),
}

/// `coefficient · Π items`.
#[derive(Clone, Debug, PartialEq)]
pub struct Term {
    /// The numeric coefficient (its sign is the term's sign).
    pub coef: Number,
    /// The factors and brackets, in printing order.
    pub items: Vec<Item>,
}

/// A sum of terms in printing order; empty is zero.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sum {
    /// The terms.
    pub terms: Vec<Term>,
}

impl Sum {
    /// Its value, given the value of each factor.
    pub fn eval(&self, value: &mut dyn FnMut(&Factor) -> f64) -> f64 {
        self.terms.iter().map(|t| t.eval(value)).sum()
    }

    /// Appends every factor it mentions (with repeats) to `out`.
    pub fn factors(&self, out: &mut Vec<Factor>) {
        for t in &self.terms {
            for item in &t.items {
                match item {
                    Item::Power(f, _) => out.push(f.clone()),
                    Item::Group(s) => s.factors(out),
                }
            }
        }
    }

    /// Whether it is zero (no terms).
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }
}

impl Term {
    /// Its value, given the value of each factor.
    pub fn eval(&self, value: &mut dyn FnMut(&Factor) -> f64) -> f64 {
        let mut x = self.coef.to_f64();
        for item in &self.items {
            x *= match item {
                Item::Power(f, e) => value(f).powi(*e),
                Item::Group(s) => s.eval(value),
            };
        }
        x
    }
}

/// What a factor is, in printing order within a product.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) enum Class {
    Mass,
    Length,
    Inertia,
    Gravity,
    Named,
    Joint,
    Trig,
    Velocity,
    Acceleration,
}

impl Class {
    fn of_kind(kind: Kind) -> Class {
        match kind {
            Kind::Mass => Class::Mass,
            Kind::Length => Class::Length,
            Kind::Inertia => Class::Inertia,
            Kind::Gravity => Class::Gravity,
        }
    }

    /// Whether a factor of this class belongs to the `q`-dependent part of a term.
    fn is_trig(self) -> bool {
        matches!(self, Class::Joint | Class::Trig)
    }
}

/// The full sort key of a factor: its class, then indices, then kind (cos before sin), then a
/// name.
type FullKey = (Class, Vec<u64>, u8, String);

/// A factor's class and its rank in the order of [`FullKey`]s, precomputed per context.
pub(crate) type FactorKey = (Class, u32);

/// `coefficient · Π factor^power`, the factors sorted by [`FactorKey`].
pub(crate) type Mono = (Number, Vec<(Factor, i32)>);

/// What the grouping and the printers need to know about a pool and its joint variables.
pub struct Context<'a> {
    pub(crate) pool: &'a Pool,
    /// Joint variable symbols: (order 0/1/2, 1-based joint index).
    joints: FxHashMap<Symbol, (usize, usize)>,
    /// Whether an expression depends on a joint variable (every node reachable from the
    /// dynamics' roots).
    depends: FxHashMap<ExprId, bool>,
    /// The sort keys of the symbols, sines, cosines and π among them.
    ranks: FxHashMap<ExprId, FactorKey>,
}

impl<'a> Context<'a> {
    /// The context of a derivation's pool.
    pub fn new(pool: &'a Pool, dy: &Dynamics) -> Context<'a> {
        let mut roots: Vec<ExprId> = dy.mass_matrix.iter().flatten().copied().collect();
        roots.extend(dy.christoffel.iter().flatten().flatten());
        roots.extend(&dy.gravity);
        Context::with_roots(pool, dy, &roots)
    }

    /// The context for grouping and printing `roots` (and their subexpressions), with the
    /// joint variables of a derivation.
    pub fn with_roots(pool: &'a Pool, dy: &Dynamics, roots: &[ExprId]) -> Context<'a> {
        let mut joints = FxHashMap::default();
        for (order, syms) in [&dy.q, &dy.qd, &dy.qdd].into_iter().enumerate() {
            for (i, s) in syms.iter().enumerate() {
                joints.insert(*s, (order, i + 1));
            }
        }
        let mut depends: FxHashMap<ExprId, bool> = FxHashMap::default();
        // Ids come in increasing order, children before parents.
        for id in pool.reachable(roots) {
            let d = match pool.node(id) {
                Node::Num(_) | Node::Pi => false,
                Node::Sym(s) => joints.contains_key(s),
                Node::Add(_, ts) => ts.iter().any(|t| depends[&t.0]),
                Node::Mul(fs) => fs.iter().any(|f| depends[&f.0]),
                Node::Sin(x) | Node::Cos(x) | Node::Sign(x) => depends[x],
            };
            depends.insert(id, d);
        }
        let mut ctx = Context {
            pool,
            joints,
            depends,
            ranks: FxHashMap::default(),
        };
        let mut keyed: Vec<(FullKey, ExprId)> = ctx
            .depends
            .keys()
            .filter(|id| {
                matches!(
                    pool.node(**id),
                    Node::Sym(_) | Node::Sin(_) | Node::Cos(_) | Node::Sign(_) | Node::Pi
                )
            })
            .map(|&id| (ctx.full_key(&Factor::Expr(id)), id))
            .collect();
        keyed.sort();
        for (rank, (key, id)) in keyed.into_iter().enumerate() {
            ctx.ranks.insert(id, (key.0, rank as u32));
        }
        ctx
    }

    /// The joint variable a symbol is, if it is one: (order 0/1/2, 1-based index).
    pub(crate) fn joint(&self, s: Symbol) -> Option<(usize, usize)> {
        self.joints.get(&s).copied()
    }

    fn depends_on_q(&self, id: ExprId) -> bool {
        self.depends.get(&id).copied().unwrap_or(false)
    }

    /// The joint indices of an angle `q_i + q_j + …` (sorted), if it is one.
    pub(crate) fn angle_indices(&self, x: ExprId) -> Option<Vec<usize>> {
        let single = |id: ExprId| match self.pool.node(id) {
            Node::Sym(s) => match self.joint(*s) {
                Some((0, i)) => Some(i),
                _ => None,
            },
            _ => None,
        };
        let mut ix = match self.pool.node(x) {
            Node::Sym(_) => vec![single(x)?],
            Node::Add(k, ts) if self.pool.number(*k).is_zero() => ts
                .iter()
                .map(|&(t, c)| {
                    if self.pool.number(c).is_one() {
                        single(t)
                    } else {
                        None
                    }
                })
                .collect::<Option<Vec<usize>>>()?,
            _ => return None,
        };
        ix.sort_unstable();
        Some(ix)
    }

    pub(crate) fn class(&self, f: &Factor) -> Class {
        self.key(f).0
    }

    /// The sort key of a factor.
    pub(crate) fn key(&self, f: &Factor) -> FactorKey {
        let u = |i: usize| u32::try_from(i).unwrap_or(u32::MAX);
        match f {
            Factor::Expr(id) => self
                .ranks
                .get(id)
                .copied()
                .unwrap_or((self.slow_class(f), u32::MAX)),
            Factor::Qd(j) => (Class::Velocity, u(*j)),
            Factor::Qdd(j) => (Class::Acceleration, u(*j)),
            Factor::D(i, j) => (Class::Named, u(1_000_000 + 1000 * i + j)),
            Factor::C(i, j, k) => (Class::Named, u(2_000_000 + 10_000 * i + 100 * j + k)),
            Factor::G(i) => (Class::Named, u(3_000_000 + i)),
        }
    }

    fn slow_class(&self, f: &Factor) -> Class {
        match f {
            Factor::Expr(id) => match self.pool.node(*id) {
                Node::Sym(s) => match self.joint(*s) {
                    Some((0, _)) => Class::Joint,
                    Some((1, _)) => Class::Velocity,
                    Some(_) => Class::Acceleration,
                    None => Class::of_kind(names::kind(self.pool.symbol_name(*s))),
                },
                Node::Sin(_) | Node::Cos(_) if self.depends_on_q(*id) => Class::Trig,
                Node::Sign(_) if self.depends_on_q(*id) => Class::Velocity,
                _ if self.depends_on_q(*id) => Class::Joint,
                _ => Class::Length,
            },
            Factor::Qd(_) => Class::Velocity,
            Factor::Qdd(_) => Class::Acceleration,
            Factor::D(..) | Factor::C(..) | Factor::G(_) => Class::Named,
        }
    }

    fn full_key(&self, f: &Factor) -> FullKey {
        let class = self.slow_class(f);
        let u = |i: usize| i as u64;
        match f {
            Factor::Expr(id) => match self.pool.node(*id) {
                Node::Sym(s) => {
                    let name = self.pool.symbol_name(*s);
                    let ix = match self.joint(*s) {
                        Some((_, i)) => u(i),
                        None => names::index_of(name).unwrap_or(0),
                    };
                    (class, vec![ix], 0, name.to_owned())
                }
                Node::Sin(x) | Node::Cos(x) => {
                    let kind = u8::from(matches!(self.pool.node(*id), Node::Sin(_)));
                    match self.angle_indices(*x) {
                        Some(ix) => {
                            let mut k = vec![u(ix.len())];
                            k.extend(ix.into_iter().map(u));
                            (class, k, kind, String::new())
                        }
                        None => (class, vec![u64::MAX], kind, self.pool.to_text(*x)),
                    }
                }
                _ => (class, vec![u64::MAX], 0, self.pool.to_text(*id)),
            },
            Factor::Qd(j) | Factor::Qdd(j) => (class, vec![u(*j)], 0, String::new()),
            Factor::D(i, j) => (class, vec![0, u(*i), u(*j)], 0, String::new()),
            Factor::C(i, j, k) => (class, vec![1, u(*i), u(*j), u(*k)], 0, String::new()),
            Factor::G(i) => (class, vec![2, u(*i)], 0, String::new()),
        }
    }

    /// The terms of an expanded expression as monomials with sorted factors.
    pub(crate) fn monos(&self, terms: &[(ExprId, Number)]) -> Vec<Mono> {
        terms
            .iter()
            .map(|&(m, c)| {
                let mut fs: Vec<(Factor, i32)> = if m == self.pool.one() {
                    Vec::new()
                } else {
                    match self.pool.node(m) {
                        Node::Mul(fs) => fs.iter().map(|&(b, e)| (Factor::Expr(b), e)).collect(),
                        _ => vec![(Factor::Expr(m), 1)],
                    }
                };
                self.sort_factors(&mut fs);
                (c, fs)
            })
            .collect()
    }

    fn sort_factors(&self, fs: &mut [(Factor, i32)]) {
        fs.sort_by_key(|(f, e)| (self.key(f), *e));
    }

    /// The grouped form of an expanded expression.
    pub fn expression(&self, id: ExprId) -> Sum {
        let terms = self.pool.terms(id);
        self.group(self.monos(&terms))
    }

    /// The terms as written, sorted but not grouped.
    pub(crate) fn flat(&self, monos: Vec<Mono>) -> Sum {
        let mut terms: Vec<Term> = monos.into_iter().map(term_of).collect();
        self.sort_terms(&mut terms);
        Sum { terms }
    }

    /// Groups monomials: by trigonometric factor, then by mass (see the module docs).
    pub(crate) fn group(&self, monos: Vec<Mono>) -> Sum {
        // 1. By trigonometric part.
        let mut order: Vec<Vec<(Factor, i32)>> = Vec::new();
        let mut buckets: FxHashMap<Vec<(Factor, i32)>, Vec<Mono>> = FxHashMap::default();
        for (c, fs) in monos {
            let (trig, rest): (Vec<_>, Vec<_>) =
                fs.into_iter().partition(|(f, _)| self.class(f).is_trig());
            let bucket = buckets.entry(trig.clone()).or_insert_with(|| {
                order.push(trig);
                Vec::new()
            });
            bucket.push((c, rest));
        }
        let mut terms: Vec<Term> = Vec::new();
        let mut singles: Vec<Mono> = Vec::new();
        for trig in order {
            let params = buckets.remove(&trig).expect("every key has a bucket");
            if trig.is_empty() || params.len() < 2 {
                for (c, mut rest) in params {
                    rest.extend(trig.iter().cloned());
                    self.sort_factors(&mut rest);
                    singles.push((c, rest));
                }
                continue;
            }
            let (coef, common, inner) = pull_common(params);
            let mut items: Vec<Item> = vec![Item::Group(self.flat(inner))];
            items.extend(common.into_iter().map(|(f, e)| Item::Power(f, e)));
            items.extend(trig.into_iter().map(|(f, e)| Item::Power(f, e)));
            self.sort_items(&mut items);
            terms.push(Term { coef, items });
        }
        // 2. By mass.
        let mut order: Vec<Vec<(Factor, i32)>> = Vec::new();
        let mut buckets: FxHashMap<Vec<(Factor, i32)>, Vec<Mono>> = FxHashMap::default();
        for (c, fs) in singles {
            let (mass, rest): (Vec<_>, Vec<_>) = fs
                .into_iter()
                .partition(|(f, _)| self.class(f) == Class::Mass);
            let bucket = buckets.entry(mass.clone()).or_insert_with(|| {
                order.push(mass);
                Vec::new()
            });
            bucket.push((c, rest));
        }
        for mass in order {
            let rest = buckets.remove(&mass).expect("every key has a bucket");
            if mass.is_empty() || rest.len() < 2 {
                for (c, mut fs) in rest {
                    fs.extend(mass.iter().cloned());
                    self.sort_factors(&mut fs);
                    terms.push(term_of((c, fs)));
                }
                continue;
            }
            let negative = rest.iter().all(|(c, _)| c.is_negative());
            let (coef, inner) = if negative {
                let inner = rest.into_iter().map(|(c, fs)| (-c, fs)).collect();
                (Number::MINUS_ONE, inner)
            } else {
                (Number::ONE, rest)
            };
            let mut items: Vec<Item> = mass.into_iter().map(|(f, e)| Item::Power(f, e)).collect();
            items.push(Item::Group(self.flat(inner)));
            self.sort_items(&mut items);
            terms.push(Term { coef, items });
        }
        self.sort_terms(&mut terms);
        Sum { terms }
    }

    /// The smallest class of anything in a sum.
    fn min_class(&self, s: &Sum) -> Option<Class> {
        s.terms
            .iter()
            .flat_map(|t| t.items.iter())
            .filter_map(|item| match item {
                Item::Power(f, _) => Some(self.class(f)),
                Item::Group(g) => self.min_class(g),
            })
            .min()
    }

    /// Orders a product's items; a bracket goes after the factors of its first factor's class.
    pub(crate) fn sort_items(&self, items: &mut [Item]) {
        items.sort_by_cached_key(|item| match item {
            Item::Power(f, e) => (self.key(f), 0u8, *e),
            Item::Group(s) => {
                let class = self.min_class(s).unwrap_or(Class::Length);
                ((class, u32::MAX), 1u8, 0)
            }
        });
    }

    /// The smallest mass factor anywhere in a term.
    fn min_mass(&self, items: &[Item]) -> Option<FactorKey> {
        items
            .iter()
            .filter_map(|item| match item {
                Item::Power(f, _) if self.class(f) == Class::Mass => Some(self.key(f)),
                Item::Power(..) => None,
                Item::Group(s) => s.terms.iter().filter_map(|t| self.min_mass(&t.items)).min(),
            })
            .min()
    }

    fn term_key(&self, t: &Term) -> TermKey {
        let mass = self.min_mass(&t.items);
        let mut degree = 0;
        let mut trig = Vec::new();
        let mut rest = Vec::new();
        for item in &t.items {
            if let Item::Power(f, e) = item {
                let key = (self.key(f), *e);
                if self.class(f).is_trig() {
                    degree += e;
                    trig.push(key);
                } else {
                    rest.push(key);
                }
            }
        }
        TermKey {
            no_mass: mass.is_none(),
            mass,
            degree,
            trig,
            rest,
        }
    }

    pub(crate) fn sort_terms(&self, terms: &mut [Term]) {
        let mut keyed: Vec<(TermKey, usize)> = terms
            .iter()
            .enumerate()
            .map(|(i, t)| (self.term_key(t), i))
            .collect();
        keyed.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.cmp(&b.1)));
        let old: Vec<Term> = terms.to_vec();
        for (slot, (_, i)) in terms.iter_mut().zip(keyed) {
            *slot = old[i].clone();
        }
    }
}

#[derive(PartialEq, Eq, PartialOrd, Ord)]
struct TermKey {
    no_mass: bool,
    mass: Option<FactorKey>,
    degree: i32,
    trig: Vec<(FactorKey, i32)>,
    rest: Vec<(FactorKey, i32)>,
}

pub(crate) fn term_of((coef, fs): Mono) -> Term {
    Term {
        coef,
        items: fs.into_iter().map(|(f, e)| Item::Power(f, e)).collect(),
    }
}

fn gcd(a: i128, b: i128) -> i128 {
    let (mut a, mut b) = (a.abs(), b.abs());
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

/// The common numeric factor of coefficients: the rationals' gcd (negative when all are),
/// otherwise ±1, or the common magnitude when every coefficient has it.
pub(crate) fn common_number(cs: &[Number]) -> Number {
    let negative = cs.iter().all(|c| c.is_negative());
    let sign = if negative {
        Number::MINUS_ONE
    } else {
        Number::ONE
    };
    let rationals: Option<Vec<(i128, i128)>> = cs
        .iter()
        .map(|c| match c {
            Number::Rat(n, d) => Some((*n, *d)),
            Number::Float(_) => None,
        })
        .collect();
    if let Some(rs) = rationals {
        let mut num = 0i128;
        let mut den = 1i128;
        for (n, d) in rs {
            num = gcd(num, n);
            let g = gcd(den, d);
            match (den / g).checked_mul(d) {
                Some(l) => den = l,
                None => return sign,
            }
        }
        if num == 0 {
            return sign;
        }
        return Number::rational(num, den) * sign;
    }
    let first = cs[0];
    let abs = |c: Number| if c.is_negative() { -c } else { c };
    if cs.iter().all(|c| abs(*c) == abs(first)) {
        abs(first) * sign
    } else {
        sign
    }
}

/// Splits monomials into their common factor (number, factors with their smallest positive
/// power) and the quotients.
fn pull_common(monos: Vec<Mono>) -> (Number, Vec<(Factor, i32)>, Vec<Mono>) {
    let mut common: Vec<(Factor, i32)> =
        monos[0].1.iter().filter(|(_, e)| *e > 0).cloned().collect();
    for (_, fs) in &monos[1..] {
        common = common
            .into_iter()
            .filter_map(|(f, e)| {
                fs.iter()
                    .find(|(g, _)| *g == f)
                    .filter(|(_, e2)| *e2 > 0)
                    .map(|(_, e2)| (f, e.min(*e2)))
            })
            .collect();
    }
    let coefs: Vec<Number> = monos.iter().map(|m| m.0).collect();
    let number = common_number(&coefs);
    let inner = monos
        .into_iter()
        .map(|(c, fs)| {
            let fs = fs
                .into_iter()
                .filter_map(|(f, e)| {
                    let taken = common.iter().find(|(g, _)| *g == f).map_or(0, |(_, k)| *k);
                    (e != taken).then_some((f, e - taken))
                })
                .collect();
            (c / number, fs)
        })
        .collect();
    (number, common, inner)
}

/// Compares two term lists for `a == sign · b`.
pub(crate) fn same_up_to_sign(a: &[(ExprId, Number)], b: &[(ExprId, Number)]) -> Option<bool> {
    if a.len() != b.len() {
        return None;
    }
    if a == b {
        return Some(false);
    }
    let negated = a
        .iter()
        .zip(b)
        .all(|((ma, ca), (mb, cb))| ma == mb && *ca == -*cb);
    negated.then_some(true)
}

/// `a + b` of two term lists (sorted by monomial, constant first), zero terms dropped.
pub(crate) fn add_terms(a: &[(ExprId, Number)], b: &[(ExprId, Number)]) -> Vec<(ExprId, Number)> {
    let mut out: Vec<(ExprId, Number)> = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() || j < b.len() {
        let ord = match (a.get(i), b.get(j)) {
            (Some(x), Some(y)) => x.0.cmp(&y.0),
            (Some(_), None) => Ordering::Less,
            _ => Ordering::Greater,
        };
        match ord {
            Ordering::Less => {
                out.push(a[i]);
                i += 1;
            }
            Ordering::Greater => {
                out.push(b[j]);
                j += 1;
            }
            Ordering::Equal => {
                let c = a[i].1 + b[j].1;
                if !c.is_zero() {
                    out.push((a[i].0, c));
                }
                i += 1;
                j += 1;
            }
        }
    }
    out
}
