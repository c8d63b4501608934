//! Printing a grouped [`Sum`] as TeX or as plain text, broken into lines at `+` and `−`.

use super::group::{Class, Context, Factor, Item, Sum, Term};
use super::names;
use crate::expr::{ExprId, Node, Number};
use std::collections::BTreeSet;

/// A trigonometric abbreviation in use: (joint indices, 0 for cos / 1 for sin).
pub(crate) type Abbrev = (Vec<usize>, u8);

/// A piece of a printed line; a line may break before a piece that starts a term.
#[derive(Clone, Debug)]
pub(crate) struct Chunk {
    pub(crate) text: String,
    pub(crate) breakable: bool,
}

/// Prints sums of one context in one style, collecting the abbreviations it uses.
pub(crate) struct Writer<'a> {
    pub(crate) ctx: &'a Context<'a>,
    /// TeX (or plain text).
    pub(crate) tex: bool,
    /// Significant digits of rounded (floating-point or numeric-mode) coefficients.
    pub(crate) digits: usize,
    /// Print exact rationals as rounded decimals too (numeric-parameter robots).
    pub(crate) decimals: bool,
    /// Write `c_1`, `s_2`, `c_{12}` for sines and cosines of joint angles and their sums.
    pub(crate) abbreviate: bool,
    /// The abbreviations printed so far.
    pub(crate) used: BTreeSet<(usize, Abbrev)>,
}

impl Writer<'_> {
    /// A sum as pieces, a break allowed before each of its terms but the first (at any depth).
    pub(crate) fn chunks(&mut self, s: &Sum) -> Vec<Chunk> {
        let mut out = vec![Chunk {
            text: String::new(),
            breakable: false,
        }];
        self.sum(s, &mut out, true);
        out
    }

    /// A sum on one line.
    pub(crate) fn inline(&mut self, s: &Sum) -> String {
        let mut out = vec![Chunk {
            text: String::new(),
            breakable: false,
        }];
        self.sum(s, &mut out, false);
        out.into_iter().map(|c| c.text).collect()
    }

    fn push(out: &mut [Chunk], s: &str) {
        out.last_mut().expect("never empty").text.push_str(s);
    }

    fn sum(&mut self, s: &Sum, out: &mut Vec<Chunk>, breaks: bool) {
        if s.terms.is_empty() {
            Self::push(out, "0");
            return;
        }
        for (i, t) in s.terms.iter().enumerate() {
            let negative = t.coef.is_negative();
            if i == 0 {
                if negative {
                    Self::push(out, "-");
                }
            } else {
                if breaks {
                    out.push(Chunk {
                        text: String::new(),
                        breakable: true,
                    });
                }
                Self::push(out, if negative { " - " } else { " + " });
            }
            self.term(t, out, breaks);
        }
    }

    fn term(&mut self, t: &Term, out: &mut Vec<Chunk>, breaks: bool) {
        let abs = if t.coef.is_negative() {
            -t.coef
        } else {
            t.coef
        };
        let sep = if self.tex { " " } else { "*" };
        let mut first = true;
        if !abs.is_one() || t.items.is_empty() {
            let n = self.number(abs);
            Self::push(out, &n);
            first = false;
        }
        for item in &t.items {
            if !first {
                Self::push(out, sep);
            }
            first = false;
            match item {
                Item::Power(f, e) => {
                    let text = self.power(f, *e);
                    Self::push(out, &text);
                }
                Item::Group(s) => {
                    Self::push(out, "(");
                    self.sum(s, out, breaks);
                    Self::push(out, ")");
                }
            }
        }
    }

    /// A non-negative number.
    pub(crate) fn number(&self, n: Number) -> String {
        match n {
            Number::Rat(k, 1) if k.abs() < 1_000_000 || !self.decimals => k.to_string(),
            Number::Rat(k, d) if !self.decimals => {
                if self.tex {
                    format!(r"\frac{{{k}}}{{{d}}}")
                } else {
                    format!("{k}/{d}")
                }
            }
            _ => round(n.to_f64(), self.digits, self.tex),
        }
    }

    fn exponent(&self, e: i32) -> String {
        match (e, self.tex) {
            (1, _) => String::new(),
            (0..=9, true) => format!("^{e}"),
            (_, true) => format!("^{{{e}}}"),
            (_, false) if e < 0 => format!("^({e})"),
            (_, false) => format!("^{e}"),
        }
    }

    fn power(&mut self, f: &Factor, e: i32) -> String {
        if let Factor::Expr(id) = f
            && let Node::Sin(x) | Node::Cos(x) = self.ctx.pool.node(*id)
            && self.ctx.class(f) == Class::Trig
        {
            let sine = matches!(self.ctx.pool.node(*id), Node::Sin(_));
            if let Some(ix) = self.ctx.angle_indices(*x).filter(|_| self.abbreviate) {
                let name = names::trig(sine, &ix, self.tex);
                self.used.insert((ix.len(), (ix, u8::from(sine))));
                return format!("{name}{}", self.exponent(e));
            }
            let angle = self.angle(*x);
            let func = if sine { "sin" } else { "cos" };
            return if self.tex {
                format!(r"\{func}{}{angle}", self.exponent(e))
            } else {
                format!("{func}({angle}){}", self.exponent(e))
            };
        }
        let base = self.factor(f);
        let wrap = matches!(f, Factor::Expr(id) if matches!(self.ctx.pool.node(*id), Node::Add(..) | Node::Mul(_) | Node::Sin(_) | Node::Cos(_)))
            && e != 1;
        if wrap {
            format!("({base}){}", self.exponent(e))
        } else {
            format!("{base}{}", self.exponent(e))
        }
    }

    /// A trigonometric argument: `q_1` alone, `(q_1 - q_2)` bracketed (TeX); bare in text.
    fn angle(&mut self, x: ExprId) -> String {
        let terms = self.ctx.pool.terms(x);
        let flat = self.ctx.flat(self.ctx.monos(&terms));
        let text = self.inline(&flat);
        let simple =
            flat.terms.len() == 1 && flat.terms[0].coef.is_one() && flat.terms[0].items.len() == 1;
        if self.tex && !simple {
            format!("({text})")
        } else if self.tex {
            format!(" {text}")
        } else {
            text
        }
    }

    fn factor(&mut self, f: &Factor) -> String {
        let t = self.tex;
        match f {
            Factor::Expr(id) => match self.ctx.pool.node(*id) {
                Node::Sym(s) => match self.ctx.joint(*s) {
                    Some((order, i)) => names::joint(order, i, t),
                    None => {
                        let name = self.ctx.pool.symbol_name(*s);
                        if t {
                            names::parameter(name)
                        } else {
                            name.to_owned()
                        }
                    }
                },
                Node::Pi => (if t { r"\pi" } else { "pi" }).to_owned(),
                Node::Num(n) => {
                    let n = &self.ctx.pool.number(*n);
                    let s = self.number(if n.is_negative() { -*n } else { *n });
                    if n.is_negative() {
                        format!("(-{s})")
                    } else {
                        s
                    }
                }
                Node::Sin(x) | Node::Cos(x) => {
                    let sine = matches!(self.ctx.pool.node(*id), Node::Sin(_));
                    let angle = self.angle(*x);
                    let func = if sine { "sin" } else { "cos" };
                    if t {
                        format!(r"\{func}{angle}")
                    } else {
                        format!("{func}({angle})")
                    }
                }
                Node::Sign(x) => {
                    let terms = self.ctx.pool.terms(*x);
                    let flat = self.ctx.flat(self.ctx.monos(&terms));
                    let text = self.inline(&flat);
                    if t {
                        format!(r"\operatorname{{sgn}}({text})")
                    } else {
                        format!("sgn({text})")
                    }
                }
                Node::Add(..) | Node::Mul(_) => {
                    let terms = self.ctx.pool.terms(*id);
                    let flat = self.ctx.flat(self.ctx.monos(&terms));
                    let text = self.inline(&flat);
                    if matches!(self.ctx.pool.node(*id), Node::Add(..)) {
                        format!("({text})")
                    } else {
                        text
                    }
                }
            },
            Factor::Qd(j) => names::joint(1, *j, t),
            Factor::Qdd(j) => names::joint(2, *j, t),
            Factor::D(i, j) => names::indexed("d", &[*i, *j], t),
            Factor::C(i, j, k) => names::indexed("c", &[*i, *j, *k], t),
            Factor::G(i) => names::indexed("g", &[*i], t),
        }
    }

    /// The key of the abbreviations used: `c_{12} = \cos(q_1 + q_2)`, one piece each.
    pub(crate) fn key(&self) -> Vec<String> {
        self.used
            .iter()
            .map(|(_, (ix, sine))| {
                let name = names::trig(*sine == 1, ix, self.tex);
                let qs: Vec<String> = ix.iter().map(|&i| names::joint(0, i, self.tex)).collect();
                let func = if *sine == 1 { "sin" } else { "cos" };
                match (self.tex, qs.len()) {
                    (true, 1) => format!(r"{name} = \{func} {}", qs[0]),
                    (true, _) => format!(r"{name} = \{func}({})", qs.join(" + ")),
                    (false, _) => format!("{name} = {func}({})", qs.join(" + ")),
                }
            })
            .collect()
    }
}

/// `x` to `digits` significant digits: `2.79`, `0.0279`, `12340`; in TeX, magnitudes below
/// 10⁻³ or from 10⁶ up as `1.169 \cdot 10^{-4}`. Text never uses an exponent.
pub(crate) fn round(x: f64, digits: usize, tex: bool) -> String {
    let digits = digits.max(1);
    if x == 0.0 {
        return "0".to_owned();
    }
    if !x.is_finite() {
        // `latex` and `text` refuse non-finite coefficients before printing; a tool that
        // prints one sum (`sum_to_string`) sees Rust's form.
        return format!("{x}");
    }
    let sci = format!("{:.*e}", digits - 1, x.abs());
    let Some((mantissa, exp)) = sci.split_once('e') else {
        return format!("{x}");
    };
    let Ok(exp) = exp.parse::<i32>() else {
        return format!("{x}");
    };
    let mut ds: String = mantissa.chars().filter(|c| c.is_ascii_digit()).collect();
    while ds.len() > 1 && ds.ends_with('0') {
        ds.pop();
    }
    let sign = if x < 0.0 { "-" } else { "" };
    if tex && !(-3..6).contains(&exp) {
        let m = if ds.len() > 1 {
            format!("{}.{}", &ds[..1], &ds[1..])
        } else {
            ds
        };
        return format!(r"{sign}{m} \cdot 10^{{{exp}}}");
    }
    let point = exp + 1; // digits before the decimal point
    let body = if point <= 0 {
        format!("0.{}{ds}", "0".repeat((-point) as usize))
    } else if (point as usize) >= ds.len() {
        format!("{ds}{}", "0".repeat(point as usize - ds.len()))
    } else {
        format!("{}.{}", &ds[..point as usize], &ds[point as usize..])
    };
    format!("{sign}{body}")
}

/// An estimate of a TeX string's printed width in characters: commands count one (accents
/// none), braces, scripts markers and spaces nothing.
pub(crate) fn tex_width(s: &str) -> usize {
    let mut width = 0;
    let mut chars = s.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' => {
                let mut name = String::new();
                while let Some(&d) = chars.peek() {
                    if d.is_ascii_alphabetic() {
                        name.push(d);
                        chars.next();
                    } else {
                        break;
                    }
                }
                if name.is_empty() {
                    chars.next();
                }
                width += match name.as_str() {
                    "dot" | "ddot" | "frac" | "mathrm" | "text" => 0,
                    "cos" | "sin" => 3,
                    "quad" => 2,
                    _ => 1,
                };
            }
            '{' | '}' | '_' | '^' | ' ' | '&' => {}
            _ => width += 1,
        }
    }
    width
}

/// Fills lines greedily with pieces, breaking before a breakable piece that would pass
/// `budget`; `first` is the width already used on the first line.
pub(crate) fn fill(chunks: Vec<Chunk>, budget: usize, first: usize, tex: bool) -> Vec<String> {
    let width = |s: &str| {
        if tex { tex_width(s) } else { s.chars().count() }
    };
    let mut lines: Vec<String> = vec![String::new()];
    let mut used = first;
    for c in chunks {
        let w = width(&c.text);
        let line = lines.last_mut().expect("never empty");
        if c.breakable && used + w > budget && !line.trim().is_empty() {
            lines.push(c.text.trim_start().to_owned());
            used = w;
        } else {
            line.push_str(&c.text);
            used += w;
        }
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rounding_to_significant_digits() {
        assert_eq!(round(2.789572885125, 4, true), "2.79");
        assert_eq!(round(0.02191385, 4, true), "0.02191");
        assert_eq!(round(-0.000116928, 4, true), r"-1.169 \cdot 10^{-4}");
        assert_eq!(round(-0.000116928, 4, false), "-0.0001169");
        assert_eq!(round(184.8325436323, 4, false), "184.8");
        assert_eq!(round(9.99996, 4, false), "10");
        assert_eq!(round(12346.0, 4, false), "12350");
        // An exact tie rounds to even, as Rust's formatting does.
        assert_eq!(round(12345.0, 4, false), "12340");
        assert_eq!(round(2.5e7, 3, true), r"2.5 \cdot 10^{7}");
        assert_eq!(round(0.35, 4, true), "0.35");
    }

    #[test]
    fn widths_ignore_markup() {
        assert_eq!(tex_width(r"m_2 a_{c,2}^2"), 7);
        assert_eq!(tex_width(r"\dot q_1 \dot q_2"), 4);
        assert_eq!(tex_width(r"\cos q_1"), 5);
    }
}
