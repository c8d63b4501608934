//! The vectorised trigonometry of the generated code: one branch-free, dependency-free
//! `sin_cos` over the array of a function's angles, emitted verbatim into every generated
//! module (its source is `KERNEL`, the file `trig_kernel.rs`).
//!
//! `sin_cos<const K: usize>(x: &[f64; K]) -> ([f64; K], [f64; K])` reduces each angle by π/2
//! (Cody–Waite, π/2 in three exact parts and a tail, error-free sums) and evaluates fdlibm's
//! minimax polynomials, the quadrant chosen with bit masks: one loop over the lanes without a
//! data-dependent branch, which LLVM vectorises (packed `mulpd`/`addpd`, or `vmulpd` with AVX).
//!
//! Accuracy, as tested against `f64::sin_cos` (`tests/tests/suite/trig.rs` and the unit tests here):
//! at most 1 ulp and 1.2e-16 absolute for |x| ≤ 2²⁰ = 1 048 576 rad, the supported range
//! (about 3 % of the results differ from `f64::sin_cos`, by that ulp); (±0, 1) for ±0, (x, 1)
//! for tiny and subnormal x; NaN, ±∞ and every |x| > 2²⁰ give (NaN, NaN) in both results, never
//! a finite value outside [−1, 1].
//!
//! Why it exists is speed: over the six or seven angles of an arm the lanes beat one
//! `f64::sin_cos` call per angle, more so with wider vectors (`-C target-cpu=native`).
//! `cargo bench -p dynsym-tests --bench trig` measures it against `f64::sin_cos` in the same run.

/// The kernel's source: one `pub fn sin_cos<const K: usize>`, using nothing outside `core`.
pub(crate) const KERNEL: &str = include_str!("trig_kernel.rs");

/// The kernel as a generated module holds it: a private `mod trig` of `KERNEL`'s items, so
/// that the module's functions call `trig::sin_cos(&[…])`.
pub fn module_tokens() -> proc_macro2::TokenStream {
    // Tokens, not a parsed `syn::File`: the kernel has no inner attributes, and parsing items
    // would need syn's `full` feature on the derive's path.
    let items: proc_macro2::TokenStream = KERNEL.parse().expect("the trigonometry kernel lexes");
    quote::quote! {
        /// The sines and cosines of a function's angles, all at once: branch-free arithmetic
        /// that the compiler vectorises across the angles (within 1 ulp of std's for
        /// |angle| ≤ 2²⁰ rad; NaN beyond, and for NaN or infinite angles).
        ///
        /// The polynomial coefficients are fdlibm's (`k_sin.c`, `k_cos.c`): "Copyright (C)
        /// 1993 by Sun Microsystems, Inc. All rights reserved. Developed at SunPro, a Sun
        /// Microsystems, Inc. business. Permission to use, copy, modify, and distribute this
        /// software is freely granted, provided that this notice is preserved."
        #[allow(
            clippy::inline_always,
            clippy::unreadable_literal,
            clippy::excessive_precision,
            clippy::cast_lossless,
            clippy::many_single_char_names,
            clippy::similar_names
        )]
        mod trig {
            #items
        }
    }
}

/// The kernel compiled here, for tests, benchmarks and `dynsym eval`: the very source that
/// [`module_tokens`] emits.
pub mod compiled {
    include!("trig_kernel.rs");
}

#[cfg(test)]
mod tests {
    use super::compiled::sin_cos;
    use super::module_tokens;

    /// The distance in ulps between two finite doubles of the same sign (or ±0).
    fn ulps(a: f64, b: f64) -> u64 {
        let key = |x: f64| {
            let bits = x.to_bits() as i64;
            if bits < 0 { i64::MIN - bits } else { bits }
        };
        key(a).abs_diff(key(b))
    }

    #[test]
    fn agrees_with_std_on_a_sweep() {
        let x: [f64; 1000] = core::array::from_fn(|i| (i as f64 - 500.0) * 0.0137);
        let (s, c) = sin_cos(&x);
        for i in 0..1000 {
            let (es, ec) = x[i].sin_cos();
            assert!(ulps(s[i], es) <= 1, "sin {} = {} not {es}", x[i], s[i]);
            assert!(ulps(c[i], ec) <= 1, "cos {} = {} not {ec}", x[i], c[i]);
        }
    }

    #[test]
    fn special_values() {
        let (s, c) = sin_cos(&[
            0.0,
            -0.0,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            1e-310,
        ]);
        assert_eq!((s[0].to_bits(), c[0]), (0.0f64.to_bits(), 1.0));
        assert_eq!((s[1].to_bits(), c[1]), ((-0.0f64).to_bits(), 1.0));
        for i in 2..5 {
            assert!(s[i].is_nan() && c[i].is_nan(), "{i}: {} {}", s[i], c[i]);
        }
        assert_eq!((s[5], c[5]), (1e-310, 1.0));
    }

    #[test]
    fn tokens_are_the_private_kernel() {
        let text = module_tokens().to_string();
        assert!(text.contains("fn sin_cos < const K : usize >"), "{text}");
        // A private module: its `pub` items reach only the generated module around it.
        assert!(
            text.contains("mod trig {") && !text.contains("pub mod"),
            "{text}"
        );
        // Nothing outside `core` (no path into `std` or `alloc`; the docs may name std).
        assert!(
            !text.contains("std ::") && !text.contains("alloc ::"),
            "{text}"
        );
        assert!(!text.contains("use "), "{text}");
    }
}
