//! The source tree's shape as ARCHITECTURE.md promises it: no two modules that import each other (no circle in the import graph, tests aside), and small modules (none over 700 lines).

#![allow(clippy::expect_used, clippy::unwrap_used)] // a panic is how a test reports failure

mod common;

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Every `.rs` file under `dir`, with its module path (`experiment::config::schema`).
fn modules(dir: &Path, prefix: &[String], out: &mut BTreeMap<String, String>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .expect("src")
        .map(|e| e.expect("entry").path())
        .collect();
    entries.sort();
    for path in entries {
        let name = path.file_stem().unwrap().to_string_lossy().into_owned();
        if path.is_dir() {
            let mut p = prefix.to_vec();
            p.push(name);
            modules(&path, &p, out);
        } else if path.extension().is_some_and(|x| x == "rs") {
            if prefix.is_empty() && name == "main" {
                continue; // the binary is a crate of its own, over the library's public API
            }
            let mut p = prefix.to_vec();
            if !matches!(name.as_str(), "mod" | "lib") {
                p.push(name);
            }
            let module = if p.is_empty() {
                "crate".to_owned()
            } else {
                p.join("::")
            };
            out.insert(module, std::fs::read_to_string(&path).expect("source"));
        }
    }
}

/// The source without its test module and its comments.
fn code(source: &str) -> String {
    let source = source
        .split("#[cfg(test)]\nmod tests")
        .next()
        .unwrap_or_default();
    source
        .lines()
        .map(|l| l.find("//").map_or(l, |i| &l[..i]))
        .collect::<Vec<_>>()
        .join("\n")
}

fn is_ident(c: char) -> bool {
    c.is_ascii_alphanumeric() || c == '_'
}

/// Every path that `chars[i..]` names after a `base` prefix: `a::b::C` or a use group
/// `{a, b::{c, d}}`, each as the full list of segments.
fn paths(chars: &[char], mut i: usize, base: Vec<String>, out: &mut Vec<Vec<String>>) -> usize {
    let mut segments = base;
    loop {
        while i < chars.len() && chars[i].is_whitespace() {
            i += 1;
        }
        if i < chars.len() && chars[i] == '{' {
            i += 1;
            loop {
                i = paths(chars, i, segments.clone(), out);
                while i < chars.len() && (chars[i].is_whitespace() || chars[i] == ',') {
                    i += 1;
                }
                if i >= chars.len() || chars[i] == '}' {
                    return i + 1;
                }
            }
        }
        let start = i;
        while i < chars.len() && is_ident(chars[i]) {
            i += 1;
        }
        if i == start {
            out.push(segments);
            return i;
        }
        segments.push(chars[start..i].iter().collect());
        if chars.get(i) == Some(&':') && chars.get(i + 1) == Some(&':') {
            i += 2;
        } else {
            out.push(segments);
            return i;
        }
    }
}

/// The modules `module`'s code refers to through `crate::`, `super::` and `self::` paths.
fn imports(module: &str, source: &str, all: &BTreeSet<String>) -> BTreeSet<String> {
    let own: Vec<String> = if module == "crate" {
        Vec::new()
    } else {
        module.split("::").map(str::to_owned).collect()
    };
    let chars: Vec<char> = code(source).chars().collect();
    let mut found = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let rest: String = chars[i..chars.len().min(i + 7)].iter().collect();
        let before_ok = i == 0 || !is_ident(chars[i - 1]);
        let prefix = ["crate::", "super::", "self::"]
            .into_iter()
            .find(|p| before_ok && rest.starts_with(p));
        let Some(p) = prefix else {
            i += 1;
            continue;
        };
        let base = match p {
            "crate::" => Vec::new(),
            "super::" => own[..own.len().saturating_sub(1)].to_vec(),
            _ => own.clone(),
        };
        i = paths(&chars, i + p.len(), base, &mut found);
    }
    found
        .into_iter()
        .filter_map(|segments| {
            (1..=segments.len())
                .rev()
                .map(|k| segments[..k].join("::"))
                .find(|m| all.contains(m))
        })
        .filter(|m| m != module)
        .collect()
}

/// The strongly connected components of more than one module (Tarjan's algorithm).
fn circles(graph: &BTreeMap<String, BTreeSet<String>>) -> Vec<Vec<String>> {
    struct State<'a> {
        graph: &'a BTreeMap<String, BTreeSet<String>>,
        index: BTreeMap<&'a str, usize>,
        low: BTreeMap<&'a str, usize>,
        stack: Vec<&'a str>,
        on_stack: BTreeSet<&'a str>,
        out: Vec<Vec<String>>,
    }
    fn visit<'a>(s: &mut State<'a>, v: &'a str) {
        let n = s.index.len();
        s.index.insert(v, n);
        s.low.insert(v, n);
        s.stack.push(v);
        s.on_stack.insert(v);
        for w in &s.graph[v] {
            let w = w.as_str();
            if !s.index.contains_key(w) {
                visit(s, w);
                let low = s.low[v].min(s.low[w]);
                s.low.insert(v, low);
            } else if s.on_stack.contains(w) {
                let low = s.low[v].min(s.index[w]);
                s.low.insert(v, low);
            }
        }
        if s.low[v] == s.index[v] {
            let mut component = Vec::new();
            while let Some(w) = s.stack.pop() {
                s.on_stack.remove(w);
                component.push(w.to_owned());
                if w == v {
                    break;
                }
            }
            if component.len() > 1 {
                component.sort();
                s.out.push(component);
            }
        }
    }
    let mut s = State {
        graph,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        out: Vec::new(),
    };
    for v in graph.keys() {
        if !s.index.contains_key(v.as_str()) {
            visit(&mut s, v);
        }
    }
    s.out
}

/// The most lines a module under `src` may hold (ARCHITECTURE.md: small modules).
const MAX_FILE_LINES: usize = 700;

fn source_modules() -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    modules(&common::repo("src"), &[], &mut out);
    out
}

#[test]
fn no_two_modules_import_each_other() {
    let sources = source_modules();
    let all: BTreeSet<String> = sources.keys().cloned().collect();
    let graph: BTreeMap<String, BTreeSet<String>> = sources
        .iter()
        .map(|(m, s)| (m.clone(), imports(m, s, &all)))
        .collect();
    let found = circles(&graph);
    let described: Vec<String> = found
        .iter()
        .map(|c| {
            c.iter()
                .map(|m| {
                    let inside: Vec<&str> = graph[m]
                        .iter()
                        .filter(|t| c.contains(t))
                        .map(String::as_str)
                        .collect();
                    format!("{m} → {}", inside.join(", "))
                })
                .collect::<Vec<_>>()
                .join("; ")
        })
        .collect();
    assert!(described.is_empty(), "circles: {described:#?}");
}

#[test]
fn the_import_scanner_sees_use_groups_and_paths() {
    let all: BTreeSet<String> = ["a", "a::b", "a::c", "d"]
        .into_iter()
        .map(str::to_owned)
        .collect();
    let found = imports(
        "a::b",
        "use super::c::{X, y::Z};\nuse crate::d;\n// crate::e\nfn f() { crate::a::c::g(); }\n#[cfg(test)]\nmod tests { use crate::d; }",
        &all,
    );
    assert_eq!(
        found,
        ["a::c", "d"].into_iter().map(str::to_owned).collect()
    );
    let graph: BTreeMap<String, BTreeSet<String>> =
        [("a", vec!["b"]), ("b", vec!["a"]), ("c", vec!["a"])]
            .into_iter()
            .map(|(k, v)| (k.to_owned(), v.into_iter().map(str::to_owned).collect()))
            .collect();
    assert_eq!(circles(&graph), vec![vec!["a".to_owned(), "b".to_owned()]]);
}

#[test]
fn no_source_file_is_over_700_lines() {
    let mut long = Vec::new();
    for (module, source) in source_modules() {
        let lines = source.lines().count();
        if lines > MAX_FILE_LINES {
            long.push(format!("{module}: {lines} lines"));
        }
    }
    assert!(long.is_empty(), "over {MAX_FILE_LINES} lines: {long:?}");
}
