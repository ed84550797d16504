//! Every dependency must be usable in an MIT OR Apache-2.0 project: no GPL.

use std::process::Command;

const ALLOWED: &[&str] = &[
    "MIT",
    "Apache-2.0",
    "BSD-2-Clause",
    "BSD-3-Clause",
    "ISC",
    "Zlib",
    "CC0-1.0",
    "Unicode-3.0",
    "Unicode-DFS-2016",
    "MPL-2.0",
    "BSL-1.0",
    "Unlicense",
    "0BSD",
    "LLVM-exception",
    "MIT-0",
    "CDLA-Permissive-2.0",
];

/// Whether an SPDX expression (with the old `/` separator too) allows use here.
fn allowed(expr: &str) -> bool {
    let expr = expr.replace('/', " OR ").replace(['(', ')'], " ");
    expr.split(" OR ").any(|alt| {
        alt.split(" AND ")
            .flat_map(|p| p.split(" WITH "))
            .map(str::trim)
            .filter(|p| !p.is_empty())
            .all(|p| ALLOWED.contains(&p))
    })
}

#[test]
fn expressions() {
    assert!(allowed("MIT OR Apache-2.0"));
    assert!(allowed("(MIT OR Apache-2.0) AND Unicode-3.0"));
    assert!(allowed("Apache-2.0 WITH LLVM-exception"));
    assert!(allowed("MIT/Apache-2.0"));
    assert!(!allowed("GPL-3.0-or-later"));
    assert!(!allowed("MIT AND GPL-2.0"));
    assert!(allowed("GPL-2.0 OR MIT"));
}

#[test]
fn every_dependency_has_a_permissive_licence() {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args(["metadata", "--format-version", "1", "--all-features"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run cargo metadata");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let mut bad = Vec::new();
    let packages = meta["packages"].as_array().unwrap();
    for p in packages {
        let name = p["name"].as_str().unwrap_or("?");
        match p["license"].as_str() {
            Some(l) if allowed(l) => {}
            other => bad.push(format!("{name} {}: {other:?}", p["version"])),
        }
    }
    assert!(packages.len() > 50, "cargo metadata listed only {} packages", packages.len());
    assert!(bad.is_empty(), "dependencies with a licence we cannot ship:\n{}", bad.join("\n"));
}
