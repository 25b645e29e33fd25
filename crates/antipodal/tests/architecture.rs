//! No source file imports a file that imports it back.
//!
//! For each crate (the core `antipodal`, `tactile`, and the bindings `antipodal-py`) the test
//! reads every `src/**/*.rs`, builds the graph "file A uses something defined in file B" and
//! fails naming the files of any cycle. The rule it checks:
//!
//! - Each file is a module: `src/lib.rs` is the crate root, `src/a/mod.rs` and `src/a.rs` are
//!   module `a`, `src/a/b.rs` is `a::b`.
//! - An import is a path in a `use` declaration (braced trees included) or anywhere in the code
//!   (`crate::a::f(..)`), starting with `crate`, `super`, `self` or the name of a child module.
//!   Comments, string literals and `#[cfg(test)]` items are not read: a unit test may use any
//!   fixture, and nothing imports a test.
//! - A path resolves to the deepest module file that exists along it; when the next name is
//!   itself imported by that file (a re-export, or a `use` its children can reach through
//!   `super::`), it is followed to the file that defines it, so a facade never hides a cycle.
//! - `mod` declarations are not imports, and neither are a module file's `pub use` re-exports of
//!   its own descendants (the facade of a folder). Any other `use` in a `mod.rs` counts.
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A crate's source files: path relative to `src/` → contents.
type Sources = BTreeMap<String, String>;

/// Makes a path written in module `m` absolute (from the crate root), if it is a crate path.
type Absolute<'a> = dyn Fn(&[String], &[String]) -> Option<Vec<String>> + 'a;

/// The module path of a source file (`a/b.rs` → `["a", "b"]`, `a/mod.rs` → `["a"]`).
fn module_of(file: &str) -> Vec<String> {
    let mut parts: Vec<String> = file
        .trim_end_matches(".rs")
        .split('/')
        .map(String::from)
        .collect();
    if matches!(
        parts.last().map(String::as_str),
        Some("mod" | "lib" | "main")
    ) {
        parts.pop();
    }
    parts
}

/// The text with comments, string and char literals blanked (newlines kept).
fn strip(src: &str) -> String {
    let b = src.as_bytes();
    let mut out = String::with_capacity(src.len());
    let mut i = 0;
    while i < b.len() {
        let c = b[i] as char;
        if src[i..].starts_with("//") {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if src[i..].starts_with("/*") {
            let mut depth = 0;
            while i < b.len() {
                if src[i..].starts_with("/*") {
                    depth += 1;
                    i += 2;
                } else if src[i..].starts_with("*/") {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
        } else if c == 'r' && (src[i..].starts_with("r\"") || src[i..].starts_with("r#")) {
            // raw string r#"..."#
            let mut j = i + 1;
            let mut hashes = 0;
            while j < b.len() && b[j] == b'#' {
                hashes += 1;
                j += 1;
            }
            if j < b.len() && b[j] == b'"' {
                let close = format!("\"{}", "#".repeat(hashes));
                let end = src[j + 1..]
                    .find(&close)
                    .map_or(b.len(), |k| j + 1 + k + close.len());
                out.extend(src[i..end].chars().filter(|&ch| ch == '\n'));
                out.push(' ');
                i = end;
            } else {
                out.push(c);
                i += 1;
            }
        } else if c == '"' {
            i += 1;
            while i < b.len() && b[i] != b'"' {
                if b[i] == b'\\' {
                    i += 1;
                }
                if i < b.len() && b[i] == b'\n' {
                    out.push('\n');
                }
                i += 1;
            }
            i += 1;
            out.push_str("\"\"");
        } else if c == '\'' {
            // a char literal ('a', '\n', '\u{..}') or a lifetime ('a)
            let rest = &src[i + 1..];
            let lit = if rest.starts_with('\\') {
                rest.get(2..).and_then(|r| r.find('\'')).map(|k| k + 4)
            } else {
                let mut it = rest.char_indices();
                match (it.next(), it.next()) {
                    (Some(_), Some((k, '\''))) => Some(k + 2),
                    _ => None,
                }
            };
            match lit {
                Some(len) => {
                    out.push_str("' '");
                    i += len;
                }
                None => {
                    out.push(c);
                    i += 1;
                }
            }
        } else {
            let ch = src[i..].chars().next().unwrap();
            out.push(ch);
            i += ch.len_utf8();
        }
    }
    out
}

/// Removes every item that follows a `#[cfg(test)]` attribute (up to its `;` or its matching
/// closing brace).
fn drop_test_items(code: &str) -> String {
    let mut out = code.to_string();
    while let Some(at) = out.find("#[cfg(test)]") {
        let rest = &out[at..];
        let mut end = rest.len();
        let mut depth = 0usize;
        for (k, ch) in rest.char_indices().skip("#[cfg(test)]".len()) {
            match ch {
                '{' => depth += 1,
                '}' => {
                    depth -= 1;
                    if depth == 0 {
                        end = k + 1;
                        break;
                    }
                }
                ';' if depth == 0 => {
                    end = k + 1;
                    break;
                }
                _ => {}
            }
        }
        out.replace_range(at..at + end, "");
    }
    out
}

/// One leaf of a `use` tree: the path (as written) and the name it binds.
#[derive(Debug, Clone)]
struct UseLeaf {
    path: Vec<String>,
    name: String,
    public: bool,
}

/// Expands a `use` tree (`a::{b, c::{d as e, self}}`) into its leaves.
fn expand_tree(tree: &str, prefix: &[String], public: bool, out: &mut Vec<UseLeaf>) {
    let tree = tree.trim();
    if tree.is_empty() {
        return;
    }
    // split at the first top-level `{`
    if let Some(open) = tree.find('{') {
        let head = tree[..open].trim().trim_end_matches("::");
        let mut p = prefix.to_vec();
        p.extend(
            head.split("::")
                .map(|s| s.trim().to_string())
                .filter(|s| !s.is_empty()),
        );
        let inner = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
        let mut depth = 0;
        let mut start = 0;
        for (k, ch) in inner.char_indices() {
            match ch {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    expand_tree(&inner[start..k], &p, public, out);
                    start = k + 1;
                }
                _ => {}
            }
        }
        expand_tree(&inner[start..], &p, public, out);
        return;
    }
    let (path, alias) = match tree.split_once(" as ") {
        Some((p, a)) => (p.trim(), Some(a.trim().to_string())),
        None => (tree, None),
    };
    let mut p = prefix.to_vec();
    p.extend(
        path.split("::")
            .map(|s| s.trim().to_string())
            .filter(|s| !s.is_empty()),
    );
    if p.last().map(String::as_str) == Some("self") {
        p.pop();
    }
    let name = alias.unwrap_or_else(|| p.last().cloned().unwrap_or_default());
    out.push(UseLeaf {
        path: p,
        name,
        public,
    });
}

/// The `use` declarations of a file (comments and tests already stripped), with the code that
/// remains outside them.
fn uses(code: &str) -> (Vec<UseLeaf>, String) {
    let mut leaves = Vec::new();
    let mut rest = String::new();
    let mut i = 0;
    let bytes = code.as_bytes();
    while i < code.len() {
        let is_word_start =
            i == 0 || !(bytes[i - 1] as char).is_alphanumeric() && bytes[i - 1] != b'_';
        if is_word_start && code[i..].starts_with("use ") {
            let end = code[i..].find(';').map_or(code.len(), |k| i + k);
            // visibility just before `use`
            let before = rest.trim_end();
            let public = before.ends_with("pub")
                || before.ends_with(')') && {
                    let k = before.rfind("pub(");
                    k.is_some_and(|k| !before[k..].contains('\n'))
                };
            expand_tree(&code[i + 4..end], &[], public, &mut leaves);
            i = end + 1;
        } else {
            let ch = code[i..].chars().next().unwrap();
            rest.push(ch);
            i += ch.len_utf8();
        }
    }
    (leaves, rest)
}

/// Paths such as `crate::a::b` or `super::c` written in code outside `use` declarations.
fn inline_paths(code: &str) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let b = code.as_bytes();
    for start_kw in ["crate::", "super::", "self::"] {
        let mut from = 0;
        while let Some(k) = code[from..].find(start_kw) {
            let at = from + k;
            from = at + start_kw.len();
            let prev_ok = at == 0 || {
                let p = b[at - 1] as char;
                !(p.is_alphanumeric() || p == '_' || p == ':')
                    || (p == '$' && start_kw == "crate::")
            };
            if !prev_ok {
                continue;
            }
            let mut end = at;
            while end < code.len() {
                let ch = b[end] as char;
                if ch.is_alphanumeric() || ch == '_' || ch == ':' {
                    end += 1;
                } else {
                    break;
                }
            }
            let path: Vec<String> = code[at..end]
                .split("::")
                .filter(|s| !s.is_empty())
                .map(String::from)
                .collect();
            out.push(path);
        }
    }
    out
}

/// What one file says: the leaves of its `use` declarations and its inline paths.
struct FileInfo {
    module: Vec<String>,
    is_module_file: bool,
    leaves: Vec<UseLeaf>,
    inline: Vec<Vec<String>>,
}

/// The import graph of one crate's files: file → files it imports.
fn graph(src: &Sources) -> BTreeMap<String, BTreeSet<String>> {
    let mut modules: BTreeMap<Vec<String>, String> = BTreeMap::new();
    let mut info: BTreeMap<String, FileInfo> = BTreeMap::new();
    for (file, text) in src {
        let module = module_of(file);
        modules.insert(module.clone(), file.clone());
        let code = drop_test_items(&strip(text));
        let (leaves, rest) = uses(&code);
        let is_module_file = file == "lib.rs" || file == "main.rs" || file.ends_with("/mod.rs");
        info.insert(
            file.clone(),
            FileInfo {
                module,
                is_module_file,
                leaves,
                inline: inline_paths(&rest),
            },
        );
    }
    // a file's module path for `super::` and `self::`
    let absolute = |module: &[String], path: &[String]| -> Option<Vec<String>> {
        let first = path.first()?.as_str();
        let mut base: Vec<String> = match first {
            "crate" | "$crate" => Vec::new(),
            "self" => module.to_vec(),
            "super" => module.to_vec(),
            _ => {
                // a child module of the current one, or an external crate / local item
                let mut child = module.to_vec();
                child.push(first.to_string());
                if modules.contains_key(&child) {
                    module.to_vec()
                } else {
                    return None;
                }
            }
        };
        let mut rest = if matches!(first, "crate" | "$crate" | "self") {
            &path[1..]
        } else {
            path
        };
        while rest.first().map(String::as_str) == Some("super") {
            base.pop()?;
            rest = &rest[1..];
        }
        base.extend(rest.iter().cloned());
        Some(base)
    };
    // resolves an absolute path to the file defining what it names
    fn resolve(
        path: &[String],
        modules: &BTreeMap<Vec<String>, String>,
        info: &BTreeMap<String, FileInfo>,
        absolute: &Absolute,
        depth: usize,
    ) -> Option<String> {
        let mut cur: Vec<String> = Vec::new();
        let mut i = 0;
        while i < path.len() {
            let mut next = cur.clone();
            next.push(path[i].clone());
            if modules.contains_key(&next) {
                cur = next;
                i += 1;
            } else {
                break;
            }
        }
        let file = modules.get(&cur)?.clone();
        if i < path.len() && depth < 16 {
            let name = &path[i];
            let fi = &info[&file];
            if let Some(leaf) = fi.leaves.iter().find(|l| &l.name == name) {
                if let Some(abs) = absolute(&fi.module, &leaf.path) {
                    let mut abs = abs;
                    abs.extend(path[i + 1..].iter().cloned());
                    if let Some(f) = resolve(&abs, modules, info, absolute, depth + 1) {
                        return Some(f);
                    }
                }
            }
        }
        Some(file)
    }
    let mut g: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (file, fi) in &info {
        let edges = g.entry(file.clone()).or_default();
        let descendant = |target: &str| {
            let m = &info[target].module;
            m.len() > fi.module.len() && m.starts_with(&fi.module)
        };
        let mut add = |path: &[String], reexport: bool| {
            let Some(abs) = absolute(&fi.module, path) else {
                return;
            };
            let Some(target) = resolve(&abs, &modules, &info, &absolute, 0) else {
                return;
            };
            if target == *file || (reexport && descendant(&target)) {
                return;
            }
            edges.insert(target);
        };
        for leaf in &fi.leaves {
            add(&leaf.path, fi.is_module_file && leaf.public);
        }
        for p in &fi.inline {
            add(p, false);
        }
    }
    g
}

/// A cycle of the graph, as the list of its files (the first repeated at the end), if any.
fn find_cycle(g: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    // iterative-free DFS with colours
    fn visit(
        n: &str,
        g: &BTreeMap<String, BTreeSet<String>>,
        colour: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        colour.insert(n.to_string(), 1);
        stack.push(n.to_string());
        for m in g.get(n).into_iter().flatten() {
            match colour.get(m).copied().unwrap_or(0) {
                0 => {
                    if let Some(c) = visit(m, g, colour, stack) {
                        return Some(c);
                    }
                }
                1 => {
                    let at = stack.iter().position(|s| s == m).unwrap();
                    let mut cycle = stack[at..].to_vec();
                    cycle.push(m.clone());
                    return Some(cycle);
                }
                _ => {}
            }
        }
        stack.pop();
        colour.insert(n.to_string(), 2);
        None
    }
    let mut colour = BTreeMap::new();
    for n in g.keys() {
        if colour.get(n).copied().unwrap_or(0) == 0 {
            let mut stack = Vec::new();
            if let Some(c) = visit(n, g, &mut colour, &mut stack) {
                return Some(c);
            }
        }
    }
    None
}

fn read_sources(dir: &Path) -> Sources {
    fn walk(dir: &Path, root: &Path, out: &mut Sources) {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()))
            .map(|e| e.unwrap().path())
            .collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                walk(&p, root, out);
            } else if p.extension().is_some_and(|x| x == "rs") {
                let rel = p
                    .strip_prefix(root)
                    .unwrap()
                    .to_string_lossy()
                    .replace('\\', "/");
                out.insert(rel, std::fs::read_to_string(&p).unwrap());
            }
        }
    }
    let mut out = Sources::new();
    walk(dir, dir, &mut out);
    out
}

fn check_crate(name: &str, src_dir: &Path) {
    let src = read_sources(src_dir);
    assert!(
        src.contains_key("lib.rs"),
        "{name}: no src/lib.rs in {}",
        src_dir.display()
    );
    if let Some(c) = find_cycle(&graph(&src)) {
        panic!("{name}: import cycle between files: {}", c.join(" -> "));
    }
}

fn crate_dir(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

#[test]
fn the_core_crate_has_no_import_cycle() {
    check_crate("antipodal", &crate_dir("src"));
}

#[test]
fn tactile_has_no_import_cycle() {
    check_crate("tactile", &crate_dir("../tactile/src"));
}

#[test]
fn the_bindings_have_no_import_cycle() {
    check_crate("antipodal-py", &crate_dir("../antipodal-py/src"));
}

fn sources(files: &[(&str, &str)]) -> Sources {
    files
        .iter()
        .map(|(f, t)| (f.to_string(), t.to_string()))
        .collect()
}

#[test]
fn a_planted_cycle_is_found_and_named() {
    let src = sources(&[
        ("lib.rs", "mod a;\nmod b;\n"),
        ("a.rs", "use crate::b::Thing;\npub struct Other;\n"),
        (
            "b.rs",
            "pub struct Thing;\nfn f() -> crate::a::Other { todo!() }\n",
        ),
    ]);
    let c = find_cycle(&graph(&src)).expect("the planted cycle is found");
    assert_eq!(c.first(), c.last());
    assert!(
        c.contains(&"a.rs".to_string()) && c.contains(&"b.rs".to_string()),
        "{c:?}"
    );
}

#[test]
fn a_cycle_through_a_facade_and_braced_trees_is_found() {
    // `x/mod.rs` only re-exports, but `x/p.rs` reaches `x/q.rs` through it and back
    let src = sources(&[
        ("lib.rs", "pub mod x;\n"),
        ("x/mod.rs", "mod p;\nmod q;\npub use p::P;\npub use q::Q;\n"),
        ("x/p.rs", "use super::{Q as Queue};\npub struct P;\n"),
        ("x/q.rs", "use crate::{x::{P}};\npub struct Q;\n"),
    ]);
    let c = find_cycle(&graph(&src)).expect("found through the facade");
    assert!(
        c.contains(&"x/p.rs".to_string()) && c.contains(&"x/q.rs".to_string()),
        "{c:?}"
    );
    assert!(!c.contains(&"x/mod.rs".to_string()), "{c:?}");
}

#[test]
fn facades_declarations_comments_strings_and_tests_are_not_imports() {
    let src = sources(&[
        ("lib.rs", "pub mod x;\npub use x::P;\n"),
        ("x/mod.rs", "//! see [`crate::x::p`]\nmod p;\nmod q;\npub use p::P;\npub(crate) use q::{Q, self};\n"),
        (
            "x/p.rs",
            "use super::q::Q;\npub struct P(Q);\n#[cfg(test)]\nmod tests {\n    use crate::x::P;\n}\n",
        ),
        ("x/q.rs", "/// uses `crate::x::p::P` in a comment\npub struct Q;\nconst S: &str = \"crate::x::p\";\n"),
    ]);
    let g = graph(&src);
    assert_eq!(find_cycle(&g), None, "{g:?}");
    assert!(g["x/p.rs"].contains("x/q.rs"), "{g:?}");
    assert!(g["x/mod.rs"].is_empty(), "{g:?}");
    assert!(g["x/q.rs"].is_empty(), "{g:?}");
}
