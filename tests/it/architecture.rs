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
