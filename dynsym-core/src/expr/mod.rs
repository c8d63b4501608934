//! The computer-algebra core: a hash-consed expression DAG in an arena.
//!
//! Invariants of a [`Pool`]:
//! - Structurally equal expressions share one [`ExprId`] (hash-consing through `memo`).
//! - A node's children have smaller ids than the node, so every pass can walk ids in order.
//! - Every node is canonical: sums are `constant + Σ cᵢ·tᵢ` with the terms sorted by id and no
//!   term a number or a sum; products are `Π bᵢ^eᵢ` with integer powers, bases sorted by id, no
//!   base a number or a product, and no coefficient (coefficients live in sums, so `2·x·y` is a
//!   one-term sum over the product `x·y`).
//! - The pool is passed explicitly; there is no global state.
//!
//! [`Pool::mul`] does not distribute; [`Pool::expand`] and `Pool::mul_expanded` give the
//! expanded sum of monomials that the derivation works in, where like terms collect exactly.

mod diff;
mod display;
mod eval;
mod number;
mod trig;

pub use eval::Tape;
pub use number::Number;

use rustc_hash::FxHashMap;
use std::fmt;

/// The id of an expression in a [`Pool`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ExprId(u32);

impl ExprId {
    /// The index of this expression in its pool.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

impl fmt::Display for ExprId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "e{}", self.0)
    }
}

/// A named symbol of a [`Pool`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Symbol(u32);

impl Symbol {
    /// The index of this symbol in its pool's symbol table.
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A constant of a [`Pool`]: nodes hold these ids, the pool each distinct [`Number`] once
/// ([`Pool::number`]). Equal ids are equal numbers, so hash-consing compares ids; a real chain
/// has a few thousand distinct constants over millions of terms, and a term takes 8 bytes
/// instead of 64.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NumId(u32);

/// One node of the DAG. See the module docs for the canonical-form invariants.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub enum Node {
    /// A constant.
    Num(NumId),
    /// A symbol.
    Sym(Symbol),
    /// The constant π.
    Pi,
    /// `constant + Σ coefficient · term`.
    Add(NumId, Box<[(ExprId, NumId)]>),
    /// `Π base ^ power`.
    Mul(Box<[(ExprId, i32)]>),
    /// `sin(x)`.
    Sin(ExprId),
    /// `cos(x)`.
    Cos(ExprId),
    /// `sgn(x)`: 1 for `x > 0`, −1 for `x < 0`, 0 at 0 (the Coulomb friction's sign of a joint
    /// velocity; its derivative is taken as 0, as everywhere but at 0).
    Sign(ExprId),
}

/// The largest power of a monomial that [`Pool::expand`] multiplies out factor by factor.
const FACTOR_BY_FACTOR: i32 = 64;

/// `a + b` for two exponents of one base. Exponents never wrap: past `i32` this panics, naming
/// the bound that keeps every description far inside it (the loaders refuse a field whose
/// monomials' total degree passes `robot::MAX_FIELD_DEGREE`).
pub(crate) fn exponent_sum(a: i32, b: i32) -> i32 {
    a.checked_add(b)
        .unwrap_or_else(|| exponent_overflow(i64::from(a) + i64::from(b)))
}

/// `e · n` for an exponent `e` raised to the power `n`; past `i32` it panics as [`exponent_sum`].
pub(crate) fn exponent_product(e: i32, n: i32) -> i32 {
    e.checked_mul(n)
        .unwrap_or_else(|| exponent_overflow(i64::from(e) * i64::from(n)))
}

#[cold]
fn exponent_overflow(exact: i64) -> ! {
    panic!(
        "an exponent of {exact} does not fit an i32: the expression pool never wraps one \
         (descriptions are refused at the field whose degree passes robot::MAX_FIELD_DEGREE)"
    )
}

/// `sgn x` as [`Node::Sign`] means it and the generated code computes it: 1 for `x > 0`, −1
/// for `x < 0`, 0 at ±0 and for NaN.
pub fn sign(x: f64) -> f64 {
    f64::from(u8::from(x > 0.0)) - f64::from(u8::from(x < 0.0))
}

/// Counts of what a pool has done, for benchmarks and notes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Stats {
    /// Distinct nodes interned.
    pub nodes: usize,
    /// Constructions that found an existing node.
    pub shared: usize,
}

/// Limits on expansion ([`Pool::expand`], `Pool::mul_expanded`) while a budget is in force
/// ([`Pool::with_budget`]): the expanded algebra can grow combinatorially (`(a + b + c + d + e)^16`
/// has 4845 terms, a long spatial chain's Christoffel symbols millions), and a budget turns that
/// into an error instead of hours and gigabytes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Budget {
    /// The most terms one expanded sum may have.
    pub max_terms: usize,
    /// The most work the derivation may do: term products formed, terms visited by the
    /// trigonometric simplification, and nodes (with their operands) interned meanwhile. This
    /// bounds both time and the memory the new nodes take.
    pub max_work: u64,
}

/// Which limit of a [`Budget`] an expansion ran into.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exceeded {
    /// An expanded sum had `terms` terms, more than `limit`.
    Terms {
        /// The sum's terms.
        terms: usize,
        /// The budget's [`Budget::max_terms`].
        limit: usize,
    },
    /// The expansions' work passed `limit` ([`Budget::max_work`]).
    Work {
        /// The budget's [`Budget::max_work`].
        limit: u64,
    },
    /// After `spent` units of work, the derivation predicted it would need `predicted`, more
    /// than `limit` ([`Budget::max_work`]), and stopped there (`Pool::predict_work`).
    Predicted {
        /// The work predicted in all.
        predicted: u64,
        /// The work spent when it was predicted.
        spent: u64,
        /// The budget's [`Budget::max_work`].
        limit: u64,
    },
}

impl fmt::Display for Exceeded {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Exceeded::Terms { terms, limit } => {
                write!(f, "an expanded sum of {terms} terms (the limit is {limit})")
            }
            Exceeded::Work { limit } => write!(
                f,
                "more than {limit} units of work (term products, terms and nodes built)"
            ),
            Exceeded::Predicted {
                predicted,
                spent,
                limit,
            } => write!(
                f,
                "more than {limit} units of work (term products, terms and nodes built), \
                 predicted after {spent}: at least about {predicted}"
            ),
        }
    }
}

/// A budget in force and what has been spent of it.
#[derive(Clone, Copy, Debug)]
struct Meter {
    budget: Budget,
    work: u64,
    exceeded: Option<Exceeded>,
}

/// What [`Pool::bytes`] counts per node besides its operands: the node, its hash and its entry
/// in the hash table (an id and a control byte, at most 7/8 full).
pub(crate) const NODE_BYTES: usize = std::mem::size_of::<Node>() + 8 + 6;

/// What [`Pool::bytes`] counts per distinct constant: the number in the table and in its map.
pub(crate) const NUMBER_BYTES: usize = 3 * std::mem::size_of::<Number>();

/// A pool reached the size limit of [`Pool::within_size_limit`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct PoolFull {
    /// The nodes it held.
    pub nodes: usize,
    /// The bytes it would have held with the next node ([`Pool::bytes`]).
    pub bytes: usize,
    /// The limit.
    pub limit: usize,
}

/// The arena of expressions.
#[derive(Debug)]
pub struct Pool {
    nodes: Vec<Node>,
    /// The distinct constants, indexed by [`NumId`] (0 and 1 first).
    numbers: Vec<Number>,
    /// The ids of `numbers`.
    number_ids: FxHashMap<Number, NumId>,
    /// The ids of `nodes`, found by their node's hash (each node is stored once, in `nodes`).
    memo: hashbrown::HashTable<ExprId>,
    /// The hash of each node of `nodes`, so that growing `memo` hashes no node again.
    hashes: Vec<u64>,
    /// The bytes the nodes hold, estimated ([`Pool::bytes`]).
    bytes: usize,
    /// The most `bytes` may reach ([`Pool::within_size_limit`]).
    size_limit: usize,
    symbols: Vec<String>,
    symbol_ids: FxHashMap<String, Symbol>,
    expand_memo: FxHashMap<ExprId, ExprId>,
    monomial_memo: FxHashMap<(ExprId, ExprId), ExprId>,
    diff_memo: FxHashMap<(ExprId, Symbol), ExprId>,
    trig_memo: FxHashMap<ExprId, ExprId>,
    meter: Option<Meter>,
    shared: usize,
    zero: ExprId,
    one: ExprId,
    /// [`number::fallbacks`] when the pool was made.
    fallbacks_at: u64,
}

impl Default for Pool {
    fn default() -> Self {
        Self::new()
    }
}

/// A linear combination under construction: `constant + Σ c·term`.
#[derive(Clone, Debug, Default)]
pub struct LinComb {
    constant: Option<Number>,
    terms: FxHashMap<ExprId, Number>,
}

impl LinComb {
    /// An empty (zero) combination.
    pub fn new() -> Self {
        Self::default()
    }

    fn add_constant(&mut self, c: Number) {
        self.constant = Some(match self.constant {
            Some(k) => k + c,
            None => c,
        });
    }

    fn add_term(&mut self, term: ExprId, c: Number) {
        self.terms
            .entry(term)
            .and_modify(|k| *k = *k + c)
            .or_insert(c);
    }
}

impl Pool {
    /// An empty pool (holding only 0 and 1).
    pub fn new() -> Self {
        let mut pool = Pool {
            nodes: Vec::new(),
            numbers: Vec::new(),
            number_ids: FxHashMap::default(),
            memo: hashbrown::HashTable::new(),
            hashes: Vec::new(),
            bytes: 0,
            size_limit: usize::MAX,
            symbols: Vec::new(),
            symbol_ids: FxHashMap::default(),
            expand_memo: FxHashMap::default(),
            monomial_memo: FxHashMap::default(),
            diff_memo: FxHashMap::default(),
            trig_memo: FxHashMap::default(),
            meter: None,
            shared: 0,
            zero: ExprId(0),
            one: ExprId(0),
            fallbacks_at: number::fallbacks(),
        };
        pool.zero = pool.num(Number::ZERO);
        pool.one = pool.num(Number::ONE);
        pool
    }

    /// The constant of an id.
    pub fn number(&self, id: NumId) -> Number {
        self.numbers[id.0 as usize]
    }

    /// A sum's terms with their constants (`ts` of a [`Node::Add`]).
    pub(crate) fn sum_terms(&self, ts: &[(ExprId, NumId)]) -> Vec<(ExprId, Number)> {
        ts.iter().map(|&(t, c)| (t, self.number(c))).collect()
    }

    /// The id of a constant, interned on first use (its bytes counted in [`Pool::bytes`]).
    pub(crate) fn number_id(&mut self, n: Number) -> NumId {
        if let Some(&id) = self.number_ids.get(&n) {
            return id;
        }
        let id = NumId(u32::try_from(self.numbers.len()).expect("constant table overflow"));
        self.bytes += NUMBER_BYTES;
        self.numbers.push(n);
        self.number_ids.insert(n, id);
        id
    }

    /// How many operations on exact rationals overflowed `i128` and fell back to `f64` on this
    /// thread since the pool was made (the derivation's, when one pool is used at a time).
    pub fn rational_fallbacks(&self) -> u64 {
        number::fallbacks() - self.fallbacks_at
    }

    fn hash_node(node: &Node) -> u64 {
        use std::hash::BuildHasher;
        rustc_hash::FxBuildHasher.hash_one(node)
    }

    fn intern(&mut self, node: Node) -> ExprId {
        let hash = Self::hash_node(&node);
        let nodes = &self.nodes;
        if let Some(&id) = self.memo.find(hash, |id| nodes[id.index()] == node) {
            self.shared += 1;
            return id;
        }
        self.grow(&node);
        let id = ExprId(u32::try_from(self.nodes.len()).expect("expression pool overflow"));
        debug_assert!(self.children(&node).iter().all(|c| *c < id));
        if self.meter.is_some() {
            // What the pool holds grows with its nodes and their operands: count them as work.
            let operands = match &node {
                Node::Add(_, ts) => ts.len(),
                Node::Mul(fs) => fs.len(),
                _ => 1,
            };
            self.spend(1 + operands as u64);
        }
        self.nodes.push(node);
        self.hashes.push(hash);
        let hashes = &self.hashes;
        self.memo.insert_unique(hash, id, |id| hashes[id.index()]);
        id
    }

    /// Counts a new node's bytes; past the size limit in force, unwinds to
    /// [`Pool::within_size_limit`] (the node not added).
    fn grow(&mut self, node: &Node) {
        let operands = match node {
            Node::Add(_, ts) => std::mem::size_of_val::<[(ExprId, NumId)]>(ts),
            Node::Mul(fs) => std::mem::size_of_val::<[(ExprId, i32)]>(fs),
            _ => 0,
        };
        let bytes = self.bytes + NODE_BYTES + operands;
        if bytes > self.size_limit {
            std::panic::resume_unwind(Box::new(PoolFull {
                nodes: self.nodes.len(),
                bytes,
                limit: self.size_limit,
            }));
        }
        self.bytes = bytes;
    }

    /// The bytes the pool's nodes hold, estimated: per node its [`Node`], its hash and its entry
    /// in the hash table, and its operands.
    pub fn bytes(&self) -> usize {
        self.bytes
    }

    /// `f` with the pool limited to `limit` bytes ([`Pool::bytes`]): the first node that would
    /// pass it stops `f` at once (the pool unwinds, without the panic hook: nothing is printed)
    /// and the result is [`PoolFull`]; the pool stays valid (every node complete), but what `f`
    /// was building is lost. Other panics pass through. Requires unwinding (`panic = "abort"`
    /// turns the stop into an abort).
    pub(crate) fn within_size_limit<T>(
        &mut self,
        limit: usize,
        f: impl FnOnce(&mut Pool) -> T,
    ) -> Result<T, PoolFull> {
        let outer = self.size_limit;
        self.size_limit = limit.min(outer);
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| f(self)));
        self.size_limit = outer;
        result.map_err(|payload| match payload.downcast::<PoolFull>() {
            Ok(full) => *full,
            Err(other) => std::panic::resume_unwind(other),
        })
    }

    /// The children of a node, in its order.
    pub fn children(&self, node: &Node) -> Vec<ExprId> {
        match node {
            Node::Num(_) | Node::Sym(_) | Node::Pi => Vec::new(),
            Node::Add(_, ts) => ts.iter().map(|t| t.0).collect(),
            Node::Mul(fs) => fs.iter().map(|f| f.0).collect(),
            Node::Sin(x) | Node::Cos(x) | Node::Sign(x) => vec![*x],
        }
    }

    /// The id of a node, if the pool holds it.
    pub fn find(&self, node: &Node) -> Option<ExprId> {
        let nodes = &self.nodes;
        self.memo
            .find(Self::hash_node(node), |id| nodes[id.index()] == *node)
            .copied()
    }

    /// The node of an id.
    pub fn node(&self, id: ExprId) -> &Node {
        &self.nodes[id.index()]
    }

    /// Number of nodes in the pool.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Whether the pool is empty (it never is: it always holds 0 and 1).
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// What the pool has done so far.
    pub fn stats(&self) -> Stats {
        Stats {
            nodes: self.nodes.len(),
            shared: self.shared,
        }
    }

    // ----- leaves -----

    /// The constant 0.
    pub fn zero(&self) -> ExprId {
        self.zero
    }

    /// The constant 1.
    pub fn one(&self) -> ExprId {
        self.one
    }

    /// A constant.
    pub fn num(&mut self, n: Number) -> ExprId {
        let n = self.number_id(n);
        self.intern(Node::Num(n))
    }

    /// An integer constant.
    pub(crate) fn int(&mut self, n: i64) -> ExprId {
        self.num(Number::int(n))
    }

    /// The constant π.
    pub fn pi(&mut self) -> ExprId {
        self.intern(Node::Pi)
    }

    /// The symbol of this name, created on first use.
    pub fn symbol(&mut self, name: &str) -> Symbol {
        if let Some(&s) = self.symbol_ids.get(name) {
            return s;
        }
        let s = Symbol(self.symbols.len() as u32);
        self.symbols.push(name.to_owned());
        self.symbol_ids.insert(name.to_owned(), s);
        s
    }

    /// A new symbol named `name` for display only: never equal to another symbol, and never
    /// what [`Pool::symbol`] or [`Pool::find_symbol`] return for that name, so the inputs a
    /// program makes for itself (the torques `tau1`, the base parameters `beta1`) cannot
    /// collide with a description's parameter of the same name.
    pub(crate) fn fresh_symbol(&mut self, name: &str) -> Symbol {
        let s = Symbol(self.symbols.len() as u32);
        self.symbols.push(name.to_owned());
        s
    }

    /// The expression of a symbol of this name.
    pub fn var(&mut self, name: &str) -> ExprId {
        let s = self.symbol(name);
        self.intern(Node::Sym(s))
    }

    /// The expression of a symbol.
    pub fn sym(&mut self, s: Symbol) -> ExprId {
        self.intern(Node::Sym(s))
    }

    /// Number of symbols created so far.
    pub fn symbol_count(&self) -> usize {
        self.symbols.len()
    }

    /// A symbol's name.
    pub fn symbol_name(&self, s: Symbol) -> &str {
        &self.symbols[s.index()]
    }

    /// The symbol of this name, if it exists.
    pub fn find_symbol(&self, name: &str) -> Option<Symbol> {
        self.symbol_ids.get(name).copied()
    }

    /// The constant value of an expression, if it is a number.
    pub(crate) fn as_number(&self, id: ExprId) -> Option<Number> {
        match self.node(id) {
            Node::Num(n) => Some(self.number(*n)),
            _ => None,
        }
    }

    /// Whether an expression is the constant zero.
    pub fn is_zero(&self, id: ExprId) -> bool {
        id == self.zero || matches!(self.node(id), Node::Num(n) if self.number(*n).is_zero())
    }

    // ----- sums -----

    /// Adds `c · id` into a combination, flattening sums.
    pub fn accumulate(&self, acc: &mut LinComb, id: ExprId, c: Number) {
        if c.is_zero() {
            return;
        }
        match self.node(id) {
            Node::Num(n) => acc.add_constant(self.number(*n) * c),
            Node::Add(k, ts) => {
                let k = self.number(*k);
                if !k.is_zero() {
                    acc.add_constant(k * c);
                }
                for &(t, tc) in ts.iter() {
                    acc.add_term(t, self.number(tc) * c);
                }
            }
            _ => acc.add_term(id, c),
        }
    }

    /// The canonical expression of a combination.
    pub fn finish(&mut self, acc: LinComb) -> ExprId {
        let constant = acc.constant.unwrap_or(Number::ZERO);
        let mut terms: Vec<(ExprId, Number)> = acc
            .terms
            .into_iter()
            .filter(|(_, c)| !c.is_zero())
            .collect();
        terms.sort_unstable_by_key(|t| t.0);
        self.make_sum(constant, terms)
    }

    fn make_sum(&mut self, constant: Number, terms: Vec<(ExprId, Number)>) -> ExprId {
        match terms.len() {
            0 => self.num(constant),
            1 if constant.is_zero() && terms[0].1.is_one() => terms[0].0,
            _ => {
                let constant = self.number_id(constant);
                let terms = terms
                    .into_iter()
                    .map(|(t, c)| (t, self.number_id(c)))
                    .collect();
                self.intern(Node::Add(constant, terms))
            }
        }
    }

    /// `Σ items`.
    pub fn add_all(&mut self, items: &[ExprId]) -> ExprId {
        let mut acc = LinComb::new();
        for &x in items {
            self.accumulate(&mut acc, x, Number::ONE);
        }
        self.finish(acc)
    }

    /// `a + b`.
    pub fn add(&mut self, a: ExprId, b: ExprId) -> ExprId {
        if self.is_zero(a) {
            return b;
        }
        if self.is_zero(b) {
            return a;
        }
        self.add_all(&[a, b])
    }

    /// `a − b`.
    pub fn sub(&mut self, a: ExprId, b: ExprId) -> ExprId {
        let mut acc = LinComb::new();
        self.accumulate(&mut acc, a, Number::ONE);
        self.accumulate(&mut acc, b, Number::MINUS_ONE);
        self.finish(acc)
    }

    /// `c · x`.
    pub fn scale(&mut self, x: ExprId, c: Number) -> ExprId {
        if c.is_one() {
            return x;
        }
        let mut acc = LinComb::new();
        self.accumulate(&mut acc, x, c);
        self.finish(acc)
    }

    /// `−x`.
    pub fn neg(&mut self, x: ExprId) -> ExprId {
        self.scale(x, Number::MINUS_ONE)
    }

    // ----- products -----

    /// Splits an expression into a coefficient and the factors of its monomial part:
    /// `c · Π bᵢ^eᵢ`. A sum of several terms is one factor.
    fn factors_of(&self, id: ExprId) -> (Number, Vec<(ExprId, i32)>) {
        match self.node(id) {
            Node::Num(n) => (self.number(*n), Vec::new()),
            Node::Add(k, ts) if self.number(*k).is_zero() && ts.len() == 1 => {
                let (t, c) = ts[0];
                let (c2, fs) = self.factors_of(t);
                (self.number(c) * c2, fs)
            }
            Node::Mul(fs) => (Number::ONE, fs.to_vec()),
            _ => (Number::ONE, vec![(id, 1)]),
        }
    }

    /// The monomial `Π bᵢ^eᵢ` of sorted, merged factors (no coefficient).
    fn make_monomial(&mut self, mut factors: Vec<(ExprId, i32)>) -> ExprId {
        factors.retain(|f| f.1 != 0);
        match factors.as_slice() {
            [] => self.one,
            [(b, 1)] => *b,
            _ => self.intern(Node::Mul(factors.into_boxed_slice())),
        }
    }

    fn merge_factors(a: &[(ExprId, i32)], b: &[(ExprId, i32)]) -> Vec<(ExprId, i32)> {
        let mut out = Vec::with_capacity(a.len() + b.len());
        let (mut i, mut j) = (0, 0);
        while i < a.len() && j < b.len() {
            match a[i].0.cmp(&b[j].0) {
                std::cmp::Ordering::Less => {
                    out.push(a[i]);
                    i += 1;
                }
                std::cmp::Ordering::Greater => {
                    out.push(b[j]);
                    j += 1;
                }
                std::cmp::Ordering::Equal => {
                    let e = exponent_sum(a[i].1, b[j].1);
                    if e != 0 {
                        out.push((a[i].0, e));
                    }
                    i += 1;
                    j += 1;
                }
            }
        }
        out.extend_from_slice(&a[i..]);
        out.extend_from_slice(&b[j..]);
        out
    }

    fn coef_times(&mut self, c: Number, mono: ExprId) -> ExprId {
        if c.is_zero() {
            self.zero
        } else if mono == self.one {
            self.num(c)
        } else if c.is_one() {
            mono
        } else {
            self.make_sum(Number::ZERO, vec![(mono, c)])
        }
    }

    /// `Π items`, without distributing over sums.
    pub(crate) fn mul_all(&mut self, items: &[ExprId]) -> ExprId {
        let mut coef = Number::ONE;
        let mut factors: Vec<(ExprId, i32)> = Vec::new();
        for &x in items {
            let (c, fs) = self.factors_of(x);
            coef = coef * c;
            if coef.is_zero() {
                return self.zero;
            }
            factors = Self::merge_factors(&factors, &fs);
        }
        let mono = self.make_monomial(factors);
        self.coef_times(coef, mono)
    }

    /// `a · b`, without distributing over sums.
    pub fn mul(&mut self, a: ExprId, b: ExprId) -> ExprId {
        self.mul_all(&[a, b])
    }

    /// `x ^ n`, without expanding sums.
    pub fn pow(&mut self, x: ExprId, n: i32) -> ExprId {
        let (c, fs) = self.factors_of(x);
        if c.is_zero() {
            return if n == 0 { self.one } else { self.zero };
        }
        let fs = fs
            .into_iter()
            .map(|(b, e)| (b, exponent_product(e, n)))
            .collect();
        let mono = self.make_monomial(fs);
        self.coef_times(c.powi(n), mono)
    }

    // ----- trigonometry -----

    /// Splits an angle into `rest + k·π` with `k` rational.
    fn split_pi(&mut self, x: ExprId) -> (ExprId, Number) {
        let pi = self.pi();
        if x == pi {
            return (self.zero, Number::ONE);
        }
        if let Node::Add(k, ts) = self.node(x)
            && let Some(pos) = ts.iter().position(|t| t.0 == pi)
        {
            let coef = self.number(ts[pos].1);
            let k = self.number(*k);
            let mut rest: Vec<(ExprId, Number)> =
                ts.iter().map(|&(t, c)| (t, self.number(c))).collect();
            rest.remove(pos);
            let rest = self.make_sum(k, rest);
            return (rest, coef);
        }
        (x, Number::ZERO)
    }

    /// Whether the canonical form of an angle reads as negative (its first term, or its
    /// constant when it has none, is negative).
    pub(crate) fn reads_negative(&self, x: ExprId) -> bool {
        match self.node(x) {
            Node::Num(n) => self.number(*n).is_negative(),
            Node::Add(k, ts) => ts.first().map_or(self.number(*k).is_negative(), |t| {
                self.number(t.1).is_negative()
            }),
            _ => false,
        }
    }

    /// Reduces `k·π` to a quarter turn count in `0..4` if `k` is a multiple of ½.
    fn quarter_turns(k: Number) -> Option<i128> {
        let twice = (k * Number::int(2)).as_integer()?;
        Some(twice.rem_euclid(4))
    }

    /// `sin(x)`, with `sin(−x) = −sin x`, shifts by multiples of π/2 and numbers folded.
    pub fn sin(&mut self, x: ExprId) -> ExprId {
        self.trig(x, false)
    }

    /// `cos(x)`, with `cos(−x) = cos x`, shifts by multiples of π/2 and numbers folded.
    pub fn cos(&mut self, x: ExprId) -> ExprId {
        self.trig(x, true)
    }

    fn trig(&mut self, x: ExprId, cosine: bool) -> ExprId {
        let (rest, k) = self.split_pi(x);
        if !k.is_zero() {
            if let Some(turns) = Self::quarter_turns(k) {
                // sin(u + π/2) = cos u, sin(u + π) = −sin u, sin(u + 3π/2) = −cos u; cos likewise.
                let (use_cos, negate) = match (cosine, turns) {
                    (false, 0) => (false, false),
                    (false, 1) => (true, false),
                    (false, 2) => (false, true),
                    (false, _) => (true, true),
                    (true, 0) => (true, false),
                    (true, 1) => (false, true),
                    (true, 2) => (true, true),
                    (true, _) => (false, false),
                };
                let base = self.trig(rest, use_cos);
                return if negate { self.neg(base) } else { base };
            }
            let value = self
                .as_number(rest)
                .map(|r| r.to_f64() + k.to_f64() * std::f64::consts::PI);
            if let Some(v) = value {
                return self.num(Number::float(if cosine { v.cos() } else { v.sin() }));
            }
        }
        if let Some(n) = self.as_number(x) {
            if n.is_zero() {
                return if cosine { self.one } else { self.zero };
            }
            let v = n.to_f64();
            return self.num(Number::float(if cosine { v.cos() } else { v.sin() }));
        }
        if self.reads_negative(x) {
            let pos = self.neg(x);
            let t = self.trig(pos, cosine);
            return if cosine { t } else { self.neg(t) };
        }
        self.intern(if cosine { Node::Cos(x) } else { Node::Sin(x) })
    }

    /// `sgn(x)` ([`Node::Sign`]), folded for a number and odd: `sgn(−x) = −sgn(x)`.
    pub fn sign(&mut self, x: ExprId) -> ExprId {
        if let Some(n) = self.as_number(x) {
            let v = n.to_f64();
            return if v > 0.0 {
                self.one
            } else if v < 0.0 {
                self.num(Number::int(-1))
            } else {
                self.zero
            };
        }
        if self.reads_negative(x) {
            let pos = self.neg(x);
            let s = self.sign(pos);
            return self.neg(s);
        }
        self.intern(Node::Sign(x))
    }

    // ----- the expansion budget -----

    /// Runs `f` with `budget` in force over the expansions it does, and reports the first limit
    /// they ran into. Once a limit is passed, [`Pool::expand`] returns its argument unexpanded
    /// and `Pool::mul_expanded` the unexpanded product, so `f` finishes quickly with results
    /// that are equal in value but not expanded (nor memoised as expanded); a caller that sees
    /// `Some` discards them. Budgets nest: the inner one's work counts towards the outer one.
    pub fn with_budget<T>(
        &mut self,
        budget: Budget,
        f: impl FnOnce(&mut Pool) -> T,
    ) -> (T, Option<Exceeded>) {
        let outer = self.meter.replace(Meter {
            budget,
            work: 0,
            exceeded: None,
        });
        let value = f(self);
        let inner = std::mem::replace(&mut self.meter, outer).expect("the budget is in force");
        if let Some(m) = &mut self.meter {
            m.work = m.work.saturating_add(inner.work);
        }
        self.spend(0);
        (value, inner.exceeded)
    }

    /// The work counted so far against the budget in force (0 when none is).
    pub fn work_spent(&self) -> u64 {
        self.meter.map_or(0, |m| m.work)
    }

    /// The first limit of the budget in force that an expansion ran into.
    pub(crate) fn budget_exceeded(&self) -> Option<Exceeded> {
        self.meter.and_then(|m| m.exceeded)
    }

    /// `expand(id)` within `budget`; `None` if the expansion would pass it.
    pub(crate) fn expand_within(&mut self, id: ExprId, budget: Budget) -> Option<ExprId> {
        match self.with_budget(budget, |pool| pool.expand(id)) {
            (e, None) => Some(e),
            (_, Some(_)) => None,
        }
    }

    /// Whether a limit of the budget in force has been passed.
    pub(crate) fn over_budget(&self) -> bool {
        self.meter.is_some_and(|m| m.exceeded.is_some())
    }

    /// Counts `work` against the budget in force; `false` once it is passed.
    pub(crate) fn spend(&mut self, work: u64) -> bool {
        let Some(m) = &mut self.meter else {
            return true;
        };
        m.work = m.work.saturating_add(work);
        if m.exceeded.is_none() && m.work > m.budget.max_work {
            m.exceeded = Some(Exceeded::Work {
                limit: m.budget.max_work,
            });
        }
        m.exceeded.is_none()
    }

    /// Stops the work under the budget in force as if it had been passed, if `predicted` (the
    /// caller's estimate of the work the whole computation needs) is more than its
    /// [`Budget::max_work`]; `false` once the budget is passed (predicted or spent).
    pub(crate) fn predict_work(&mut self, predicted: u64) -> bool {
        if let Some(m) = &mut self.meter
            && m.exceeded.is_none()
            && predicted > m.budget.max_work
        {
            m.exceeded = Some(Exceeded::Predicted {
                predicted,
                spent: m.work,
                limit: m.budget.max_work,
            });
        }
        !self.over_budget()
    }

    /// Counts an expanded sum against the budget in force; `false` once it is passed.
    fn spend_sum(&mut self, id: ExprId) -> bool {
        let terms = match self.node(id) {
            Node::Add(_, ts) => ts.len(),
            _ => 1,
        };
        if let Some(m) = &mut self.meter
            && m.exceeded.is_none()
            && terms > m.budget.max_terms
        {
            m.exceeded = Some(Exceeded::Terms {
                terms,
                limit: m.budget.max_terms,
            });
        }
        !self.over_budget()
    }

    // ----- expansion -----

    /// The terms `(monomial, coefficient)` of an expanded expression; the constant's monomial is
    /// [`Pool::one`].
    pub fn terms(&self, id: ExprId) -> Vec<(ExprId, Number)> {
        match self.node(id) {
            Node::Num(n) => {
                let n = self.number(*n);
                if n.is_zero() {
                    Vec::new()
                } else {
                    vec![(self.one, n)]
                }
            }
            Node::Add(k, ts) => {
                let mut out = Vec::with_capacity(ts.len() + 1);
                let k = self.number(*k);
                if !k.is_zero() {
                    out.push((self.one, k));
                }
                out.extend(ts.iter().map(|&(t, c)| (t, self.number(c))));
                out
            }
            _ => vec![(id, Number::ONE)],
        }
    }

    /// The product of two monomials (memoised).
    pub(crate) fn monomial_mul(&mut self, a: ExprId, b: ExprId) -> ExprId {
        if a == self.one {
            return b;
        }
        if b == self.one {
            return a;
        }
        let key = if a <= b { (a, b) } else { (b, a) };
        if let Some(&m) = self.monomial_memo.get(&key) {
            return m;
        }
        let (_, fa) = self.factors_of(a);
        let (_, fb) = self.factors_of(b);
        let merged = Self::merge_factors(&fa, &fb);
        let m = self.make_monomial(merged);
        self.monomial_memo.insert(key, m);
        m
    }

    /// `a · b` for expanded `a` and `b`, expanded.
    pub(crate) fn mul_expanded(&mut self, a: ExprId, b: ExprId) -> ExprId {
        if self.is_zero(a) || self.is_zero(b) {
            return self.zero;
        }
        if let Some(c) = self.as_number(a) {
            return self.scale(b, c);
        }
        if let Some(c) = self.as_number(b) {
            return self.scale(a, c);
        }
        if self.over_budget() {
            return self.mul(a, b);
        }
        let ta = self.terms(a);
        let tb = self.terms(b);
        if !self.spend((ta.len() as u64).saturating_mul(tb.len() as u64)) {
            return self.mul(a, b);
        }
        let mut acc = LinComb::new();
        acc.terms.reserve(ta.len() * tb.len());
        for &(ma, ca) in &ta {
            for &(mb, cb) in &tb {
                let m = self.monomial_mul(ma, mb);
                let c = ca * cb;
                if m == self.one {
                    acc.add_constant(c);
                } else {
                    acc.add_term(m, c);
                }
            }
        }
        let product = self.finish(acc);
        self.spend_sum(product);
        product
    }

    /// The expanded form: a sum of coefficient·monomial terms, where a monomial is a product of
    /// symbols, π, sines and cosines (of expanded arguments) and negative powers. Memoised.
    /// Under a [`Budget`] that has been passed, `id` itself (see [`Pool::with_budget`]).
    pub fn expand(&mut self, id: ExprId) -> ExprId {
        if let Some(&e) = self.expand_memo.get(&id) {
            return e;
        }
        if self.over_budget() {
            return id;
        }
        let result = match self.node(id).clone() {
            Node::Num(_) | Node::Sym(_) | Node::Pi => id,
            Node::Sin(x) => {
                let x = self.expand(x);
                self.sin(x)
            }
            Node::Cos(x) => {
                let x = self.expand(x);
                self.cos(x)
            }
            Node::Sign(x) => {
                let x = self.expand(x);
                self.sign(x)
            }
            Node::Add(k, ts) => {
                let mut acc = LinComb::new();
                acc.add_constant(self.number(k));
                for (t, c) in ts.iter() {
                    let e = self.expand(*t);
                    self.accumulate(&mut acc, e, self.number(*c));
                }
                let sum = self.finish(acc);
                self.spend_sum(sum);
                sum
            }
            Node::Mul(fs) => {
                let mut result = self.one;
                for &(b, e) in fs.iter() {
                    let eb = self.expand(b);
                    result = self.times_power(result, eb, e);
                }
                result
            }
        };
        // A result built after the budget was passed may be unexpanded: never memoise it.
        // (The budget only ever goes from kept to passed, so anything memoised was built whole
        // before.)
        if !self.over_budget() {
            self.expand_memo.insert(id, result);
            self.expand_memo.insert(result, result);
        }
        result
    }

    /// `result · x ^ n` for expanded `result` and `x`, expanded. A negative power is
    /// [`Pool::pow`] (of a sum: an opaque factor), as is a monomial's (one term, or a number)
    /// beyond the [`FACTOR_BY_FACTOR`]th: one exponent product. Otherwise `x` is multiplied into
    /// `result` once per factor (building the partial products, whose ids order the printed
    /// terms), the budget consulted before each product: once it is passed, the rest of the
    /// power stays unexpanded (`result · x^k`, equal in value).
    fn times_power(&mut self, mut result: ExprId, x: ExprId, n: i32) -> ExprId {
        let one_term = match self.node(x) {
            Node::Add(k, ts) => self.number(*k).is_zero() && ts.len() == 1,
            _ => true,
        };
        if n < 0 || (one_term && n > FACTOR_BY_FACTOR) {
            let p = self.pow(x, n);
            return self.mul_expanded(result, p);
        }
        for done in 0..n {
            if self.over_budget() {
                let rest = self.pow(x, n - done);
                return self.mul(result, rest);
            }
            result = self.mul_expanded(result, x);
        }
        result
    }

    /// Expands, then simplifies trigonometric pairs (`Pool::simplify_trig`).
    pub fn simplify(&mut self, id: ExprId) -> ExprId {
        let e = self.expand(id);
        self.simplify_trig(e)
    }

    /// Replaces every occurrence of a symbol with an expression (the result is not expanded).
    pub fn substitute(&mut self, id: ExprId, map: &FxHashMap<Symbol, ExprId>) -> ExprId {
        let mut memo: FxHashMap<ExprId, ExprId> = FxHashMap::default();
        self.substitute_memo(id, map, &mut memo)
    }

    /// [`Pool::substitute`] over several expressions, their shared nodes replaced once.
    pub(crate) fn substitute_all(
        &mut self,
        ids: &[ExprId],
        map: &FxHashMap<Symbol, ExprId>,
    ) -> Vec<ExprId> {
        let mut memo: FxHashMap<ExprId, ExprId> = FxHashMap::default();
        ids.iter()
            .map(|id| self.substitute_memo(*id, map, &mut memo))
            .collect()
    }

    fn substitute_memo(
        &mut self,
        id: ExprId,
        map: &FxHashMap<Symbol, ExprId>,
        memo: &mut FxHashMap<ExprId, ExprId>,
    ) -> ExprId {
        if let Some(&r) = memo.get(&id) {
            return r;
        }
        let r = match self.node(id).clone() {
            Node::Num(_) | Node::Pi => id,
            Node::Sym(s) => map.get(&s).copied().unwrap_or(id),
            Node::Sin(x) => {
                let x = self.substitute_memo(x, map, memo);
                self.sin(x)
            }
            Node::Cos(x) => {
                let x = self.substitute_memo(x, map, memo);
                self.cos(x)
            }
            Node::Sign(x) => {
                let x = self.substitute_memo(x, map, memo);
                self.sign(x)
            }
            Node::Add(k, ts) => {
                let mut acc = LinComb::new();
                acc.add_constant(self.number(k));
                for (t, c) in ts.iter() {
                    let e = self.substitute_memo(*t, map, memo);
                    self.accumulate(&mut acc, e, self.number(*c));
                }
                self.finish(acc)
            }
            Node::Mul(fs) => {
                let parts: Vec<ExprId> = fs
                    .iter()
                    .map(|&(b, e)| {
                        let b = self.substitute_memo(b, map, memo);
                        self.pow(b, e)
                    })
                    .collect();
                self.mul_all(&parts)
            }
        };
        memo.insert(id, r);
        r
    }

    /// Every node reachable from the roots, in increasing id order.
    pub fn reachable(&self, roots: &[ExprId]) -> Vec<ExprId> {
        let mut seen = vec![false; self.nodes.len()];
        let mut stack: Vec<ExprId> = roots.to_vec();
        while let Some(id) = stack.pop() {
            if std::mem::replace(&mut seen[id.index()], true) {
                continue;
            }
            match self.node(id) {
                Node::Num(_) | Node::Sym(_) | Node::Pi => {}
                Node::Add(_, ts) => stack.extend(ts.iter().map(|t| t.0)),
                Node::Mul(fs) => stack.extend(fs.iter().map(|f| f.0)),
                Node::Sin(x) | Node::Cos(x) | Node::Sign(x) => stack.push(*x),
            }
        }
        seen.iter()
            .enumerate()
            .filter(|(_, s)| **s)
            .map(|(i, _)| ExprId(i as u32))
            .collect()
    }

    /// For every node, indexed by id, whether it or a node below it holds a number that is not
    /// finite: one pass in id order (children come first).
    pub fn non_finite(&self) -> Vec<bool> {
        let mut bad = vec![false; self.nodes.len()];
        for i in 0..self.nodes.len() {
            let node = &self.nodes[i];
            bad[i] = match node {
                Node::Num(k) => !self.number(*k).is_finite(),
                Node::Add(k, ts) => {
                    !self.number(*k).is_finite() || ts.iter().any(|t| !self.number(t.1).is_finite())
                }
                _ => false,
            } || self.children(node).iter().any(|c| bad[c.index()]);
        }
        bad
    }

    /// The number of distinct nodes reachable from the roots.
    pub fn count_nodes(&self, roots: &[ExprId]) -> usize {
        self.reachable(roots).len()
    }
}

#[cfg(test)]
mod tests;
