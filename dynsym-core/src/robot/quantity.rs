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

use super::model::Quantity;

/// Why a field's text is not a quantity; `offset` is the byte offset in the text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct ParseError {
    pub(crate) offset: usize,
    pub(crate) message: String,
    pub(crate) help: Option<String>,
}

/// Parses `text`; `resolve` maps a name to a parameter index or explains why it cannot.
pub(crate) fn parse(
    text: &str,
    resolve: &dyn Fn(&str) -> Result<usize, (String, Option<String>)>,
) -> Result<Quantity, ParseError> {
    let mut p = Parser {
        text,
        pos: 0,
        resolve,
    };
    p.skip_ws();
    if p.pos == text.len() {
        return Err(p.error(
            "an empty expression",
            Some("write a number, a parameter name or arithmetic of them"),
        ));
    }
    let q = p.expr()?;
    p.skip_ws();
    if p.pos < text.len() {
        return Err(p.error(
            &format!("unexpected `{}`", &text[p.pos..].chars().next().unwrap_or(' ')),
            Some("numeric fields allow + - * / ^, parentheses, numbers, parameter names, pi, sin() and cos()"),
        ));
    }
    Ok(q)
}

struct Parser<'a> {
    text: &'a str,
    pos: usize,
    resolve: &'a dyn Fn(&str) -> Result<usize, (String, Option<String>)>,
}

impl Parser<'_> {
    fn error(&self, message: &str, help: Option<&str>) -> ParseError {
        ParseError {
            offset: self.pos,
            message: message.to_owned(),
            help: help.map(str::to_owned),
        }
    }

    fn peek(&self) -> Option<char> {
        self.text[self.pos..].chars().next()
    }

    fn skip_ws(&mut self) {
        while self.peek().is_some_and(char::is_whitespace) {
            self.pos += 1;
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

    fn expr(&mut self) -> Result<Quantity, ParseError> {
        let mut left = self.term()?;
        loop {
            if self.eat('+') {
                let right = self.term()?;
                left = Quantity::Add(Box::new(left), Box::new(right));
            } else if self.eat('-') {
                let right = self.term()?;
                left = Quantity::Sub(Box::new(left), Box::new(right));
            } else {
                return Ok(left);
            }
        }
    }

    fn term(&mut self) -> Result<Quantity, ParseError> {
        let mut left = self.unary()?;
        loop {
            if self.eat('*') {
                let right = self.unary()?;
                left = Quantity::Mul(Box::new(left), Box::new(right));
            } else if self.eat('/') {
                let right = self.unary()?;
                left = Quantity::Div(Box::new(left), Box::new(right));
            } else {
                return Ok(left);
            }
        }
    }

    fn unary(&mut self) -> Result<Quantity, ParseError> {
        if self.eat('-') {
            let x = self.unary()?;
            return Ok(Quantity::Neg(Box::new(x)));
        }
        if self.eat('+') {
            return self.unary();
        }
        self.power()
    }

    fn power(&mut self) -> Result<Quantity, ParseError> {
        let base = self.atom()?;
        if !self.eat('^') {
            return Ok(base);
        }
        self.skip_ws();
        let start = self.pos;
        if self.peek() == Some('-') {
            self.pos += 1;
        }
        while self.peek().is_some_and(|c| c.is_ascii_digit()) {
            self.pos += 1;
        }
        match self.text[start..self.pos].parse::<i32>() {
            Ok(n) => Ok(Quantity::Pow(Box::new(base), n)),
            Err(_) => {
                self.pos = start;
                Err(self.error(
                    "the exponent after `^` must be an integer",
                    Some("write for example a1^2"),
                ))
            }
        }
    }

    fn atom(&mut self) -> Result<Quantity, ParseError> {
        self.skip_ws();
        let start = self.pos;
        match self.peek() {
            Some('(') => {
                self.pos += 1;
                let x = self.expr()?;
                if !self.eat(')') {
                    return Err(self.error("missing `)`", None));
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
                    Ok(x) => Ok(Quantity::Number(x)),
                    Err(_) => {
                        self.pos = start;
                        Err(self.error("malformed number", None))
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
                    "pi" => Ok(Quantity::Pi),
                    "sin" | "cos" => {
                        if !self.eat('(') {
                            return Err(self.error(
                                &format!("`{name}` needs an argument in parentheses"),
                                None,
                            ));
                        }
                        let x = self.expr()?;
                        if !self.eat(')') {
                            return Err(self.error("missing `)`", None));
                        }
                        Ok(if name == "sin" {
                            Quantity::Sin(Box::new(x))
                        } else {
                            Quantity::Cos(Box::new(x))
                        })
                    }
                    _ => match (self.resolve)(name) {
                        Ok(i) => Ok(Quantity::Param(i)),
                        Err((message, help)) => Err(ParseError {
                            offset: start,
                            message,
                            help,
                        }),
                    },
                }
            }
            Some(c) => Err(self.error(&format!("unexpected `{c}`"), None)),
            None => Err(self.error("the expression ends too early", None)),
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
    }
}
