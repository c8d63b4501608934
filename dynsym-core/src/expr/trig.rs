//! Trigonometric simplification of expanded sums.
//!
//! With `M` a monomial, `s = sin u` and `c = cos u`, three pair rules each replace two terms by
//! one:
//!
//! - `a·M·s² + a·M·c² → a·M`
//! - `a·M·s² − a·M → −a·M·c²`
//! - `a·M·c² − a·M → −a·M·s²`
//!
//! and so do the angle-sum rules, for two different angles `A` and `B`:
//!
//! - `a·M·cos A·cos B ∓ a·M·sin A·sin B → a·M·cos(A ± B)`
//! - `a·M·sin A·cos B ± a·M·cos A·sin B → a·M·sin(A ± B)`
//!
//! so repeated application terminates. Coefficients must be equal (exactly for rationals, within
//! [`super::FLOAT_MATCH_TOLERANCE`] for floats). Together with angle sums built by composing
//! rotations about parallel axes, this is what turns the lecture's RR arm into `MATH.md`'s closed
//! forms; the angle-sum rules fold what a product of such rotations multiplied out
//! (`cos q2 cos q3 − sin q2 sin q3 → cos(q2 + q3)`), which would otherwise double a planar
//! chain's sums with every link.
//!
//! A partner term is found without building it: a monomial's key is the wrapping sum of
//! `power · h(base)` over its factors (`h` a fixed mix of the base's id), so the key of a partner
//! is the term's key with a few factors swapped, and only a key that is present is checked
//! factor by factor.

use super::{ExprId, LinComb, Node, Number, Pool};
use rustc_hash::FxHashMap;

/// The key of one factor's base (splitmix64 of its id).
fn base_key(b: ExprId) -> u64 {
    let mut z = (b.0 as u64).wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// `power · key(base)`, wrapping.
fn factor_key(b: ExprId, power: i32) -> u64 {
    base_key(b).wrapping_mul(i64::from(power) as u64)
}

fn monomial_key(factors: &[(ExprId, i32)]) -> u64 {
    factors
        .iter()
        .fold(0u64, |k, &(b, e)| k.wrapping_add(factor_key(b, e)))
}

/// The terms of a sum being simplified, with the monomials indexed by key.
struct Terms {
    coef: FxHashMap<ExprId, Number>,
    by_key: FxHashMap<u64, ExprId>,
}

impl Terms {
    fn remove(&mut self, m: ExprId, key: u64) {
        self.coef.remove(&m);
        if self.by_key.get(&key) == Some(&m) {
            self.by_key.remove(&key);
        }
    }

    /// Adds `c·m` (`key` is `m`'s key).
    fn add(&mut self, m: ExprId, key: u64, c: Number) {
        let entry = self.coef.entry(m).or_insert(Number::ZERO);
        *entry = *entry + c;
        if entry.is_zero() {
            self.remove(m, key);
        } else {
            self.by_key.insert(key, m);
        }
    }
}

/// One sine or cosine factor of a term.
#[derive(Clone, Copy)]
struct TrigFactor {
    pos: usize,
    base: ExprId,
    power: i32,
    arg: ExprId,
    is_sin: bool,
    /// The other function of the same argument, if the pool holds it.
    other: Option<ExprId>,
}

impl Pool {
    /// Applies the pair rules to an expanded sum until none applies. Memoised.
    pub(crate) fn simplify_trig(&mut self, id: ExprId) -> ExprId {
        if let Some(&r) = self.trig_memo.get(&id) {
            return r;
        }
        let terms = self.terms(id);
        if terms.len() < 2 {
            return id;
        }
        let mut sum = Terms {
            coef: terms.iter().copied().collect(),
            by_key: FxHashMap::default(),
        };
        for &(m, _) in &terms {
            let (_, fs) = self.factors_of(m);
            sum.by_key.insert(monomial_key(&fs), m);
        }
        let mut changed_any = false;
        loop {
            if !self.spend(sum.coef.len() as u64) {
                // Over the budget (see `Pool::with_budget`): stop, leaving the sum as it is.
                return id;
            }
            let mut changed = false;
            let mut monos: Vec<ExprId> = sum.coef.keys().copied().collect();
            monos.sort_unstable();
            for m in monos {
                let Some(&a) = sum.coef.get(&m) else { continue };
                if self.apply_pair_rule(m, a, &mut sum) {
                    changed = true;
                }
            }
            if !changed {
                break;
            }
            changed_any = true;
        }
        let result = if changed_any {
            let mut acc = LinComb::new();
            let mut entries: Vec<(ExprId, Number)> = sum.coef.into_iter().collect();
            entries.sort_unstable_by_key(|e| e.0);
            for (m, c) in entries {
                self.accumulate(&mut acc, m, c);
            }
            self.finish(acc)
        } else {
            id
        };
        self.trig_memo.insert(id, result);
        self.trig_memo.insert(result, result);
        result
    }

    /// The term of `sum` whose monomial has exactly `factors` (key `key`), with its coefficient.
    fn partner(
        &self,
        sum: &Terms,
        key: u64,
        factors: &[(ExprId, i32)],
    ) -> Option<(ExprId, Number)> {
        let &p = sum.by_key.get(&key)?;
        let &b = sum.coef.get(&p)?;
        let (_, fp) = self.factors_of(p);
        (fp == factors).then_some((p, b))
    }

    /// `c · mono(rest · f)` added to `sum`, for `f` an expression `k · Π factors`.
    fn add_product(&mut self, sum: &mut Terms, rest: &[(ExprId, i32)], f: ExprId, c: Number) {
        let (k, fs) = self.factors_of(f);
        let c = c * k;
        if c.is_zero() {
            return;
        }
        let merged = Self::merge_factors(rest, &fs);
        let key = monomial_key(&merged);
        let mono = self.make_monomial(merged);
        sum.add(mono, key, c);
    }

    /// Tries the pair rules on the term `a·m`; applies the first that fits.
    fn apply_pair_rule(&mut self, m: ExprId, a: Number, sum: &mut Terms) -> bool {
        let (_, factors) = self.factors_of(m);
        let key = monomial_key(&factors);
        let trig: Vec<TrigFactor> = factors
            .iter()
            .enumerate()
            .filter_map(|(pos, &(base, power))| {
                let (arg, is_sin) = match self.node(base) {
                    Node::Sin(u) => (*u, true),
                    Node::Cos(u) => (*u, false),
                    _ => return None,
                };
                if power <= 0 {
                    return None;
                }
                let other = self.find(&if is_sin {
                    Node::Cos(arg)
                } else {
                    Node::Sin(arg)
                });
                Some(TrigFactor {
                    pos,
                    base,
                    power,
                    arg,
                    is_sin,
                    other,
                })
            })
            .collect();
        for t in trig.iter().filter(|t| t.power >= 2) {
            let mut rest = factors.clone();
            rest[t.pos].1 -= 2;
            let rest: Vec<(ExprId, i32)> = rest.into_iter().filter(|f| f.1 != 0).collect();
            let rest_key = key.wrapping_sub(factor_key(t.base, 2));
            // a·M·s² + a·M·c² → a·M (only from the sine side, so each pair is seen once).
            if t.is_sin
                && let Some(other) = t.other
            {
                let swapped = Self::merge_factors(&rest, &[(other, 2)]);
                let swapped_key = rest_key.wrapping_add(factor_key(other, 2));
                if let Some((p, b)) = self.partner(sum, swapped_key, &swapped)
                    && a.matches(b)
                {
                    sum.remove(m, key);
                    sum.remove(p, swapped_key);
                    let rest_mono = self.make_monomial(rest);
                    sum.add(rest_mono, rest_key, a);
                    return true;
                }
            }
            // a·M·x² − a·M → −a·M·y².
            if let Some((p, b)) = self.partner(sum, rest_key, &rest)
                && a.matches(-b)
            {
                sum.remove(m, key);
                sum.remove(p, rest_key);
                let y = if t.is_sin {
                    self.cos(t.arg)
                } else {
                    self.sin(t.arg)
                };
                let y2 = self.pow(y, 2);
                self.add_product(sum, &rest, y2, -a);
                return true;
            }
        }
        self.apply_angle_sum_rule(m, a, key, &factors, &trig, sum)
    }

    /// The angle-sum rules on the term `a·m = a·M·f(A)·cos B` (`A ≠ B`), from the
    /// `cos A cos B` and `sin A cos B` sides (each pair is met from one of them at least).
    fn apply_angle_sum_rule(
        &mut self,
        m: ExprId,
        a: Number,
        key: u64,
        factors: &[(ExprId, i32)],
        trig: &[TrigFactor],
        sum: &mut Terms,
    ) -> bool {
        for fa in trig {
            for fb in trig {
                // The second factor is a cosine; the first a sine, or a cosine earlier in the
                // monomial (each cos·cos pair once).
                if fa.pos == fb.pos
                    || fa.arg == fb.arg
                    || fb.is_sin
                    || (!fa.is_sin && fa.pos > fb.pos)
                {
                    continue;
                }
                // The partner: sA·sB for cA·cB, cA·sB for sA·cB.
                let (Some(oa), Some(ob)) = (fa.other, fb.other) else {
                    continue;
                };
                let partner_key = key
                    .wrapping_sub(base_key(fa.base))
                    .wrapping_sub(base_key(fb.base))
                    .wrapping_add(base_key(oa))
                    .wrapping_add(base_key(ob));
                if !sum.by_key.contains_key(&partner_key) {
                    continue;
                }
                let mut rest = factors.to_vec();
                rest[fa.pos].1 -= 1;
                rest[fb.pos].1 -= 1;
                let rest: Vec<(ExprId, i32)> = rest.into_iter().filter(|f| f.1 != 0).collect();
                let mut pair = [(oa, 1), (ob, 1)];
                pair.sort_unstable_by_key(|f| f.0);
                let expected = Self::merge_factors(&rest, &pair);
                let Some((p, b)) = self.partner(sum, partner_key, &expected) else {
                    continue;
                };
                // cA·cB − sA·sB = cos(A + B), cA·cB + sA·sB = cos(A − B),
                // sA·cB + cA·sB = sin(A + B), sA·cB − cA·sB = sin(A − B).
                let plus = if a.matches(b) {
                    fa.is_sin
                } else if a.matches(-b) {
                    !fa.is_sin
                } else {
                    continue;
                };
                let angle = if plus {
                    self.add(fa.arg, fb.arg)
                } else {
                    self.sub(fa.arg, fb.arg)
                };
                let f = if fa.is_sin {
                    self.sin(angle)
                } else {
                    self.cos(angle)
                };
                sum.remove(m, key);
                sum.remove(p, partner_key);
                self.add_product(sum, &rest, f, a);
                return true;
            }
        }
        false
    }
}
