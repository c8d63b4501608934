//! Every `rust` block of `README.md` and `docs/*.md` runs as written: each is a binary of one
//! crate written to a temporary folder, which depends on this `dynsym` (with `nalgebra`) and has
//! the bundled `robots/` beside its `Cargo.toml`, as a user's crate would (a block without
//! `fn main` is its body, as rustdoc reads it). The crate is built with
//! `cargo build --offline` and each binary run. The commands, links and claims of the same
//! pages are checked by `dynsym-cli/tests/suite/docs.rs`.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The fenced ```` ```rust ```` blocks of `text`, without their fences' indentation.
fn rust_blocks(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut current: Option<(usize, bool, String)> = None;
    for line in text.lines() {
        let trimmed = line.trim_start();
        let indent = line.len() - trimmed.len();
        match &mut current {
            None if trimmed.starts_with("```") => {
                current = Some((indent, trimmed[3..].trim() == "rust", String::new()));
            }
            None => {}
            Some((i, rust, body)) => {
                if trimmed.starts_with("```") {
                    if *rust {
                        out.push(std::mem::take(body));
                    }
                    current = None;
                } else {
                    body.push_str(line.get(*i..).unwrap_or(""));
                    body.push('\n');
                }
            }
        }
    }
    assert!(current.is_none(), "an unclosed fence");
    out
}

#[test]
fn every_rust_block_of_the_docs_runs() {
    let mut pages = vec![PathBuf::from("README.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .unwrap()
        .map(|e| PathBuf::from("docs").join(e.unwrap().file_name()))
        .filter(|p| p.extension().is_some_and(|x| x == "md"))
        .collect();
    docs.sort();
    pages.extend(docs);

    let dir = tempfile::Builder::new()
        .prefix("dynsym-docs-")
        .tempdir()
        .unwrap();
    let dir = dir.path();
    std::fs::create_dir_all(dir.join("src/bin")).unwrap();
    std::fs::create_dir_all(dir.join("robots")).unwrap();
    for e in std::fs::read_dir(root().join("robots")).unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), dir.join("robots").join(e.file_name())).unwrap();
    }
    std::fs::write(
        dir.join("Cargo.toml"),
        format!(
            "[package]\nname = \"docs-examples\"\nversion = \"0.1.0\"\nedition = \"2024\"\npublish = false\n\n[dependencies]\ndynsym = {{ path = {:?}, features = [\"nalgebra\"] }}\n\n[workspace]\n",
            Path::new(env!("CARGO_MANIFEST_DIR")).display().to_string()
        ),
    )
    .unwrap();
    let mut bins = Vec::new();
    for page in &pages {
        let text = std::fs::read_to_string(root().join(page)).unwrap();
        let stem = page.file_stem().unwrap().to_str().unwrap().to_lowercase();
        for (i, block) in rust_blocks(&text).into_iter().enumerate() {
            let name = format!("{stem}_{i}");
            let source = if block.contains("fn main(") {
                block
            } else {
                format!("fn main() {{\n{block}}}\n")
            };
            std::fs::write(dir.join("src/bin").join(format!("{name}.rs")), source).unwrap();
            bins.push((page.display().to_string(), name));
        }
    }
    assert!(
        bins.iter().any(|(p, _)| p == "README.md"),
        "the README has a rust block"
    );
    assert!(bins.len() >= 6, "{bins:?}");

    let target = Path::new(env!("CARGO_TARGET_TMPDIR")).join("docs-target");
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let build = Command::new(cargo)
        .args(["build", "--offline", "--quiet", "--bins"])
        .current_dir(dir)
        // Kept between runs, so that dynsym's dependencies are built once.
        .env("CARGO_TARGET_DIR", &target)
        .output()
        .unwrap();
    assert!(
        build.status.success(),
        "the docs' rust blocks do not build:\n{}",
        String::from_utf8_lossy(&build.stderr)
    );
    for (page, name) in &bins {
        let run = Command::new(target.join("debug").join(name))
            .current_dir(dir)
            .output()
            .unwrap();
        assert!(
            run.status.success(),
            "{page}: the block of src/bin/{name}.rs failed:\n{}",
            String::from_utf8_lossy(&run.stderr)
        );
    }
}
