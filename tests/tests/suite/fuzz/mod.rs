//! The fuzzing harness (issue 8): proptest-generated mutants of the bundled descriptions, on
//! the stable toolchain, over four targets.
//!
//! | test | input | property |
//! | --- | --- | --- |
//! | `yaml_loader` | byte, line and number mutations of `robots/*.yaml` | `robot::yaml::parse` returns a located error naming the file, or a robot whose every quantity is finite, axes unit and Newton–Euler torques finite |
//! | `urdf_loader` | the same over `robots/*.urdf`, with XML snippets and nesting | the same for `robot::urdf::parse` (default options) |
//! | `field_arithmetic` | generated expressions (and token soup) in one field of `planar_rr.yaml` | as `pipeline` |
//! | `pipeline` | the small bundled YAML robots with numbers rewritten in place | load → `lagrange::derive` and `codegen::Functions` in both modes → Rust emission, LaTeX and text: every number finite, D, C·qd, g and tau equal to `rnea::Rnea` (1e-9 relative), forward dynamics inverting inverse dynamics |
//!
//! Every case runs on a worker thread under a limit of its CPU time (a hang fails; a loaded
//! machine does not make one), panics caught with
//! their location. `cargo test` runs a fixed number of cases per target (seconds);
//! `DYNSYM_FUZZ_SECONDS=600` runs each target that long and prints executions and distinct
//! failures (docs/fuzzing.md). Failures are shrunk, their inputs saved under
//! `target/fuzz-findings/TARGET/`; proptest's seeds persist in `tests/fuzz/proptest-regressions/`;
//! minimal inputs of past failures live in `tests/fuzz/regressions/TARGET/` and are replayed,
//! each in its own process, by `regressions`.

mod check;
mod harness;
mod mutate;

use harness::{Cases, Target, fuzz};
use proptest::prelude::*;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

/// The bundled descriptions with this extension, sorted by name.
fn seeds(ext: &str) -> Vec<String> {
    let mut paths: Vec<PathBuf> = std::fs::read_dir(dynsym_tests::robots_dir())
        .expect("robots/ exists")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == ext))
        .collect();
    paths.sort();
    paths
        .iter()
        .map(|p| std::fs::read_to_string(p).expect("a readable robot"))
        .collect()
}

fn seed_text(name: &str) -> String {
    std::fs::read_to_string(dynsym_tests::robots_dir().join(name)).expect("a bundled robot")
}

/// Random mutations of the seeds.
fn mutants(
    seeds: Vec<String>,
    mutation: BoxedStrategy<mutate::Mutation>,
    max: usize,
) -> impl Strategy<Value = String> {
    let n = seeds.len();
    (0..n, prop::collection::vec(mutation, 1..=max))
        .prop_map(move |(i, m)| mutate::text(&mutate::apply(seeds[i].as_bytes(), &m)))
}

fn yaml_target() -> Target<impl Strategy<Value = String>> {
    Target {
        name: "yaml",
        ext: "yaml",
        check: check::yaml,
        strategy: mutants(seeds("yaml"), mutate::mutation().boxed(), 6),
        short_cases: 400,
    }
}

fn urdf_target() -> Target<impl Strategy<Value = String>> {
    Target {
        name: "urdf",
        ext: "urdf",
        check: check::urdf,
        strategy: mutants(seeds("urdf"), mutate::mutation().boxed(), 6),
        short_cases: 150,
    }
}

fn field_target() -> Target<impl Strategy<Value = String>> {
    let template = seed_text("planar_rr.yaml");
    Target {
        name: "field",
        ext: "yaml",
        check: check::field,
        strategy: (0..mutate::FIELD_SITES.len(), mutate::expression())
            .prop_map(move |(site, e)| mutate::field_case(&template, site, &e)),
        short_cases: 60,
    }
}

/// The robots small enough for the whole pipeline in both modes many times a second.
const PIPELINE_SEEDS: &[&str] = &["planar_rr.yaml", "double_pendulum.yaml", "scara.yaml"];

fn pipeline_target() -> Target<impl Strategy<Value = String>> {
    Target {
        name: "pipeline",
        ext: "yaml",
        check: check::pipeline,
        strategy: mutants(
            PIPELINE_SEEDS.iter().map(|s| seed_text(s)).collect(),
            mutate::number_mutation().boxed(),
            4,
        ),
        short_cases: 40,
    }
}

/// `DYNSYM_FUZZ_SECONDS`: the long run's time per target.
fn long_run() -> Option<Duration> {
    std::env::var("DYNSYM_FUZZ_SECONDS")
        .ok()
        .map(|s| Duration::from_secs_f64(s.parse().expect("DYNSYM_FUZZ_SECONDS is a number")))
}

/// `DYNSYM_FUZZ_SEED`, else a fixed seed per target (the short run is deterministic).
fn seed(name: &str) -> u64 {
    std::env::var("DYNSYM_FUZZ_SEED")
        .ok()
        .map(|s| s.parse().expect("DYNSYM_FUZZ_SEED is an integer"))
        .unwrap_or_else(|| check::hash(name))
}

fn run<S: Strategy<Value = String>>(t: Target<S>) {
    let report = match long_run() {
        None => fuzz(&t, t.short_cases, seed(t.name), None),
        Some(d) => fuzz(&t, 200, seed(t.name), Some(Instant::now() + d)),
    };
    println!("fuzz {}: {report}", t.name);
    assert!(
        report.findings.is_empty(),
        "fuzz target `{}` found failures:\n{report}",
        t.name
    );
}

#[test]
fn yaml_loader() {
    run(yaml_target());
}

#[test]
fn urdf_loader() {
    run(urdf_target());
}

#[test]
fn field_arithmetic() {
    run(field_target());
}

#[test]
fn pipeline() {
    run(pipeline_target());
}

/// The check of a regressions folder.
fn check_of(target: &str) -> harness::Check {
    match target {
        "yaml" => check::yaml,
        "urdf" => check::urdf,
        "field" => check::field,
        "pipeline" => check::pipeline,
        other => panic!("unknown regressions folder `{other}`"),
    }
}

fn regressions_dir() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/fuzz/regressions"
    ))
}

/// Every saved input of a past failure passes its target's property. Each runs in a child
/// process (this test again, with `DYNSYM_FUZZ_REPLAY` naming the file), so that an abort or a
/// hang fails that input only.
#[test]
fn regressions() {
    if let Some(path) = std::env::var_os("DYNSYM_FUZZ_REPLAY") {
        return replay(Path::new(&path));
    }
    let mut files: Vec<PathBuf> = Vec::new();
    for dir in std::fs::read_dir(regressions_dir()).expect("the regressions folder") {
        let dir = dir.expect("entry").path();
        if dir.is_dir() {
            for f in std::fs::read_dir(&dir).expect("a regressions subfolder") {
                files.push(f.expect("entry").path());
            }
        }
    }
    files.sort();
    assert!(!files.is_empty(), "no regression inputs found");
    // The child holds its case to the CPU-time limit itself; this only stops a child that
    // never answers (a deadlock, or a hung start-up).
    let limit = harness::case_timeout() * harness::STALL_FACTOR + Duration::from_secs(30);
    let mut failed = Vec::new();
    for file in &files {
        let mut child = Command::new(std::env::current_exe().expect("the test binary"))
            .args([
                "fuzz::regressions",
                "--exact",
                "--nocapture",
                "--test-threads=1",
            ])
            .env("DYNSYM_FUZZ_REPLAY", file)
            .stdout(std::process::Stdio::piped())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .expect("run the test binary");
        let start = Instant::now();
        let status = loop {
            if let Some(s) = child.try_wait().expect("wait for the replay") {
                break Some(s);
            }
            if start.elapsed() > limit {
                child.kill().expect("kill a hung replay");
                child.wait().expect("reap it");
                break None;
            }
            std::thread::sleep(Duration::from_millis(5));
        };
        let output = child.wait_with_output().expect("the replay's output");
        let name = file
            .strip_prefix(regressions_dir())
            .unwrap_or(file)
            .display()
            .to_string();
        match status {
            Some(s) if s.success() => println!("regression {name}: ok"),
            Some(s) => {
                let stdout = String::from_utf8_lossy(&output.stdout);
                let why = stdout
                    .lines()
                    .find_map(|l| l.split_once("REPLAY FAILED: "))
                    .map(|(_, why)| why.to_string())
                    .unwrap_or_else(|| {
                        let err = String::from_utf8_lossy(&output.stderr);
                        format!("exit {s}: {}", err.lines().last().unwrap_or(""))
                    });
                failed.push(format!("{name}: {why}"));
            }
            None => failed.push(format!("{name}: no answer in {limit:?}, killed")),
        }
    }
    assert!(
        failed.is_empty(),
        "{} of {} regression inputs fail:\n{}",
        failed.len(),
        files.len(),
        failed.join("\n")
    );
}

/// Runs one saved input in this process (the child side of [`regressions`]).
fn replay(path: &Path) {
    let target = path
        .parent()
        .and_then(Path::file_name)
        .and_then(|n| n.to_str())
        .expect("a file in a target's folder");
    let bytes = std::fs::read(path).expect("a regression input");
    let text = mutate::text(&bytes);
    let mut cases = Cases::new(harness::case_timeout());
    if let Err(f) = cases.run(check_of(target), &text) {
        let line = f.to_string().replace('\n', " | ");
        println!("REPLAY FAILED: {line}");
        panic!("{}: {f}", path.display());
    }
}
