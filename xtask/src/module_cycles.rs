//! The module-cycle check, a test of xtask's that `cargo xtask test` runs: within each crate, no two modules may use
//! each other, directly or through others. A cycle is where a type's parts were split across
//! files that each need the other; the fix is a leaf module for what both use.
//!
//! It reads source, not the compiler's view: a module's edges are the `crate::…` and
//! `super::…` paths in its code (comments and everything from the first `#[cfg(test)] mod`
//! on are left out), each resolved to the longest module path it names. Paths into the crate root (its
//! re-exports) are not edges, so a cycle through `lib.rs` goes unseen.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use anyhow::{Context, Result, bail};

use crate::tasks::root;

type Module = Vec<String>;

/// Fails with every cycle found in the workspace's crates, by crate and module.
pub fn check() -> Result<()> {
    let crates = root().join("crates");
    let mut cycles = Vec::new();
    let mut entries: Vec<_> = std::fs::read_dir(&crates)
        .with_context(|| format!("cannot read {}", crates.display()))?
        .collect::<Result<_, _>>()?;
    entries.sort_by_key(|e| e.file_name());
    for entry in entries {
        let src = entry.path().join("src");
        if src.is_dir() {
            for cycle in crate_cycles(&src)? {
                cycles.push(format!(
                    "{}: {}",
                    entry.file_name().to_string_lossy(),
                    cycle
                ));
            }
        }
    }
    if !cycles.is_empty() {
        bail!("modules that use each other:\n  {}", cycles.join("\n  "));
    }
    eprintln!("module cycles: none");
    Ok(())
}

/// The cycles among the modules under `src`, each as "a → b → a".
pub fn crate_cycles(src: &Path) -> Result<Vec<String>> {
    let modules = modules(src, src)?;
    let known: BTreeSet<&Module> = modules.keys().collect();
    let graph: BTreeMap<&Module, BTreeSet<Module>> = modules
        .iter()
        .map(|(module, text)| {
            let edges = references(module, text)
                .into_iter()
                .filter_map(|path| {
                    (1..=path.len())
                        .rev()
                        .map(|k| path[..k].to_vec())
                        .find(|p| known.contains(p))
                })
                .filter(|target| target != module)
                .collect();
            (module, edges)
        })
        .collect();
    Ok(strongly_connected(&graph)
        .into_iter()
        .map(|component| {
            let names: Vec<String> = component.iter().map(|m| m.join("::")).collect();
            format!("{} → {}", names.join(" → "), names[0])
        })
        .collect())
}

/// Every module file under `dir` with its code, keyed by its module path (`lib.rs` is `[]`).
fn modules(src: &Path, dir: &Path) -> Result<BTreeMap<Module, String>> {
    let mut out = BTreeMap::new();
    for entry in std::fs::read_dir(dir).with_context(|| format!("cannot read {}", dir.display()))? {
        let path = entry?.path();
        if path.is_dir() {
            out.extend(modules(src, &path)?);
            continue;
        }
        if path.extension().is_none_or(|e| e != "rs") {
            continue;
        }
        let relative = path
            .strip_prefix(src)
            .expect("under src")
            .with_extension("");
        let mut module: Module = relative
            .components()
            .map(|c| c.as_os_str().to_string_lossy().into_owned())
            .collect();
        if matches!(
            module.last().map(String::as_str),
            Some("lib" | "main" | "mod")
        ) {
            module.pop();
        }
        if module.iter().any(|m| m == "tests" || m.ends_with("_tests")) {
            continue;
        }
        let text = std::fs::read_to_string(&path)
            .with_context(|| format!("cannot read {}", path.display()))?;
        out.insert(module, code_of(&text));
    }
    Ok(out)
}

/// The text before the first `#[cfg(test)]` test module, without line comments. A
/// `#[cfg(test)]` on any other item (a test-only method) cuts nothing.
fn code_of(text: &str) -> String {
    let cut = text
        .match_indices("#[cfg(test)]")
        .map(|(at, attr)| at + attr.len())
        .find(|&end| text[end..].trim_start().starts_with("mod "))
        .map_or(text.len(), |end| end - "#[cfg(test)]".len());
    let code = &text[..cut];
    code.lines()
        .map(|line| line.split("//").next().unwrap_or_default())
        .collect::<Vec<_>>()
        .join("\n")
}

/// The module paths `text` names through `crate::` or `super::` (chains of them too),
/// relative to the crate root.
fn references(module: &[String], text: &str) -> Vec<Module> {
    let mut out = Vec::new();
    for prefix in ["crate::", "super::"] {
        for (at, _) in text.match_indices(prefix) {
            let before = &text[..at];
            let continues = before.ends_with("::");
            let inside_a_name = before
                .chars()
                .next_back()
                .is_some_and(|c| c.is_alphanumeric() || c == '_' || c == '$');
            if continues || inside_a_name {
                continue;
            }
            let mut rest = &text[at + prefix.len()..];
            let base = if prefix == "crate::" {
                Vec::new()
            } else {
                let mut ups = 1;
                while let Some(r) = rest.strip_prefix("super::") {
                    rest = r;
                    ups += 1;
                }
                module[..module.len().saturating_sub(ups)].to_vec()
            };
            for path in paths_in(rest) {
                let mut full = base.clone();
                full.extend(path.into_iter().filter(|p| p != "self"));
                out.push(full);
            }
        }
    }
    out
}

/// The paths at the start of `rest`: `a::b::C` is one, `{a::B, c}` (a use group) several.
fn paths_in(rest: &str) -> Vec<Module> {
    if let Some(group) = rest.strip_prefix('{') {
        let inner = &group[..group.find('}').unwrap_or(group.len())];
        return inner
            .split(',')
            .map(|item| split_path(item.trim()))
            .filter(|p| !p.is_empty())
            .collect();
    }
    vec![split_path(rest)]
}

fn split_path(text: &str) -> Module {
    let end = text
        .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
        .unwrap_or(text.len());
    text[..end]
        .split("::")
        .filter(|s| !s.is_empty())
        .map(str::to_owned)
        .collect()
}

/// Tarjan's strongly connected components with more than one module.
fn strongly_connected<'a>(graph: &BTreeMap<&'a Module, BTreeSet<Module>>) -> Vec<Vec<&'a Module>> {
    struct State<'a> {
        next: usize,
        index: BTreeMap<&'a Module, usize>,
        low: BTreeMap<&'a Module, usize>,
        stack: Vec<&'a Module>,
        components: Vec<Vec<&'a Module>>,
    }
    fn visit<'a>(v: &'a Module, graph: &BTreeMap<&'a Module, BTreeSet<Module>>, s: &mut State<'a>) {
        s.index.insert(v, s.next);
        s.low.insert(v, s.next);
        s.next += 1;
        s.stack.push(v);
        for w in &graph[v] {
            let (w, _) = graph.get_key_value(w).expect("edges name known modules");
            if !s.index.contains_key(w) {
                visit(w, graph, s);
                let low = s.low[v].min(s.low[w]);
                s.low.insert(v, low);
            } else if s.stack.contains(w) {
                let low = s.low[v].min(s.index[w]);
                s.low.insert(v, low);
            }
        }
        if s.low[v] == s.index[v] {
            let mut component = Vec::new();
            while let Some(w) = s.stack.pop() {
                component.push(w);
                if w == v {
                    break;
                }
            }
            if component.len() > 1 {
                component.reverse();
                s.components.push(component);
            }
        }
    }
    let mut state = State {
        next: 0,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        components: Vec::new(),
    };
    for v in graph.keys() {
        if !state.index.contains_key(v) {
            visit(v, graph, &mut state);
        }
    }
    state.components
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(dir: &Path, files: &[(&str, &str)]) {
        for (name, text) in files {
            let path = dir.join(name);
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(path, text).unwrap();
        }
    }

    #[test]
    fn a_cycle_is_named_and_comments_tests_and_re_exports_are_not_edges() {
        let tmp = std::env::temp_dir().join(format!("xtask-cycles-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&tmp);
        write(
            &tmp,
            &[
                ("lib.rs", "mod a;\nmod b;\nmod c;\npub use a::A;\n"),
                ("a.rs", "use crate::{b::B, c};\npub struct A;\n"),
                // A test-only method before the edge back cuts nothing (it once cut the rest).
                (
                    "b.rs",
                    "pub struct B;\n#[cfg(test)]\nfn probe() {}\npub fn f(_: super::a::A) {}\n",
                ),
                // Only a comment, a test and the root name a: no edge back.
                (
                    "c.rs",
                    "//! See [`crate::a`].\nuse crate::A;\n#[cfg(test)]\nmod t { use crate::a; }\n",
                ),
                ("d/mod.rs", "mod e;\n"),
                ("d/e.rs", "use super::super::c;\n"),
            ],
        );
        let cycles = crate_cycles(&tmp).unwrap();
        assert_eq!(cycles, ["a → b → a"]);
        std::fs::remove_file(tmp.join("b.rs")).unwrap();
        write(&tmp, &[("b.rs", "pub struct B;\n")]);
        assert!(crate_cycles(&tmp).unwrap().is_empty());
        std::fs::remove_dir_all(&tmp).unwrap();
    }

    #[test]
    fn the_workspace_has_no_module_cycles() {
        check().unwrap();
    }
}
