//! `dynsym derive FILE`: the equations of motion as plain text, with node counts.

use crate::Input;
use anyhow::bail;
use dynsym_core::expr::{ExprId, Node, Pool};
use dynsym_core::lagrange::Dynamics;
use std::fmt::Write as _;

/// Arguments of `dynsym derive`.
#[derive(Debug, clap::Args)]
pub(crate) struct Args {
    #[command(flatten)]
    input: Input,
    /// Print only the node counts, not the expressions.
    #[arg(long)]
    counts: bool,
}

pub(crate) fn run(args: &Args) -> anyhow::Result<()> {
    let (robot, pool, dy) = args.input.derive()?;
    let n = dy.dof;
    let mut out = String::new();
    let params: Vec<&str> = dy.parameters.iter().map(|s| pool.symbol_name(*s)).collect();
    writeln!(out, "robot {}: {n} joints", robot.name)?;
    if params.is_empty() {
        writeln!(out, "parameters: numeric")?;
    } else {
        writeln!(out, "parameters: {}", params.join(", "))?;
    }
    let d: Vec<_> = dy.mass_matrix.iter().flatten().copied().collect();
    let c: Vec<_> = dy.coriolis.iter().flatten().copied().collect();
    let chr: Vec<_> = dy.christoffel.iter().flatten().flatten().copied().collect();
    if !args.counts {
        writeln!(out, "\nmass matrix D(q), symmetric (d_ji = d_ij):")?;
        for i in 0..n {
            for j in i..n {
                writeln!(
                    out,
                    "  d{}{} = {}",
                    i + 1,
                    j + 1,
                    pool.display(dy.mass_matrix[i][j])
                )?;
            }
        }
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
                        writeln!(out, "  c{}{}{} = {}", i + 1, j + 1, k + 1, pool.display(e))?;
                    }
                }
            }
        }
        writeln!(out, "  ({zero} others with i <= j are zero)")?;
        writeln!(out, "\nCoriolis matrix C(q, qd), C_kj = sum_i c_ijk qd_i:")?;
        for k in 0..n {
            for j in 0..n {
                writeln!(
                    out,
                    "  C{}{} = {}",
                    k + 1,
                    j + 1,
                    pool.display(dy.coriolis[k][j])
                )?;
            }
        }
        writeln!(out, "\ngravity g(q) = dP/dq:")?;
        for i in 0..n {
            writeln!(out, "  g{} = {}", i + 1, pool.display(dy.gravity[i]))?;
        }
        writeln!(out)?;
    }
    writeln!(
        out,
        "nodes: D {}, Christoffel {}, C {}, g {}, all {} (pool {})",
        pool.count_nodes(&d),
        pool.count_nodes(&chr),
        pool.count_nodes(&c),
        pool.count_nodes(&dy.gravity),
        pool.count_nodes(&dy.roots()),
        pool.len()
    )?;
    crate::output::print(out.as_bytes())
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
                Node::Num(c) => Some(c.to_f64()),
                Node::Add(c, terms) => std::iter::once(c.to_f64())
                    .chain(terms.iter().map(|(_, k)| k.to_f64()))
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
