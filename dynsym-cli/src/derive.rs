//! `dynsym derive FILE`: the equations of motion as plain text, with node counts.

use crate::Input;
use std::fmt::Write as _;
use std::io::Write as _;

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
    std::io::stdout().lock().write_all(out.as_bytes())?;
    Ok(())
}
