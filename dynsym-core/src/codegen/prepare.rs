//! What depends on the parameters alone, computed once per parameter set.
//!
//! In symbolic mode a generated function reads the fields of `Params`, and many of its
//! subexpressions depend on them only: products such as `m2·ac2` inside `m2·ac2·cos q2`, sums
//! such as `Izz1 + Izz2 + m2·ac2²`, sines of symbolic angles. [`Hoisted`] finds, over every
//! function of a module, the largest such pieces that a function's arithmetic reads — whole
//! nodes, and the parameter-only part of a product or a sum whose other factors or terms vary —
//! as new nodes of the pool, the *slots*. The emitted `Params` holds their values, computed when
//! the parameters are set; the functions read them (`Var::Prepared`) instead of recomputing
//! them on every call. In numeric mode there are no parameters and nothing is hoisted.

use crate::expr::{ExprId, Node, Number, Pool, Symbol};
use rustc_hash::{FxHashMap, FxHashSet};

/// The factors of a product.
type Monomial = Vec<(ExprId, i32)>;

/// How a function computes a node whose parameter-only part is a slot.
#[derive(Clone, Debug)]
pub(crate) enum Split {
    /// `slot · Π rest`.
    Mul(usize, Vec<(ExprId, i32)>),
    /// `slot + Σ c · rest`, or without a slot `constant + Σ c · rest`.
    Add(Option<usize>, Number, Vec<(ExprId, Number)>),
}

/// The parameter-only pieces of a module's functions.
#[derive(Clone, Debug, Default)]
pub struct Hoisted {
    /// The slots' expressions, in slot order (each a node of the pool, of parameters only).
    pub slots: Vec<ExprId>,
    /// Nodes a function reads whole from a slot.
    pub(crate) whole: FxHashMap<ExprId, usize>,
    /// Nodes a function computes from a slot and its varying part.
    pub(crate) split: FxHashMap<ExprId, Split>,
    /// Products built for grouped terms (newer than the sums that read them), by the smallest
    /// id of those sums: scheduled just before it.
    anchor: FxHashMap<ExprId, ExprId>,
}

impl Hoisted {
    /// Nothing hoisted (numeric mode).
    pub fn none() -> Hoisted {
        Hoisted::default()
    }

    /// The slots of the functions whose results are `roots`, where `inputs` are the symbols of
    /// the argument arrays (everything else that is a symbol is a parameter).
    pub fn new(pool: &mut Pool, roots: &[ExprId], inputs: &FxHashSet<Symbol>) -> Hoisted {
        let order = pool.reachable(roots);
        // Whether a node depends on an input: children come first in id order.
        let mut varying: FxHashMap<ExprId, bool> = FxHashMap::default();
        for &id in &order {
            let v = match pool.node(id) {
                Node::Sym(s) => inputs.contains(s),
                Node::Num(_) | Node::Pi => false,
                node => pool.children(node).iter().any(|c| varying[c]),
            };
            varying.insert(id, v);
        }
        // Worth a slot: a parameter-only node that is not a lone parameter or a constant.
        let worth = |pool: &Pool, id: ExprId| {
            !matches!(pool.node(id), Node::Sym(_) | Node::Num(_) | Node::Pi)
        };
        let mut h = Hoisted::default();
        let mut slot_of: FxHashMap<ExprId, usize> = FxHashMap::default();
        let mut slot = |h: &mut Hoisted, id: ExprId| -> usize {
            *slot_of.entry(id).or_insert_with(|| {
                h.slots.push(id);
                h.slots.len() - 1
            })
        };
        for &id in &order {
            if !varying[&id] {
                continue;
            }
            let node = pool.node(id).clone();
            let children: Vec<ExprId> = match &node {
                Node::Mul(fs) => {
                    let (fixed, rest): (Vec<_>, Vec<_>) =
                        fs.iter().copied().partition(|(b, _)| !varying[b]);
                    // A lone parameter to the first power is as cheap to read from `Params`.
                    let lone = fixed.len() == 1 && fixed[0].1 == 1 && !worth(pool, fixed[0].0);
                    if fixed.is_empty() || lone {
                        fs.iter().map(|f| f.0).collect()
                    } else {
                        let parts: Vec<ExprId> =
                            fixed.iter().map(|(b, e)| pool.pow(*b, *e)).collect();
                        let g = pool.mul_all(&parts);
                        let k = slot(&mut h, g);
                        let kids = rest.iter().map(|f| f.0).collect();
                        h.split.insert(id, Split::Mul(k, rest));
                        kids
                    }
                }
                Node::Add(k0, ts) => {
                    let k0 = &pool.number(*k0);
                    let ts = pool.sum_terms(ts);
                    let (fixed, mut rest): (Vec<_>, Vec<_>) =
                        ts.iter().copied().partition(|(t, _)| !varying[t]);
                    // Terms `c·P·V` with the same varying part `V` and parameter-only `P` are
                    // one `(Σ c·P)·V`, its sum a slot (as numeric mode folds `c₁·V + c₂·V`).
                    let mut groups: FxHashMap<Monomial, Vec<(ExprId, Number)>> =
                        FxHashMap::default();
                    let mut keys = Vec::new();
                    let mut plain = Vec::new();
                    for (t, c) in rest {
                        let key: Option<Vec<(ExprId, i32)>> = match pool.node(t) {
                            Node::Mul(fs) if fs.iter().any(|(b, _)| !varying[b]) => {
                                Some(fs.iter().copied().filter(|(b, _)| varying[b]).collect())
                            }
                            _ => None,
                        };
                        match key {
                            Some(key) => {
                                let g = groups.entry(key.clone()).or_default();
                                if g.is_empty() {
                                    keys.push(key);
                                }
                                g.push((t, c));
                            }
                            None => plain.push((t, c)),
                        }
                    }
                    rest = plain;
                    let mut grouped = false;
                    for key in keys {
                        let members = &groups[&key];
                        if members.len() == 1 {
                            rest.push(members[0]);
                            continue;
                        }
                        grouped = true;
                        let mut parts = Vec::new();
                        for (t, c) in members {
                            let Node::Mul(fs) = pool.node(*t).clone() else {
                                unreachable!("grouped terms are products")
                            };
                            let fixed: Vec<ExprId> = fs
                                .iter()
                                .filter(|(b, _)| !varying[b])
                                .map(|(b, e)| pool.pow(*b, *e))
                                .collect();
                            let p = pool.mul_all(&fixed);
                            parts.push(pool.scale(p, *c));
                        }
                        let sum = pool.add_all(&parts);
                        let k = slot(&mut h, sum);
                        let v: Vec<ExprId> = key.iter().map(|(b, e)| pool.pow(*b, *e)).collect();
                        let v = pool.mul_all(&v);
                        let w = pool.mul(sum, v);
                        h.split.insert(w, Split::Mul(k, key.clone()));
                        let a = h.anchor.entry(w).or_insert(id);
                        *a = (*a).min(id);
                        rest.push((w, Number::int(1)));
                    }
                    let lone = k0.is_zero()
                        && fixed.len() == 1
                        && fixed[0].1.is_one()
                        && !worth(pool, fixed[0].0);
                    let mut parts: Vec<ExprId> =
                        fixed.iter().map(|(t, c)| pool.scale(*t, *c)).collect();
                    parts.push(pool.num(*k0));
                    let g = pool.add_all(&parts);
                    if fixed.is_empty() || lone || !worth(pool, g) {
                        if grouped {
                            // The constant and a lone parameter stay terms of the sum.
                            rest.extend(fixed.iter().copied());
                            h.split.insert(id, Split::Add(None, *k0, rest));
                        }
                        ts.iter().map(|t| t.0).collect()
                    } else {
                        let kids = rest.iter().map(|t| t.0).collect();
                        let k = slot(&mut h, g);
                        h.split
                            .insert(id, Split::Add(Some(k), Number::int(0), rest));
                        kids
                    }
                }
                other => pool.children(other),
            };
            for c in children {
                // (Products built here for grouped terms are not in `varying`: skipped.)
                if varying.get(&c) == Some(&false) && worth(pool, c) {
                    let k = slot(&mut h, c);
                    h.whole.insert(c, k);
                }
            }
        }
        for &r in roots {
            if !varying[&r] && worth(pool, r) {
                let k = slot(&mut h, r);
                h.whole.insert(r, k);
            }
        }
        h
    }

    /// Whether nothing is hoisted.
    pub fn is_empty(&self) -> bool {
        self.slots.is_empty()
    }

    /// How a function computes node `id` from a slot, if it does.
    pub(crate) fn split(&self, id: ExprId) -> Option<&Split> {
        self.split.get(&id)
    }

    /// The nodes a function computes itself for these results: from the roots down, stopping
    /// at whole slots and, below a split node, following only its varying part; in id order.
    pub(crate) fn reachable(&self, pool: &Pool, roots: &[ExprId]) -> Vec<ExprId> {
        let mut seen: FxHashSet<ExprId> = FxHashSet::default();
        let mut stack: Vec<ExprId> = roots.to_vec();
        while let Some(id) = stack.pop() {
            if !seen.insert(id) || self.whole.contains_key(&id) {
                continue;
            }
            match self.split.get(&id) {
                Some(Split::Mul(_, rest)) => stack.extend(rest.iter().map(|f| f.0)),
                Some(Split::Add(_, _, rest)) => stack.extend(rest.iter().map(|t| t.0)),
                None => stack.extend(pool.children(pool.node(id))),
            }
        }
        let mut out: Vec<ExprId> = seen
            .into_iter()
            .filter(|id| !self.whole.contains_key(id))
            .collect();
        // Id order (children first), a grouped product just before the first sum reading it
        // (its factors are older than that sum).
        out.sort_unstable_by_key(|id| match self.anchor.get(id) {
            Some(a) => (*a, 0, *id),
            None => (*id, 1, *id),
        });
        out
    }
}
