//! Symbolic differentiation, memoised per (expression, symbol).

use super::{ExprId, LinComb, Node, Number, Pool, Symbol};

impl Pool {
    /// `∂x/∂s`. The result is canonical but not expanded; expanded input gives expanded output
    /// whenever every trigonometric argument is linear in `s` (as joint angles are). Under a
    /// [`super::Budget`], each node visited counts as one unit of work (its memo entry).
    pub fn diff(&mut self, x: ExprId, s: Symbol) -> ExprId {
        if let Some(&d) = self.diff_memo.get(&(x, s)) {
            return d;
        }
        self.spend(1);
        let d = match self.node(x).clone() {
            // sgn is constant but at 0, where its derivative is taken as 0 too.
            Node::Num(_) | Node::Pi | Node::Sign(_) => self.zero(),
            Node::Sym(t) => {
                if t == s {
                    self.one()
                } else {
                    self.zero()
                }
            }
            Node::Add(_, ts) => {
                let mut acc = LinComb::new();
                for (t, c) in ts.iter() {
                    let dt = self.diff(*t, s);
                    self.accumulate(&mut acc, dt, self.number(*c));
                }
                self.finish(acc)
            }
            Node::Mul(fs) => {
                let mut acc = LinComb::new();
                for (i, &(base, power)) in fs.iter().enumerate() {
                    let db = self.diff(base, s);
                    if self.is_zero(db) {
                        continue;
                    }
                    let mut rest = fs.to_vec();
                    rest[i].1 = super::exponent_sum(power, -1);
                    let rest = self.make_monomial(rest);
                    let p = self.int(power as i64);
                    let term = self.mul_all(&[p, rest, db]);
                    self.accumulate(&mut acc, term, Number::ONE);
                }
                self.finish(acc)
            }
            Node::Sin(u) => {
                let du = self.diff(u, s);
                if self.is_zero(du) {
                    self.zero()
                } else {
                    let c = self.cos(u);
                    self.mul(c, du)
                }
            }
            Node::Cos(u) => {
                let du = self.diff(u, s);
                if self.is_zero(du) {
                    self.zero()
                } else {
                    let sn = self.sin(u);
                    let m = self.mul(sn, du);
                    self.neg(m)
                }
            }
        };
        self.diff_memo.insert((x, s), d);
        d
    }
}
