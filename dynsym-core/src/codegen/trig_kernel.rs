/// The sines and cosines of `K` angles at once, `(sin x[i], cos x[i])` lane by lane.
///
/// Branch-free and dependency-free (only `core`): the angles go through in chunks of one
/// vector register's width, each chunk one loop over its lanes that LLVM vectorises. Cody–Waite
/// reduction by π/2 (k = round(2x/π) by adding 1.5·2⁵²), π/2 in three parts of at most 32 bits
/// (k·part exact) and a tail, error-free sums keeping x − k·π/2 to about 150 bits; fdlibm's
/// minimax polynomials on [−π/4, π/4] (degree 13 for sin, 14 for cos, their own error below
/// 2⁻⁵⁸) with the reduction's tail folded in; the quadrant chosen with masks from k's low bits.
///
/// Supported range |x| ≤ 2²⁰ (1 048 576 rad): there the results are at most 1 ulp (and 1.2e-16)
/// from `f64::sin_cos`, and equal to it in about 97 % of cases (tested on random, log-uniform
/// and every multiple of π/2). ±0 gives (±0, 1), a tiny or subnormal x gives (x, 1) exactly.
/// NaN, ±∞ and every |x| > 2²⁰ give (NaN, NaN): beyond the range k·part would not be exact.
#[inline(always)]
pub fn sin_cos<const K: usize>(x: &[f64; K]) -> ([f64; K], [f64; K]) {
    // The lanes of one vector register: the angles go through in chunks of this many (the last
    // padded with zeros), so each chunk is one straight run of packed operations. (With AVX-512
    // LLVM still splits a chunk of 8 into two 256-bit halves unless told
    // `-C target-feature=-prefer-256-bit`.)
    const W: usize = if cfg!(target_feature = "avx512f") {
        8
    } else if cfg!(target_feature = "avx") {
        4
    } else {
        2
    };
    let mut sin = [0.0; K];
    let mut cos = [0.0; K];
    let mut xs = x.chunks_exact(W);
    let mut ss = sin.chunks_exact_mut(W);
    let mut cs = cos.chunks_exact_mut(W);
    for ((x, s), c) in (&mut xs).zip(&mut ss).zip(&mut cs) {
        let mut lanes = [0.0; W];
        lanes.copy_from_slice(x);
        let (ls, lc) = sin_cos_lanes(&lanes);
        s.copy_from_slice(&ls);
        c.copy_from_slice(&lc);
    }
    // The last K mod W angles (a condition on K, not on the data).
    let x = xs.remainder();
    if !x.is_empty() {
        let n = x.len();
        let mut lanes = [0.0; W];
        lanes[..n].copy_from_slice(x);
        let (ls, lc) = sin_cos_lanes(&lanes);
        ss.into_remainder().copy_from_slice(&ls[..n]);
        cs.into_remainder().copy_from_slice(&lc[..n]);
    }
    (sin, cos)
}

/// [`sin_cos`] of one chunk of `W` angles: the loop over the lanes that LLVM vectorises.
#[inline(always)]
fn sin_cos_lanes<const W: usize>(x: &[f64; W]) -> ([f64; W], [f64; W]) {
    // 2/π, and 1.5·2⁵²: adding it rounds to an integer, whose low bits land in the mantissa.
    const FRAC_2_PI: f64 = f64::from_bits(0x3FE4_5F30_6DC9_C883);
    const ROUND: f64 = 6_755_399_441_055_744.0;
    // π/2 = P1 + P2 + P3 + P3T; P1, P2 and P3 have at most 32 significant bits.
    const P1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
    const P2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000);
    const P3: f64 = f64::from_bits(0x3BA3_198A_2E00_0000);
    const P3T: f64 = f64::from_bits(0x397B_839A_2520_49C1);
    // The largest |x| reduced (k stays below 2²⁰, so k·P1, k·P2, k·P3 are exact).
    const LIMIT: f64 = 1_048_576.0;
    // fdlibm's k_sin.c and k_cos.c: "Copyright (C) 1993 by Sun Microsystems, Inc. All rights
    // reserved. Developed at SunPro, a Sun Microsystems, Inc. business. Permission to use,
    // copy, modify, and distribute this software is freely granted, provided that this notice
    // is preserved."
    const S1: f64 = f64::from_bits(0xBFC5_5555_5555_5549);
    const S2: f64 = f64::from_bits(0x3F81_1111_1110_F8A6);
    const S3: f64 = f64::from_bits(0xBF2A_01A0_19C1_61D5);
    const S4: f64 = f64::from_bits(0x3EC7_1DE3_57B1_FE7D);
    const S5: f64 = f64::from_bits(0xBE5A_E5E6_8A2B_9CEB);
    const S6: f64 = f64::from_bits(0x3DE5_D93A_5ACF_D57C);
    const C1: f64 = f64::from_bits(0x3FA5_5555_5555_554C);
    const C2: f64 = f64::from_bits(0xBF56_C16C_16C1_5177);
    const C3: f64 = f64::from_bits(0x3EFA_01A0_19CB_1590);
    const C4: f64 = f64::from_bits(0xBE92_7E4F_809C_52AD);
    const C5: f64 = f64::from_bits(0x3E21_EE9E_BDB4_B1C4);
    const C6: f64 = f64::from_bits(0xBDA8_FAE9_BE88_38D4);
    const SIGN: u64 = 0x8000_0000_0000_0000;
    const QUIET_NAN: u64 = 0x7FF8_0000_0000_0000;

    let mut sin = [0.0; W];
    let mut cos = [0.0; W];
    for ((&x, sin), cos) in x.iter().zip(sin.iter_mut()).zip(cos.iter_mut()) {
        // Outside the range (NaN and ±∞ included), x becomes NaN and so do both results.
        let inside = f64::from_bits(x.to_bits() & !SIGN) <= LIMIT;
        let x = f64::from_bits(x.to_bits() | (QUIET_NAN & !(inside as u64).wrapping_neg()));

        // k = round(2x/π), and r + y = x − k·π/2 with |r| ≤ π/4 (about), |y| ≤ ulp(r).
        let t = x * FRAC_2_PI + ROUND;
        let quadrant = t.to_bits();
        let k = t - ROUND;
        let a = x - k * P1; // exact (Sterbenz)
        // Two fast two-sums, s + e1 = a − k·P2 and r + e2 = s − k·P3 exactly: either the first
        // addend is the larger, or the sum is exact (it then spans at most 52 bits: |k·P2| <
        // 2⁻¹⁴ with its last bit at 2⁻⁶⁵, a a multiple of 2⁻⁵³; |k·P3| < 2⁻⁴⁸, s a multiple
        // of 2⁻⁶⁵ and k·P3 of 2⁻⁹⁶) and the error term comes out 0.
        let b = -(k * P2); // exact
        let s = a + b;
        let e1 = b - (s - a);
        let b = -(k * P3); // exact
        let r = s + b;
        let e2 = b - (r - s);
        let y = (e1 + e2) - k * P3T;

        // sin(r + y) and cos(r + y) (fdlibm's kernels with the tail y).
        let z = r * r;
        let w = z * z;
        let v = z * r;
        let ps = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
        let sin_r = r - ((z * (0.5 * y - v * ps) - y) - v * S1);
        let pc = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
        let hz = 0.5 * z;
        let one_hz = 1.0 - hz;
        let cos_r = one_hz + (((1.0 - one_hz) - hz) + (z * pc - r * y));

        // Quadrant k mod 4: sin x = sin r, cos r, −sin r, −cos r; cos x = cos r, −sin r,
        // −cos r, sin r.
        let swap = (quadrant & 1).wrapping_neg();
        let (sb, cb) = (sin_r.to_bits(), cos_r.to_bits());
        let sin_bits = (sb & !swap) | (cb & swap);
        let cos_bits = (cb & !swap) | (sb & swap);
        *sin = f64::from_bits(sin_bits ^ ((quadrant & 2) << 62));
        *cos = f64::from_bits(cos_bits ^ ((quadrant.wrapping_add(1) & 2) << 62));
    }
    (sin, cos)
}
