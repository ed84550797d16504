//! The layout rules of ARCHITECTURE.md, checked on the sources: no function
//! over 80 lines and no module cycles (through `crate::` paths) in `src/` and
//! `stages/*/src`, tests left out.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

use petgraph::algo::tarjan_scc;
use petgraph::graph::{DiGraph, NodeIndex};

/// The longest function allowed, from `fn` to its closing brace.
const MAX_FN_LINES: usize = 80;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The source folder of every crate (`src/`, `cache/src`, `stages/*/src`)
/// with its Rust files.
fn crate_srcs() -> Vec<(PathBuf, Vec<PathBuf>)> {
    let mut dirs = vec![root().join("src"), root().join("cache/src")];
    let mut stages: Vec<_> = fs::read_dir(root().join("stages"))
        .unwrap()
        .map(|e| e.unwrap().path().join("src"))
        .filter(|p| p.is_dir())
        .collect();
    stages.sort();
    dirs.extend(stages);
    dirs.into_iter()
        .map(|d| {
            let mut files = Vec::new();
            rust_files(&d, &mut files);
            (d, files)
        })
        .collect()
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

fn peek(c: &[char], i: usize) -> char {
    c.get(i).copied().unwrap_or('\0')
}

/// The text with comments, strings and char literals blanked to spaces, so
/// that braces and keywords in them do not count; lines are kept.
fn code_only(src: &str) -> String {
    let c: Vec<char> = src.chars().collect();
    let mut out = String::with_capacity(src.len());
    let mut i = 0;
    let blank = |ch: char| if ch == '\n' { '\n' } else { ' ' };
    while i < c.len() {
        if c[i] == '/' && peek(&c, i + 1) == '/' {
            while i < c.len() && c[i] != '\n' {
                out.push(' ');
                i += 1;
            }
        } else if c[i] == '/' && peek(&c, i + 1) == '*' {
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && peek(&c, i + 1) == '*' {
                    depth += 1;
                    out.push_str("  ");
                    i += 2;
                } else if c[i] == '*' && peek(&c, i + 1) == '/' {
                    depth -= 1;
                    out.push_str("  ");
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    out.push(blank(c[i]));
                    i += 1;
                }
            }
        } else if c[i] == 'r'
            && (peek(&c, i + 1) == '"' || (peek(&c, i + 1) == '#' && matches!(peek(&c, i + 2), '"' | '#')))
            && (i == 0 || !c[i - 1].is_alphanumeric() && c[i - 1] != '_')
        {
            let mut hashes = 0;
            let mut j = i + 1;
            while c[j] == '#' {
                hashes += 1;
                j += 1;
            }
            j += 1;
            loop {
                if c[j] == '"' && (0..hashes).all(|h| c.get(j + 1 + h) == Some(&'#')) {
                    j += 1 + hashes;
                    break;
                }
                j += 1;
            }
            out.extend(c[i..j].iter().map(|&ch| blank(ch)));
            i = j;
        } else if c[i] == '"' {
            let mut j = i + 1;
            while c[j] != '"' {
                j += if c[j] == '\\' { 2 } else { 1 };
            }
            out.extend(c[i..=j].iter().map(|&ch| blank(ch)));
            i = j + 1;
        } else if c[i] == '\'' && (peek(&c, i + 1) == '\\' || peek(&c, i + 2) == '\'') {
            let mut j = i + 1;
            while c[j] != '\'' {
                j += if c[j] == '\\' { 2 } else { 1 };
            }
            out.extend(c[i..=j].iter().map(|&ch| blank(ch)));
            i = j + 1;
        } else {
            out.push(c[i]);
            i += 1;
        }
    }
    out
}

/// The code with `#[cfg(test)]` items (the test modules) blanked.
fn without_tests(code: &str) -> String {
    let mut out = code.to_string();
    while let Some(at) = out.find("#[cfg(test)]") {
        let bytes = out.as_bytes();
        let mut j = at;
        let mut depth = 0usize;
        let mut opened = false;
        while j < bytes.len() {
            match bytes[j] {
                b'{' => {
                    depth += 1;
                    opened = true;
                }
                b'}' => depth -= 1,
                b';' if !opened => break,
                _ => {}
            }
            j += 1;
            if opened && depth == 0 {
                break;
            }
        }
        let blanked: String = out[at..j].chars().map(|ch| if ch == '\n' { '\n' } else { ' ' }).collect();
        out.replace_range(at..j, &blanked);
    }
    out
}

/// Whether `line` starts a function item (`fn name`), after any qualifiers.
fn fn_name(line: &str) -> Option<&str> {
    let mut words = line.split_whitespace().peekable();
    while let Some(w) = words.next() {
        let w = w.trim_start_matches("pub(crate)").trim_start_matches("pub(super)");
        match w {
            "pub" | "const" | "async" | "unsafe" | "extern" | "" => continue,
            "fn" => return words.next().map(|n| n.split(['(', '<']).next().unwrap_or(n)),
            _ => return None,
        }
    }
    None
}

/// Every function longer than [`MAX_FN_LINES`]: (file:line, name, lines).
fn long_functions(path: &Path, src: &str) -> Vec<(String, usize)> {
    let code = without_tests(&code_only(src));
    let lines: Vec<&str> = code.lines().collect();
    let mut long = Vec::new();
    for (start, line) in lines.iter().enumerate() {
        let Some(name) = fn_name(line) else { continue };
        let mut depth = 0usize;
        // Brackets of the signature: a `;` in `[u8; 4]` does not end it.
        let mut nest = 0i32;
        let mut opened = false;
        'scan: for (k, l) in lines[start..].iter().enumerate() {
            for ch in l.chars() {
                match ch {
                    '{' => {
                        depth += 1;
                        opened = true;
                    }
                    '}' => depth -= 1,
                    '(' | '[' if !opened => nest += 1,
                    ')' | ']' if !opened => nest -= 1,
                    ';' if !opened && nest == 0 => break 'scan,
                    _ => {}
                }
                if opened && depth == 0 {
                    if k + 1 > MAX_FN_LINES {
                        long.push((format!("{}:{} {name}", path.display(), start + 1), k + 1));
                    }
                    break 'scan;
                }
            }
        }
    }
    long
}

#[test]
fn no_function_is_over_80_lines() {
    let mut long = Vec::new();
    for (_, files) in crate_srcs() {
        for f in files {
            let src = fs::read_to_string(&f).unwrap();
            let rel = f.strip_prefix(root()).unwrap().to_path_buf();
            long.extend(long_functions(&rel, &src));
        }
    }
    let list: Vec<String> = long.iter().map(|(at, n)| format!("{n:4} lines  {at}")).collect();
    assert!(list.is_empty(), "functions over {MAX_FN_LINES} lines:\n{}", list.join("\n"));
}

/// The top-level modules a file's code names through `crate::` paths.
fn crate_refs(code: &str) -> Vec<String> {
    let mut refs = Vec::new();
    let mut rest = code;
    while let Some(at) = rest.find("crate::") {
        let before = rest[..at].chars().next_back();
        rest = &rest[at + "crate::".len()..];
        if before.is_some_and(|b| b.is_alphanumeric() || b == '_') {
            continue;
        }
        let tail = rest.trim_start();
        if let Some(group) = tail.strip_prefix('{') {
            let mut depth = 1;
            let mut word = String::new();
            let mut at_start = true;
            for ch in group.chars() {
                match ch {
                    '{' => depth += 1,
                    '}' => depth -= 1,
                    _ => {}
                }
                if depth == 0 {
                    break;
                }
                if depth == 1 && at_start && (ch.is_alphanumeric() || ch == '_') {
                    word.push(ch);
                } else if !word.is_empty() {
                    refs.push(std::mem::take(&mut word));
                    at_start = false;
                }
                if depth == 1 && ch == ',' {
                    at_start = true;
                }
            }
        } else {
            let name: String = tail.chars().take_while(|c| c.is_alphanumeric() || *c == '_').collect();
            refs.push(name);
        }
    }
    refs
}

/// The crate's top-level module of a file under its `src/` (`None` for the root).
fn module_of(src: &Path, file: &Path) -> Option<String> {
    let rel = file.strip_prefix(src).unwrap();
    let first = rel.components().next()?.as_os_str().to_str()?.to_string();
    let name = first.trim_end_matches(".rs").to_string();
    (!matches!(name.as_str(), "lib" | "main")).then_some(name)
}

#[test]
fn no_module_imports_one_that_imports_it() {
    let mut cycles = Vec::new();
    for (dir, files) in crate_srcs() {
        let mut names: BTreeMap<String, usize> = BTreeMap::new();
        for f in &files {
            if let Some(m) = module_of(&dir, f) {
                let n = names.len();
                names.entry(m).or_insert(n);
            }
        }
        let mut graph = DiGraph::<(), ()>::new();
        let nodes: Vec<NodeIndex> = (0..names.len()).map(|_| graph.add_node(())).collect();
        for f in &files {
            let Some(m) = module_of(&dir, f) else { continue };
            let code = without_tests(&code_only(&fs::read_to_string(f).unwrap()));
            for r in crate_refs(&code) {
                if let Some(&to) = names.get(&r) {
                    if r != m {
                        graph.update_edge(nodes[names[&m]], nodes[to], ());
                    }
                }
            }
        }
        let by_id: BTreeMap<usize, &String> = names.iter().map(|(k, v)| (*v, k)).collect();
        for scc in tarjan_scc(&graph) {
            if scc.len() > 1 {
                let mut ms: Vec<&str> = scc.iter().map(|i| by_id[&i.index()].as_str()).collect();
                ms.sort();
                let rel = dir.strip_prefix(root()).unwrap().display().to_string();
                cycles.push(format!("{rel}: {}", ms.join(" <-> ")));
            }
        }
    }
    cycles.sort();
    assert!(cycles.is_empty(), "modules that import each other:\n{}", cycles.join("\n"));
}

#[test]
fn the_checks_see_long_functions_cycles_and_skip_strings_and_tests() {
    let body = "    let x = 1;\n".repeat(MAX_FN_LINES);
    let src = format!(
        "/// fn not_this() {{\nfn long() {{\n{body}}}\nfn short() {{ let s = \"}}\"; let c = '}}'; }}\n\
         fn sig(a: [u8; 4]) -> [u8; 4] {{\n{body}}}\n\
         #[cfg(test)]\nmod tests {{\n    fn also_long() {{\n{body}    }}\n}}\n"
    );
    let long = long_functions(Path::new("x.rs"), &src);
    let sig = 5 + MAX_FN_LINES;
    assert_eq!(
        long,
        vec![("x.rs:2 long".to_string(), MAX_FN_LINES + 2), (format!("x.rs:{sig} sig"), MAX_FN_LINES + 2)]
    );
    let refs = crate_refs("use crate::{a::B, c, d::{e, f}};\nlet _ = crate::g::h();\nmycrate::z");
    assert_eq!(refs, vec!["a", "c", "d", "g"]);
}
