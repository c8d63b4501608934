//! The vectorised `sin_cos` kernel of the generated code (`dynsym_core::codegen::trig`)
//! against `f64::sin_cos`: at most [`MAX_ULPS`] ulp and [`MAX_ABS`] absolute error over the
//! supported range |x| ≤ 2²⁰ (random, log-uniform and hard points), with at most [`MAX_OFF`]
//! of the results differing at all; exact at ±0 and tiny arguments; NaN for NaN, ±∞ and beyond
//! the range; the same bits for every lane count.

use dynsym_core::codegen::trig::compiled::sin_cos;
use dynsym_tests::Rng;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4};

/// The stated bound: within 1 ulp of `f64::sin_cos` (itself within an ulp of the exact value).
const MAX_ULPS: u64 = 1;
/// The stated absolute bound.
const MAX_ABS: f64 = 1.2e-16;
/// At most this fraction of the results differ from `f64::sin_cos` at all (about 3 % do: the
/// polynomials' last bit; an argument reduction that drops a term of its error makes it 15 %).
const MAX_OFF: f64 = 0.04;
/// The largest |x| the kernel reduces; beyond it both results are NaN.
const LIMIT: f64 = 1_048_576.0;

/// The distance in ulps between two doubles (across zero: the ulps on both sides summed).
fn ulps(a: f64, b: f64) -> u64 {
    let key = |x: f64| {
        let bits = x.to_bits() as i64;
        if bits < 0 { i64::MIN - bits } else { bits }
    };
    key(a).abs_diff(key(b))
}

/// The largest errors over a set of angles.
#[derive(Debug, Default)]
struct Errors {
    ulps: u64,
    abs: f64,
    /// The angle with the largest ulp error.
    worst: f64,
    /// How many results differ from `f64::sin_cos`, of how many.
    off: usize,
    of: usize,
}

impl Errors {
    fn add(&mut self, x: f64, got: f64, want: f64) {
        assert!(
            got.is_finite() && (-1.0..=1.0).contains(&got),
            "{got} at x = {x:e}"
        );
        let u = ulps(got, want);
        self.off += usize::from(u != 0);
        self.of += 1;
        if u > self.ulps {
            self.ulps = u;
            self.worst = x;
        }
        self.abs = self.abs.max((got - want).abs());
    }

    fn assert_within(&self, what: &str) {
        eprintln!("{what}: {self:?}");
        assert!(
            self.ulps <= MAX_ULPS
                && self.abs <= MAX_ABS
                && self.off as f64 <= MAX_OFF * self.of as f64,
            "{what}: {self:?} (bound {MAX_ULPS} ulp, {MAX_ABS:e}, {MAX_OFF} of the results off)"
        );
    }
}

/// The kernel over `xs`, `K` angles per call (the last call padded), against `f64::sin_cos`.
fn errors<const K: usize>(xs: &[f64]) -> Errors {
    let mut e = Errors::default();
    for chunk in xs.chunks(K) {
        let mut lanes = [0.0; K];
        lanes[..chunk.len()].copy_from_slice(chunk);
        let (s, c) = sin_cos(&lanes);
        for (i, &x) in chunk.iter().enumerate() {
            let (ws, wc) = x.sin_cos();
            e.add(x, s[i], ws);
            e.add(x, c[i], wc);
        }
    }
    e
}

fn uniform(n: usize, a: f64, seed: u64) -> Vec<f64> {
    let mut rng = Rng::new(seed);
    (0..n).map(|_| rng.uniform(-a, a)).collect()
}

/// `n` angles of random sign with |x| log-uniform in [10^lo, 10^hi].
fn log_uniform(n: usize, lo: f64, hi: f64, seed: u64) -> Vec<f64> {
    let mut rng = Rng::new(seed);
    (0..n)
        .map(|_| {
            let x = 10f64.powf(rng.uniform(lo, hi));
            if rng.next_u64() & 1 == 0 { x } else { -x }
        })
        .collect()
}

/// The doubles either side of `x`, and `x`.
fn neighbours(x: f64) -> [f64; 3] {
    [x.next_down(), x, x.next_up()]
}

#[test]
fn a_million_random_angles_within_1e4() {
    let e = errors::<8>(&uniform(1_000_000, 1e4, 11));
    e.assert_within("uniform |x| ≤ 1e4");
    let e = errors::<8>(&uniform(100_000, std::f64::consts::PI, 12));
    e.assert_within("uniform |x| ≤ π");
}

#[test]
fn log_uniform_angles_from_1e_300_to_the_limit() {
    let e = errors::<8>(&log_uniform(1_000_000, -300.0, 5.0, 13));
    e.assert_within("log-uniform 1e-300 ≤ |x| ≤ 1e5");
    let e = errors::<8>(&log_uniform(100_000, 5.0, LIMIT.log10(), 14));
    e.assert_within("log-uniform 1e5 ≤ |x| ≤ 2^20");
}

#[test]
fn multiples_of_a_quarter_turn_and_their_neighbours() {
    let mut xs = Vec::new();
    for k in -10_000i32..=10_000 {
        xs.extend(neighbours(f64::from(k) * FRAC_PI_2));
        xs.extend(neighbours(f64::from(k) * FRAC_PI_4));
    }
    // Every multiple of π/2 up to the limit (the doubles nearest them, where the reduced
    // argument is smallest).
    let top = (LIMIT / FRAC_PI_2) as i32;
    for k in 10_001..=top {
        xs.extend(neighbours(f64::from(k) * FRAC_PI_2));
        xs.extend(neighbours(-f64::from(k) * FRAC_PI_2));
    }
    xs.extend(neighbours(LIMIT).into_iter().take(2));
    xs.extend(neighbours(-LIMIT).into_iter().skip(1));
    let e = errors::<8>(&xs);
    e.assert_within("k·π/2, k·π/4 and neighbours");
    // sin(k·π/2) for even k is the tiny x − k·π/2 (the argument's own rounding): only an
    // accurate reduction gets it to an ulp.
    let (s, _) = sin_cos(&[10_000.0 * FRAC_PI_2]);
    let (want, _) = (10_000.0 * FRAC_PI_2).sin_cos();
    assert!(
        want.abs() < 1e-11 && ulps(s[0], want) <= MAX_ULPS,
        "{} {want}",
        s[0]
    );
}

#[test]
fn zeros_and_tiny_arguments_are_exact() {
    let xs = [
        0.0,
        -0.0,
        f64::from_bits(1),
        -f64::from_bits(1),
        1e-310,
        -1e-310,
        f64::MIN_POSITIVE,
        1e-300,
        -1e-300,
        1e-20,
        1.0e-9,
    ];
    let (s, c) = sin_cos(&xs);
    for (i, &x) in xs.iter().enumerate() {
        // Below 2⁻²⁶, sin x rounds to x and cos x to 1.
        assert_eq!(s[i].to_bits(), x.to_bits(), "sin {x:e} = {:e}", s[i]);
        assert_eq!(c[i], 1.0, "cos {x:e}");
    }
    let (s, c) = sin_cos(&[-0.0, 0.0]);
    assert!(s[0].is_sign_negative() && s[1].is_sign_positive());
    assert_eq!(c, [1.0, 1.0]);
}

#[test]
fn nan_infinities_and_huge_arguments_give_nan() {
    let xs = [
        f64::NAN,
        -f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::MAX,
        f64::MIN,
        LIMIT.next_up(),
        -LIMIT.next_up(),
        1.1e6,
        1e10,
        4.5e15,
        1e300,
    ];
    let (s, c) = sin_cos(&xs);
    for (i, &x) in xs.iter().enumerate() {
        assert!(s[i].is_nan() && c[i].is_nan(), "{x:e}: {} {}", s[i], c[i]);
    }
    // A NaN lane leaves its neighbours alone.
    let (s, c) = sin_cos(&[1.0, f64::NAN, 2.0]);
    assert_eq!((s[0], c[0]), 1f64.sin_cos());
    assert_eq!((s[2], c[2]), 2f64.sin_cos());
    assert!(s[1].is_nan() && c[1].is_nan());
}

/// Every lane count gives the bits of the one-lane kernel, within the bound.
fn same_bits<const K: usize>(seed: u64) {
    let xs = uniform(K * 1000, 10.0, seed);
    for chunk in xs.chunks_exact(K) {
        let lanes: [f64; K] = chunk.try_into().unwrap();
        let (s, c) = sin_cos(&lanes);
        for i in 0..K {
            let (s1, c1) = sin_cos(&[lanes[i]]);
            assert_eq!(
                (s[i].to_bits(), c[i].to_bits()),
                (s1[0].to_bits(), c1[0].to_bits()),
                "K = {K}, lane {i}, x = {}",
                lanes[i]
            );
        }
    }
    errors::<K>(&xs).assert_within(&format!("K = {K}"));
}

#[test]
fn every_lane_count_agrees() {
    same_bits::<1>(21);
    same_bits::<6>(22);
    same_bits::<7>(23);
    same_bits::<8>(24);
    same_bits::<13>(25);
    let (s, c) = sin_cos::<0>(&[]);
    assert_eq!((s.len(), c.len()), (0, 0));
}

/// The emitted kernel (private, as a generated module holds it) compiles without a warning in
/// a `#![no_std]` crate: it needs nothing outside `core`.
#[test]
fn emitted_kernel_compiles_under_no_std() {
    let kernel = dynsym_core::codegen::trig::module_tokens().to_string();
    let source = format!(
        "#![no_std]\n#![deny(warnings)]\nmod generated {{\n{kernel}\npub fn angles(q: &[f64; 7]) -> ([f64; 7], [f64; 7]) {{ trig::sin_cos(q) }}\n}}\npub use generated::angles;\n"
    );
    let dir = dynsym_tests::scratch("trig");
    let file = dir.join("kernel.rs");
    std::fs::write(&file, source).unwrap();
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let out = std::process::Command::new(rustc)
        .args([
            "--edition",
            "2024",
            "--crate-type",
            "lib",
            "--emit",
            "metadata",
            "-o",
        ])
        .arg(dir.join("libkernel.rmeta"))
        .arg(&file)
        .output()
        .expect("rustc runs");
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}
