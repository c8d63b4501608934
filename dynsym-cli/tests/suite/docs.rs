//! `README.md` and `docs/*.md` as a user meets them: every command of their `sh` blocks runs as
//! written (the `dynsym` ones with this build's binary, in a folder holding the bundled
//! `robots/`; the `cargo` ones are checked to name packages, targets, test modules and tests that
//! exist, since a test cannot run Cargo on its own workspace), every inline `dynsym …` synopsis
//! names options the command has, every inline `cargo …` span names what exists, every relative
//! link and picture resolves (anchors to headings), the main job prints what the README shows,
//! `eval`'s JSON has the keys the docs show, and `docs/crates.md` names every generated function.
//! The `rust` blocks are built and run by `dynsym/tests/suite/docs.rs`.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// `README.md`, then every `docs/*.md` by name: (path relative to the root, text).
fn pages() -> Vec<(String, String)> {
    let mut names: Vec<String> = std::fs::read_dir(root().join("docs"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.ends_with(".md"))
        .map(|n| format!("docs/{n}"))
        .collect();
    names.sort();
    assert!(names.len() >= 7, "the docs pages: {names:?}");
    std::iter::once("README.md".to_string())
        .chain(names)
        .map(|n| {
            let text = std::fs::read_to_string(root().join(&n)).unwrap();
            (n, text)
        })
        .collect()
}

/// The fenced blocks of `text` whose info string is `lang`, without their fences' indentation.
fn blocks(text: &str, lang: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut current: Option<(usize, String)> = None;
    for line in text.lines() {
        let trimmed = line.trim_start();
        let indent = line.len() - trimmed.len();
        match &mut current {
            None if trimmed.starts_with("```") => {
                current = Some((indent, String::new()));
                if trimmed[3..].trim() != lang {
                    current = Some((usize::MAX, String::new()));
                }
            }
            None => {}
            Some((i, body)) => {
                if trimmed.starts_with("```") {
                    if *i != usize::MAX {
                        out.push(std::mem::take(body));
                    }
                    current = None;
                } else if *i != usize::MAX {
                    body.push_str(line.get(*i..).unwrap_or("").trim_end());
                    body.push('\n');
                }
            }
        }
    }
    assert!(current.is_none(), "an unclosed fence");
    out
}

/// `text` without its fenced blocks.
fn prose(text: &str) -> String {
    let mut out = String::new();
    let mut fenced = false;
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
        } else if !fenced {
            out.push_str(line);
            out.push('\n');
        }
    }
    out
}

/// The inline code spans of the prose (single backticks; a span may continue on the next line).
fn spans(text: &str) -> Vec<String> {
    let prose = prose(text);
    let mut out = Vec::new();
    let mut rest = prose.as_str();
    while let Some(start) = rest.find('`') {
        let ticks = rest[start..].chars().take_while(|&c| c == '`').count();
        let after = &rest[start + ticks..];
        let fence = "`".repeat(ticks);
        let Some(end) = after.find(&fence) else { break };
        out.push(after[..end].replace('\n', " "));
        rest = &after[end + ticks..];
    }
    out
}

/// The commands of a shell block: continuations joined, comments and blank lines dropped.
fn commands(block: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut current = String::new();
    for line in block.lines() {
        let line = match line.find(" #") {
            Some(i) => &line[..i],
            None => line,
        };
        let line = line.trim();
        if let Some(head) = line.strip_suffix('\\') {
            current.push_str(head);
            current.push(' ');
            continue;
        }
        current.push_str(line);
        if !current.trim().is_empty() {
            out.push(current.split_whitespace().collect::<Vec<_>>().join(" "));
        }
        current.clear();
    }
    out
}

/// Shell words, with double quotes.
fn words(command: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut word = String::new();
    let mut quoted = false;
    let mut any = false;
    for c in command.chars() {
        match c {
            '"' => {
                quoted = !quoted;
                any = true;
            }
            c if c.is_whitespace() && !quoted => {
                if any || !word.is_empty() {
                    out.push(std::mem::take(&mut word));
                }
                any = false;
            }
            c => word.push(c),
        }
    }
    if any || !word.is_empty() {
        out.push(word);
    }
    out
}

/// Leading `NAME=VALUE` words split off.
fn env_prefix(words: &[String]) -> (Vec<(String, String)>, &[String]) {
    let mut env = Vec::new();
    let mut i = 0;
    while let Some((name, value)) = words.get(i).and_then(|w| w.split_once('=')) {
        if name.is_empty() || !name.chars().all(|c| c.is_ascii_uppercase() || c == '_') {
            break;
        }
        env.push((name.to_string(), value.to_string()));
        i += 1;
    }
    (env, &words[i..])
}

/// The workspace's packages: name → folder.
fn packages() -> Vec<(String, PathBuf)> {
    [
        "dynsym-core",
        "dynsym-macro",
        "dynsym",
        "dynsym-cli",
        "tests",
    ]
    .iter()
    .map(|dir| {
        let dir = root().join(dir);
        let toml = std::fs::read_to_string(dir.join("Cargo.toml")).unwrap();
        let name = toml
            .lines()
            .find_map(|l| l.strip_prefix("name = \""))
            .and_then(|l| l.strip_suffix('"'))
            .unwrap()
            .to_string();
        (name, dir)
    })
    .collect()
}

/// Every `.rs` file under `dir`, concatenated.
fn sources(dir: &Path) -> String {
    let mut out = String::new();
    let Ok(entries) = std::fs::read_dir(dir) else {
        return out;
    };
    for e in entries {
        let path = e.unwrap().path();
        if path.is_dir() {
            out.push_str(&sources(&path));
        } else if path.extension().is_some_and(|x| x == "rs") {
            out.push_str(&std::fs::read_to_string(&path).unwrap());
        }
    }
    out
}

/// Whether package folder `dir` has a target of `kind` (`test`, `bench`, `example`) `name`.
fn has_target(dir: &Path, kind: &str, name: &str) -> bool {
    let folder = match kind {
        "test" => "tests",
        "bench" => "benches",
        _ => "examples",
    };
    let toml = std::fs::read_to_string(dir.join("Cargo.toml")).unwrap();
    dir.join(folder).join(format!("{name}.rs")).is_file()
        || dir.join(folder).join(name).join("main.rs").is_file()
        || toml.contains(&format!("[[{kind}]]\nname = \"{name}\""))
}

/// Checks a `cargo …` command of the docs without running it: its packages, targets, paths,
/// test filters (`MODULE::` or `MODULE::test`) and `DYNSYM_*` variables exist.
fn check_cargo(command: &str, env: &[(String, String)], args: &[String]) {
    let sub = args.get(1).map(String::as_str);
    assert!(
        matches!(
            sub,
            Some("test" | "bench" | "run" | "install" | "build" | "doc")
        ),
        "{command}: an unchecked cargo command"
    );
    let packages = packages();
    let mut package: Option<PathBuf> = None;
    let mut test_target: Option<String> = None;
    let mut filters = Vec::new();
    let mut i = 2;
    let mut after_dashes = false;
    while i < args.len() {
        let a = args[i].as_str();
        let value = || {
            args.get(i + 1)
                .unwrap_or_else(|| panic!("{command}: `{a}` without a value"))
        };
        match a {
            "--" => after_dashes = true,
            _ if after_dashes => {
                if !a.starts_with('-') && a.contains("::") {
                    filters.push(a.to_string());
                }
            }
            "-p" | "--package" => {
                let name = value();
                let dir = packages
                    .iter()
                    .find(|(n, _)| n == name)
                    .unwrap_or_else(|| panic!("{command}: no package `{name}`"));
                package = Some(dir.1.clone());
                i += 1;
            }
            "--test" | "--bench" | "--example" => {
                let name = value();
                let dir = package
                    .as_ref()
                    .unwrap_or_else(|| panic!("{command}: `{a}` before `-p`"));
                assert!(
                    has_target(dir, &a[2..], name),
                    "{command}: no {} target `{name}`",
                    &a[2..]
                );
                if a == "--test" {
                    test_target = Some(name.clone());
                }
                i += 1;
            }
            "--path" => {
                let path = value();
                assert!(
                    root().join(path).join("Cargo.toml").is_file(),
                    "{command}: no crate at `{path}`"
                );
                i += 1;
            }
            "--features" => i += 1,
            "--release" | "--workspace" | "--offline" | "--doc" | "--open" | "--all-targets"
            | "--quiet" | "--timings" => {}
            _ if a.starts_with('-') => panic!("{command}: an unchecked option `{a}`"),
            _ => filters.push(a.to_string()),
        }
        i += 1;
    }
    for filter in &filters {
        let dir = package
            .as_ref()
            .unwrap_or_else(|| panic!("{command}: a filter without `-p`"));
        let target = test_target
            .as_deref()
            .unwrap_or_else(|| panic!("{command}: a filter without `--test`"));
        let (module, test) = filter
            .split_once("::")
            .unwrap_or_else(|| panic!("{command}: the filter `{filter}` names no module"));
        let folder = dir.join("tests").join(target);
        let file = folder.join(format!("{module}.rs"));
        let text = if file.is_file() {
            std::fs::read_to_string(file).unwrap()
        } else {
            let sub = folder.join(module);
            assert!(
                sub.join("mod.rs").is_file(),
                "{command}: no module `{module}` in {}",
                folder.display()
            );
            sources(&sub)
        };
        if !test.is_empty() {
            assert!(
                text.contains(&format!("fn {test}(")),
                "{command}: no test `{test}` in module `{module}`"
            );
        }
    }
    for (name, _) in env {
        if name.starts_with("DYNSYM_") {
            let dir = package.as_ref().expect("a package");
            assert!(
                sources(dir).contains(&format!("\"{name}\"")),
                "{command}: nothing reads `{name}`"
            );
        }
    }
}

/// A folder holding (a link to) the bundled robots, where the docs' commands run and write.
fn workdir() -> crate::common::Scratch {
    let dir = crate::common::scratch("docs");
    std::os::unix::fs::symlink(root().join("robots"), dir.join("robots")).unwrap();
    dir
}

fn dynsym(dir: &Path, args: &[String], env: &[(String, String)]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_dynsym"))
        .args(args)
        .envs(env.iter().map(|(k, v)| (k, v)))
        .current_dir(dir)
        .output()
        .unwrap()
}

/// The arguments of `dynsym` in a command, or `None` for another program.
fn dynsym_args(args: &[String]) -> Option<Vec<String>> {
    if args.first().is_some_and(|a| a == "dynsym") {
        return Some(args[1..].to_vec());
    }
    // `cargo run` in the dev profile (quick to build) or the release one (quick to run).
    for via_cargo in [
        &["cargo", "run", "-p", "dynsym-cli", "--"][..],
        &["cargo", "run", "--release", "-p", "dynsym-cli", "--"][..],
    ] {
        if args.len() > via_cargo.len() && args[..via_cargo.len()] == *via_cargo {
            return Some(args[via_cargo.len()..].to_vec());
        }
    }
    None
}

#[test]
fn every_command_of_the_docs_runs_as_written() {
    let dir = workdir();
    let mut ran = 0;
    for (page, text) in pages() {
        for block in blocks(&text, "sh") {
            for command in commands(&block) {
                let all = words(&command);
                let (env, args) = env_prefix(&all);
                if let Some(dynsym_args) = dynsym_args(args) {
                    let out = dynsym(&dir, &dynsym_args, &env);
                    assert!(
                        out.status.success(),
                        "{page}: `{command}` failed:\n{}",
                        String::from_utf8_lossy(&out.stderr)
                    );
                    assert!(!out.stdout.is_empty() || dynsym_args.iter().any(|a| a == "-o"));
                    ran += 1;
                } else if args[0] == "cargo" {
                    check_cargo(&command, &env, args);
                } else if args[0] == "python3" {
                    assert!(root().join(&args[1]).is_file(), "{page}: `{command}`");
                } else {
                    panic!("{page}: `{command}` is a command no test checks");
                }
            }
        }
    }
    assert!(ran >= 20, "{ran} dynsym commands");
}

/// The subcommands `dynsym --help` lists.
fn subcommands() -> Vec<String> {
    let out = Command::new(env!("CARGO_BIN_EXE_dynsym"))
        .arg("--help")
        .output()
        .unwrap();
    let help = String::from_utf8(out.stdout).unwrap();
    let list = help.split("Commands:").nth(1).unwrap();
    let list = list.split("Options:").next().unwrap();
    list.lines()
        .filter_map(|l| l.split_whitespace().next())
        .filter(|c| *c != "help")
        .map(String::from)
        .collect()
}

#[test]
fn every_inline_command_names_what_exists() {
    let subs = subcommands();
    let mut helps = std::collections::HashMap::new();
    let mut checked = 0;
    for (page, text) in pages() {
        for span in spans(&text) {
            let all = words(&span);
            let (env, args) = env_prefix(&all);
            if args.first().is_some_and(|a| a == "cargo") && args.len() > 2 {
                check_cargo(&span, &env, args);
                checked += 1;
            } else if args.first().is_some_and(|a| a == "dynsym")
                && args
                    .get(1)
                    .is_some_and(|a| a.starts_with(|c: char| c == '-' || c.is_ascii_alphabetic()))
            {
                // `dynsym --help`, `dynsym COMMAND --help`: the options of the command itself.
                let (sub, rest) = if args[1].starts_with('-')
                    || args[1].chars().all(|c| c.is_ascii_uppercase())
                {
                    (String::new(), &args[1..])
                } else {
                    (args[1].clone(), &args[2..])
                };
                assert!(
                    sub.is_empty() || subs.contains(&sub),
                    "{page}: `{span}`: no command `{sub}` ({subs:?})"
                );
                let help = helps.entry(sub.clone()).or_insert_with(|| {
                    let out = Command::new(env!("CARGO_BIN_EXE_dynsym"))
                        .args([sub.as_str(), "--help"].iter().filter(|a| !a.is_empty()))
                        .output()
                        .unwrap();
                    String::from_utf8(out.stdout).unwrap()
                });
                for word in rest {
                    let Some(i) = word.find("--") else { continue };
                    let flag: String = word[i..]
                        .chars()
                        .take_while(|c| *c == '-' || c.is_ascii_alphanumeric())
                        .collect();
                    if flag == "--" {
                        continue;
                    }
                    let found = help.match_indices(&flag).any(|(j, _)| {
                        !help[j + flag.len()..]
                            .starts_with(|c: char| c == '-' || c.is_ascii_alphanumeric())
                    });
                    assert!(found, "{page}: `{span}`: `dynsym {sub}` has no `{flag}`");
                }
                checked += 1;
            }
        }
    }
    assert!(checked >= 30, "{checked} inline commands");
}

/// GitHub's anchor of a heading.
fn slug(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

fn anchors(text: &str) -> Vec<String> {
    prose(text)
        .lines()
        .filter(|l| l.starts_with('#'))
        .map(|l| slug(l.trim_start_matches('#')))
        .collect()
}

#[test]
fn every_link_and_picture_resolves() {
    let mut checked = 0;
    for (page, text) in pages() {
        let base = root().join(&page).parent().unwrap().to_path_buf();
        let prose = prose(&text);
        for (i, _) in prose.match_indices("](") {
            let target = &prose[i + 2..];
            let target = &target[..target.find(')').unwrap()];
            if target.starts_with("http://") || target.starts_with("https://") {
                continue;
            }
            let (path, anchor) = target.split_once('#').unwrap_or((target, ""));
            let file = if path.is_empty() {
                root().join(&page)
            } else {
                base.join(path)
            };
            assert!(file.exists(), "{page}: the link `{target}` leads nowhere");
            if !anchor.is_empty() {
                let headings = anchors(&std::fs::read_to_string(&file).unwrap());
                assert!(
                    headings.iter().any(|h| h == anchor),
                    "{page}: no heading `#{anchor}` in {path}: {headings:?}"
                );
            }
            checked += 1;
        }
    }
    assert!(checked >= 40, "{checked} links");
    // Every page of docs/ is linked from the README.
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    for (page, _) in pages().iter().skip(1) {
        assert!(
            readme.contains(&format!("]({page})")),
            "README.md does not link {page}"
        );
    }
}

#[test]
fn the_main_job_prints_what_the_readme_shows() {
    let readme = std::fs::read_to_string(root().join("README.md")).unwrap();
    let setup = blocks(&readme, "sh").remove(0);
    let main_job = commands(&setup).remove(0);
    let args = dynsym_args(&words(&main_job)).expect("the main job runs dynsym");
    assert_eq!(args, ["derive", "robots/planar_rr.yaml"]);
    let out = dynsym(&workdir(), &args, &[]);
    assert!(out.status.success());
    let printed = String::from_utf8(out.stdout).unwrap();
    let mut lines = printed.lines();
    let shown = blocks(&readme, "text").remove(0);
    for want in shown.lines() {
        let found = match want.strip_suffix(" ...") {
            Some(prefix) => lines.any(|l| l.starts_with(prefix)),
            None => lines.any(|l| l == want),
        };
        assert!(found, "the README shows `{want}`, in order, of:\n{printed}");
    }
}

/// The keys of a JSON text, in order of first appearance.
fn keys(json: &str) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for (i, _) in json.match_indices("\":") {
        let start = json[..i].rfind('"').unwrap();
        let key = json[start + 1..i].to_string();
        if !out.contains(&key) {
            out.push(key);
        }
    }
    out
}

#[test]
fn evals_json_has_the_keys_the_docs_show() {
    let cli = std::fs::read_to_string(root().join("docs/cli.md")).unwrap();
    let shown = blocks(&cli, "json").remove(0);
    let args: Vec<String> = ["eval", "robots/planar_rr.yaml", "--q", "0.1,0.2"]
        .map(String::from)
        .to_vec();
    let out = dynsym(&workdir(), &args, &[]);
    assert!(out.status.success());
    assert_eq!(keys(&shown), keys(&String::from_utf8(out.stdout).unwrap()));
}

#[test]
fn the_crates_page_names_every_generated_function() {
    let args: Vec<String> = ["rust", "robots/planar_rr.yaml", "--functions", "nope"]
        .map(String::from)
        .to_vec();
    let out = dynsym(&workdir(), &args, &[]);
    let err = String::from_utf8(out.stderr).unwrap();
    let list = err
        .split("the functions are ")
        .nth(1)
        .and_then(|l| l.split(" (").next())
        .unwrap_or_else(|| panic!("{err}"));
    let names: Vec<&str> = list.split(", ").collect();
    assert!(names.len() >= 20, "{names:?}");
    let crates = std::fs::read_to_string(root().join("docs/crates.md")).unwrap();
    for name in &names {
        assert!(
            crates.contains(&format!("`{name}")),
            "docs/crates.md does not name `{name}`"
        );
    }
    // The tables' functions are generated ones.
    for page in ["docs/crates.md", "docs/derivatives.md"] {
        let text = std::fs::read_to_string(root().join(page)).unwrap();
        for row in text.lines().filter(|l| l.starts_with("| `")) {
            let cell = row.split('|').nth(1).unwrap();
            for span in cell.split('`').skip(1).step_by(2) {
                let name = span.split('(').next().unwrap();
                assert!(names.contains(&name), "{page}: `{name}` is not generated");
            }
        }
    }
}
