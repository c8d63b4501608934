//! Potential-field planning (the course's Lab 5) on the bundled Panda, through the kinematics
//! that `#[derive(dynsym::Dynamics)]` generates (`link_poses`, `link_origin_jacobians`).
//!
//! ```text
//! cargo run --release -p dynsym --example potential_field -- --out DIR [--seed N]
//! ```
//!
//! Runs a few scenes (free space; an obstacle on the straight path, a sphere and a box; a wall
//! whose local minima need random walks; a goal inside an obstacle), prints per run the steps, the final distance to the goal (joint space
//! and task space), the smallest clearance and the time, and writes `DIR/potential_field.svg`.
//! The planner is in `planner.rs`, the Panda adapter in `panda.rs`, the picture in `plot.rs`.

mod panda;
mod planner;
mod plot;
#[cfg(test)]
mod urdf_fk;

use panda::PandaArm;
use planner::{Arm, Obstacle, Params, Run, plan};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

const USAGE: &str = "usage: potential_field --out DIR [--seed N]
  --out DIR   write DIR/potential_field.svg (DIR is created)
  --seed N    seed of the random walks (an unsigned integer; default 1)";

/// What the command line asks for.
#[derive(Debug, PartialEq)]
enum Command {
    Help,
    Run { out: PathBuf, seed: u64 },
}

fn parse_args(args: impl IntoIterator<Item = String>) -> Result<Command, String> {
    let mut out = None;
    let mut seed = 1;
    let mut args = args.into_iter();
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "-h" | "--help" => return Ok(Command::Help),
            "--out" => match args.next() {
                Some(dir) if !dir.is_empty() => out = Some(PathBuf::from(dir)),
                _ => return Err("--out needs a directory".into()),
            },
            "--seed" => {
                let v = args.next().ok_or("--seed needs a value")?;
                seed = v.parse().map_err(|_| {
                    format!("--seed {v:?}: not an unsigned integer (0 to 18446744073709551615)")
                })?;
            }
            other => return Err(format!("unknown argument {other:?}")),
        }
    }
    let out = out.ok_or("--out DIR is required")?;
    Ok(Command::Run { out, seed })
}

/// One scene.
struct Scenario {
    name: &'static str,
    start: [f64; 7],
    goal: [f64; 7],
    obstacles: Vec<Obstacle>,
}

/// Start and goal of every scene: the arm swings its hand across the front.
const START: [f64; 7] = [-0.9, -0.3, 0.0, -2.2, 0.0, 2.0, 0.8];
const GOAL: [f64; 7] = [0.9, 0.3, 0.0, -1.6, 0.0, 1.9, 0.8];

/// A ball in front of the arm, across both the TCP's path along the straight joint-space line
/// and its path in free space (the tests check both).
const SPHERE: Obstacle = Obstacle::Sphere {
    centre: [0.5, 0.0, 0.4],
    radius: 0.08,
};

/// A post standing in the hand's way (the tests check that it blocks the straight line).
const POST: Obstacle = Obstacle::Box {
    min: [0.42, -0.04, 0.0],
    max: [0.62, 0.04, 0.45],
};

/// A wall across the hand's way, open above 0.6 m and toward the base: the descent meets local
/// minima against it and leaves them by random walks.
const WALL: Obstacle = Obstacle::Box {
    min: [0.35, -0.02, 0.0],
    max: [0.9, 0.02, 0.6],
};

fn scenarios() -> Vec<Scenario> {
    let tcp_goal = PandaArm.points(&GOAL).pos[7];
    vec![
        Scenario {
            name: "free space",
            start: START,
            goal: GOAL,
            obstacles: vec![],
        },
        Scenario {
            name: "sphere on the straight path",
            start: START,
            goal: GOAL,
            obstacles: vec![SPHERE],
        },
        Scenario {
            name: "box on the straight path",
            start: START,
            goal: GOAL,
            obstacles: vec![POST],
        },
        Scenario {
            name: "wall (local minima)",
            start: START,
            goal: GOAL,
            obstacles: vec![WALL],
        },
        Scenario {
            name: "goal inside an obstacle",
            start: START,
            goal: GOAL,
            // A 10 cm cube around the TCP's goal position.
            obstacles: vec![Obstacle::Box {
                min: tcp_goal.map(|x| x - 0.05),
                max: tcp_goal.map(|x| x + 0.05),
            }],
        },
    ]
}

/// The planner's settings for the Panda.
fn params(seed: u64) -> Params {
    Params {
        seed,
        ..Params::default()
    }
}

fn main() -> ExitCode {
    let (out, seed) = match parse_args(std::env::args().skip(1)) {
        Ok(Command::Help) => {
            println!("{USAGE}");
            return ExitCode::SUCCESS;
        }
        Ok(Command::Run { out, seed }) => (out, seed),
        Err(msg) => {
            eprintln!("potential_field: {msg}\n{USAGE}");
            return ExitCode::from(2);
        }
    };
    match run(&out, seed) {
        Ok(()) => ExitCode::SUCCESS,
        Err(msg) => {
            eprintln!("potential_field: {msg}");
            ExitCode::FAILURE
        }
    }
}

fn run(out: &Path, seed: u64) -> Result<(), String> {
    std::fs::create_dir_all(out)
        .map_err(|e| format!("cannot create the output directory {}: {e}", out.display()))?;
    let params = params(seed);
    let mut runs: Vec<(&'static str, Run<7>)> = Vec::new();
    for s in scenarios() {
        let t0 = Instant::now();
        let r = plan(&PandaArm, &s.start, &s.goal, &s.obstacles, &params)
            .map_err(|e| format!("scene {:?}: {e}", s.name))?;
        let ms = t0.elapsed().as_secs_f64() * 1e3;
        let last = r.last();
        let clearance = r.min_clearance();
        println!(
            "{:<28} {}; {} steps, {} random walks, |q - q_goal| = {:.4} rad, task distance {:.4} m, min clearance {}, {:.1} ms",
            s.name,
            r.outcome_message(),
            r.steps(),
            r.walks,
            last.joint_distance,
            last.task_distance,
            if clearance.is_finite() {
                format!("{clearance:.4} m")
            } else {
                "none (no obstacle)".into()
            },
            ms
        );
        runs.push((s.name, r));
    }
    let svg = picture(&runs)?;
    let path = out.join("potential_field.svg");
    write_atomically(&path, svg.as_bytes())?;
    println!("wrote {}", path.display());
    Ok(())
}

/// The picture: the wall scene (obstacle, local minima, random walks), free space for
/// comparison.
fn picture(runs: &[(&'static str, Run<7>)]) -> Result<String, String> {
    let find = |name| {
        runs.iter()
            .find(|(n, _)| *n == name)
            .expect("a scene of the list")
    };
    let (free, wall) = (find("free space"), find("wall (local minima)"));
    plot::svg(
        &format!("Panda, {}", wall.0),
        &wall.1,
        Some((free.0, &free.1)),
    )
}

/// Writes `bytes` to a temporary file beside `path` and renames it over `path`: readers see the
/// old file or the whole new one, never a part.
fn write_atomically(path: &Path, bytes: &[u8]) -> Result<(), String> {
    let name = path
        .file_name()
        .map_or_else(|| "out".into(), |n| n.to_string_lossy().into_owned());
    let tmp = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    std::fs::write(&tmp, bytes)
        .and_then(|()| std::fs::rename(&tmp, path))
        .map_err(|e| {
            let _ = std::fs::remove_file(&tmp);
            format!("cannot write {}: {e}", path.display())
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(list: &[&str]) -> Result<Command, String> {
        parse_args(list.iter().map(|s| s.to_string()))
    }

    #[test]
    fn arguments() {
        assert_eq!(
            args(&["--out", "x"]),
            Ok(Command::Run {
                out: "x".into(),
                seed: 1
            })
        );
        assert_eq!(
            args(&["--seed", "9", "--out", "x"]),
            Ok(Command::Run {
                out: "x".into(),
                seed: 9
            })
        );
        assert_eq!(args(&["--help"]), Ok(Command::Help));
        assert_eq!(args(&[]), Err("--out DIR is required".into()));
        assert_eq!(args(&["--out"]), Err("--out needs a directory".into()));
        assert!(
            args(&["--out", "x", "--seed", "-3"])
                .unwrap_err()
                .contains("--seed \"-3\"")
        );
        assert!(
            args(&["--out", "x", "--fast"])
                .unwrap_err()
                .contains("unknown argument \"--fast\"")
        );
    }

    #[test]
    fn writes_atomically_and_reports_the_path() {
        let tmp = tempfile::Builder::new()
            .prefix("potential_field_")
            .tempdir()
            .unwrap();
        let dir = tmp.path().to_path_buf();
        let path = dir.join("a.svg");
        write_atomically(&path, b"<svg/>").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"<svg/>");
        // Only the file: no temporary left behind.
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
        // A directory in the way: an error naming the path, nothing left behind.
        let blocked = dir.join("sub");
        std::fs::create_dir_all(blocked.join("x")).unwrap();
        let e = write_atomically(&blocked, b"<svg/>").unwrap_err();
        assert!(e.contains("cannot write") && e.contains("sub"), "{e}");
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 2);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

#[cfg(test)]
mod panda_tests {
    //! The planner on the Panda: the example's own scenes.
    use super::*;
    use planner::{Field, Outcome, StuckReason};

    fn scene(name: &str) -> Scenario {
        scenarios().into_iter().find(|s| s.name == name).unwrap()
    }

    fn run(s: &Scenario) -> Run<7> {
        plan(&PandaArm, &s.start, &s.goal, &s.obstacles, &params(1)).unwrap()
    }

    /// Smallest clearance along the straight joint-space line from START to GOAL.
    fn straight_line_clearance(obstacles: &[Obstacle]) -> f64 {
        let field = Field::new(&PandaArm, &GOAL, obstacles, params(1));
        (0..=200)
            .map(|k| {
                let s = k as f64 / 200.0;
                field
                    .eval(&std::array::from_fn(|j| (1.0 - s) * START[j] + s * GOAL[j]))
                    .clearance
            })
            .fold(f64::INFINITY, f64::min)
    }

    fn assert_reached(r: &Run<7>) {
        let p = params(1);
        assert_eq!(r.outcome, Outcome::Reached, "{:?}", r.last());
        assert!(r.steps() <= p.max_steps);
        assert!(r.last().task_distance < p.epsilon || r.last().joint_distance < p.tolerance);
        for (k, s) in r.trace.iter().enumerate() {
            assert!(s.clearance > 0.0, "step {k}: clearance {}", s.clearance);
            for (j, (&x, &(lo, hi))) in s.q.iter().zip(&panda::LIMITS).enumerate() {
                assert!(lo <= x && x <= hi, "step {k}: joint {} = {x}", j + 1);
            }
        }
    }

    #[test]
    fn free_space_reaches_the_goal() {
        let r = run(&scene("free space"));
        assert_reached(&r);
        assert!(r.last().joint_distance < 0.1, "{}", r.last().joint_distance);
    }

    #[test]
    fn obstacles_on_the_straight_path_are_avoided() {
        let free = run(&scene("free space"));
        for name in [
            "sphere on the straight path",
            "box on the straight path",
            "wall (local minima)",
        ] {
            let s = scene(name);
            // The obstacle blocks the straight joint-space line…
            assert!(straight_line_clearance(&s.obstacles) < 0.0, "{name}");
            // …the run goes round it, never touching it.
            let r = run(&s);
            assert_reached(&r);
            assert!(
                r.min_clearance() < 0.1,
                "{name}: the obstacle never came near"
            );
        }
        // The sphere also blocks the path the arm takes in free space.
        let field = Field::new(&PandaArm, &GOAL, &[SPHERE], params(1));
        assert!(free.trace.iter().any(|s| field.eval(&s.q).clearance < 0.0));
    }

    #[test]
    fn goal_inside_an_obstacle_is_stuck() {
        let r = run(&scene("goal inside an obstacle"));
        match &r.outcome {
            Outcome::Stuck {
                reason:
                    StuckReason::GoalInObstacle {
                        probe, obstacle: 0, ..
                    },
                steps: 0,
                walks: 0,
            } => assert_eq!(probe, "the hand's TCP"),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn tau_is_minus_the_gradient_of_the_potential() {
        // Configurations of the sphere scene's run with both obstacles within ρ₀ of a probe
        // (and, for the attraction, control points both within and beyond d of their goals).
        let p = Params {
            rho0: 0.3,
            ..params(1)
        };
        let obstacles = [SPHERE, POST];
        let field = Field::new(&PandaArm, &GOAL, &obstacles, p);
        let near = |q: &[f64; 7]| {
            obstacles.iter().all(|o| {
                let c = Field::new(&PandaArm, &GOAL, std::slice::from_ref(o), p)
                    .eval(q)
                    .clearance;
                c > 0.0 && c < p.rho0
            })
        };
        let trace = run(&scene("sphere on the straight path")).trace;
        let chosen: Vec<_> = trace.iter().filter(|s| near(&s.q)).step_by(40).collect();
        assert!(chosen.iter().any(|s| s.task_distance > p.d));
        assert!(chosen.iter().any(|s| s.task_distance < p.d));
        for s in chosen {
            check_gradient(&field, &s.q);
        }
    }

    fn check_gradient(field: &Field<'_, PandaArm, 7, 9>, q: &[f64; 7]) {
        let q = *q;
        let e = field.eval(&q);
        let h = 1e-6;
        let scale = e.tau.iter().map(|t| t.abs()).fold(1e-3, f64::max);
        for j in 0..7 {
            let (mut qp, mut qm) = (q, q);
            qp[j] += h;
            qm[j] -= h;
            let fd = (field.eval(&qp).potential - field.eval(&qm).potential) / (2.0 * h);
            assert!(
                (e.tau[j] + fd).abs() < 1e-6 * scale,
                "joint {}: tau {} vs -dU/dq {}",
                j + 1,
                e.tau[j],
                -fd
            );
        }
    }

    /// The picture is drawn from plans computed with `a·b + c` as two operations; where the
    /// generated code fuses them (a target with FMA instructions, `-C target-cpu=native`), the
    /// last bits of every step differ and so would the SVG, which this test compares exactly.
    #[test]
    #[cfg_attr(
        target_feature = "fma",
        ignore = "the committed SVG is of a build without fused multiply-adds"
    )]
    fn the_readme_picture_is_current() {
        let runs: Vec<_> = scenarios().iter().map(|s| (s.name, run(s))).collect();
        let svg = picture(&runs).unwrap();
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../docs/potential_field.svg");
        let committed = std::fs::read_to_string(path).unwrap();
        assert!(
            svg == committed,
            "docs/potential_field.svg is stale: run `cargo run --release -p dynsym --example potential_field -- --out docs`"
        );
    }

    #[test]
    fn the_wall_takes_random_walks() {
        let r = run(&scene("wall (local minima)"));
        assert!(r.walks > 0 && r.trace.iter().any(|s| s.kind == planner::StepKind::Walk));
    }

    #[test]
    fn deterministic_for_a_fixed_seed() {
        let s = scene("wall (local minima)");
        let bits = |r: &Run<7>| -> Vec<u64> {
            r.trace.iter().flat_map(|t| t.q.map(f64::to_bits)).collect()
        };
        assert_eq!(bits(&run(&s)), bits(&run(&s)));
        let other = plan(&PandaArm, &s.start, &s.goal, &s.obstacles, &params(2)).unwrap();
        assert_ne!(bits(&run(&s)), bits(&other));
    }
}
