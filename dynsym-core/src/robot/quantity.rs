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
//! [`Quantity`] can overflow the stack on a pathological field.

use super::model::Quantity;

/// The largest exponent magnitude a field may use: powers are expanded symbolically.
pub(crate) const MAX_EXPONENT: u32 = 16;

/// The deepest nesting, and the deepest expression tree, a numeric field may have.
pub(crate) const MAX_DEPTH: usize = 200;

/// The most terms a field's expanded form may have when parameters stay symbols: the symbolic
/// derivation expands every field, and a field such as `(a + b + c + d + e)^16` (4845 terms)
/// makes the closed forms explode. Numeric derivations fold fields into numbers and are not
/// limited.
pub const MAX_FIELD_TERMS: usize = 1000;

/// How to write a numeric field.
const SYNTAX_HELP: &str =
    "numeric fields allow + - * / ^, parentheses, numbers, parameter names, pi, sin() and cos()";

/// Maps a name to a parameter index, or explains (message, help) why it cannot.
pub(crate) type Resolve<'a> = dyn Fn(&str) -> Result<usize, (String, Option<String>)> + 'a;

/// A parsed subexpression and the depth of its tree.
type Node = (Quantity, usize);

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
    fn binary(
        &self,
        op: fn(Box<Quantity>, Box<Quantity>) -> Quantity,
        (left, dl): Node,
        (right, dr): Node,
    ) -> Result<Node, ParseError> {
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
        let mut left = self.term()?;
        loop {
            if self.eat('+') {
                let right = self.term()?;
                left = self.binary(Quantity::Add, left, right)?;
            } else if self.eat('-') {
                let right = self.term()?;
                left = self.binary(Quantity::Sub, left, right)?;
            } else {
                return Ok(left);
            }
        }
    }

    fn term(&mut self) -> Result<Node, ParseError> {
        let mut left = self.unary()?;
        loop {
            if self.eat('*') {
                let right = self.unary()?;
                left = self.binary(Quantity::Mul, left, right)?;
            } else if self.eat('/') {
                let right = self.unary()?;
                left = self.binary(Quantity::Div, left, right)?;
            } else {
                return Ok(left);
            }
        }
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
            format!("1{}", "+1".repeat(n)),
            format!("1{}", "*2".repeat(n)),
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
}
