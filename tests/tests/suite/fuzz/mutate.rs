//! Mutations of the bundled descriptions, as data: proptest generates and shrinks lists of them,
//! `apply` turns a seed file and a list into one input. Every input stays bounded
//! ([`MAX_LEN`] bytes, nesting under [`MAX_NESTING`] levels per insertion) so one case is fast.

use proptest::prelude::*;
use proptest::sample::Index;

/// The largest input, in bytes.
pub(crate) const MAX_LEN: usize = 48 * 1024;

/// The deepest nesting one insertion adds (urdf-rs recurses per XML level: 20,000 levels overflow
/// its stack, issue 8 row 4; the loader is to check depth before it parses).
pub(crate) const MAX_NESTING: usize = 400;

/// Numbers that stress conversions, overflow and the lexers.
pub(crate) const EXTREME_NUMBERS: &[&str] = &[
    "0",
    "-0",
    "-0.0",
    "1e308",
    "-1e308",
    "1.7976931348623157e308",
    "1e309",
    "1e400",
    "1e-320",
    "4.9e-324",
    "1e-300",
    "1e200",
    "-1e200",
    "1e150",
    "1e100",
    "1e-100",
    "1e20",
    "1e-20",
    "NaN",
    "nan",
    ".nan",
    ".NaN",
    "inf",
    ".inf",
    "-.inf",
    "infinity",
    "170141183460469231731687303715884105727",
    "170141183460469231731687303715884105728",
    "-170141183460469231731687303715884105728",
    "340282366920938463463374607431768211456",
    "99999999999999999999999999999999999999999999",
    "0.30000000000000004",
    "0.1",
    "1",
    "-1",
    "2",
    "3",
    "12",
    "1e10",
    "1e-10",
    "3.141592653589793",
    "1.5707963267948966",
    "0x10",
    "0o17",
    "1_000",
    "1.",
    ".5",
    "1e",
    "--1",
    "+1",
    "1e+5",
    "0.000000000000000000000000000001",
    "123456789012345678901234567890.5",
];

/// Text inserted at a random place.
pub(crate) const SNIPPETS: &[&str] = &[
    "\n",
    " ",
    "\t",
    ":",
    ": ",
    "- ",
    "#",
    "\"",
    "'",
    "\\",
    "[",
    "]",
    "{",
    "}",
    ",",
    "&a ",
    "*a",
    "<<: *a\n",
    "!!binary ",
    "!!str ",
    "!!float ",
    "? ",
    "|\n",
    ">\n",
    "---\n",
    "...\n",
    "~",
    "null",
    "true",
    "\u{feff}",
    "\u{0}",
    "\r\n",
    "é",
    "\u{202e}",
    "<",
    ">",
    "/>",
    "&",
    "&amp;",
    "&lt;",
    "&#0;",
    "&#x110000;",
    "&unknown;",
    "<!-- c -->",
    "<![CDATA[1 2 3]]>",
    "<!DOCTYPE r [<!ENTITY e \"1 2 3\">]>",
    "&e;",
    "<?xml version=\"1e308\"?>",
    "<?xml version=\"1.0\" encoding=\"UTF-16\"?>",
    "<link name=\"x\"/>",
    "<joint name=\"j\" type=\"revolute\"><parent link=\"x\"/><child link=\"y\"/></joint>",
    "<inertial><mass value=\"1\"/><inertia ixx=\"1\" iyy=\"1\" izz=\"1\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>",
    "<axis xyz=\"1e200 1e200 0\"/>",
    "<axis xyz=\"0 0 0\"/>",
    "<origin xyz=\"1e200 0 0\" rpy=\"0 0 0\"/>",
    "<limit effort=\"abc\" lower=\"0\" upper=\"1\" velocity=\"1\"/>",
    "<mimic joint=\"j\" multiplier=\"2\"/>",
    "<dynsym tip=\"nope\"/>",
    "xmlns:a=\"b\" ",
];

/// Building blocks of nesting and long lines: (opening, closing).
pub(crate) const NESTERS: &[(&str, &str)] = &[
    ("[", "]"),
    ("{a: ", "}"),
    ("- ", ""),
    ("(", ")"),
    ("-", ""),
    ("<a>", "</a>"),
    ("<link name=\"n\">", "</link>"),
    ("x", ""),
    ("9", ""),
    (" ", ""),
    ("a1*", "1"),
];

/// What to write in place of a number.
#[derive(Clone, Debug)]
pub(crate) enum NewNumber {
    /// One of [`EXTREME_NUMBERS`].
    Extreme(Index),
    /// The old value times a factor.
    Scale(f64),
    /// A value `±10^e`.
    Power(bool, i32),
}

impl NewNumber {
    fn text(&self, old: &str) -> String {
        match self {
            NewNumber::Extreme(i) => EXTREME_NUMBERS[i.index(EXTREME_NUMBERS.len())].to_string(),
            NewNumber::Scale(f) => match old.parse::<f64>() {
                Ok(v) => format!("{:?}", v * f),
                Err(_) => format!("{f:?}"),
            },
            NewNumber::Power(neg, e) => format!("{}1e{e}", if *neg { "-" } else { "" }),
        }
    }
}

fn new_number() -> impl Strategy<Value = NewNumber> {
    prop_oneof![
        3 => any::<Index>().prop_map(NewNumber::Extreme),
        2 => prop_oneof![Just(0.0), Just(-1.0), Just(0.5), Just(2.0), -10.0..10.0f64]
            .prop_map(NewNumber::Scale),
        1 => (any::<bool>(), -330..330i32).prop_map(|(n, e)| NewNumber::Power(n, e)),
    ]
}

/// One mutation of a text.
#[derive(Clone, Debug)]
pub(crate) enum Mutation {
    /// XOR one byte with a mask.
    Flip(Index, u8),
    /// Overwrite one byte.
    Set(Index, u8),
    /// Cut the text here.
    Truncate(Index),
    /// Delete up to this many bytes here.
    Delete(Index, u8),
    /// Write a line twice (duplicated keys, elements and list entries).
    DuplicateLine(Index),
    /// Copy a line before another one.
    CopyLine(Index, Index),
    /// Exchange two lines.
    SwapLines(Index, Index),
    /// Replace the n-th number of the text.
    Number(Index, NewNumber),
    /// Insert one of [`SNIPPETS`].
    Insert(Index, Index),
    /// Insert `count` openings of a [`NESTERS`] entry and then as many closings.
    Nest(Index, Index, usize),
}

/// Any mutation; `nesting` bounds [`Mutation::Nest`].
pub(crate) fn mutation() -> impl Strategy<Value = Mutation> {
    let i = any::<Index>;
    prop_oneof![
        2 => (i(), 1..=255u8).prop_map(|(a, m)| Mutation::Flip(a, m)),
        1 => (i(), any::<u8>()).prop_map(|(a, b)| Mutation::Set(a, b)),
        1 => i().prop_map(Mutation::Truncate),
        1 => (i(), any::<u8>()).prop_map(|(a, n)| Mutation::Delete(a, n)),
        2 => i().prop_map(Mutation::DuplicateLine),
        1 => (i(), i()).prop_map(|(a, b)| Mutation::CopyLine(a, b)),
        1 => (i(), i()).prop_map(|(a, b)| Mutation::SwapLines(a, b)),
        6 => (i(), new_number()).prop_map(|(a, n)| Mutation::Number(a, n)),
        3 => (i(), i()).prop_map(|(a, s)| Mutation::Insert(a, s)),
        1 => (i(), i(), prop_oneof![1..8usize, 8..MAX_NESTING, Just(4096)])
            .prop_map(|(a, s, n)| Mutation::Nest(a, s, n)),
    ]
}

/// A mutation that only rewrites numbers, so the description stays parseable.
pub(crate) fn number_mutation() -> impl Strategy<Value = Mutation> {
    let gentle = prop_oneof![
        4 => prop_oneof![Just(0.0), Just(-1.0), Just(0.5), Just(2.0), 0.1..10.0f64]
            .prop_map(NewNumber::Scale),
        1 => (any::<bool>(), -4..4i32).prop_map(|(n, e)| NewNumber::Power(n, e)),
        1 => any::<Index>().prop_map(NewNumber::Extreme),
    ];
    (any::<Index>(), gentle).prop_map(|(a, n)| Mutation::Number(a, n))
}

/// Byte ranges of the number tokens of a text (not parts of names such as `a1`).
pub(crate) fn numbers(text: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut i = 0;
    let word = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
    while i < text.len() {
        let c = text[i];
        let starts = c.is_ascii_digit()
            || (c == b'-' || c == b'.') && text.get(i + 1).is_some_and(u8::is_ascii_digit);
        if starts && (i == 0 || !word(text[i - 1]) && text[i - 1] != b'.') {
            let start = i;
            i += 1;
            while i < text.len() {
                let c = text[i];
                let exp_sign = (c == b'-' || c == b'+') && matches!(text[i - 1], b'e' | b'E');
                if c.is_ascii_digit() || c == b'.' || c == b'e' || c == b'E' || exp_sign {
                    i += 1;
                } else {
                    break;
                }
            }
            if i < text.len() && word(text[i]) {
                // `1abc`: part of a name.
                while i < text.len() && word(text[i]) {
                    i += 1;
                }
                continue;
            }
            out.push((start, i));
        } else {
            i += 1;
        }
    }
    out
}

fn lines(text: &[u8]) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = 0;
    for (i, &c) in text.iter().enumerate() {
        if c == b'\n' {
            out.push((start, i + 1));
            start = i + 1;
        }
    }
    if start < text.len() {
        out.push((start, text.len()));
    }
    out
}

/// Applies the mutations in order, keeping the text at most [`MAX_LEN`] bytes.
pub(crate) fn apply(seed: &[u8], mutations: &[Mutation]) -> Vec<u8> {
    let mut t = seed.to_vec();
    // XML levels added so far: insertions may land inside each other.
    let mut xml_levels = 0;
    for m in mutations {
        let m = match m {
            Mutation::Nest(i, s, count) if NESTERS[s.index(NESTERS.len())].0.starts_with('<') => {
                let count = (*count).min(MAX_NESTING - xml_levels);
                xml_levels += count;
                Mutation::Nest(*i, *s, count)
            }
            m => m.clone(),
        };
        apply_one(&mut t, &m);
        t.truncate(MAX_LEN);
    }
    t
}

fn apply_one(t: &mut Vec<u8>, m: &Mutation) {
    let len = t.len();
    let at = |i: &Index| if len == 0 { 0 } else { i.index(len + 1) };
    match m {
        Mutation::Flip(i, mask) if len > 0 => {
            let k = i.index(len);
            t[k] ^= mask;
        }
        Mutation::Set(i, b) if len > 0 => {
            let k = i.index(len);
            t[k] = *b;
        }
        Mutation::Truncate(i) => t.truncate(at(i)),
        Mutation::Delete(i, n) => {
            let k = at(i);
            let end = (k + *n as usize).min(len);
            t.drain(k..end);
        }
        Mutation::DuplicateLine(i) => {
            let ls = lines(t);
            if !ls.is_empty() {
                let (s, e) = ls[i.index(ls.len())];
                let line = t[s..e].to_vec();
                t.splice(e..e, line);
            }
        }
        Mutation::CopyLine(a, b) => {
            let ls = lines(t);
            if !ls.is_empty() {
                let (s, e) = ls[a.index(ls.len())];
                let (to, _) = ls[b.index(ls.len())];
                let mut line = t[s..e].to_vec();
                if line.last() != Some(&b'\n') {
                    line.push(b'\n');
                }
                t.splice(to..to, line);
            }
        }
        Mutation::SwapLines(a, b) => {
            let ls = lines(t);
            if ls.len() >= 2 {
                let (x, y) = (a.index(ls.len()), b.index(ls.len()));
                let (x, y) = (x.min(y), x.max(y));
                if x != y {
                    let (xs, xe) = ls[x];
                    let (ys, ye) = ls[y];
                    let mut out = t[..xs].to_vec();
                    out.extend_from_slice(&t[ys..ye]);
                    out.extend_from_slice(&t[xe..ys]);
                    out.extend_from_slice(&t[xs..xe]);
                    out.extend_from_slice(&t[ye..]);
                    *t = out;
                }
            }
        }
        Mutation::Number(i, n) => {
            let ns = numbers(t);
            if !ns.is_empty() {
                let (s, e) = ns[i.index(ns.len())];
                let old = String::from_utf8_lossy(&t[s..e]).into_owned();
                t.splice(s..e, n.text(&old).into_bytes());
            }
        }
        Mutation::Insert(i, s) => {
            let k = at(i);
            let snippet = SNIPPETS[s.index(SNIPPETS.len())].as_bytes();
            t.splice(k..k, snippet.iter().copied());
        }
        Mutation::Nest(i, s, count) => {
            let k = at(i);
            let (open, close) = NESTERS[s.index(NESTERS.len())];
            let mut ins = open.repeat(*count);
            ins.push_str(&close.repeat(*count));
            t.splice(k..k, ins.into_bytes());
        }
        _ => {}
    }
}

/// The text of a case: the mutated bytes, invalid UTF-8 replaced (the loaders take text; the
/// CLI refuses invalid UTF-8 when it reads the file).
pub(crate) fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// A field expression in the grammar of `robot::quantity`, over planar_rr's parameters, with
/// bounded depth and size and small exponents (so its expansion stays small), or a soup of
/// the grammar's tokens (the parser's error paths).
pub(crate) fn expression() -> impl Strategy<Value = String> {
    let leaf = prop_oneof![
        3 => prop::sample::select(vec![
            "m1", "m2", "a1", "a2", "ac1", "ac2", "Izz1", "Izz2", "g", "pi", "q", "zz",
        ])
        .prop_map(str::to_string),
        2 => prop_oneof![
            (0..20i32).prop_map(|k| k.to_string()),
            (0.001..100.0f64).prop_map(|x| format!("{x}")),
        ],
        1 => any::<Index>().prop_map(|i| EXTREME_NUMBERS[i.index(EXTREME_NUMBERS.len())].to_string()),
    ];
    let tree = leaf.prop_recursive(5, 40, 2, |inner| {
        prop_oneof![
            (inner.clone(), inner.clone()).prop_map(|(a, b)| format!("{a} + {b}")),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| format!("{a} - ({b})")),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| format!("({a})*({b})")),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| format!("({a})/({b})")),
            (
                inner.clone(),
                prop_oneof![8 => -4..=4i32, 1 => Just(16), 1 => Just(17), 1 => Just(-17)]
            )
                .prop_map(|(a, k)| format!("({a})^{k}")),
            inner.clone().prop_map(|a| format!("-({a})")),
            inner.clone().prop_map(|a| format!("sin({a})")),
            inner.prop_map(|a| format!("cos({a})")),
        ]
    });
    let soup = prop::collection::vec(
        prop::sample::select(vec![
            "(",
            ")",
            "+",
            "-",
            "*",
            "/",
            "^",
            "^-",
            "1",
            "2.5",
            "0",
            "1e308",
            "1e-320",
            "a1",
            "m2",
            "pi",
            "sin",
            "cos",
            " ",
            "e",
            ".",
            "17",
            "9999999999999999999999999",
            "q",
            ",",
        ]),
        1..24,
    )
    .prop_map(|v| v.concat());
    prop_oneof![4 => tree, 1 => soup]
}

/// The planar RR arm with field `site` (an index into [`FIELD_SITES`]) set to `expr`.
pub(crate) fn field_case(template: &str, site: usize, expr: &str) -> String {
    let quoted = format!("\"{}\"", expr.replace('\\', "\\\\").replace('"', "\\\""));
    let (from, to) = FIELD_SITES[site];
    let to = to.replace("EXPR", &quoted);
    assert!(template.contains(from), "the template has `{from}`");
    template.replacen(from, &to, 1)
}

/// Where the field target writes its expression in `planar_rr.yaml`: (original, replacement).
pub(crate) const FIELD_SITES: &[(&str, &str)] = &[
    ("    mass: m2", "    mass: EXPR"),
    ("    mass: m1", "    mass: EXPR"),
    ("    com: [ac2 - a2, 0, 0]", "    com: [EXPR, 0, 0]"),
    ("    com: [ac1 - a1, 0, 0]", "    com: [ac1 - a1, EXPR, 0]"),
    (
        "    dh: { a: a2, alpha: 0, d: 0 }",
        "    dh: { a: EXPR, alpha: 0, d: 0 }",
    ),
    (
        "    dh: { a: a1, alpha: 0, d: 0 }",
        "    dh: { a: a1, alpha: EXPR, d: 0 }",
    ),
    (
        "    dh: { a: a2, alpha: 0, d: 0 }",
        "    dh: { a: a2, alpha: 0, d: EXPR }",
    ),
    (
        "    inertia: { iyy: Izz2, izz: Izz2 }",
        "    inertia: { iyy: EXPR, izz: EXPR }",
    ),
    ("gravity: [0, \"-g\", 0]", "gravity: [0, EXPR, 0]"),
    (
        "    dh: { a: a2, alpha: 0, d: 0 }",
        "    dh: { a: a2, alpha: 0, d: 0 }\n    offset: EXPR",
    ),
];
