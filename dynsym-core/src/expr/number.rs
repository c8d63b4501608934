//! Exact rational constants, with a floating-point fallback.
//!
//! Robot data are decimals (`0.4318`, `17.4`), so they are read as exact rationals and the whole
//! derivation cancels exactly (`½`, `a1 − a1`, `sin² + cos²`). Numerator and denominator are
//! `i128`; an operation that would overflow them gives a [`Number::Float`] instead, which is
//! still exact to double precision and only loses the guarantee of exact cancellation.

use std::cell::Cell;
use std::cmp::Ordering;
use std::fmt;
use std::hash::{Hash, Hasher};

thread_local! {
    static FALLBACKS: Cell<u64> = const { Cell::new(0) };
}

/// How many operations on exact rationals have overflowed `i128` on this thread and given a
/// [`Number::Float`] instead (see [`crate::expr::Pool::rational_fallbacks`]).
pub(crate) fn fallbacks() -> u64 {
    FALLBACKS.with(Cell::get)
}

/// Records one fallback from exact rationals to `f64`.
fn fell_back() {
    FALLBACKS.with(|c| c.set(c.get() + 1));
}

/// A constant: an exact rational `num/den` (`den > 0`, lowest terms) or a float (finite for
/// every valid description; see [`Number::float`]).
#[derive(Clone, Copy, Debug)]
pub enum Number {
    /// `num / den`, `den > 0`, `gcd(num, den) = 1`.
    Rat(i128, i128),
    /// A float (`-0.0` is stored as `0.0`); non-finite only after an overflow.
    Float(f64),
}

impl PartialEq for Number {
    fn eq(&self, other: &Self) -> bool {
        match (self, other) {
            (Number::Rat(a, b), Number::Rat(c, d)) => a == c && b == d,
            (Number::Float(x), Number::Float(y)) => x.to_bits() == y.to_bits(),
            _ => false,
        }
    }
}

impl Eq for Number {}

impl Hash for Number {
    fn hash<H: Hasher>(&self, state: &mut H) {
        match self {
            Number::Rat(a, b) => {
                0u8.hash(state);
                a.hash(state);
                b.hash(state);
            }
            Number::Float(x) => {
                1u8.hash(state);
                x.to_bits().hash(state);
            }
        }
    }
}

/// `gcd(|a|, |b|)` by the binary algorithm (no divisions: this is the hot path of exact
/// arithmetic), in 64 bits when both fit.
fn gcd(a: i128, b: i128) -> i128 {
    let (a, b) = (a.unsigned_abs(), b.unsigned_abs());
    if a == 0 {
        return b as i128;
    }
    if b == 0 || a == 1 || b == 1 {
        return if b == 0 { a as i128 } else { 1 };
    }
    if let (Ok(x), Ok(y)) = (u64::try_from(a), u64::try_from(b)) {
        return binary_gcd_u64(x, y) as i128;
    }
    binary_gcd_u128(a, b) as i128
}

/// Stein's binary gcd of two non-zero numbers, one function per width (the 64-bit one is the
/// common, fast case).
macro_rules! binary_gcd {
    ($name:ident, $t:ty) => {
        fn $name(mut a: $t, mut b: $t) -> $t {
            let shift = (a | b).trailing_zeros();
            a >>= a.trailing_zeros();
            loop {
                b >>= b.trailing_zeros();
                if a > b {
                    std::mem::swap(&mut a, &mut b);
                }
                b -= a;
                if b == 0 {
                    return a << shift;
                }
            }
        }
    };
}

binary_gcd!(binary_gcd_u64, u64);
binary_gcd!(binary_gcd_u128, u128);

/// Relative tolerance under which two float coefficients count as equal when simplifying.
pub(crate) const FLOAT_MATCH_TOLERANCE: f64 = 1e-13;

impl Number {
    /// Zero.
    pub const ZERO: Number = Number::Rat(0, 1);
    /// One.
    pub(crate) const ONE: Number = Number::Rat(1, 1);
    /// Minus one.
    pub(crate) const MINUS_ONE: Number = Number::Rat(-1, 1);

    /// An integer.
    pub(crate) fn int(n: i64) -> Number {
        Number::Rat(n as i128, 1)
    }

    /// `num / den` in lowest terms. A zero `den` gives the non-finite float `num / 0` (see
    /// [`Number::float`]).
    pub fn rational(num: i128, den: i128) -> Number {
        Self::make(num, den).unwrap_or_else(|| {
            if den != 0 {
                fell_back();
            }
            Number::Float(num as f64 / den as f64)
        })
    }

    fn make(num: i128, den: i128) -> Option<Number> {
        if den == 0 {
            return None;
        }
        if den == 1 {
            return Some(Number::Rat(num, 1));
        }
        let g = gcd(num, den);
        let (mut n, mut d) = (num / g, den / g);
        if d < 0 {
            n = n.checked_neg()?;
            d = d.checked_neg()?;
        }
        Some(Number::Rat(n, d))
    }

    /// A float, kept as a float (`-0.0` becomes `0.0`).
    ///
    /// Arithmetic that overflows `f64` (or divides by an exact zero) gives an infinite or NaN
    /// float rather than panicking: the loaders bound every input field by
    /// [`crate::robot::MAX_MAGNITUDE`] so that valid descriptions stay finite, and every
    /// emitter (code generation, LaTeX) checks [`Number::is_finite`] and refuses to print one.
    pub fn float(x: f64) -> Number {
        Number::Float(if x == 0.0 { 0.0 } else { x })
    }

    /// Whether this is finite (always, for a rational).
    pub fn is_finite(self) -> bool {
        match self {
            Number::Rat(..) => true,
            Number::Float(x) => x.is_finite(),
        }
    }

    /// The exact rational of the shortest decimal that reads back as `x` (`0.1` is `1/10`), or
    /// the float itself when that decimal does not fit.
    pub fn from_decimal(x: f64) -> Number {
        if x == 0.0 {
            return Number::ZERO;
        }
        let text = format!("{x:e}");
        let (mantissa, exponent) = text.split_once('e').unwrap_or((&text, "0"));
        let exponent: i32 = exponent.parse().unwrap_or(0);
        let negative = mantissa.starts_with('-');
        let mantissa = mantissa.trim_start_matches('-');
        let (int_part, frac_part) = mantissa.split_once('.').unwrap_or((mantissa, ""));
        let digits = format!("{int_part}{frac_part}");
        let scale = exponent - frac_part.len() as i32;
        let Ok(mut num) = digits.parse::<i128>() else {
            return Number::float(x);
        };
        if negative {
            num = -num;
        }
        let pow10 = |k: u32| 10i128.checked_pow(k);
        let result = if scale >= 0 {
            pow10(scale as u32)
                .and_then(|p| num.checked_mul(p))
                .map(|n| Number::Rat(n, 1))
        } else {
            pow10((-scale) as u32).and_then(|p| Self::make(num, p))
        };
        result.unwrap_or(Number::float(x))
    }

    /// The value as a float.
    pub fn to_f64(self) -> f64 {
        match self {
            Number::Rat(n, d) => n as f64 / d as f64,
            Number::Float(x) => x,
        }
    }

    /// Whether this is exactly zero.
    pub fn is_zero(self) -> bool {
        match self {
            Number::Rat(n, _) => n == 0,
            Number::Float(x) => x == 0.0,
        }
    }

    /// Whether this is exactly one.
    pub(crate) fn is_one(self) -> bool {
        match self {
            Number::Rat(n, d) => n == 1 && d == 1,
            Number::Float(x) => x == 1.0,
        }
    }

    /// Whether this is negative.
    pub(crate) fn is_negative(self) -> bool {
        match self {
            Number::Rat(n, _) => n < 0,
            Number::Float(x) => x < 0.0,
        }
    }

    /// Whether this is an exact integer, and which.
    pub(crate) fn as_integer(self) -> Option<i128> {
        match self {
            Number::Rat(n, 1) => Some(n),
            _ => None,
        }
    }

    /// `1 / self`; `self` must not be zero.
    pub(crate) fn recip(self) -> Number {
        match self {
            Number::Rat(n, d) => Self::make(d, n).unwrap_or_else(|| {
                if n != 0 {
                    fell_back();
                }
                Number::float(d as f64 / n as f64)
            }),
            Number::Float(x) => Number::float(1.0 / x),
        }
    }

    /// `self ^ n`: by repeated multiplication up to the 16th power, by squaring beyond (so a
    /// large `n` takes `O(log n)` products).
    pub fn powi(self, n: i32) -> Number {
        let base = if n < 0 { self.recip() } else { self };
        let k = n.unsigned_abs();
        if k > 16 {
            let half = base.powi(i32::try_from(k / 2).expect("half of an i32 fits"));
            let square = half * half;
            return if k % 2 == 1 { square * base } else { square };
        }
        let mut result = Number::ONE;
        for _ in 0..k {
            result = result * base;
        }
        result
    }

    /// Equality for simplification: exact for rationals, within `FLOAT_MATCH_TOLERANCE`
    /// (relative) when either side is a float.
    pub fn matches(self, other: Number) -> bool {
        match (self, other) {
            (Number::Rat(..), Number::Rat(..)) => self == other,
            _ => {
                let (x, y) = (self.to_f64(), other.to_f64());
                (x - y).abs() <= FLOAT_MATCH_TOLERANCE * x.abs().max(y.abs())
            }
        }
    }

    /// A total order used only to make output deterministic.
    pub fn total_cmp(&self, other: &Number) -> Ordering {
        self.to_f64().total_cmp(&other.to_f64())
    }
}

impl std::ops::Neg for Number {
    type Output = Number;
    fn neg(self) -> Number {
        match self {
            Number::Rat(n, d) => match n.checked_neg() {
                Some(m) => Number::Rat(m, d),
                None => {
                    fell_back();
                    Number::float(-(n as f64) / d as f64)
                }
            },
            Number::Float(x) => Number::float(-x),
        }
    }
}

impl std::ops::Add for Number {
    type Output = Number;
    fn add(self, other: Number) -> Number {
        if let (Number::Rat(a, b), Number::Rat(c, d)) = (self, other) {
            if b == 1 && d == 1 {
                if let Some(s) = a.checked_add(c) {
                    return Number::Rat(s, 1);
                }
            } else {
                // Knuth's form: with g = gcd(b, d) the result reduces by gcd(t, g) alone.
                let g = if b == d { b } else { gcd(b, d) };
                let exact = (|| {
                    let t = a.checked_mul(d / g)?.checked_add(c.checked_mul(b / g)?)?;
                    let g2 = if g == 1 { 1 } else { gcd(t, g).max(1) };
                    let den = (b / g).checked_mul(d / g2)?;
                    Some(Number::Rat(t / g2, den))
                })();
                if let Some(r) = exact {
                    return if r.is_zero() { Number::ZERO } else { r };
                }
            }
            fell_back();
        }
        Number::float(self.to_f64() + other.to_f64())
    }
}

impl std::ops::Sub for Number {
    type Output = Number;
    fn sub(self, other: Number) -> Number {
        self + -other
    }
}

impl std::ops::Mul for Number {
    type Output = Number;
    fn mul(self, other: Number) -> Number {
        if let (Number::Rat(a, b), Number::Rat(c, d)) = (self, other) {
            if b == 1 && d == 1 {
                if let Some(p) = a.checked_mul(c) {
                    return Number::Rat(p, 1);
                }
            } else {
                let g1 = if d == 1 { 1 } else { gcd(a, d).max(1) };
                let g2 = if b == 1 { 1 } else { gcd(c, b).max(1) };
                let exact = (|| {
                    // Cross-cancelled factors of reduced fractions give a reduced fraction.
                    let n = (a / g1).checked_mul(c / g2)?;
                    let den = (b / g2).checked_mul(d / g1)?;
                    Some(if n == 0 {
                        Number::ZERO
                    } else {
                        Number::Rat(n, den)
                    })
                })();
                if let Some(r) = exact {
                    return r;
                }
            }
            fell_back();
        }
        Number::float(self.to_f64() * other.to_f64())
    }
}

impl std::ops::Div for Number {
    type Output = Number;
    /// `self / other`; `other` must not be zero.
    fn div(self, other: Number) -> Number {
        std::ops::Mul::mul(self, other.recip())
    }
}

impl fmt::Display for Number {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Number::Rat(n, 1) => write!(f, "{n}"),
            Number::Rat(n, d) => {
                // A decimal denominator (2^a 5^b) prints as a decimal, others as a fraction.
                let mut rest = *d;
                while rest % 2 == 0 {
                    rest /= 2;
                }
                while rest % 5 == 0 {
                    rest /= 5;
                }
                if rest == 1 && *d > 2 {
                    write!(f, "{}", *n as f64 / *d as f64)
                } else {
                    write!(f, "{n}/{d}")
                }
            }
            Number::Float(x) => write!(f, "{x:?}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimals_are_exact() {
        assert_eq!(Number::from_decimal(0.1), Number::Rat(1, 10));
        assert_eq!(Number::from_decimal(-0.4318), Number::Rat(-2159, 5000));
        assert_eq!(Number::from_decimal(17.4), Number::Rat(87, 5));
        assert_eq!(Number::from_decimal(1.5e-4), Number::Rat(3, 20000));
        assert_eq!(Number::from_decimal(2500.0), Number::Rat(2500, 1));
    }

    #[test]
    fn arithmetic_is_exact_and_falls_back() {
        let half = Number::rational(1, 2);
        assert_eq!(half + half, Number::ONE);
        assert_eq!(half * Number::int(4), Number::int(2));
        assert_eq!(Number::rational(2, -4), Number::Rat(-1, 2));
        let big = Number::Rat(i128::MAX / 3, 1);
        let before = fallbacks();
        assert!(matches!(big * big, Number::Float(_)));
        assert_eq!(fallbacks(), before + 1);
        assert_eq!(Number::rational(3, 7).powi(-2), Number::Rat(49, 9));
    }
}

#[cfg(test)]
mod gcd_tests {
    #[test]
    fn binary_gcd_agrees_with_euclid() {
        fn euclid(mut a: i128, mut b: i128) -> i128 {
            a = a.abs();
            b = b.abs();
            while b != 0 {
                (a, b) = (b, a % b);
            }
            a
        }
        let cases = [
            (0, 5),
            (5, 0),
            (12, 18),
            (-12, 18),
            (1 << 70, 3 << 40),
            (i128::MAX, 7),
            (10i128.pow(30), 4 * 10i128.pow(20)),
            (97, 89),
        ];
        for (a, b) in cases {
            assert_eq!(super::gcd(a, b), euclid(a, b), "gcd({a}, {b})");
        }
    }
}
