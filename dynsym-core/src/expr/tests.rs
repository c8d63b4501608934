use super::*;

fn sym(p: &mut Pool, name: &str) -> ExprId {
    p.var(name)
}

/// `sin(x)^2 + cos(x)^2` style checks through one helper: build both sides, simplify, compare ids.
fn check_simplify(p: &mut Pool, lhs: ExprId, rhs: ExprId) {
    let l = p.simplify(lhs);
    let r = p.simplify(rhs);
    assert_eq!(p.to_text(l), p.to_text(r));
    assert_eq!(l, r);
}

#[test]
fn hash_consing_shares_equal_expressions() {
    let mut p = Pool::new();
    let x = sym(&mut p, "x");
    let y = sym(&mut p, "y");
    let a = p.add(x, y);
    let b = p.add(y, x);
    assert_eq!(a, b);
    let m1 = p.mul(x, y);
    let m2 = p.mul(y, x);
    assert_eq!(m1, m2);
    assert!(p.stats().shared > 0);
}

#[test]
fn constants_fold_and_like_terms_collect() {
    let mut p = Pool::new();
    let x = sym(&mut p, "x");
    let half = p.num(Number::rational(1, 2));
    let hx = p.mul(half, x);
    let s = p.add(hx, hx);
    assert_eq!(s, x);
    let d = p.sub(x, x);
    assert_eq!(d, p.zero());
    let two = p.int(2);
    let three = p.int(3);
    let five = p.add(two, three);
    assert_eq!(p.as_number(five), Some(Number::int(5)));
    let xx = p.mul(x, x);
    let x2 = p.pow(x, 2);
    assert_eq!(xx, x2);
    let xinv = p.pow(x, -1);
    assert_eq!(p.mul(x, xinv), p.one());
}

#[test]
fn pythagoras_collapses() {
    let mut p = Pool::new();
    let q = sym(&mut p, "q");
    let m = sym(&mut p, "m");
    let s = p.sin(q);
    let c = p.cos(q);
    let s2 = p.pow(s, 2);
    let c2 = p.pow(c, 2);
    let sum = p.add(s2, c2);
    let one = p.one();
    check_simplify(&mut p, sum, one);
    // m s² + m c² + m → 2m
    let ms2 = p.mul(m, s2);
    let mc2 = p.mul(m, c2);
    let lhs = p.add_all(&[ms2, mc2, m]);
    let rhs = p.scale(m, Number::int(2));
    check_simplify(&mut p, lhs, rhs);
    // m − m s² → m c²
    let lhs = p.sub(m, ms2);
    check_simplify(&mut p, lhs, mc2);
    // nested: s2² s3² + s2² c3² + c2² → 1
    let r = sym(&mut p, "r");
    let sr = p.sin(r);
    let cr = p.cos(r);
    let sr2 = p.pow(sr, 2);
    let cr2 = p.pow(cr, 2);
    let t1 = p.mul(s2, sr2);
    let t2 = p.mul(s2, cr2);
    let lhs = p.add_all(&[t1, t2, c2]);
    check_simplify(&mut p, lhs, one);
}

#[test]
fn trig_of_special_angles() {
    let mut p = Pool::new();
    let q = sym(&mut p, "q");
    let pi = p.pi();
    let half_pi = p.scale(pi, Number::rational(1, 2));
    let arg = p.add(q, half_pi);
    let sin_shifted = p.sin(arg);
    let cos_q = p.cos(q);
    assert_eq!(sin_shifted, cos_q);
    let cos_shifted = p.cos(arg);
    let sin_q = p.sin(q);
    let minus_sin = p.neg(sin_q);
    assert_eq!(cos_shifted, minus_sin);
    let negq = p.neg(q);
    let s = p.sin(negq);
    assert_eq!(s, minus_sin);
    let c = p.cos(negq);
    assert_eq!(c, cos_q);
    let zero = p.zero();
    assert_eq!(p.cos(zero), p.one());
    let pi_2 = p.sin(half_pi);
    assert_eq!(pi_2, p.one());
    assert_eq!(p.cos(pi), p.int(-1));
}

#[test]
fn expansion_distributes() {
    let mut p = Pool::new();
    let x = sym(&mut p, "x");
    let y = sym(&mut p, "y");
    let s = p.add(x, y);
    let sq = p.pow(s, 2);
    let e = p.expand(sq);
    let xx = p.mul(x, x);
    let yy = p.mul(y, y);
    let xy = p.mul(x, y);
    let xy2 = p.scale(xy, Number::int(2));
    let want = p.add_all(&[xx, yy, xy2]);
    assert_eq!(e, want);
    assert_eq!(p.mul_expanded(s, s), want);
}

#[test]
fn derivatives() {
    let mut p = Pool::new();
    let q1 = sym(&mut p, "q1");
    let q2 = sym(&mut p, "q2");
    let a = sym(&mut p, "a");
    let s1 = p.symbol("q1");
    let sum = p.add(q1, q2);
    let c12 = p.cos(sum);
    let term = p.mul(a, c12);
    let d = p.diff(term, s1);
    let d = p.simplify(d);
    let s12 = p.sin(sum);
    let want = p.mul(a, s12);
    let want = p.neg(want);
    assert_eq!(d, want);
    // d/dq1 (q1^3) = 3 q1^2
    let cube = p.pow(q1, 3);
    let d = p.diff(cube, s1);
    let sq = p.pow(q1, 2);
    let want = p.scale(sq, Number::int(3));
    assert_eq!(d, want);
}

#[test]
fn tape_evaluates() {
    let mut p = Pool::new();
    let x = sym(&mut p, "x");
    let y = sym(&mut p, "y");
    let sx = p.sin(x);
    let prod = p.mul(sx, y);
    let y2 = p.pow(y, 2);
    let e = p.add_all(&[prod, y2]);
    let half = p.num(Number::rational(1, 2));
    let e = p.add(e, half);
    let tape = Tape::new(&p, &[e, prod]);
    let vals = tape.eval(&[0.3, 2.0]);
    assert!((vals[0] - (0.3f64.sin() * 2.0 + 4.0 + 0.5)).abs() < 1e-15);
    assert!((vals[1] - 0.3f64.sin() * 2.0).abs() < 1e-15);
    // Every node's value in one pass is the tape's, bit for bit.
    let all = p.values(&[0.3, 2.0]);
    assert_eq!(all[e.index()].to_bits(), vals[0].to_bits());
    assert_eq!(all[prod.index()].to_bits(), vals[1].to_bits());
}

#[test]
fn constants_are_stored_once_and_compared_by_id() {
    // A term's coefficient is an id into the pool's table of distinct numbers: many sums over
    // the same few constants add no constant, and equal sums still share one node.
    let mut p = Pool::new();
    let xs: Vec<ExprId> = (0..50).map(|i| sym(&mut p, &format!("x{i}"))).collect();
    let before = p.bytes();
    let k = Number::from_decimal(0.0375);
    let first = p.scale(xs[0], k);
    let with_constant = p.bytes() - before;
    let mut sums = Vec::new();
    for w in xs.windows(2) {
        let a = p.scale(w[0], k);
        let b = p.scale(w[1], -k);
        sums.push(p.add(a, b));
    }
    let again = {
        let a = p.scale(xs[0], k);
        let b = p.scale(xs[1], -k);
        p.add(a, b)
    };
    assert_eq!(again, sums[0]);
    assert_eq!(p.scale(xs[0], k), first);
    // 97 one-term sums (48 of k, 49 of -k) and 49 two-term ones, of 8-byte terms; one more
    // constant (-k).
    assert_eq!(
        p.bytes() - before - with_constant,
        (97 + 49) * super::NODE_BYTES + (97 + 2 * 49) * 8 + super::NUMBER_BYTES
    );
    let Node::Add(_, ts) = p.node(sums[0]) else {
        panic!("a sum")
    };
    assert_eq!(std::mem::size_of_val(&ts[0]), 8);
    assert_eq!(p.number(ts[0].1), k);
    assert_eq!(p.number(ts[1].1), -k);
}

#[test]
fn display_is_readable() {
    let mut p = Pool::new();
    let m = sym(&mut p, "m");
    let a = sym(&mut p, "a");
    let q = sym(&mut p, "q");
    let c = p.cos(q);
    let t = p.mul_all(&[m, a, c]);
    let t = p.scale(t, Number::int(-2));
    let a2 = p.pow(a, 2);
    let e = p.add(a2, t);
    let text = p.to_text(e);
    assert!(
        text == "a^2 - 2*m*a*cos(q)" || text == "-2*m*a*cos(q) + a^2",
        "{text}"
    );
}

#[test]
fn a_budget_stops_expansion_and_memoises_nothing_past_it() {
    let mut p = Pool::new();
    let vars: Vec<ExprId> = ["a", "b", "c", "d", "e"].iter().map(|n| p.var(n)).collect();
    let s = p.add_all(&vars);
    let big = p.pow(s, 16);
    let tight = Budget {
        max_terms: 1000,
        max_work: u64::MAX,
    };
    assert_eq!(p.expand_within(big, tight), None);
    let (_, exceeded) = p.with_budget(tight, |p| p.expand(big));
    assert!(matches!(
        exceeded,
        Some(Exceeded::Terms { limit: 1000, .. })
    ));
    // Outside the budget the expansion is whole: C(20, 4) = 4845 terms, none memoised short.
    let e = p.expand(big);
    assert_eq!(p.terms(e).len(), 4845);
    let roomy = Budget {
        max_terms: 5000,
        max_work: u64::MAX,
    };
    assert_eq!(p.expand_within(big, roomy), Some(e));
    // The work limit, and nesting: the inner budget's work counts towards the outer one.
    let work = Budget {
        max_terms: usize::MAX,
        max_work: 100,
    };
    let s2 = p.add_all(&vars[..4]);
    let big2 = p.pow(s2, 8);
    let ((_, inner), outer) = p.with_budget(work, |p| p.with_budget(roomy, |p| p.expand(big2)));
    assert_eq!(inner, None);
    assert_eq!(outer, Some(Exceeded::Work { limit: 100 }));
    assert_eq!(p.budget_exceeded(), None);
}

#[test]
fn angle_sums_fold_back() {
    // cos a cos b − sin a sin b → cos(a + b); sin a cos b − cos a sin b → sin(a − b); and a
    // three-angle product, multiplied out, folds back into one cosine.
    let mut p = Pool::new();
    let (a, b, c, m) = (
        sym(&mut p, "a"),
        sym(&mut p, "b"),
        sym(&mut p, "c"),
        sym(&mut p, "m"),
    );
    let (ca, sa, cb, sb) = (p.cos(a), p.sin(a), p.cos(b), p.sin(b));
    let x = p.mul_all(&[m, ca, cb]);
    let y = p.mul_all(&[m, sa, sb]);
    let lhs = p.sub(x, y);
    let ab = p.add(a, b);
    let cab = p.cos(ab);
    let rhs = p.mul(m, cab);
    check_simplify(&mut p, lhs, rhs);
    let x = p.mul(sa, cb);
    let y = p.mul(ca, sb);
    let lhs = p.sub(x, y);
    let a_b = p.sub(a, b);
    let rhs = p.sin(a_b);
    check_simplify(&mut p, lhs, rhs);
    // cos(a + b + c) from the rotation products' expansion.
    let (cc, sc) = (p.cos(c), p.sin(c));
    let cos_ab = {
        let u = p.mul(ca, cb);
        let v = p.mul(sa, sb);
        p.sub(u, v)
    };
    let sin_ab = {
        let u = p.mul(sa, cb);
        let v = p.mul(ca, sb);
        p.add(u, v)
    };
    let u = p.mul_expanded(cos_ab, cc);
    let v = p.mul_expanded(sin_ab, sc);
    let lhs = p.sub(u, v);
    let abc = p.add(ab, c);
    let rhs = p.cos(abc);
    check_simplify(&mut p, lhs, rhs);
    // Unequal coefficients do not fold.
    let two = p.int(2);
    let y2 = p.mul_all(&[two, sa, sb]);
    let x = p.mul(ca, cb);
    let e = p.sub(x, y2);
    let s = p.simplify(e);
    assert_eq!(p.terms(s).len(), 2);
}

#[test]
fn a_size_limit_stops_construction_at_the_first_node_past_it() {
    let mut pool = Pool::new();
    let x = pool.var("x");
    let before = (pool.len(), pool.bytes());
    let limit = before.1 + 100 * NODE_BYTES;
    let mut built = 0;
    let full = pool
        .within_size_limit(limit, |pool| {
            let mut acc = x;
            for k in 2..1_000_000 {
                let power = pool.pow(x, k);
                acc = pool.add(acc, power);
                built += 1;
            }
            acc
        })
        .unwrap_err();
    assert!(full.bytes > limit && full.limit == limit, "{full:?}");
    assert!(pool.bytes() <= limit && built < 100, "{built} sums built");
    assert_eq!(full.nodes, pool.len());
    // The pool is whole and unlimited again: what it holds is found, and it grows.
    let x2 = pool.pow(x, 2);
    assert_eq!(pool.find(pool.node(x2)), Some(x2));
    let y = pool.var("y");
    let sum = pool.add(x2, y);
    assert!(pool.len() > full.nodes && pool.find(pool.node(sum)) == Some(sum));
    // Other panics pass through.
    let other = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        pool.within_size_limit(usize::MAX, |_| panic!("another"))
    }));
    assert!(other.is_err());
}

#[test]
fn exponents_never_wrap() {
    // 16^8 = 2^32 does not fit an i32: it wrapped to 0 and `m1` dropped out of the product.
    let outcome = std::panic::catch_unwind(|| {
        let mut p = Pool::new();
        let mut x = p.var("m1");
        for _ in 0..8 {
            x = p.pow(x, 16);
        }
        x
    });
    let message = outcome.expect_err("2^32 is no i32 exponent");
    let message = message
        .downcast_ref::<String>()
        .map(String::as_str)
        .unwrap_or_default();
    assert!(
        message.contains("an exponent of 4294967296 does not fit an i32"),
        "{message}"
    );
    // Products merge exponents checked too.
    let outcome = std::panic::catch_unwind(|| {
        let mut p = Pool::new();
        let x = p.var("x");
        let big = p.pow(x, i32::MAX);
        p.mul(big, x)
    });
    assert!(outcome.is_err());
    // Within i32, exact: (x^16)^7 = x^(2^28).
    let mut p = Pool::new();
    let x = p.var("x");
    let mut y = x;
    for _ in 0..7 {
        y = p.pow(y, 16);
    }
    assert_eq!(p.node(y), &Node::Mul(vec![(x, 1 << 28)].into_boxed_slice()));
}

#[test]
fn a_large_power_expands_in_one_step_or_stops_at_the_budget() {
    // x^(2^28) is one monomial: raising it is one exponent product, not 2^28 products (which
    // built one node per factor: 2^28 nodes, gigabytes).
    let mut p = Pool::new();
    let x = p.var("x");
    let c = p.int(3);
    let cx = p.mul(c, x);
    let big = p.pow(x, 1 << 28);
    let before = p.len();
    let budget = Budget {
        max_terms: 1000,
        max_work: 1_000_000,
    };
    assert_eq!(p.expand_within(big, budget), Some(big));
    assert!(p.len() - before < 10, "{} nodes", p.len() - before);
    // A coefficient is raised by squaring: 3^40 exactly, in a few products.
    let cx40 = p.pow(cx, 40);
    let e = p.expand_within(cx40, budget).unwrap();
    assert_eq!(
        p.terms(e)[0].1,
        Number::int(3_i64.pow(20)) * Number::int(3_i64.pow(20))
    );
    // A sum raised to a large power stops at the budget within the loop: the rest stays one
    // unexpanded power instead of one new node per remaining factor.
    let y = p.var("y");
    let s = p.add(x, y);
    let huge = p.pow(s, 100_000);
    let before = p.len();
    let budget = Budget {
        max_terms: 1000,
        max_work: 100_000,
    };
    let (e, exceeded) = p.with_budget(budget, |p| p.expand(huge));
    assert!(exceeded.is_some());
    // Each node built counts as work: a few hundred steps fit the budget, not 10^5.
    assert!(p.len() - before < 50_000, "{} nodes", p.len() - before);
    // Equal in value: (x + y)^d expanded (d + 1 terms) times (x + y)^k unexpanded, d + k = 10^5.
    let Node::Mul(fs) = p.node(e).clone() else {
        panic!("{}", p.to_text(e))
    };
    let [(a, ea), (b, eb)] = fs[..] else {
        panic!("{fs:?}")
    };
    let ((expanded, 1), k) = (
        if a == s { (b, eb) } else { (a, ea) },
        if a == s { ea } else { eb },
    ) else {
        panic!("{fs:?}")
    };
    let d = p.terms(expanded).len() as i32 - 1;
    assert!(d > 0 && d + k == 100_000, "{d} + {k}");
}
