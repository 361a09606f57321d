//! The shape of `src/` (issue 27, item 11): no import cycle between top-level modules, so each
//! can be read, tested and changed from the bottom up.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Each top-level module (`src/<m>.rs` or `src/<m>/`) and the top-level modules its non-test code
/// names (`crate::<m>`, `use crate::{<m>, …}`; the binary's `wishbone::<m>`).
fn imports() -> BTreeMap<String, BTreeSet<String>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files: BTreeMap<String, Vec<std::path::PathBuf>> = BTreeMap::new();
    for e in std::fs::read_dir(&src).unwrap() {
        let p = e.unwrap().path();
        let name = p.file_stem().unwrap().to_string_lossy().into_owned();
        if p.is_dir() {
            let mut all = Vec::new();
            let mut stack = vec![p];
            while let Some(d) = stack.pop() {
                for e in std::fs::read_dir(d).unwrap() {
                    let q = e.unwrap().path();
                    if q.is_dir() {
                        stack.push(q);
                    } else if q.extension().is_some_and(|x| x == "rs") {
                        all.push(q);
                    }
                }
            }
            files.insert(name, all);
        } else if p.extension().is_some_and(|x| x == "rs") && name != "lib" && name != "main" {
            files.insert(name, vec![p]);
        }
    }
    let names: BTreeSet<String> = files.keys().cloned().collect();
    let ident = |s: &str| s.chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '_').collect::<String>();
    files
        .iter()
        .map(|(m, paths)| {
            let mut to = BTreeSet::new();
            for p in paths {
                let text = std::fs::read_to_string(p).unwrap();
                // Test modules may reach anywhere.
                let text = text.split("#[cfg(test)]\nmod tests").next().unwrap();
                for prefix in ["crate::", "wishbone::"] {
                    for (i, _) in text.match_indices(prefix) {
                        let rest = &text[i + prefix.len()..];
                        let mut named = vec![ident(rest)];
                        if let Some(group) = rest.strip_prefix('{') {
                            let group = &group[..group.find('}').unwrap_or(group.len())];
                            named.extend(group.split(',').map(|g| ident(g.trim())));
                        }
                        to.extend(named.into_iter().filter(|n| names.contains(n) && n != m));
                    }
                }
            }
            (m.clone(), to)
        })
        .collect()
}

#[test]
fn no_top_level_module_imports_one_that_imports_it_back() {
    let graph = imports();
    assert!(graph.len() > 10 && graph.values().map(BTreeSet::len).sum::<usize>() > 40, "the scan found the modules: {graph:?}");
    // A path from `to` back to `from` for every edge from → to is a cycle.
    let reaches = |start: &str, goal: &str| -> Option<Vec<String>> {
        let mut seen = BTreeSet::new();
        let mut stack = vec![vec![start.to_string()]];
        while let Some(path) = stack.pop() {
            let last = path.last().unwrap().clone();
            if last == goal {
                return Some(path);
            }
            if seen.insert(last.clone()) {
                for n in &graph[&last] {
                    let mut p = path.clone();
                    p.push(n.clone());
                    stack.push(p);
                }
            }
        }
        None
    };
    let cycles: Vec<String> = graph
        .iter()
        .flat_map(|(from, tos)| tos.iter().map(move |to| (from.clone(), to.clone())))
        .filter_map(|(from, to)| reaches(&to, &from).map(|back| format!("{from} -> {}", back.join(" -> "))))
        .collect();
    assert!(cycles.is_empty(), "import cycles between top-level modules:\n{}", cycles.join("\n"));
}
