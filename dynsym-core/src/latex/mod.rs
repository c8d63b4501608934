//! The equations of motion as a reader writes them, in the lecture's notation: LaTeX
//! ([`latex`]) and plain text with the same grouping ([`text`]).
//!
//! [`equations`] turns a [`Dynamics`] into grouped printed trees ([`group::Sum`]):
//!
//! - `d_ij` for `i ≤ j` (the symmetry is stated as `d_12 = d_21 = …`);
//! - every non-zero Christoffel symbol, equal ones (up to sign) in one chain,
//!   `c_121 = c_211 = c_221 = −c_112 = …`, ordered by `(k, i, j)`, and how many are zero;
//! - `g_i`;
//! - `τ_k = Σ_j d_kj q̈_j + Σ_{i≤j} (c_ijk + c_jik or c_iik) q̇_i q̇_j + g_k`, the lecture's EOM
//!   slide. When every non-zero Christoffel symbol is one term, their values are written in and
//!   grouped by common factor (`−m2 a1 ac2 s2 (2 q̇1 q̇2 + q̇2²)`, `MATH.md`); otherwise by name
//!   (`2 c_123 q̇1 q̇2`), since the values are listed above.
//!
//! The grouping changes only the printed form: [`group::Sum::eval`] evaluates a printed tree.
//! Sines and cosines of joint angles and their sums print as `c_1`, `s_2`, `c_12` with a key
//! printed once, at the end; parameters as `m_1`, `a_{c,2}`, `I_{zz,2}` ([`names`]).

pub mod group;
pub mod names;
mod render;

use crate::expr::{ExprId, Number, Pool};
use crate::lagrange::Dynamics;
use crate::robot::Mode;
use group::{Context, Factor, Item, Sum, Term};
use render::{Chunk, Writer};

/// How to print.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Options {
    /// Significant digits of rounded coefficients (floating-point constants, and every
    /// non-integer constant of a numeric-parameter derivation).
    pub digits: usize,
    /// A compilable `article` document instead of a fragment of `align*` environments.
    pub standalone: bool,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            digits: 4,
            standalone: false,
        }
    }
}

/// Width of a printed line, in characters, before an entry breaks (TeX's estimated width).
pub(crate) const TEX_LINE_WIDTH: usize = 60;
/// Width of a plain-text line before an entry breaks.
pub(crate) const TEXT_LINE_WIDTH: usize = 100;

/// The most rows one `align*` environment holds; longer blocks continue in the next one.
/// KaTeX stops after 1000 macro expansions per formula by default, and every row break and
/// `\quad` is one.
pub const ALIGN_ROWS: usize = 200;

/// The entry `d_ij` of the mass matrix (1-based, `i ≤ j`).
#[derive(Clone, Debug, PartialEq)]
pub struct Entry {
    /// Row.
    pub i: usize,
    /// Column.
    pub j: usize,
    /// Its printed form.
    pub value: Sum,
}

/// Christoffel symbols with one value up to sign.
#[derive(Clone, Debug, PartialEq)]
pub struct ChristoffelGroup {
    /// `(i, j, k, negated)`, 1-based: `c_ijk = value`, or `−value` when negated. The first is
    /// not negated.
    pub members: Vec<(usize, usize, usize, bool)>,
    /// Their value.
    pub value: Sum,
}

/// The printed trees of a derivation.
#[derive(Clone, Debug, PartialEq)]
pub struct Equations {
    /// Degrees of freedom.
    pub dof: usize,
    /// `d_ij`, `i ≤ j`, row by row.
    pub mass_matrix: Vec<Entry>,
    /// The non-zero Christoffel symbols, grouped, ordered by their first member's `(k, i, j)`.
    pub christoffel: Vec<ChristoffelGroup>,
    /// How many of the `n³` symbols are zero.
    pub christoffel_zeros: usize,
    /// `g_i`.
    pub gravity: Vec<Sum>,
    /// `τ_k` in terms of `d_kj` ([`Factor::D`]), the Christoffel symbols (written in, or
    /// [`Factor::C`]), `g_k` ([`Factor::G`]) and the joint rates ([`Factor::Qd`], [`Factor::Qdd`]).
    pub tau: Vec<Sum>,
    /// Whether `tau` writes the Christoffel symbols' values in (else their names).
    pub coriolis_written_in: bool,
    /// Whether `tau` ends with the joints' friction `Fv q̇ + Fc sgn(q̇)`, written in.
    pub friction: bool,
}

/// A coefficient of the equations is not a finite number (the description's values are so large
/// that their products overflow `f64`; the loaders bound them by
/// [`crate::robot::MAX_MAGNITUDE`], so valid descriptions never give this).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct NonFinite {
    /// The entry, in plain text (`d11`, `c112`, `g2`, `tau1`).
    pub entry: String,
}

impl std::fmt::Display for NonFinite {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "a coefficient of {} overflows f64: the description's values are too large\n  help: keep every value within ±{:e} (SI units: m, kg, kg·m²)",
            self.entry,
            crate::robot::MAX_MAGNITUDE
        )
    }
}

impl std::error::Error for NonFinite {}

/// Whether every number of a printed sum (and of the pool expressions it names) is finite;
/// `bad` is [`Pool::non_finite`].
fn sum_is_finite(bad: &[bool], s: &Sum) -> bool {
    s.terms.iter().all(|t| {
        t.coef.is_finite()
            && t.items.iter().all(|item| match item {
                Item::Power(Factor::Expr(id), _) => !bad[id.index()],
                Item::Power(..) => true,
                Item::Group(g) => sum_is_finite(bad, g),
            })
    })
}

/// The first entry of `eq` with a non-finite number, if any.
fn check_finite(pool: &Pool, eq: &Equations) -> Result<(), NonFinite> {
    let bad = pool.non_finite();
    let fail = |entry: String| Err(NonFinite { entry });
    for e in &eq.mass_matrix {
        if !sum_is_finite(&bad, &e.value) {
            return fail(format!("d{}{}", e.i, e.j));
        }
    }
    for c in &eq.christoffel {
        if !sum_is_finite(&bad, &c.value) {
            let (i, j, k, _) = c.members[0];
            return fail(format!("c{i}{j}{k}"));
        }
    }
    for (name, sums) in [("g", &eq.gravity), ("tau", &eq.tau)] {
        if let Some(i) = sums.iter().position(|s| !sum_is_finite(&bad, s)) {
            return fail(format!("{name}{}", i + 1));
        }
    }
    Ok(())
}

/// The grouped printed trees of a derivation.
pub fn equations(pool: &Pool, dy: &Dynamics) -> Equations {
    let ctx = Context::new(pool, dy);
    equations_in(&ctx, dy)
}

/// The terms of an expanded expression (see [`Pool::terms`]).
type TermList = Vec<(ExprId, Number)>;
/// `(i, j, k, negated)` of a Christoffel symbol in a chain.
type Member = (usize, usize, usize, bool);
/// The coefficient of `q̇_i q̇_j` in `τ_k`: `(i, j, terms)`.
type Pair = (usize, usize, TermList);

fn equations_in(ctx: &Context<'_>, dy: &Dynamics) -> Equations {
    let pool = ctx.pool;
    let n = dy.dof;
    let mut mass_matrix = Vec::new();
    for i in 0..n {
        for j in i..n {
            mass_matrix.push(Entry {
                i: i + 1,
                j: j + 1,
                value: ctx.expression(dy.mass_matrix[i][j]),
            });
        }
    }
    // Christoffel symbols in (k, i, j) order, grouped by value up to sign.
    let mut groups: Vec<(TermList, Vec<Member>)> = Vec::new();
    let mut zeros = 0;
    for k in 0..n {
        for i in 0..n {
            for j in 0..n {
                let e = dy.christoffel[i][j][k];
                if pool.is_zero(e) {
                    zeros += 1;
                    continue;
                }
                let terms = pool.terms(e);
                let found = groups.iter_mut().find_map(|(value, members)| {
                    group::same_up_to_sign(&terms, value).map(|neg| (members, neg))
                });
                match found {
                    Some((members, neg)) => members.push((i + 1, j + 1, k + 1, neg)),
                    None => groups.push((terms, vec![(i + 1, j + 1, k + 1, false)])),
                }
            }
        }
    }
    let christoffel = groups
        .into_iter()
        .map(|(value, members)| {
            let (mut plus, minus): (Vec<_>, Vec<_>) = members.into_iter().partition(|m| !m.3);
            plus.extend(minus);
            ChristoffelGroup {
                members: plus,
                value: ctx.group(ctx.monos(&value)),
            }
        })
        .collect();
    let gravity = dy.gravity.iter().map(|&g| ctx.expression(g)).collect();
    let written_in = dy
        .christoffel
        .iter()
        .flatten()
        .flatten()
        .all(|&c| pool.terms(c).len() <= 1);
    let tau = (0..n)
        .map(|k| tau(ctx, dy, k, written_in))
        .collect::<Vec<_>>();
    Equations {
        dof: n,
        mass_matrix,
        christoffel,
        christoffel_zeros: zeros,
        gravity,
        tau,
        coriolis_written_in: written_in,
        friction: dy.friction.is_some(),
    }
}

fn power(f: Factor, e: i32) -> Item {
    Item::Power(f, e)
}

/// `q̇_i q̇_j` (1-based) as items.
fn rates(i: usize, j: usize) -> Vec<Item> {
    if i == j {
        vec![power(Factor::Qd(i), 2)]
    } else {
        vec![power(Factor::Qd(i), 1), power(Factor::Qd(j), 1)]
    }
}

/// `τ_k` (0-based `k`): `Σ_j d_kj q̈_j`, the velocity products, `g_k`.
fn tau(ctx: &Context<'_>, dy: &Dynamics, k: usize, written_in: bool) -> Sum {
    let pool = ctx.pool;
    let n = dy.dof;
    let mut terms: Vec<Term> = Vec::new();
    for j in 0..n {
        if !pool.is_zero(dy.mass_matrix[k][j]) {
            terms.push(Term {
                coef: Number::ONE,
                items: vec![
                    power(Factor::D(k + 1, j + 1), 1),
                    power(Factor::Qdd(j + 1), 1),
                ],
            });
        }
    }
    // The coefficient of q̇_i q̇_j, i ≤ j: c_ijk + c_jik, or c_iik.
    let mut pairs: Vec<Pair> = Vec::new();
    for i in 0..n {
        for j in i..n {
            let a = pool.terms(dy.christoffel[i][j][k]);
            let coef = if i == j {
                a
            } else {
                group::add_terms(&a, &pool.terms(dy.christoffel[j][i][k]))
            };
            if !coef.is_empty() {
                pairs.push((i + 1, j + 1, coef));
            }
        }
    }
    if written_in {
        terms.extend(coriolis_grouped(ctx, pairs));
    } else {
        for (i, j, _) in pairs {
            // c_ijk + c_jik = 2 c_ijk: a derivation's Christoffel symbols are symmetric in i, j.
            let symmetric = dy.christoffel[i - 1][j - 1][k] == dy.christoffel[j - 1][i - 1][k];
            let name = |a, b| power(Factor::C(a, b, k + 1), 1);
            let (coef, mut items) = if i == j {
                (Number::ONE, vec![name(i, j)])
            } else if symmetric {
                (Number::int(2), vec![name(i, j)])
            } else {
                let one = |a, b| Term {
                    coef: Number::ONE,
                    items: vec![name(a, b)],
                };
                let both = Sum {
                    terms: vec![one(i, j), one(j, i)],
                };
                (Number::ONE, vec![Item::Group(both)])
            };
            items.extend(rates(i, j));
            terms.push(Term { coef, items });
        }
    }
    if !pool.is_zero(dy.gravity[k]) {
        terms.push(Term {
            coef: Number::ONE,
            items: vec![power(Factor::G(k + 1), 1)],
        });
    }
    if let Some(f) = &dy.friction {
        terms.extend(ctx.expression(f[k]).terms);
    }
    Sum { terms }
}

/// The velocity products with their coefficients written in, those equal up to a rational
/// factor grouped: `−m2 a1 ac2 s2 (2 q̇1 q̇2 + q̇2²)`.
fn coriolis_grouped(ctx: &Context<'_>, pairs: Vec<Pair>) -> Vec<Term> {
    type Key = TermList;
    type Rates = Vec<(Number, usize, usize)>;
    let mut groups: Vec<(Key, Rates)> = Vec::new();
    for (i, j, coef) in pairs {
        let r = coef[0].1;
        let key: Key = coef.iter().map(|&(m, c)| (m, c / r)).collect();
        match groups.iter_mut().find(|(k, _)| *k == key) {
            Some((_, members)) => members.push((r, i, j)),
            None => groups.push((key, vec![(r, i, j)])),
        }
    }
    let mut out = Vec::new();
    for (key, mut members) in groups {
        // Whole numbers in the velocity bracket where possible, its first term positive.
        let rs: Vec<Number> = members.iter().map(|m| m.0).collect();
        let mut common = group::common_number(&rs);
        if (members[0].0 / common).is_negative() {
            common = -common;
        }
        for m in &mut members {
            m.0 = m.0 / common;
        }
        let key: Key = key.into_iter().map(|(m, c)| (m, c * common)).collect();
        let value = ctx.group(ctx.monos(&key));
        let velocities = Sum {
            terms: members
                .into_iter()
                .map(|(r, i, j)| Term {
                    coef: r,
                    items: rates(i, j),
                })
                .collect(),
        };
        let (mut coef, mut items) = (Number::ONE, Vec::new());
        for part in [value, velocities] {
            if part.terms.len() == 1 {
                let t = part.terms.into_iter().next().expect("one term");
                coef = coef * t.coef;
                items.extend(t.items);
            } else {
                items.push(Item::Group(part));
            }
        }
        ctx.sort_items(&mut items);
        out.push(Term { coef, items });
    }
    out
}

/// One titled block of equations: `lhs = rhs` lines (a missing lhs for a remark).
struct Block {
    title_tex: String,
    title_text: String,
    lines: Vec<(Option<String>, Line)>,
}

enum Line {
    Sum(Sum),
    Remark { tex: String, text: String },
}

fn lhs_d(i: usize, j: usize, tex: bool) -> String {
    let a = names::indexed("d", &[i, j], tex);
    if i == j {
        a
    } else {
        format!("{a} = {}", names::indexed("d", &[j, i], tex))
    }
}

fn lhs_c(members: &[(usize, usize, usize, bool)], tex: bool) -> String {
    members
        .iter()
        .map(|&(i, j, k, neg)| {
            let name = names::indexed("c", &[i, j, k], tex);
            if neg { format!("-{name}") } else { name }
        })
        .collect::<Vec<_>>()
        .join(" = ")
}

fn blocks(eq: &Equations, tex: bool) -> Vec<Block> {
    let mut out = Vec::new();
    out.push(Block {
        title_tex: r"Mass matrix $D(q)$, symmetric: $d_{ji} = d_{ij}$".into(),
        title_text: "mass matrix D(q), symmetric (d_ji = d_ij):".into(),
        lines: eq
            .mass_matrix
            .iter()
            .map(|e| (Some(lhs_d(e.i, e.j, tex)), Line::Sum(e.value.clone())))
            .collect(),
    });
    let mut lines: Vec<(Option<String>, Line)> = eq
        .christoffel
        .iter()
        .map(|g| (Some(lhs_c(&g.members, tex)), Line::Sum(g.value.clone())))
        .collect();
    let remark = if eq.christoffel.is_empty() {
        ("all $c_{ijk} = 0$", "all c_ijk = 0")
    } else if eq.christoffel_zeros > 0 {
        ("all other $c_{ijk} = 0$", "all other c_ijk = 0")
    } else {
        ("no $c_{ijk}$ is zero", "no c_ijk is zero")
    };
    lines.push((
        None,
        Line::Remark {
            tex: remark_tex(remark.0),
            text: remark.1.into(),
        },
    ));
    out.push(Block {
        title_tex: r"Christoffel symbols $c_{ijk} = \frac{1}{2} \left( \frac{\partial d_{kj}}{\partial q_i} + \frac{\partial d_{ki}}{\partial q_j} - \frac{\partial d_{ij}}{\partial q_k} \right)$, equal ones together".into(),
        title_text: "Christoffel symbols c_ijk = 1/2 (dd_kj/dq_i + dd_ki/dq_j - dd_ij/dq_k), equal ones together:".into(),
        lines,
    });
    out.push(Block {
        title_tex: r"Gravity $g(q) = \partial P / \partial q$".into(),
        title_text: "gravity g(q) = dP/dq:".into(),
        lines: eq
            .gravity
            .iter()
            .enumerate()
            .map(|(i, g)| {
                (
                    Some(names::indexed("g", &[i + 1], tex)),
                    Line::Sum(g.clone()),
                )
            })
            .collect(),
    });
    let (title_tex, title_text) = if eq.friction {
        (
            r"Equations of motion $\tau = D(q) \ddot q + C(q, \dot q) \dot q + g(q) + F_v \dot q + F_c \operatorname{sgn}(\dot q)$, with the joints' friction ($\operatorname{sgn} 0 = 0$)",
            "equations of motion tau = D(q) qdd + C(q, qd) qd + g(q) + Fv qd + Fc sgn(qd), with the joints' friction (sgn(0) = 0):",
        )
    } else {
        (
            r"Equations of motion $\tau = D(q) \ddot q + C(q, \dot q) \dot q + g(q)$",
            "equations of motion tau = D(q) qdd + C(q, qd) qd + g(q):",
        )
    };
    out.push(Block {
        title_tex: title_tex.into(),
        title_text: title_text.into(),
        lines: eq
            .tau
            .iter()
            .enumerate()
            .map(|(k, t)| {
                (
                    Some(names::indexed(r"\tau", &[k + 1], tex)),
                    Line::Sum(t.clone()),
                )
            })
            .collect(),
    });
    out
}

/// `all other $c_{ijk} = 0$` as TeX inside `align*`: `\text{all other } c_{ijk} = 0`.
fn remark_tex(s: &str) -> String {
    let mut out = String::new();
    for (i, part) in s.split('$').enumerate() {
        if part.is_empty() {
            continue;
        }
        if i % 2 == 0 {
            out.push_str(&format!(r"\text{{{part}}}"));
        } else {
            out.push_str(part);
        }
    }
    out
}

fn writer<'a>(ctx: &'a Context<'a>, dy: &Dynamics, options: &Options, tex: bool) -> Writer<'a> {
    let abbreviate = !dy
        .parameters
        .iter()
        .any(|s| names::clashes_with_abbreviation(ctx.pool.symbol_name(*s)));
    Writer {
        ctx,
        tex,
        digits: options.digits,
        decimals: dy.mode == Mode::Numeric || dy.parameters.is_empty(),
        abbreviate,
        used: Default::default(),
    }
}

fn describe(pool: &Pool, dy: &Dynamics, options: &Options) -> String {
    match dy.mode {
        Mode::Symbolic if !dy.parameters.is_empty() => {
            let names: Vec<&str> = dy.parameters.iter().map(|s| pool.symbol_name(*s)).collect();
            format!("parameters {}", names.join(", "))
        }
        _ => format!(
            "numeric parameters, coefficients to {} significant digits",
            options.digits
        ),
    }
}

/// One printed sum on one line, as TeX (or plain text), for tests and tools; abbreviations
/// (`c_1`) are not keyed.
pub fn sum_to_string(ctx: &Context<'_>, sum: &Sum, tex: bool, options: &Options) -> String {
    let mut w = Writer {
        ctx,
        tex,
        digits: options.digits,
        decimals: false,
        abbreviate: true,
        used: Default::default(),
    };
    w.inline(sum)
}

fn describe_tex(pool: &Pool, dy: &Dynamics, options: &Options) -> String {
    match dy.mode {
        Mode::Symbolic if !dy.parameters.is_empty() => {
            let names: Vec<String> = dy
                .parameters
                .iter()
                .map(|s| format!("${}$", names::parameter(pool.symbol_name(*s))))
                .collect();
            format!("Parameters {}", names.join(", "))
        }
        _ => format!(
            "Numeric parameters, coefficients to {} significant digits",
            options.digits
        ),
    }
}

/// The LaTeX of a derivation: a fragment of `align*` environments, or with
/// [`Options::standalone`] a compilable `article` (amsmath). The robot's name is written on one
/// line in the comment of a fragment and escaped (`\textbackslash{}`, `\{`, …) in a document's
/// heading. Fails, printing nothing, if a coefficient is not finite.
pub fn latex(
    pool: &Pool,
    dy: &Dynamics,
    robot: &str,
    options: &Options,
) -> Result<String, NonFinite> {
    let ctx = Context::new(pool, dy);
    let eq = equations_in(&ctx, dy);
    check_finite(pool, &eq)?;
    let mut w = writer(&ctx, dy, options, true);
    let mut out = String::new();
    let heading = format!(
        "{}: {} joints, {}",
        crate::text::one_line(robot),
        dy.dof,
        describe(pool, dy, options)
    );
    if options.standalone {
        out.push_str("\\documentclass{article}\n\\usepackage{amsmath}\n\\allowdisplaybreaks\n");
        out.push_str("\\begin{document}\n");
        out.push_str(&format!(
            "\\section*{{Equations of motion of \\texttt{{{}}}}}\n{}.\n",
            tex_escape(robot),
            describe_tex(pool, dy, options)
        ));
    } else {
        out.push_str(&format!("% dynsym latex: {heading}\n"));
    }
    for block in blocks(&eq, true) {
        if options.standalone {
            out.push_str(&format!("\n\\paragraph{{{}}}\n", block.title_tex));
        } else {
            out.push_str(&format!("% {}\n", block.title_text.trim_end_matches(':')));
        }
        let mut rows: Vec<String> = Vec::new();
        for (lhs, line) in block.lines {
            match (lhs, line) {
                (Some(lhs), Line::Sum(s)) => {
                    let chunks = w.chunks(&s);
                    let first = render::tex_width(&lhs) + 3;
                    let lines = render::fill(chunks, TEX_LINE_WIDTH, first, true);
                    // Aligned at the first `=` of a chain `d_{12} = d_{21} = …`.
                    let aligned = lhs.replacen(" = ", " &= ", 1);
                    let eq = if aligned.contains('&') { " = " } else { " &= " };
                    for (i, l) in lines.into_iter().enumerate() {
                        rows.push(if i == 0 {
                            format!("{aligned}{eq}{l}")
                        } else {
                            format!("  &\\quad {{}}{l}")
                        });
                    }
                }
                (_, Line::Remark { tex, .. }) => rows.push(format!("&{tex}")),
                (None, Line::Sum(s)) => rows.push(format!("&{}", w.inline(&s))),
            }
        }
        push_aligns(&mut out, &rows);
    }
    let key = w.key();
    if !key.is_empty() {
        if options.standalone {
            out.push_str("\n\\paragraph{Abbreviations}\n");
        } else {
            out.push_str("% abbreviations\n");
        }
        let mut chunks = vec![Chunk {
            text: r"&\text{where } ".into(),
            breakable: false,
        }];
        let last = key.len() - 1;
        for (i, k) in key.into_iter().enumerate() {
            chunks.push(Chunk {
                text: if i < last { format!(r"{k},\ ") } else { k },
                breakable: i > 0,
            });
        }
        let lines = render::fill(chunks, TEX_LINE_WIDTH, 0, true);
        let rows: Vec<String> = lines
            .into_iter()
            .enumerate()
            .map(|(i, l)| if i == 0 { l } else { format!("  &\\quad {l}") })
            .collect();
        push_aligns(&mut out, &rows);
    }
    if options.standalone {
        out.push_str("\\end{document}\n");
    }
    Ok(out)
}

/// The plain-text form with the same grouping, ASCII names (`ac2`, `Izz2`, `qd1`) and `*`; the
/// robot's name on one line. Fails, printing nothing, if a coefficient is not finite.
pub fn text(
    pool: &Pool,
    dy: &Dynamics,
    robot: &str,
    options: &Options,
) -> Result<String, NonFinite> {
    let ctx = Context::new(pool, dy);
    let eq = equations_in(&ctx, dy);
    check_finite(pool, &eq)?;
    let mut w = writer(&ctx, dy, options, false);
    let mut body = String::new();
    for block in blocks(&eq, false) {
        body.push_str(&format!("\n{}\n", block.title_text));
        for (lhs, line) in block.lines {
            match (lhs, line) {
                (Some(lhs), Line::Sum(s)) => {
                    let chunks = w.chunks(&s);
                    let first = lhs.len() + 5;
                    let lines = render::fill(chunks, TEXT_LINE_WIDTH, first, false);
                    let indent = " ".repeat(lhs.len() + 3);
                    body.push_str(&format!(
                        "  {lhs} = {}\n",
                        lines.join(&format!("\n  {indent}"))
                    ));
                }
                (_, Line::Remark { text, .. }) => body.push_str(&format!("  {text}\n")),
                (None, Line::Sum(s)) => body.push_str(&format!("  {}\n", w.inline(&s))),
            }
        }
    }
    let mut out = format!(
        "robot {}: {} joints, {}\n",
        crate::text::one_line(robot),
        dy.dof,
        describe(pool, dy, options)
    );
    let key = w.key();
    if !key.is_empty() {
        out.push_str(&format!("abbreviations: {}\n", key.join(", ")));
    }
    out.push_str(&body);
    Ok(out)
}

/// Writes rows as `align*` environments of at most [`ALIGN_ROWS`] rows each.
fn push_aligns(out: &mut String, rows: &[String]) {
    for part in rows.chunks(ALIGN_ROWS) {
        out.push_str("\\begin{align*}\n");
        out.push_str(&part.join(" \\\\\n"));
        out.push_str("\n\\end{align*}\n");
    }
}

/// Text for TeX's text mode: the ten special characters escaped, and every control character
/// (newlines included, which would end a paragraph or a comment) a space.
fn tex_escape(s: &str) -> String {
    let mut out = String::new();
    for c in s.chars() {
        match c {
            '\\' => out.push_str(r"\textbackslash{}"),
            '~' => out.push_str(r"\textasciitilde{}"),
            '^' => out.push_str(r"\textasciicircum{}"),
            '_' | '&' | '%' | '#' | '$' | '{' | '}' => {
                out.push('\\');
                out.push(c);
            }
            c if c.is_control() || matches!(c, '\u{2028}' | '\u{2029}') => out.push(' '),
            c => out.push(c),
        }
    }
    out
}
