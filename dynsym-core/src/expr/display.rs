//! A plain-text form of expressions: `2*a1*ac2*m2*cos(q2) + m2*ac2^2`.

use super::{ExprId, Node, Number, Pool};
use std::fmt;

/// Displays one expression of a pool (see [`Pool::display`]).
pub struct Display<'a> {
    pool: &'a Pool,
    id: ExprId,
}

impl Pool {
    /// A `Display` of an expression in plain text.
    pub fn display(&self, id: ExprId) -> Display<'_> {
        Display { pool: self, id }
    }

    /// The plain-text form of an expression.
    pub fn to_text(&self, id: ExprId) -> String {
        self.display(id).to_string()
    }
}

impl fmt::Display for Display<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write_expr(self.pool, self.id, f)
    }
}

fn write_expr(pool: &Pool, id: ExprId, f: &mut fmt::Formatter<'_>) -> fmt::Result {
    match pool.node(id) {
        Node::Num(n) => write!(f, "{}", pool.number(*n)),
        Node::Sym(s) => f.write_str(pool.symbol_name(*s)),
        Node::Pi => f.write_str("pi"),
        Node::Sin(x) => {
            f.write_str("sin(")?;
            write_expr(pool, *x, f)?;
            f.write_str(")")
        }
        Node::Cos(x) => {
            f.write_str("cos(")?;
            write_expr(pool, *x, f)?;
            f.write_str(")")
        }
        Node::Sign(x) => {
            f.write_str("sgn(")?;
            write_expr(pool, *x, f)?;
            f.write_str(")")
        }
        Node::Mul(fs) => {
            for (i, &(b, e)) in fs.iter().enumerate() {
                if i > 0 {
                    f.write_str("*")?;
                }
                write_factor(pool, b, f)?;
                if e != 1 {
                    write!(f, "^{e}")?;
                }
            }
            Ok(())
        }
        Node::Add(k, ts) => {
            for (i, &(t, c)) in ts.iter().enumerate() {
                write_term(pool, t, pool.number(c), i == 0, f)?;
            }
            let k = pool.number(*k);
            if !k.is_zero() {
                write_sign(k, false, f)?;
                write!(f, "{}", abs(k))?;
            }
            Ok(())
        }
    }
}

fn abs(n: Number) -> Number {
    if n.is_negative() { -n } else { n }
}

fn write_sign(c: Number, first: bool, f: &mut fmt::Formatter<'_>) -> fmt::Result {
    match (first, c.is_negative()) {
        (true, true) => f.write_str("-"),
        (true, false) => Ok(()),
        (false, true) => f.write_str(" - "),
        (false, false) => f.write_str(" + "),
    }
}

fn write_term(
    pool: &Pool,
    t: ExprId,
    c: Number,
    first: bool,
    f: &mut fmt::Formatter<'_>,
) -> fmt::Result {
    write_sign(c, first, f)?;
    let a = abs(c);
    if !a.is_one() {
        write!(f, "{a}*")?;
    }
    write_factor(pool, t, f)
}

fn write_factor(pool: &Pool, id: ExprId, f: &mut fmt::Formatter<'_>) -> fmt::Result {
    match pool.node(id) {
        Node::Add(..) => {
            f.write_str("(")?;
            write_expr(pool, id, f)?;
            f.write_str(")")
        }
        Node::Num(n) if pool.number(*n).is_negative() => write!(f, "({})", pool.number(*n)),
        _ => write_expr(pool, id, f),
    }
}
