//! Numeric evaluation: a [`Tape`] lists the nodes reachable from some roots in id order (children
//! first), so evaluating it is one pass with no recursion.

use super::{ExprId, Node, Pool};

#[derive(Clone, Debug)]
enum Op {
    Const(f64),
    Sym(usize),
    Add(f64, Vec<(u32, f64)>),
    Mul(Vec<(u32, i32)>),
    Sin(u32),
    Cos(u32),
    Sign(u32),
}

/// A compiled evaluator of several expressions of one pool.
#[derive(Clone, Debug)]
pub struct Tape {
    ops: Vec<Op>,
    roots: Vec<u32>,
}

impl Tape {
    /// Compiles the expressions `roots`.
    pub fn new(pool: &Pool, roots: &[ExprId]) -> Tape {
        let order = pool.reachable(roots);
        let mut slot = vec![u32::MAX; pool.len()];
        for (i, id) in order.iter().enumerate() {
            slot[id.index()] = i as u32;
        }
        let s = |id: &ExprId| slot[id.index()];
        let ops = order
            .iter()
            .map(|&id| match pool.node(id) {
                Node::Num(n) => Op::Const(pool.number(*n).to_f64()),
                Node::Pi => Op::Const(std::f64::consts::PI),
                Node::Sym(sym) => Op::Sym(sym.index()),
                Node::Add(k, ts) => Op::Add(
                    pool.number(*k).to_f64(),
                    ts.iter()
                        .map(|(t, c)| (s(t), pool.number(*c).to_f64()))
                        .collect(),
                ),
                Node::Mul(fs) => Op::Mul(fs.iter().map(|(b, e)| (s(b), *e)).collect()),
                Node::Sin(x) => Op::Sin(s(x)),
                Node::Cos(x) => Op::Cos(s(x)),
                Node::Sign(x) => Op::Sign(s(x)),
            })
            .collect();
        Tape {
            ops,
            roots: roots.iter().map(s).collect(),
        }
    }

    /// The roots' values, with `symbols[i]` the value of the symbol of index `i`
    /// (see [`super::Symbol::index`]). A symbol beyond the slice evaluates to NaN.
    pub fn eval(&self, symbols: &[f64]) -> Vec<f64> {
        let mut v = Vec::with_capacity(self.ops.len());
        for op in &self.ops {
            let x = match op {
                Op::Const(c) => *c,
                Op::Sym(i) => symbols.get(*i).copied().unwrap_or(f64::NAN),
                Op::Add(k, ts) => ts.iter().fold(*k, |acc, (t, c)| acc + c * v[*t as usize]),
                Op::Mul(fs) => fs
                    .iter()
                    .fold(1.0, |acc, (b, e)| acc * f64::powi(v[*b as usize], *e)),
                Op::Sin(x) => v[*x as usize].sin(),
                Op::Cos(x) => v[*x as usize].cos(),
                Op::Sign(x) => super::sign(v[*x as usize]),
            };
            v.push(x);
        }
        self.roots.iter().map(|r| v[*r as usize]).collect()
    }
}

impl Pool {
    /// The value of every node of the pool, indexed by id, with `symbols[i]` the value of the
    /// symbol of index `i` (a symbol beyond the slice is NaN): one pass in id order, the same
    /// arithmetic as a [`Tape`] of any roots (so the same values), and 8 bytes per node. For
    /// one evaluation of expressions that cover most of the pool (`dynsym eval`), cheaper than
    /// compiling a tape.
    pub fn values(&self, symbols: &[f64]) -> Vec<f64> {
        let constants: Vec<f64> = self.numbers.iter().map(|n| n.to_f64()).collect();
        let c = |k: &super::NumId| constants[k.0 as usize];
        let mut v: Vec<f64> = Vec::with_capacity(self.nodes.len());
        for node in &self.nodes {
            let x = match node {
                Node::Num(n) => c(n),
                Node::Pi => std::f64::consts::PI,
                Node::Sym(sym) => symbols.get(sym.index()).copied().unwrap_or(f64::NAN),
                Node::Add(k, ts) => ts
                    .iter()
                    .fold(c(k), |acc, (t, k)| acc + c(k) * v[t.index()]),
                Node::Mul(fs) => fs
                    .iter()
                    .fold(1.0, |acc, (b, e)| acc * f64::powi(v[b.index()], *e)),
                Node::Sin(x) => v[x.index()].sin(),
                Node::Cos(x) => v[x.index()].cos(),
                Node::Sign(x) => super::sign(v[x.index()]),
            };
            v.push(x);
        }
        v
    }
}
