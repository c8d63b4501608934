//! Trigonometric simplification of expanded sums.
//!
//! With `M` a monomial, `s = sin u` and `c = cos u`, three pair rules each replace two terms by
//! one, so repeated application terminates:
//!
//! - `a·M·s² + a·M·c² → a·M`
//! - `a·M·s² − a·M → −a·M·c²`
//! - `a·M·c² − a·M → −a·M·s²`
//!
//! Coefficients must be equal (exactly for rationals, within [`super::FLOAT_MATCH_TOLERANCE`] for
//! floats). Together with angle sums built by composing rotations about parallel axes, this is
//! what turns the lecture's RR arm into `MATH.md`'s closed forms.

use super::{ExprId, LinComb, Node, Number, Pool};
use rustc_hash::FxHashMap;

impl Pool {
    /// Applies the pair rules to an expanded sum until none applies. Memoised.
    pub fn simplify_trig(&mut self, id: ExprId) -> ExprId {
        if let Some(&r) = self.trig_memo.get(&id) {
            return r;
        }
        let terms = self.terms(id);
        if terms.len() < 2 {
            return id;
        }
        let mut map: FxHashMap<ExprId, Number> = terms.iter().copied().collect();
        let mut changed_any = false;
        loop {
            if !self.spend(map.len() as u64) {
                // Over the budget (see `Pool::with_budget`): stop, leaving the sum as it is.
                return id;
            }
            let mut changed = false;
            let mut monos: Vec<ExprId> = map.keys().copied().collect();
            monos.sort_unstable();
            for m in monos {
                let Some(&a) = map.get(&m) else { continue };
                if self.apply_pair_rule(m, a, &mut map) {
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
            let mut entries: Vec<(ExprId, Number)> = map.into_iter().collect();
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

    /// Tries the pair rules on the term `a·m`; applies the first that fits.
    fn apply_pair_rule(
        &mut self,
        m: ExprId,
        a: Number,
        map: &mut FxHashMap<ExprId, Number>,
    ) -> bool {
        let (_, factors) = self.factors_of(m);
        for (pos, &(base, power)) in factors.iter().enumerate() {
            if power < 2 {
                continue;
            }
            let (arg, is_sin) = match self.node(base) {
                Node::Sin(u) => (*u, true),
                Node::Cos(u) => (*u, false),
                _ => continue,
            };
            let other = self.intern(if is_sin {
                Node::Cos(arg)
            } else {
                Node::Sin(arg)
            });
            let mut rest = factors.clone();
            rest[pos].1 -= 2;
            let rest_mono = self.make_monomial(rest.clone());
            let swapped = Self::merge_factors(&rest, &[(other, 2)]);
            let swapped_mono = self.make_monomial(swapped);
            let take = |map: &mut FxHashMap<ExprId, Number>, k: ExprId, c: Number| {
                let entry = map.entry(k).or_insert(Number::ZERO);
                *entry = *entry + c;
                if entry.is_zero() {
                    map.remove(&k);
                }
            };
            // a·M·s² + a·M·c² → a·M (only from the sine side, so each pair is seen once).
            if is_sin
                && let Some(&b) = map.get(&swapped_mono)
                && a.matches(b)
            {
                map.remove(&m);
                map.remove(&swapped_mono);
                take(map, rest_mono, a);
                return true;
            }
            // a·M·x² − a·M → −a·M·y².
            if let Some(&b) = map.get(&rest_mono)
                && a.matches(-b)
            {
                map.remove(&m);
                map.remove(&rest_mono);
                take(map, swapped_mono, -a);
                return true;
            }
        }
        false
    }
}
