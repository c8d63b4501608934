//! `dynsym derive FILE`: the equations of motion as plain text, with node counts.

use crate::Input;
use crate::summary::Printed;
use anyhow::bail;
use dynsym_core::expr::{ExprId, Node, Pool};
use dynsym_core::lagrange::{self, Dynamics};
use std::fmt::Write as _;

/// Arguments of `dynsym derive`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    #[command(flatten)]
    input: Input,
    /// Print only the node counts, not the expressions.
    #[arg(long)]
    counts: bool,
    #[command(flatten)]
    printed: Printed,
}

/// One printed group of entries (`D`, the Christoffel symbols, `C`, `g`): where each entry's
/// line is in the text, for the summary.
struct Group {
    title: &'static str,
    /// `(start, end)` of each entry's line in the text.
    entries: Vec<(usize, usize)>,
    /// Its bytes in the text, heading and remarks included.
    bytes: usize,
}

/// Loads and derives the description, with a spinner on a terminal.
pub(crate) fn derive_shown(
    input: &Input,
) -> anyhow::Result<(dynsym_core::robot::Robot, Pool, Dynamics)> {
    let _stage = crate::progress::stage(&format!(
        "deriving the equations of motion of {}",
        input.file.display()
    ));
    input.derive()
}

pub(crate) fn run(args: &Args) -> anyhow::Result<()> {
    let (robot, pool, dy) = derive_shown(&args.input)?;
    let stage = crate::progress::stage("writing the text");
    let n = dy.dof;
    let mut out = String::new();
    let params: Vec<&str> = dy.parameters.iter().map(|s| pool.symbol_name(*s)).collect();
    writeln!(out, "robot {}: {n} joints", robot.name)?;
    if params.is_empty() {
        writeln!(out, "parameters: numeric")?;
    } else {
        writeln!(out, "parameters: {}", params.join(", "))?;
    }
    let heading_end = out.len();
    let mut groups: Vec<Group> = Vec::new();
    // A group begins here (its `bytes` the start until the end is known).
    fn group(out: &str, groups: &mut Vec<Group>, title: &'static str) {
        groups.push(Group {
            title,
            entries: Vec::new(),
            bytes: out.len(),
        });
    }
    // An entry's line, recorded in the last group.
    fn entry(out: &mut String, groups: &mut [Group], name: String, value: impl std::fmt::Display) {
        let start = out.len();
        let _ = writeln!(out, "  {name} = {value}");
        if let Some(g) = groups.last_mut() {
            g.entries.push((start, out.len()));
        }
    }
    if !args.counts {
        group(&out, &mut groups, "mass matrix D(q)");
        writeln!(out, "\nmass matrix D(q), symmetric (d_ji = d_ij):")?;
        for i in 0..n {
            for j in i..n {
                let name = format!("d{}{}", i + 1, j + 1);
                entry(
                    &mut out,
                    &mut groups,
                    name,
                    pool.display(dy.mass_matrix[i][j]),
                );
            }
        }
        group(&out, &mut groups, "Christoffel symbols c_ijk");
        writeln!(
            out,
            "\nChristoffel symbols c_ijk = 1/2 (dd_kj/dq_i + dd_ki/dq_j - dd_ij/dq_k), c_ijk = c_jik:"
        )?;
        let mut zero = 0;
        for i in 0..n {
            for j in i..n {
                for k in 0..n {
                    let e = dy.christoffel[i][j][k];
                    if pool.is_zero(e) {
                        zero += 1;
                    } else {
                        let name = format!("c{}{}{}", i + 1, j + 1, k + 1);
                        entry(&mut out, &mut groups, name, pool.display(e));
                    }
                }
            }
        }
        writeln!(out, "  ({zero} others with i <= j are zero)")?;
        group(&out, &mut groups, "Coriolis matrix C(q, qd)");
        writeln!(out, "\nCoriolis matrix C(q, qd), C_kj = sum_i c_ijk qd_i:")?;
        for k in 0..n {
            for j in 0..n {
                let name = format!("C{}{}", k + 1, j + 1);
                entry(&mut out, &mut groups, name, pool.display(dy.coriolis[k][j]));
            }
        }
        group(&out, &mut groups, "gravity g(q)");
        writeln!(out, "\ngravity g(q) = dP/dq:")?;
        for i in 0..n {
            entry(
                &mut out,
                &mut groups,
                format!("g{}", i + 1),
                pool.display(dy.gravity[i]),
            );
        }
        writeln!(out)?;
    }
    // Each group's bytes: from its start to the next one's (the last one's to here).
    let end = out.len();
    for k in 0..groups.len() {
        let next = groups.get(k + 1).map_or(end, |g| g.bytes);
        groups[k].bytes = next - groups[k].bytes;
    }
    let counts = node_counts(&pool, &dy);
    writeln!(out, "{counts}")?;
    drop(stage);
    let fallbacks = pool.rational_fallbacks();
    if fallbacks > 0 {
        crate::notes::defer(format!(
            "note: {fallbacks} operations on exact rationals overflowed i128 and fell back to f64 (their results lose exact cancellation only)"
        ));
    }
    args.printed.emit(&out, |written| {
        summary(
            args,
            &out[..heading_end],
            &out,
            &groups,
            &counts,
            &robot.name,
        )
        .render(written)
    })
}

/// The `nodes: D …, Christoffel …, C …, g …, all … (pool …)` line of `derive`.
pub(crate) fn node_counts(pool: &Pool, dy: &Dynamics) -> String {
    let d: Vec<_> = dy.mass_matrix.iter().flatten().copied().collect();
    let c: Vec<_> = dy.coriolis.iter().flatten().copied().collect();
    let chr: Vec<_> = dy.christoffel.iter().flatten().flatten().copied().collect();
    format!(
        "nodes: D {}, Christoffel {}, C {}, g {}, all {} (pool {})",
        pool.count_nodes(&d),
        pool.count_nodes(&chr),
        pool.count_nodes(&c),
        pool.count_nodes(&dy.gravity),
        pool.count_nodes(&dy.roots()),
        pool.len()
    )
}

/// How many of the shortest entries a summary shows, and the longest line it shows one in.
const SHORTEST: usize = 4;
const SHORTEST_WIDTH: usize = 100;

/// The summary of `derive`'s text (see [`crate::summary`]).
fn summary<'a>(
    args: &'a Args,
    heading: &str,
    text: &'a str,
    groups: &[Group],
    counts: &str,
    robot: &'a str,
) -> crate::summary::Summary<'a> {
    let parts = groups
        .iter()
        .map(|g| crate::summary::Part {
            title: g.title.to_owned(),
            holds: format!(
                "{} entr{}",
                crate::summary::count(g.entries.len()),
                if g.entries.len() == 1 { "y" } else { "ies" }
            ),
            bytes: g.bytes,
        })
        .collect();
    let mut short: Vec<&str> = groups
        .iter()
        .flat_map(|g| &g.entries)
        .map(|(start, end)| text[*start..*end].trim())
        .filter(|line| line.len() <= SHORTEST_WIDTH && !line.ends_with(" = 0"))
        .collect();
    // Shortest first; among equals, in the text's order (a stable sort).
    short.sort_by_key(|line| line.len());
    short.truncate(SHORTEST);
    let mut extra = vec![format!("  {counts}")];
    if !short.is_empty() {
        extra.push("the shortest non-zero entries:".to_owned());
        extra.extend(short.iter().map(|line| format!("  {line}")));
    }
    crate::summary::Summary {
        heading: heading.to_owned(),
        text,
        parts,
        extra,
        command: command_line("derive", &args.input, args.counts),
        file: &args.input.file,
        robot,
        extension: "txt",
    }
}

/// A derivation's error as the command reports it: the file, and for an output over the budget
/// the chain's joints (how large it got is in the error itself).
pub(crate) fn derive_error(
    file: &std::path::Path,
    robot: &dynsym_core::robot::Robot,
    e: &lagrange::Error,
) -> anyhow::Error {
    match e {
        lagrange::Error::Output { .. } => {
            anyhow::anyhow!("{} ({} joints): {e}", file.display(), robot.dof())
        }
        lagrange::Error::Field { .. } => anyhow::anyhow!("{}: {e}", file.display()),
    }
}

/// `SUBCOMMAND FILE [flags]` as the user would type it again, without `-o`.
pub(crate) fn command_line(subcommand: &str, input: &Input, counts: bool) -> String {
    let mut line = format!("{subcommand} {}", input.file.display());
    if input.numeric {
        line.push_str(" --numeric");
    }
    if counts {
        line.push_str(" --counts");
    }
    if let Some(tip) = &input.tip {
        line.push_str(&format!(" --tip {tip}"));
    }
    for (joint, value) in &input.lock {
        line.push_str(&format!(" --lock {joint}={value}"));
    }
    if input.lenient_inertia {
        line.push_str(" --lenient-inertia");
    }
    line
}

/// Every constant in the named expressions is finite, or an error naming the first expression
/// with an overflowed coefficient: no command prints `inf` or `NaN`.
pub(crate) fn check_finite(
    pool: &Pool,
    named: impl IntoIterator<Item = (String, ExprId)>,
) -> anyhow::Result<()> {
    // One pass over the pool; the offending number is looked for only on the error path.
    let bad = pool.non_finite();
    let Some((name, root)) = named.into_iter().find(|(_, r)| bad[r.index()]) else {
        return Ok(());
    };
    let x = pool
        .reachable(&[root])
        .into_iter()
        .find_map(|id| {
            match pool.node(id) {
                Node::Num(c) => Some(pool.number(*c).to_f64()),
                Node::Add(c, terms) => std::iter::once(pool.number(*c).to_f64())
                    .chain(terms.iter().map(|(_, k)| pool.number(*k).to_f64()))
                    .find(|x| !x.is_finite()),
                _ => None,
            }
            .filter(|x| !x.is_finite())
        })
        .unwrap_or(f64::NAN);
    bail!(
        "{name} has a coefficient that overflows f64 ({x}, beyond ±1.8e308): the description's numbers are too large when combined; rescale them (other units) or make them smaller"
    )
}

/// [`check_finite`] over D, the Christoffel symbols, C and g, named as `derive` prints them.
pub(crate) fn check_dynamics(pool: &Pool, dy: &Dynamics) -> anyhow::Result<()> {
    let n = dy.dof;
    let mut named = Vec::new();
    for i in 0..n {
        for j in 0..n {
            named.push((format!("d{}{}", i + 1, j + 1), dy.mass_matrix[i][j]));
            named.push((format!("C{}{}", i + 1, j + 1), dy.coriolis[i][j]));
            for k in 0..n {
                named.push((
                    format!("c{}{}{}", i + 1, j + 1, k + 1),
                    dy.christoffel[i][j][k],
                ));
            }
        }
        named.push((format!("g{}", i + 1), dy.gravity[i]));
    }
    check_finite(pool, named)
}

#[cfg(test)]
mod tests {
    use super::*;
    use dynsym_core::expr::Number;

    #[test]
    fn an_overflowed_coefficient_is_an_error_naming_the_entry() {
        let mut pool = Pool::new();
        let x = pool.var("x");
        let fine = pool.scale(x, Number::Float(2.5));
        check_finite(&pool, [("d11".to_owned(), fine)]).unwrap();
        // Built as the variant, as release builds would let an overflow through.
        let inf = pool.num(Number::Float(f64::INFINITY));
        let e =
            check_finite(&pool, [("d11".to_owned(), fine), ("g2".to_owned(), inf)]).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("g2 has a coefficient that overflows f64 (inf"),
            "{e}"
        );
    }
}
