//! The arithmetic of numeric fields: `a1/2`, `pi/2`, `-g`, `m2*(a2^2)/12`.
//!
//! Grammar (usual precedence, `^` binds tightest and takes an integer exponent):
//!
//! ```text
//! expr  := term (('+' | '-') term)*
//! term  := unary (('*' | '/') unary)*
//! unary := '-' unary | '+' unary | power
//! power := atom ('^' '-'? integer)?
//! atom  := number | name | ('sin' | 'cos') '(' expr ')' | '(' expr ')'
//! ```
//!
//! Nesting (parentheses, signs, function calls) and the depth of the resulting tree are both
//! limited to [`MAX_DEPTH`], so that neither the parser nor the recursive consumers of a
//! [`Quantity`] can overflow the stack on a pathological field. A flat chain of `+`/`-` (or
//! `*`/`/`) is not nesting: one of more than [`CHAIN_AS_WRITTEN`] operands becomes a balanced
//! tree, `⌈log₂ n⌉` deep, so a sum of any number of terms loads.

use super::model::Quantity;

/// The largest exponent magnitude a field may use: powers are expanded symbolically.
pub(crate) const MAX_EXPONENT: u32 = 16;

/// The largest total degree a monomial of a field may have: the sum of the magnitudes of its
/// exponents over parameters, `pi`, sines, cosines and reciprocals of sums (`m1^3/a1` has
/// degree 4; `((m1)^16)^16` has 256, refused). Powers of powers multiply their exponents, and the
/// algebra keeps every exponent exact: this bound keeps them, and the closed forms' products of
/// fields, far inside `i32`, and the expansions within reach.
pub const MAX_FIELD_DEGREE: u64 = 4 * MAX_EXPONENT as u64;

/// The deepest nesting, and the deepest expression tree, a numeric field may have.
pub(crate) const MAX_DEPTH: usize = 200;

/// The most terms a field's expanded form may have when parameters stay symbols: the symbolic
/// derivation expands every field, and a field such as `(a + b + c + d + e)^16` (4845 terms)
/// makes the closed forms explode. Numeric derivations fold fields into numbers and are not
/// limited.
pub(crate) const MAX_FIELD_TERMS: usize = 1000;

/// What to do about a field over [`MAX_FIELD_TERMS`].
pub(crate) const EXPANSION_HELP: &str = "derive with --numeric (the parameters' values are \
    folded in first, which keeps the expressions far smaller), or write the field in fewer \
    terms; `dynsym rust`, `dynsym crate` and `eval --rnea` take it as it is";

/// Chains of `+`/`-` (or `*`/`/`) of up to this many operands are built left to right as
/// written (`a - b + c` is `(a - b) + c`, evaluated in that order); longer ones as a balanced tree
/// of the same value (`a - b - c - d` as `(a - b) - (c - d)`), whose floating-point rounding may
/// differ in the last bits.
pub(crate) const CHAIN_AS_WRITTEN: usize = 8;

/// How to write a numeric field.
const SYNTAX_HELP: &str =
    "numeric fields allow + - * / ^, parentheses, numbers, parameter names, pi, sin() and cos()";

/// Maps a name to a parameter index, or explains (message, help) why it cannot.
pub(crate) type Resolve<'a> = dyn Fn(&str) -> Result<usize, (String, Option<String>)> + 'a;

/// A parsed subexpression and the depth of its tree.
type Node = (Quantity, usize);

/// A binary constructor of [`Quantity`].
type BinOp = fn(Box<Quantity>, Box<Quantity>) -> Quantity;

/// Why a field's text is not a quantity; `offset` is the byte offset in the text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct ParseError {
    pub(crate) offset: usize,
    pub(crate) message: String,
    pub(crate) help: Option<String>,
    /// Whether the message is the resolver's (which names the field itself).
    pub(crate) from_resolve: bool,
}

/// Parses `text`; `resolve` maps a name to a parameter index or explains why it cannot.
pub(crate) fn parse(text: &str, resolve: &Resolve<'_>) -> Result<Quantity, ParseError> {
    let mut p = Parser {
        text,
        pos: 0,
        nesting: 0,
        resolve,
    };
    p.skip_ws();
    if p.pos == text.len() {
        return Err(p.error(
            "an empty expression",
            Some("write a number, a parameter name or arithmetic of them"),
        ));
    }
    let (q, _) = p.expr()?;
    p.skip_ws();
    if p.pos < text.len() {
        return Err(p.error(
            &format!(
                "unexpected `{}`",
                &text[p.pos..].chars().next().unwrap_or(' ')
            ),
            Some(SYNTAX_HELP),
        ));
    }
    Ok(q)
}

struct Parser<'a> {
    text: &'a str,
    pos: usize,
    /// Current recursion depth of `unary`.
    nesting: usize,
    resolve: &'a Resolve<'a>,
}

impl Parser<'_> {
    fn error(&self, message: &str, help: Option<&str>) -> ParseError {
        ParseError {
            offset: self.pos,
            message: message.to_owned(),
            help: help.map(str::to_owned),
            from_resolve: false,
        }
    }

    fn too_deep(&self) -> ParseError {
        self.error(
            &format!("the expression nests more than {MAX_DEPTH} levels deep"),
            Some("write the field as a simpler expression"),
        )
    }

    /// Enters one level of recursion: every recursive cycle of the grammar passes `unary`.
    fn enter(&mut self) -> Result<(), ParseError> {
        self.nesting += 1;
        if self.nesting > MAX_DEPTH {
            return Err(self.too_deep());
        }
        Ok(())
    }

    /// `op(left, right)`, checking the depth of the result.
    fn binary(&self, op: BinOp, (left, dl): Node, (right, dr): Node) -> Result<Node, ParseError> {
        let depth = dl.max(dr) + 1;
        if depth > MAX_DEPTH {
            return Err(self.too_deep());
        }
        Ok((op(Box::new(left), Box::new(right)), depth))
    }

    /// A node one level above a child of depth `depth`, checking the depth of the result.
    fn unary_node<T>(
        &self,
        make: impl FnOnce(T) -> Quantity,
        depth: usize,
        arg: T,
    ) -> Result<Node, ParseError> {
        if depth + 1 > MAX_DEPTH {
            return Err(self.too_deep());
        }
        Ok((make(arg), depth + 1))
    }

    fn peek(&self) -> Option<char> {
        self.text[self.pos..].chars().next()
    }

    fn skip_ws(&mut self) {
        while let Some(c) = self.peek().filter(|c| c.is_whitespace()) {
            self.pos += c.len_utf8();
        }
    }

    fn eat(&mut self, c: char) -> bool {
        self.skip_ws();
        if self.peek() == Some(c) {
            self.pos += c.len_utf8();
            true
        } else {
            false
        }
    }

    fn expr(&mut self) -> Result<Node, ParseError> {
        let mut items = vec![(true, self.term()?)];
        loop {
            if self.eat('+') {
                items.push((true, self.term()?));
            } else if self.eat('-') {
                items.push((false, self.term()?));
            } else {
                return self.chain(items, Quantity::Add, Quantity::Sub);
            }
        }
    }

    fn term(&mut self) -> Result<Node, ParseError> {
        let mut items = vec![(true, self.unary()?)];
        loop {
            if self.eat('*') {
                items.push((true, self.unary()?));
            } else if self.eat('/') {
                items.push((false, self.unary()?));
            } else {
                return self.chain(items, Quantity::Mul, Quantity::Div);
            }
        }
    }

    /// The tree of a chain `x₀ ∘ x₁ ∘ … ` whose operators are `same` (for items marked `true`)
    /// and `inverse` (for `false`; the first item is `true`): left to right up to
    /// [`CHAIN_AS_WRITTEN`] operands, else balanced.
    fn chain(
        &self,
        items: Vec<(bool, Node)>,
        same: BinOp,
        inverse: BinOp,
    ) -> Result<Node, ParseError> {
        if items.len() <= CHAIN_AS_WRITTEN {
            let mut items = items.into_iter();
            let (_, mut left) = items.next().expect("a chain has an operand");
            for (positive, right) in items {
                left = self.binary(if positive { same } else { inverse }, left, right)?;
            }
            return Ok(left);
        }
        let (signs, mut nodes): (Vec<bool>, Vec<Option<Node>>) =
            items.into_iter().map(|(s, n)| (s, Some(n))).unzip();
        self.balanced(&signs, &mut nodes, 0, signs.len(), same, inverse)
    }

    /// The items `lo..hi` of a chain as a balanced tree, relative to item `lo`'s operator:
    /// `x_lo ∘ … ∘ x_hi−1` with `∘` the operator item `lo` has, `same` where an item's matches it
    /// and `inverse` where it does not. Recursion depth: `⌈log₂(hi − lo)⌉`.
    fn balanced(
        &self,
        signs: &[bool],
        nodes: &mut [Option<Node>],
        lo: usize,
        hi: usize,
        same: BinOp,
        inverse: BinOp,
    ) -> Result<Node, ParseError> {
        if hi - lo == 1 {
            return Ok(nodes[lo].take().expect("each operand is used once"));
        }
        let mid = lo + (hi - lo) / 2;
        let left = self.balanced(signs, nodes, lo, mid, same, inverse)?;
        let right = self.balanced(signs, nodes, mid, hi, same, inverse)?;
        let op = if signs[mid] == signs[lo] {
            same
        } else {
            inverse
        };
        self.binary(op, left, right)
    }

    fn unary(&mut self) -> Result<Node, ParseError> {
        self.enter()?;
        let node = if self.eat('-') {
            let (x, depth) = self.unary()?;
            self.unary_node(|x| Quantity::Neg(Box::new(x)), depth, x)?
        } else if self.eat('+') {
            self.unary()?
        } else {
            self.power()?
        };
        self.nesting -= 1;
        Ok(node)
    }

    fn power(&mut self) -> Result<Node, ParseError> {
        let (base, depth) = self.atom()?;
        if !self.eat('^') {
            return Ok((base, depth));
        }
        self.skip_ws();
        let start = self.pos;
        if self.peek() == Some('-') {
            self.pos += 1;
        }
        while self.peek().is_some_and(|c| c.is_ascii_digit()) {
            self.pos += 1;
        }
        let digits = &self.text[start..self.pos];
        match digits
            .parse::<i32>()
            .ok()
            .filter(|n| n.unsigned_abs() <= MAX_EXPONENT)
        {
            Some(n) => self.unary_node(|b| Quantity::Pow(Box::new(b), n), depth, base),
            None => {
                self.pos = start;
                if digits.trim_start_matches('-').is_empty() {
                    Err(self.error(
                        "the exponent after `^` must be an integer",
                        Some("write for example a1^2"),
                    ))
                } else {
                    Err(self.error(
                        &format!("the exponent `{digits}` after `^` is too large"),
                        Some("exponents are integers from -16 to 16, for example a1^2"),
                    ))
                }
            }
        }
    }

    fn atom(&mut self) -> Result<Node, ParseError> {
        self.skip_ws();
        let start = self.pos;
        match self.peek() {
            Some('(') => {
                self.pos += 1;
                let x = self.expr()?;
                if !self.eat(')') {
                    return Err(
                        self.error("missing `)`", Some("close every `(` with a matching `)`"))
                    );
                }
                Ok(x)
            }
            Some(c) if c.is_ascii_digit() || c == '.' => {
                while self.peek().is_some_and(|c| c.is_ascii_digit() || c == '.') {
                    self.pos += 1;
                }
                if matches!(self.peek(), Some('e' | 'E')) {
                    let save = self.pos;
                    self.pos += 1;
                    if matches!(self.peek(), Some('+' | '-')) {
                        self.pos += 1;
                    }
                    if self.peek().is_some_and(|c| c.is_ascii_digit()) {
                        while self.peek().is_some_and(|c| c.is_ascii_digit()) {
                            self.pos += 1;
                        }
                    } else {
                        self.pos = save;
                    }
                }
                match self.text[start..self.pos].parse::<f64>() {
                    Ok(x) => Ok((Quantity::Number(x), 1)),
                    Err(_) => {
                        self.pos = start;
                        Err(self.error(
                            "malformed number",
                            Some("write a number such as 0.5 or 1.5e-3"),
                        ))
                    }
                }
            }
            Some(c) if c.is_ascii_alphabetic() || c == '_' => {
                while self
                    .peek()
                    .is_some_and(|c| c.is_ascii_alphanumeric() || c == '_')
                {
                    self.pos += 1;
                }
                let name = &self.text[start..self.pos];
                match name {
                    "pi" => Ok((Quantity::Pi, 1)),
                    "sin" | "cos" => {
                        if !self.eat('(') {
                            return Err(self.error(
                                &format!("`{name}` needs an argument in parentheses"),
                                Some(&format!("write for example {name}(pi/2)")),
                            ));
                        }
                        let (x, depth) = self.expr()?;
                        if !self.eat(')') {
                            return Err(self.error(
                                &format!("missing `)` closing `{name}(`"),
                                Some("close every `(` with a matching `)`"),
                            ));
                        }
                        let f = if name == "sin" {
                            Quantity::Sin
                        } else {
                            Quantity::Cos
                        };
                        self.unary_node(|x| f(Box::new(x)), depth, x)
                    }
                    _ => match (self.resolve)(name) {
                        Ok(i) => Ok((Quantity::Param(i), 1)),
                        Err((message, help)) => Err(ParseError {
                            offset: start,
                            message,
                            help,
                            from_resolve: true,
                        }),
                    },
                }
            }
            Some(c) => Err(self.error(&format!("unexpected `{c}`"), Some(SYNTAX_HELP))),
            None => Err(self.error(
                "the expression ends too early",
                Some("complete it: an operator or `(` needs an operand after it"),
            )),
        }
    }
}

/// How many times more rounding error a field may gather when its parameters are kept as
/// symbols and it is expanded into monomials, than when it is evaluated as written. The mass
/// matrix multiplies two such fields (m·c·c), squaring the loss: at 1e3 it keeps about ten
/// digits. Beyond it (`(g - 9)^16` with `g = 9.81`: about 1e19; `((m1 - cos(Izz1))·384)^2`:
/// 1e5, which cost D seven digits) the closed forms would be wrong, so the field is refused.
pub(crate) const MAX_EXPANSION_LOSS: f64 = 1e3;

/// The first literal, intermediate result or `sin`/`cos` argument of `q` at the parameters'
/// `values` that is not finite, exceeds `max` in magnitude, is non-zero below
/// [`MIN_MAGNITUDE`](super::model::MIN_MAGNITUDE), or (an argument) exceeds
/// `max_angle`: its description, else `None`. The algebra folds every one of them, so each
/// must stay finite for every stage after the loader to stay finite.
pub(crate) fn out_of_range(
    q: &Quantity,
    values: &[f64],
    max: f64,
    max_angle: f64,
) -> Option<String> {
    fn walk(q: &Quantity, values: &[f64], max: f64, max_angle: f64) -> Result<f64, String> {
        let arg = |x: &Quantity| -> Result<f64, String> {
            let v = walk(x, values, max, max_angle)?;
            if v.abs() > max_angle {
                return Err(format!(
                    "the argument {v:e} of sin/cos is beyond ±{max_angle:e} rad"
                ));
            }
            Ok(v)
        };
        let v = match q {
            Quantity::Number(x) => *x,
            Quantity::Param(i) => values[*i],
            Quantity::Pi => std::f64::consts::PI,
            Quantity::Neg(x) => -walk(x, values, max, max_angle)?,
            Quantity::Add(x, y) => {
                walk(x, values, max, max_angle)? + walk(y, values, max, max_angle)?
            }
            Quantity::Sub(x, y) => {
                walk(x, values, max, max_angle)? - walk(y, values, max, max_angle)?
            }
            Quantity::Mul(x, y) => {
                walk(x, values, max, max_angle)? * walk(y, values, max, max_angle)?
            }
            Quantity::Div(x, y) => {
                walk(x, values, max, max_angle)? / walk(y, values, max, max_angle)?
            }
            Quantity::Pow(x, n) => walk(x, values, max, max_angle)?.powi(*n),
            Quantity::Sin(x) => arg(x)?.sin(),
            Quantity::Cos(x) => arg(x)?.cos(),
        };
        if !v.is_finite() {
            return Err(format!("an intermediate result is {v}"));
        }
        if v.abs() > max {
            return Err(format!("an intermediate result ({v:e}) is beyond ±{max:e}"));
        }
        if v != 0.0 && v.abs() < super::model::MIN_MAGNITUDE {
            return Err(format!(
                "an intermediate result ({v:e}) is below {:e} in magnitude; write 0 for a quantity that is not there",
                super::model::MIN_MAGNITUDE
            ));
        }
        Ok(v)
    }
    walk(q, values, max, max_angle).err()
}

/// A bound on the total degree of every monomial of `q`'s expanded form ([`MAX_FIELD_DEGREE`]),
/// and of every intermediate monomial the algebra forms on the way, counting parameters, `pi`,
/// each sine or cosine and each reciprocal of a sum as factors of degree 1 (and a sine's
/// argument, or a reciprocal's sum, as high as its own degree); numbers have degree 0. Products
/// and quotients of monomials cancel exactly as the algebra does (`a * b / b` has degree 2 at
/// its peak, then 1), so a flat product of many factors is as high as its highest partial
/// product; anything else never cancels (`(a + b)^16 / (a + b)^16` counts 32). Saturates rather
/// than overflow.
pub(crate) fn degree(q: &Quantity) -> u64 {
    degree_of(q).1
}

/// A monomial's exponents by factor (a parameter's index, or `usize::MAX` for `pi`).
type Monomial = std::collections::BTreeMap<usize, i64>;

fn monomial_degree(m: &Monomial) -> u64 {
    m.values()
        .fold(0u64, |d, e| d.saturating_add(e.unsigned_abs()))
}

/// `x · y^sign` of two monomials, the smaller merged into the larger.
fn merge(x: Monomial, y: Monomial, sign: i64) -> Monomial {
    let (mut big, small, small_sign) = if x.len() >= y.len() {
        (x, y, sign)
    } else {
        let mut y = y;
        if sign == -1 {
            y.values_mut().for_each(|e| *e = -*e);
        }
        (y, x, 1)
    };
    for (k, e) in small {
        let slot = big.entry(k).or_insert(0);
        *slot = slot.saturating_add(small_sign * e);
        if *slot == 0 {
            big.remove(&k);
        }
    }
    big
}

/// `q` as an exact monomial if it is one, and the bound of [`degree`].
fn degree_of(q: &Quantity) -> (Option<Monomial>, u64) {
    match q {
        Quantity::Number(_) => (Some(Monomial::new()), 0),
        Quantity::Param(i) => (Some(Monomial::from([(*i, 1)])), 1),
        Quantity::Pi => (Some(Monomial::from([(usize::MAX, 1)])), 1),
        Quantity::Neg(x) => degree_of(x),
        Quantity::Add(x, y) | Quantity::Sub(x, y) => (None, degree(x).max(degree(y))),
        Quantity::Mul(..) | Quantity::Div(..) => {
            // A flat product is a deep left spine: walked in a loop, not recursively.
            let mut spine = Vec::new();
            let mut left = q;
            while let Quantity::Mul(x, y) | Quantity::Div(x, y) = left {
                spine.push((matches!(left, Quantity::Div(..)), &**y));
                left = x;
            }
            let (mut acc, mut bound) = degree_of(left);
            for (divide, y) in spine.into_iter().rev() {
                let (my, by) = degree_of(y);
                (acc, bound) = match (acc, my) {
                    (Some(mx), Some(my)) => {
                        let m = merge(mx, my, if divide { -1 } else { 1 });
                        let d = monomial_degree(&m);
                        (Some(m), bound.max(by).max(d))
                    }
                    _ => (None, bound.saturating_add(by)),
                };
            }
            (acc, bound)
        }
        Quantity::Pow(x, n) => {
            let n = i64::from(*n);
            match degree_of(x) {
                (Some(mut m), b) => {
                    m.values_mut().for_each(|e| *e = e.saturating_mul(n));
                    let d = monomial_degree(&m);
                    (Some(m), b.max(d))
                }
                (None, b) => (None, b.saturating_mul(n.unsigned_abs())),
            }
        }
        Quantity::Sin(x) | Quantity::Cos(x) => (None, degree(x).max(1)),
    }
}

/// How many times more rounding error `q` gathers expanded into monomials of its parameters
/// than evaluated as written, at the parameters' `values` (first-order bounds, in units of the
/// rounding unit); 1 where the expanded form is no worse.
///
/// Expanded, a sum of monomials errs by about the sum of their magnitudes `M`; a factor the
/// expansion keeps whole (the reciprocal of a sum, a sine) multiplies that by `1 + R`, its
/// relative error. As written, each operation adds one rounding of its result to the
/// propagated errors of its operands.
pub(crate) fn expansion_loss(q: &Quantity, values: &[f64]) -> f64 {
    /// Value, expanded magnitude `M`, expanded relative error `R` of the kept factors, and the
    /// as-written error bound `W`.
    struct Est {
        v: f64,
        m: f64,
        r: f64,
        w: f64,
    }
    fn leaf(x: f64) -> Est {
        Est {
            v: x,
            m: x.abs(),
            r: 0.0,
            w: x.abs(),
        }
    }
    fn walk(q: &Quantity, values: &[f64]) -> Est {
        match q {
            Quantity::Number(x) => leaf(*x),
            Quantity::Param(i) => leaf(values[*i]),
            Quantity::Pi => leaf(std::f64::consts::PI),
            Quantity::Neg(x) => {
                let e = walk(x, values);
                Est { v: -e.v, ..e }
            }
            Quantity::Add(x, y) | Quantity::Sub(x, y) => {
                let (x, y) = (walk(x, values), walk(y, values));
                let v = if matches!(q, Quantity::Add(..)) {
                    x.v + y.v
                } else {
                    x.v - y.v
                };
                Est {
                    v,
                    m: x.m + y.m,
                    r: x.r.max(y.r),
                    w: x.w + y.w + v.abs(),
                }
            }
            Quantity::Mul(x, y) => {
                let (x, y) = (walk(x, values), walk(y, values));
                let v = x.v * y.v;
                Est {
                    v,
                    m: x.m * y.m,
                    r: x.r + y.r,
                    w: y.v.abs() * x.w + x.v.abs() * y.w + v.abs(),
                }
            }
            Quantity::Div(x, y) => {
                // The divisor stays a factor: its own expansion error becomes relative.
                let (x, y) = (walk(x, values), walk(y, values));
                let v = x.v / y.v;
                let d = y.v.abs();
                Est {
                    v,
                    m: x.m / d,
                    r: x.r + y.m / d * (1.0 + y.r),
                    w: x.w / d + x.v.abs() * y.w / (d * d) + v.abs(),
                }
            }
            Quantity::Pow(_, 0) => leaf(1.0),
            Quantity::Pow(x, n) => {
                let x = walk(x, values);
                let v = x.v.powi(*n);
                let k = f64::from(n.unsigned_abs());
                let w = k * x.v.abs().powi(*n - 1) * x.w + v.abs();
                if *n > 0 {
                    Est {
                        v,
                        m: x.m.powi(*n),
                        r: k * x.r,
                        w,
                    }
                } else {
                    Est {
                        v,
                        m: v.abs(),
                        r: k * x.m / x.v.abs() * (1.0 + x.r),
                        w,
                    }
                }
            }
            Quantity::Sin(x) | Quantity::Cos(x) => {
                let x = walk(x, values);
                let v = if matches!(q, Quantity::Sin(..)) {
                    x.v.sin()
                } else {
                    x.v.cos()
                };
                Est {
                    v,
                    m: v.abs() + x.m * (1.0 + x.r),
                    r: 0.0,
                    w: x.w + v.abs(),
                }
            }
        }
    }
    let e = walk(q, values);
    let expanded = e.m * (1.0 + e.r);
    let written = e.w;
    // NaN (from an intermediate the loader refuses anyway) counts as no loss.
    if expanded.is_nan() || written.is_nan() || expanded <= written {
        1.0
    } else if written > 0.0 {
        expanded / written
    } else {
        f64::INFINITY
    }
}

/// Whether a field's expanded form has more than `limit` terms: the sum of monomials in the
/// parameters that the symbolic derivation expands it into, with π, sines, cosines and negative
/// powers of sums as opaque factors. Expands with early exit, holding at most `limit` terms of
/// any one sum; more than `4 · limit² + 10⁶` term products and terms, or more than `limit` distinct opaque
/// factors, also count as too large.
pub(crate) fn expands_beyond(q: &Quantity, limit: usize) -> bool {
    let mut counter = Counter {
        limit,
        work: 0,
        max_work: 4 * (limit as u64) * (limit as u64) + 1_000_000,
        opaque: Vec::new(),
    };
    counter.poly(q).is_err()
}

/// A monomial: atoms (parameters, π, opaque factors) with their powers, sorted by atom.
type Mono = Vec<(u32, i32)>;
/// A polynomial: its monomials with their coefficients.
type Poly = rustc_hash::FxHashMap<Mono, f64>;

/// The atom of π; opaque factors are numbered from [`OPAQUE`], parameters below it.
const PI_ATOM: u32 = u32::MAX;
const OPAQUE: u32 = 1 << 30;

/// The expansion of [`expands_beyond`] passed its limits.
struct TooLarge;

struct Counter<'q> {
    limit: usize,
    work: u64,
    max_work: u64,
    opaque: Vec<&'q Quantity>,
}

impl<'q> Counter<'q> {
    fn monomial(atom: u32, power: i32) -> Poly {
        std::iter::once((vec![(atom, power)], 1.0)).collect()
    }

    fn opaque(&mut self, q: &'q Quantity, power: i32) -> Result<Poly, TooLarge> {
        let k = match self.opaque.iter().position(|o| *o == q) {
            Some(k) => k,
            None if self.opaque.len() < self.limit => {
                self.opaque.push(q);
                self.opaque.len() - 1
            }
            None => return Err(TooLarge),
        };
        Ok(Self::monomial(OPAQUE + k as u32, power))
    }

    fn checked(&self, p: Poly) -> Result<Poly, TooLarge> {
        if p.len() > self.limit || self.work > self.max_work {
            Err(TooLarge)
        } else {
            Ok(p)
        }
    }

    fn add(&mut self, mut a: Poly, b: Poly, sign: f64) -> Result<Poly, TooLarge> {
        self.work += b.len() as u64;
        for (m, c) in b {
            let e = a.entry(m).or_insert(0.0);
            *e += sign * c;
        }
        a.retain(|_, c| *c != 0.0);
        self.checked(a)
    }

    fn mul(&mut self, a: &Poly, b: &Poly) -> Result<Poly, TooLarge> {
        self.work += (a.len() as u64) * (b.len() as u64);
        if self.work > self.max_work {
            return Err(TooLarge);
        }
        let mut out = Poly::default();
        for (ma, ca) in a {
            for (mb, cb) in b {
                let mut m: Mono = Vec::with_capacity(ma.len() + mb.len());
                let (mut i, mut j) = (0, 0);
                while i < ma.len() || j < mb.len() {
                    if j == mb.len() || (i < ma.len() && ma[i].0 < mb[j].0) {
                        m.push(ma[i]);
                        i += 1;
                    } else if i == ma.len() || mb[j].0 < ma[i].0 {
                        m.push(mb[j]);
                        j += 1;
                    } else {
                        let p = ma[i].1.checked_add(mb[j].1).ok_or(TooLarge)?;
                        if p != 0 {
                            m.push((ma[i].0, p));
                        }
                        i += 1;
                        j += 1;
                    }
                }
                *out.entry(m).or_insert(0.0) += ca * cb;
            }
            if out.len() > self.limit {
                return Err(TooLarge);
            }
        }
        out.retain(|_, c| *c != 0.0);
        self.checked(out)
    }

    /// `x^n` for `n < 0`: the inverse monomial if `x` is one, else an opaque factor.
    fn inverse(&mut self, x: &'q Quantity, px: Poly, n: i32) -> Result<Poly, TooLarge> {
        if px.len() != 1 {
            return self.opaque(x, n);
        }
        let (m, c) = px.into_iter().next().expect("one term");
        let m = m
            .into_iter()
            .map(|(a, p)| Some((a, p.checked_mul(n)?)))
            .collect::<Option<Mono>>()
            .ok_or(TooLarge)?;
        Ok(std::iter::once((m, c.powi(n))).collect())
    }

    fn poly(&mut self, q: &'q Quantity) -> Result<Poly, TooLarge> {
        match q {
            Quantity::Number(x) => Ok(if *x == 0.0 {
                Poly::default()
            } else {
                std::iter::once((Vec::new(), *x)).collect()
            }),
            Quantity::Param(i) => Ok(Self::monomial(*i as u32, 1)),
            Quantity::Pi => Ok(Self::monomial(PI_ATOM, 1)),
            Quantity::Neg(x) => Ok(self.poly(x)?.into_iter().map(|(m, c)| (m, -c)).collect()),
            Quantity::Add(x, y) | Quantity::Sub(x, y) => {
                let (a, b) = (self.poly(x)?, self.poly(y)?);
                let sign = if matches!(q, Quantity::Add(..)) {
                    1.0
                } else {
                    -1.0
                };
                self.add(a, b, sign)
            }
            Quantity::Mul(x, y) => {
                let (a, b) = (self.poly(x)?, self.poly(y)?);
                self.mul(&a, &b)
            }
            Quantity::Div(x, y) => {
                let a = self.poly(x)?;
                let b = self.poly(y)?;
                let b = self.inverse(y, b, -1)?;
                self.mul(&a, &b)
            }
            Quantity::Pow(x, n) => {
                let px = self.poly(x)?;
                if *n < 0 {
                    return self.inverse(x, px, *n);
                }
                let mut out: Poly = std::iter::once((Vec::new(), 1.0)).collect();
                for _ in 0..*n {
                    out = self.mul(&out, &px)?;
                }
                Ok(out)
            }
            Quantity::Sin(_) | Quantity::Cos(_) => self.opaque(q, 1),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eval(text: &str) -> f64 {
        let names = ["a1", "g"];
        let values = [2.0, 9.81];
        let resolve = |n: &str| {
            names
                .iter()
                .position(|k| *k == n)
                .ok_or_else(|| (format!("unknown parameter `{n}`"), None))
        };
        parse(text, &resolve).unwrap().eval(&values)
    }

    /// The degree bound of a field over `a1` and `g`.
    fn degree_of_text(text: &str) -> u64 {
        let names = ["a1", "g"];
        let resolve = |n: &str| {
            names
                .iter()
                .position(|k| *k == n)
                .ok_or_else(|| (format!("unknown parameter `{n}`"), None))
        };
        degree(&parse(text, &resolve).unwrap())
    }

    #[test]
    fn the_degree_bound_cancels_monomials_and_keeps_their_peak() {
        // A flat product of many factors that cancel is as high as its highest partial product.
        let flat = format!("a1{}", " * g / g".repeat(5_000));
        assert_eq!(degree_of_text(&flat), 2);
        assert_eq!(degree_of_text("a1^16 / a1^16"), 16, "the peak, a1^16");
        assert_eq!(degree_of_text("a1^3 / g"), 4);
        // Powers of powers multiply; sums and sines never cancel.
        assert_eq!(degree_of_text("(a1^16)^16"), 256);
        assert_eq!(degree_of_text("(a1 + g)^16 / (a1 + g)^16"), 32);
        assert_eq!(degree_of_text("sin(a1) * a1^2"), 3);
        assert_eq!(
            degree_of_text("((((((((a1)^16)^16)^16)^16)^16)^16)^16)^16"),
            1 << 32
        );
    }

    #[test]
    fn arithmetic_and_precedence() {
        assert_eq!(eval("a1/2"), 1.0);
        assert_eq!(eval("-g"), -9.81);
        assert_eq!(eval("1 + 2*3^2"), 19.0);
        assert_eq!(eval("(1 + 2)*3"), 9.0);
        assert_eq!(eval("-a1^2"), -4.0);
        assert_eq!(eval("2^-1"), 0.5);
        assert_eq!(eval("1.5e-3*2"), 0.003);
        assert!((eval("pi/2") - std::f64::consts::FRAC_PI_2).abs() < 1e-16);
        assert!((eval("cos(pi)") + 1.0).abs() < 1e-16);
    }

    #[test]
    fn errors_point_at_the_problem() {
        let resolve = |n: &str| Err((format!("unknown parameter `{n}`"), None));
        let e = parse("2*mass", &resolve).unwrap_err();
        assert_eq!(
            (e.offset, e.message.as_str()),
            (2, "unknown parameter `mass`")
        );
        let e = parse("1 +", &resolve).unwrap_err();
        assert_eq!(e.message, "the expression ends too early");
        let e = parse("2 ^ x", &resolve).unwrap_err();
        assert!(e.message.contains("integer"));
        let e = parse("(1", &resolve).unwrap_err();
        assert!(e.message.contains(')'));
        let e = parse("1 $ 2", &resolve).unwrap_err();
        assert!(e.message.contains('$'));
        // Multi-byte white space (a no-break space) is skipped whole.
        let e = parse("1\u{a0}+\u{2003}x", &resolve).unwrap_err();
        assert_eq!((e.offset, e.message.as_str()), (7, "unknown parameter `x`"));
        let e = parse("2^99999999999", &resolve).unwrap_err();
        assert_eq!(
            (e.offset, e.message.as_str()),
            (2, "the exponent `99999999999` after `^` is too large")
        );
        let e = parse("2^17", &resolve).unwrap_err();
        assert_eq!(e.message, "the exponent `17` after `^` is too large");
        assert!(parse("2^-16", &resolve).is_ok());
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_stack_overflow() {
        let resolve = |n: &str| Err((format!("unknown parameter `{n}`"), None));
        let n = 100_000;
        for text in [
            format!("{}1{}", "(".repeat(n), ")".repeat(n)),
            format!("{}1", "-".repeat(n)),
            format!("{}1", "+".repeat(n)),
            format!("{}1{}", "sin(".repeat(n), ")".repeat(n)),
        ] {
            let e = parse(&text, &resolve).unwrap_err();
            assert!(e.message.contains("levels deep"), "{}", e.message);
        }
        // Within the limit: fine.
        let ok = format!(
            "{}1{}",
            "(".repeat(MAX_DEPTH - 1),
            ")".repeat(MAX_DEPTH - 1)
        );
        assert_eq!(parse(&ok, &resolve).unwrap().eval(&[]), 1.0);
        let ok = format!("1{}", "+1".repeat(MAX_DEPTH - 1));
        assert_eq!(parse(&ok, &resolve).unwrap().eval(&[]), MAX_DEPTH as f64);
    }

    /// The depth of a quantity's tree.
    fn depth(q: &Quantity) -> usize {
        match q {
            Quantity::Number(_) | Quantity::Param(_) | Quantity::Pi => 1,
            Quantity::Neg(x) | Quantity::Pow(x, _) | Quantity::Sin(x) | Quantity::Cos(x) => {
                1 + depth(x)
            }
            Quantity::Add(x, y)
            | Quantity::Sub(x, y)
            | Quantity::Mul(x, y)
            | Quantity::Div(x, y) => 1 + depth(x).max(depth(y)),
        }
    }

    #[test]
    fn flat_chains_are_not_nesting() {
        let resolve = |n: &str| Err((format!("unknown parameter `{n}`"), None));
        // 201 and 100,000 terms: balanced trees, ⌈log₂ n⌉ + 1 deep, with the value as written.
        for n in [201usize, 10_000, 100_000] {
            let sum = parse(&format!("1{}", "+1".repeat(n - 1)), &resolve).unwrap();
            assert_eq!(sum.eval(&[]), n as f64);
            assert!(depth(&sum) <= 1 + n.ilog2() as usize + 1, "{}", depth(&sum));
            let alternating = parse(&format!("1{}", "-2+3".repeat(n)), &resolve).unwrap();
            assert_eq!(alternating.eval(&[]), 1.0 + n as f64);
            let product = parse(&format!("1{}", "*2/2".repeat(n)), &resolve).unwrap();
            assert_eq!(product.eval(&[]), 1.0);
            assert!(depth(&product) <= 2 + (2 * n).ilog2() as usize + 1);
        }
        // `-` and `/` keep their meaning across the balanced split.
        let text = format!("100{}", "-1".repeat(300));
        assert_eq!(parse(&text, &resolve).unwrap().eval(&[]), -200.0);
        let text = format!("1024{}", "/2".repeat(10));
        assert_eq!(parse(&text, &resolve).unwrap().eval(&[]), 1.0);
        let text = format!("3{}", "*2/4*2".repeat(20));
        assert_eq!(parse(&text, &resolve).unwrap().eval(&[]), 3.0);
        // Short chains are built as written: left to right.
        let q = parse("1 - 2 + 3", &resolve).unwrap();
        assert!(matches!(q, Quantity::Add(ref l, _) if matches!(**l, Quantity::Sub(..))));
        // Nesting still counts: 201 levels of parentheses around a flat sum.
        let deep = format!("{}1+1{}", "(".repeat(201), ")".repeat(201));
        let e = parse(&deep, &resolve).unwrap_err();
        assert!(e.message.contains("levels deep"), "{}", e.message);
    }

    #[test]
    fn expansion_size_is_counted_with_early_exit() {
        let names = ["a", "b", "c", "d", "e"];
        let resolve = |n: &str| {
            names
                .iter()
                .position(|k| *k == n)
                .ok_or_else(|| (format!("unknown parameter `{n}`"), None))
        };
        let over =
            |text: &str, limit: usize| expands_beyond(&parse(text, &resolve).unwrap(), limit);
        // (a + b + c + d + e)^16 has C(20, 4) = 4845 terms.
        let big = "(a + b + c + d + e)^16";
        assert!(over(big, MAX_FIELD_TERMS));
        assert!(over(big, 4844));
        assert!(!over(big, 4845));
        // (a + b)^16 has 17; numbers, opaque factors and cancellations collect.
        assert!(!over("(a + b)^16", 17) && over("(a + b)^16", 16));
        assert!(!over(&format!("a{}", "+a".repeat(9_999)), 1));
        assert!(!over("(a + b)^16 - (a + b)^16 + a", 17));
        assert!(!over("(a + b)^2 - a^2 - 2*a*b", 3));
        assert!(!over("(1 + 2 + 3)^16 * sin(a + b)^3 / (c + d)^2", 3));
        assert!(!over("a / (a + b) + 2 / (b + a)", 2));
        // Each step is bounded: a product of large sums stops at the limit, within the work
        // allowed plus one product of two sums at the term limit.
        let product = parse(&format!("({big}) * ({big}) * ({big})"), &resolve).unwrap();
        let limit = MAX_FIELD_TERMS as u64;
        let mut counter = Counter {
            limit: MAX_FIELD_TERMS,
            work: 0,
            max_work: 4 * limit * limit + 1_000_000,
            opaque: Vec::new(),
        };
        assert!(counter.poly(&product).is_err());
        assert!(
            counter.work <= counter.max_work + limit * limit,
            "{} units of work",
            counter.work
        );
    }
}
