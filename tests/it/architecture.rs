//! Tidy tests: ARCHITECTURE.md names every crate, and the dependency invariants it states hold.

use std::path::Path;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn crate_dirs() -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(root().join("crates"))
        .expect("crates/ is readable")
        .filter_map(|e| e.ok())
        .filter(|e| e.path().join("Cargo.toml").is_file())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// The `[dependencies]` section of a crate's manifest: the names of our own crates it uses.
fn normal_dependencies(krate: &str) -> Vec<String> {
    let text = std::fs::read_to_string(root().join("crates").join(krate).join("Cargo.toml"))
        .expect("manifest is readable");
    let mut in_deps = false;
    let mut deps = Vec::new();
    for line in text.lines() {
        let line = line.trim();
        if line.starts_with('[') {
            in_deps = line == "[dependencies]";
            continue;
        }
        if in_deps {
            if let Some((name, _)) = line.split_once(['=', '.']) {
                let name = name.trim();
                if !name.is_empty() && !name.starts_with('#') {
                    deps.push(name.to_string());
                }
            }
        }
    }
    deps
}

#[test]
fn architecture_md_names_every_crate() {
    let text =
        std::fs::read_to_string(root().join("ARCHITECTURE.md")).expect("ARCHITECTURE.md exists");
    for name in crate_dirs() {
        assert!(
            text.contains(&format!("`crates/{name}`")),
            "ARCHITECTURE.md has no heading for crates/{name}"
        );
    }
}

#[test]
fn reference_solver_never_depends_on_rapier() {
    for krate in [
        "multibody",
        "astronaut",
        "reference-engine",
        "inverse-dynamics",
    ] {
        let deps = normal_dependencies(krate);
        for banned in ["rapier3d-f64", "rapier3d", "parry3d-f64", "rapier-engine"] {
            assert!(
                !deps.iter().any(|d| d == banned),
                "{krate} depends on {banned}"
            );
        }
    }
}

#[test]
fn multibody_is_generic() {
    // The solver knows no scenario: the astronaut crate builds the STS-49 tree on top of it.
    let ours = crate_dirs();
    let deps = normal_dependencies("multibody");
    for d in deps {
        assert!(!ours.contains(&d), "multibody depends on our crate {d}");
    }
}

#[test]
fn rapier_engine_never_depends_on_reference_solver() {
    let deps = normal_dependencies("rapier-engine");
    for banned in ["multibody", "reference-engine"] {
        assert!(
            !deps.iter().any(|d| d == banned),
            "rapier-engine depends on {banned}"
        );
    }
}

#[test]
fn geodetic_depends_on_nothing_of_ours() {
    let ours = crate_dirs();
    let deps = normal_dependencies("geodetic");
    for d in deps {
        assert!(!ours.contains(&d), "geodetic depends on our crate {d}");
    }
}

#[test]
fn dependency_parser_sees_real_dependencies() {
    // Guards the tidy tests above against a parser that finds nothing (and so can never fail).
    let deps = normal_dependencies("rapier-engine");
    assert!(
        deps.iter().any(|d| d == "rapier3d-f64"),
        "parser missed rapier3d-f64: {deps:?}"
    );
    assert!(
        deps.iter().any(|d| d == "scenario"),
        "parser missed scenario: {deps:?}"
    );
}

#[test]
fn studies_never_depends_on_an_engine() {
    let deps = normal_dependencies("studies");
    for banned in [
        "reference-engine",
        "rapier-engine",
        "engines",
        "multibody",
        "rapier3d-f64",
    ] {
        assert!(
            !deps.iter().any(|d| d == banned),
            "studies depends on {banned}: a case runner wires engines in"
        );
    }
}

#[test]
fn engines_is_the_one_library_depending_on_both_engines() {
    // The binary also names both (for `compare`'s rapier options and the export command); every
    // library besides `engines` sees at most one.
    for krate in crate_dirs().into_iter().filter(|k| k != "sandbox") {
        let deps = normal_dependencies(&krate);
        let both = deps.iter().any(|d| d == "reference-engine")
            && deps.iter().any(|d| d == "rapier-engine");
        assert_eq!(
            both,
            krate == "engines",
            "{krate}: only crates/engines may depend on both engines among the libraries (deps {deps:?})"
        );
    }
}

/// The top-level modules of a crate (`src/<name>.rs` or `src/<name>/mod.rs`), each with the text of
/// every file that belongs to it.
fn top_level_modules(krate: &str) -> Vec<(String, String)> {
    fn collect(dir: &Path, text: &mut String) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for e in entries.filter_map(|e| e.ok()) {
            let p = e.path();
            if p.is_dir() {
                collect(&p, text);
            } else if p.extension().is_some_and(|x| x == "rs") {
                text.push_str(&std::fs::read_to_string(&p).expect("source is readable"));
            }
        }
    }
    let src = root().join("crates").join(krate).join("src");
    let mut mods = Vec::new();
    for e in std::fs::read_dir(&src).expect("src/ is readable") {
        let p = e.expect("a directory entry").path();
        let Some(stem) = p.file_stem().map(|s| s.to_string_lossy().into_owned()) else {
            continue;
        };
        if p.is_file() && p.extension().is_some_and(|x| x == "rs") {
            if stem == "lib" || stem == "main" {
                continue;
            }
            let mut text = std::fs::read_to_string(&p).expect("source is readable");
            collect(&src.join(&stem), &mut text);
            mods.push((stem, text));
        } else if p.is_dir() && p.join("mod.rs").is_file() {
            let mut text = String::new();
            collect(&p, &mut text);
            mods.push((stem, text));
        }
    }
    mods.sort();
    mods
}

/// Which sibling modules each top-level module names as `crate::<module>` (also inside
/// `use crate::{a, b::c}`) outside comments.
fn module_edges(mods: &[(String, String)]) -> Vec<(String, Vec<String>)> {
    mods.iter()
        .map(|(name, text)| {
            let code: String = text
                .lines()
                .map(|l| l.split("//").next().unwrap_or(""))
                .collect::<Vec<_>>()
                .join("\n");
            let mut to: Vec<String> = Vec::new();
            let mut add = |target: &str| {
                if target != name
                    && mods.iter().any(|(m, _)| m == target)
                    && !to.iter().any(|t| t == target)
                {
                    to.push(target.to_string());
                }
            };
            for (i, _) in code.match_indices("crate::") {
                let rest = &code[i + "crate::".len()..];
                if let Some(group) = rest.strip_prefix('{') {
                    // The first path segment of every item at depth 0 of the braces.
                    let mut depth = 0;
                    let mut item = String::new();
                    for c in group.chars() {
                        match c {
                            '{' => depth += 1,
                            '}' if depth == 0 => break,
                            '}' => depth -= 1,
                            ',' if depth == 0 => {
                                add(item.trim().split("::").next().unwrap_or(""));
                                item.clear();
                            }
                            _ if depth == 0 => item.push(c),
                            _ => {}
                        }
                    }
                    add(item.trim().split("::").next().unwrap_or(""));
                    continue;
                }
                let end = rest
                    .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
                    .unwrap_or(rest.len());
                add(&rest[..end]);
            }
            to.sort();
            (name.clone(), to)
        })
        .collect()
}

/// A cycle among the modules, as the list of modules along it, if there is one.
fn find_cycle(edges: &[(String, Vec<String>)]) -> Option<Vec<String>> {
    fn visit(
        node: &str,
        edges: &[(String, Vec<String>)],
        state: &mut Vec<(String, u8)>,
        path: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        let idx = state.iter().position(|(n, _)| n == node)?;
        match state[idx].1 {
            2 => return None,
            1 => {
                let start = path.iter().position(|p| p == node).unwrap_or(0);
                let mut cycle = path[start..].to_vec();
                cycle.push(node.to_string());
                return Some(cycle);
            }
            _ => {}
        }
        state[idx].1 = 1;
        path.push(node.to_string());
        let next = edges
            .iter()
            .find(|(n, _)| n == node)
            .map(|(_, to)| to.clone())
            .unwrap_or_default();
        for t in next {
            if let Some(c) = visit(&t, edges, state, path) {
                return Some(c);
            }
        }
        path.pop();
        state[idx].1 = 2;
        None
    }
    let mut state: Vec<(String, u8)> = edges.iter().map(|(n, _)| (n.clone(), 0)).collect();
    for (n, _) in edges {
        if let Some(c) = visit(n, edges, &mut state, &mut Vec::new()) {
            return Some(c);
        }
    }
    None
}

#[test]
fn no_module_cycles_inside_any_crate() {
    for krate in crate_dirs() {
        let edges = module_edges(&top_level_modules(&krate));
        if let Some(cycle) = find_cycle(&edges) {
            panic!("crates/{krate}/src: module cycle {}", cycle.join(" -> "));
        }
    }
}

#[test]
fn module_cycle_finder_sees_real_cycles() {
    // Guards the test above against a parser or a search that finds nothing.
    let mods = vec![
        (
            "a".to_string(),
            "use crate::b::X;\n// crate::c in a comment\n".to_string(),
        ),
        ("b".to_string(), "fn f() { crate::c::g() }\n".to_string()),
        (
            "c".to_string(),
            "use crate::{\n    a::{x, b},\n    d,\n};\n".to_string(),
        ),
        ("d".to_string(), String::new()),
    ];
    let edges = module_edges(&mods);
    assert_eq!(edges[0].1, ["b"]);
    assert_eq!(edges[2].1, ["a", "d"]);
    assert_eq!(
        find_cycle(&edges),
        Some(vec!["a".into(), "b".into(), "c".into(), "a".into()])
    );
    let acyclic = module_edges(&mods[1..]);
    assert_eq!(find_cycle(&acyclic), None);
    // The binary's modules, which depend on each other one way only, are really parsed.
    let sandbox = module_edges(&top_level_modules("sandbox"));
    let run = sandbox
        .iter()
        .find(|(n, _)| n == "run")
        .expect("sandbox has run.rs");
    assert!(run.1.iter().any(|t| t == "inputs"), "{run:?}");
}
