//! The module edges of `dynsym-core` as ARCHITECTURE.md states them: every `crate::` path in
//! a module's code names only a module its row allows, and the table has no cycle
//! (rust-analyzer's "architecture invariant" practice: the rule and its check in one place).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// One allowed edge: the module, and the one file that may use it (`None`: any of the module's).
type Allowed = BTreeMap<String, BTreeMap<String, Option<String>>>;

/// The table between the `module-edges` markers of ARCHITECTURE.md: each module and the
/// modules it may use (`` `rnea` in `codegen/krate.rs` ``: from that file only).
fn allowed() -> Allowed {
    let text = std::fs::read_to_string(workspace().join("ARCHITECTURE.md")).unwrap();
    let start = text
        .find("<!-- module-edges -->")
        .expect("ARCHITECTURE.md has the module-edges table");
    let end = text[start..].find("<!-- /module-edges -->").unwrap() + start;
    let entries = |cell: &str| -> BTreeMap<String, Option<String>> {
        cell.split(',')
            .filter_map(|item| {
                let ticked: Vec<&str> = item.split('`').skip(1).step_by(2).collect();
                let module = ticked.first()?;
                Some(((*module).to_owned(), ticked.get(1).map(|f| (*f).to_owned())))
            })
            .collect()
    };
    text[start..end]
        .lines()
        .filter(|l| l.starts_with("| `"))
        .map(|l| {
            let cells: Vec<&str> = l.trim_matches('|').split('|').collect();
            let module = cells[0].trim().trim_matches('`').to_owned();
            (module, entries(cells[1]))
        })
        .collect()
}

/// Every `.rs` file under `dir`.
fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            sources(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// The top-level modules of `dynsym-core`, and for each the modules its code names through
/// `crate::` paths (comments and doc comments aside), with one place each.
fn used() -> BTreeMap<String, BTreeMap<String, Vec<String>>> {
    let src = workspace().join("dynsym-core/src");
    let mut files = Vec::new();
    sources(&src, &mut files);
    files.sort();
    let module_of = |p: &Path| -> Option<String> {
        let rel = p.strip_prefix(&src).unwrap();
        let first = rel
            .components()
            .next()?
            .as_os_str()
            .to_string_lossy()
            .into_owned();
        let name = first.trim_end_matches(".rs").to_owned();
        (name != "lib").then_some(name)
    };
    let modules: BTreeSet<String> = files.iter().filter_map(|p| module_of(p)).collect();
    let mut edges: BTreeMap<String, BTreeMap<String, Vec<String>>> = BTreeMap::new();
    for file in &files {
        let Some(module) = module_of(file) else {
            continue;
        };
        let entry = edges.entry(module.clone()).or_default();
        let text = std::fs::read_to_string(file).unwrap();
        for (i, line) in text.lines().enumerate() {
            let code = line.split("//").next().unwrap_or("");
            let mut rest = code;
            while let Some(at) = rest.find("crate::") {
                rest = &rest[at + "crate::".len()..];
                let name: String = rest
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                if name != module && modules.contains(&name) {
                    let rel = file.strip_prefix(workspace().join("dynsym-core")).unwrap();
                    entry
                        .entry(name)
                        .or_default()
                        .push(format!("{}:{}", rel.display(), i + 1));
                }
            }
        }
    }
    edges
}

#[test]
fn module_edges_are_the_ones_architecture_md_allows() {
    let allowed = allowed();
    let used = used();
    let mut wrong = Vec::new();
    for (module, uses) in &used {
        let Some(may) = allowed.get(module) else {
            wrong.push(format!(
                "`{module}` has no row in ARCHITECTURE.md's module-edges table"
            ));
            continue;
        };
        for (target, places) in uses {
            for place in places {
                let file = place.trim_start_matches("src/").split(':').next().unwrap();
                match may.get(target) {
                    Some(None) => {}
                    Some(Some(only)) if only == file => {}
                    Some(Some(only)) => wrong.push(format!(
                        "{place}: `{module}` uses `{target}`, which only `{only}` may"
                    )),
                    None => wrong.push(format!(
                        "{place}: `{module}` uses `{target}`, which its row does not allow"
                    )),
                }
            }
        }
    }
    for module in allowed.keys() {
        if !used.contains_key(module) {
            wrong.push(format!(
                "the table's `{module}` is no module of dynsym-core"
            ));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn the_allowed_module_edges_have_no_cycle() {
    let allowed = allowed();
    // Depth-first, three colours: a grey module reached again closes a cycle.
    fn visit(
        m: &str,
        allowed: &Allowed,
        state: &mut BTreeMap<String, u8>,
        path: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        match state.get(m) {
            Some(2) => return None,
            Some(1) => {
                let at = path.iter().position(|p| p == m).unwrap();
                let mut cycle = path[at..].to_vec();
                cycle.push(m.to_owned());
                return Some(cycle);
            }
            _ => {}
        }
        state.insert(m.to_owned(), 1);
        path.push(m.to_owned());
        for next in allowed.get(m).into_iter().flat_map(|row| row.keys()) {
            if let Some(c) = visit(next, allowed, state, path) {
                return Some(c);
            }
        }
        path.pop();
        state.insert(m.to_owned(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for m in allowed.keys() {
        if let Some(cycle) = visit(m, &allowed, &mut state, &mut Vec::new()) {
            panic!("the module-edges table has a cycle: {}", cycle.join(" → "));
        }
    }
}

/// `pub` items of `dynsym-core` that no other crate names, each with why it is `pub`: the type
/// of a public field or of a public function's argument or result, which the lint
/// `private_interfaces` asks to be as visible as that field or function.
const PUB_FOR_AN_INTERFACE: &[(&str, &str)] = &[
    (
        "Outlier",
        "`identification::Estimate::outlier`, `IdentifyError::Outlier`",
    ),
    ("Axis", "`kinematics::rotation`'s argument"),
    ("Elem", "`kinematics::compose`'s argument"),
    ("JointParts", "`kinematics::Lowered::joints`"),
    ("Term", "`latex::group::Sum`'s terms"),
    ("Sum", "`latex::Equations`' entries"),
    ("Entry", "`latex::Equations::mass_matrix`"),
    ("ChristoffelGroup", "`latex::Equations::christoffel`"),
    ("Kind", "`latex::names::kind`'s result"),
    ("Parameter", "`robot::Robot::parameters`"),
    ("JointDynamics", "`robot::Joint::dynamics`"),
    ("DhParams", "`robot::JointFrame::Dh`"),
    ("Inertia", "`robot::Link::inertia`"),
    ("Stats", "`expr::Pool::stats`' result"),
    ("LinComb", "`expr::Pool::accumulate`, `finish`"),
    ("Operand", "`codegen::Program`'s statements"),
    ("Var", "`codegen::Program`'s statements"),
    ("Rhs", "`codegen::Program`'s statements"),
    ("Stmt", "`codegen::Program::stmts`"),
    ("ModelCounts", "`codegen::model_counts`' result"),
    ("Hoisted", "`codegen::Functions::prepare`'s result"),
    (
        "ParamValues",
        "the symbolic module's emitted struct, named in `codegen::rust`",
    ),
    ("UnknownFunction", "`codegen::select`'s error"),
    ("JointTermsDoc", "`codegen::Spec::joint_terms_doc`"),
    ("Dim", "`codegen::Shape`'s dimensions"),
    ("Function", "`codegen::Functions::functions`"),
    ("UnknownFrame", "`codegen::Frame::named`'s error"),
];

/// The core is the implementation crate of the CLI, the derive and the tests: an item is `pub`
/// only where one of them names it (else `pub(crate)`), so that `unreachable_pub` and dead-code
/// warnings see what is really used. Names are matched as words anywhere in the other crates'
/// sources (a conservative test: a name that also means something else there passes).
#[test]
fn every_pub_item_of_the_core_is_named_by_another_crate() {
    let root = workspace();
    let mut outside = Vec::new();
    for dir in [
        "dynsym-cli",
        "dynsym-macro",
        "dynsym",
        "tests",
        "dynsym-core/examples",
        "dynsym-core/benches",
    ] {
        let dir = root.join(dir);
        if dir.is_dir() {
            sources(&dir, &mut outside);
        }
    }
    let mut words = BTreeSet::new();
    for file in &outside {
        // This file names the listed items itself.
        if file.components().any(|c| c.as_os_str() == "target") || file.ends_with(file!()) {
            continue;
        }
        let text = std::fs::read_to_string(file).unwrap();
        for w in text.split(|c: char| !(c.is_alphanumeric() || c == '_')) {
            words.insert(w.to_owned());
        }
    }
    let mut core = Vec::new();
    sources(&root.join("dynsym-core/src"), &mut core);
    core.sort();
    let kinds = ["fn", "struct", "enum", "const", "static", "type", "trait"];
    let mut unnamed = Vec::new();
    let mut count = 0;
    for file in &core {
        let text = std::fs::read_to_string(file).unwrap();
        for (i, line) in text.lines().enumerate() {
            let Some(rest) = line.trim_start().strip_prefix("pub ") else {
                continue;
            };
            let rest = rest
                .strip_prefix("const fn ")
                .or_else(|| rest.strip_prefix("unsafe fn "))
                .map_or(rest, |r| r);
            let mut parts = rest.splitn(2, ' ');
            let (kind, tail) = (parts.next().unwrap(), parts.next().unwrap_or(""));
            let kind_ok = kinds.contains(&kind) || rest.len() < line.trim_start().len() - 4;
            if !kind_ok {
                continue;
            }
            let tail = if kinds.contains(&kind) { tail } else { rest };
            let name: String = tail
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            if name.is_empty() {
                continue;
            }
            count += 1;
            if !words.contains(&name) && !PUB_FOR_AN_INTERFACE.iter().any(|(n, _)| *n == name) {
                let at = file.strip_prefix(&root).unwrap().display();
                unnamed.push(format!("{at}:{} `{name}`", i + 1));
            }
        }
    }
    println!("{count} pub items in dynsym-core");
    assert!(count > 100, "the scan found {count} items");
    assert!(
        unnamed.is_empty(),
        "pub items of dynsym-core that no other crate names (make them pub(crate), or list the \
         interface that needs them in PUB_FOR_AN_INTERFACE):\n{}",
        unnamed.join("\n")
    );
    // The list names no item that is gone or no longer needs it.
    for (name, why) in PUB_FOR_AN_INTERFACE {
        assert!(
            !words.contains(*name),
            "`{name}` ({why}) is named outside the core now: remove it from the list"
        );
    }
}
