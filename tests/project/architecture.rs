//! The architecture, checked from the `use` lines: no import circle between the files of the
//! library, and no reference upward between its layers (docs/architecture.md and the README's
//! code layout section draw the same picture).
//!
//! The check reads `src/` as text. Every path a file names (a `use` declaration, or a
//! `crate::`/`super::`/`self::` path in the code) is resolved to the file that defines the item:
//! the longest prefix of the path that is a module file, followed through that module's `pub use`
//! re-exports, so that a `mod.rs` which only declares and re-exports its children does not tie
//! them into a circle. A file's unit tests (`#[cfg(test)] mod tests`, at the end of the file or
//! in a `tests.rs`) are test code and not part of the architecture. The binary (`src/main.rs`,
//! `src/cli/`) sees the library as a user does, through `lvwind::`, and is not checked here.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The layers, lowest first: a module may name modules of its own layer's folder or of a layer
/// below, never one above. The crate root (`lib.rs`) is the public surface and names everything.
const LAYERS: &[&[&str]] = &[
    &["error", "units"],
    &["numerics", "io"],
    &["environment"],
    &["wind"],
    &["control"],
    &["vehicle"],
    &["flight"],
    &["linear"],
    &["analysis"],
    &["study"],
    &["report", "record"],
];

type ModulePath = Vec<String>;

struct Source {
    file: PathBuf,
    text: String,
}

fn module_files(src: &Path) -> BTreeMap<ModulePath, Source> {
    fn walk(dir: &Path, prefix: &[String], out: &mut BTreeMap<ModulePath, Source>) {
        let mut entries: Vec<_> = std::fs::read_dir(dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .map(|e| e.unwrap().path())
            .collect();
        entries.sort();
        for path in entries {
            let name = path.file_name().unwrap().to_string_lossy().to_string();
            if prefix.is_empty() && (name == "main.rs" || name == "cli") {
                continue; // the binary
            }
            if path.is_dir() {
                let mut p = prefix.to_vec();
                p.push(name);
                walk(&path, &p, out);
            } else if let Some(stem) = name.strip_suffix(".rs") {
                let mut p = prefix.to_vec();
                if stem != "mod" && stem != "lib" {
                    p.push(stem.to_string());
                }
                if stem == "tests" {
                    continue; // unit tests of the parent module
                }
                let text = std::fs::read_to_string(&path).unwrap();
                out.insert(
                    p,
                    Source {
                        file: path,
                        text: code_only(&text),
                    },
                );
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(src, &[], &mut out);
    out
}

/// The text without comments, string literals and the unit tests (`#[cfg(test)] mod tests
/// { ... }`, wherever it is in the file).
fn code_only(text: &str) -> String {
    let code = strip_comments_and_strings(text);
    let mut out = code.clone();
    while let Some(i) = out.find("#[cfg(test)]\nmod tests {") {
        let open = i + out[i..].find('{').unwrap();
        let mut depth = 0;
        let mut end = out.len();
        for (k, c) in out[open..].char_indices() {
            match c {
                '{' => depth += 1,
                '}' => {
                    depth -= 1;
                    if depth == 0 {
                        end = open + k + 1;
                        break;
                    }
                }
                _ => {}
            }
        }
        out.replace_range(i..end, "");
    }
    out
}

/// The text without comments and string literals (each literal left as `""`).
fn strip_comments_and_strings(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let b = text.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'/' && i + 1 < b.len() && b[i + 1] == b'/' {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if b[i] == b'/' && i + 1 < b.len() && b[i + 1] == b'*' {
            i += 2;
            while i + 1 < b.len() && !(b[i] == b'*' && b[i + 1] == b'/') {
                i += 1;
            }
            i += 2;
        } else if b[i] == b'"' && !(i > 0 && b[i - 1] == b'\'') {
            // a string literal (raw strings with # are not used in paths)
            i += 1;
            while i < b.len() && b[i] != b'"' {
                if b[i] == b'\\' {
                    i += 1;
                }
                i += 1;
            }
            i += 1;
            out.push_str("\"\"");
        } else if b[i] == b'\'' && i + 2 < b.len() && b[i + 2] == b'\'' {
            out.push_str("' '");
            i += 3;
        } else {
            out.push(b[i] as char);
            i += 1;
        }
    }
    out
}

/// Expands a use tree (`a::{b, c::{d as e, *}}`) into its paths; an alias is kept after `=`.
fn expand(tree: &str) -> Vec<(Vec<String>, Option<String>)> {
    let tree: String = tree
        .chars()
        .filter(|c| !c.is_whitespace() || *c == ' ')
        .collect();
    let tree = tree.trim();
    if let Some(open) = tree.find('{') {
        let prefix = tree[..open].trim_end_matches("::");
        let inner = &tree[open + 1..tree.rfind('}').unwrap()];
        let mut parts = Vec::new();
        let mut depth = 0;
        let mut start = 0;
        for (k, c) in inner.char_indices() {
            match c {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    parts.push(&inner[start..k]);
                    start = k + 1;
                }
                _ => {}
            }
        }
        parts.push(&inner[start..]);
        let head: Vec<String> = prefix
            .split("::")
            .filter(|s| !s.is_empty())
            .map(|s| s.trim().to_string())
            .collect();
        let mut out = Vec::new();
        for part in parts.iter().map(|p| p.trim()).filter(|p| !p.is_empty()) {
            for (mut path, alias) in expand(part) {
                let mut full = head.clone();
                if path.first().map(String::as_str) == Some("self") {
                    path.remove(0);
                }
                full.extend(path);
                out.push((full, alias));
            }
        }
        out
    } else {
        let (path, alias) = match tree.split_once(" as ") {
            Some((p, a)) => (p, Some(a.trim().to_string())),
            None => (tree, None),
        };
        vec![(
            path.split("::").map(|s| s.trim().to_string()).collect(),
            alias,
        )]
    }
}

/// The `use` declarations of a file: (is it `pub`, its tree).
fn use_declarations(code: &str) -> Vec<(bool, String)> {
    let mut out = Vec::new();
    let mut rest = code;
    while let Some(i) = find_word(rest, "use") {
        let before = rest[..i].trim_end();
        let public = before.ends_with("pub") || before.ends_with(')') && before.contains("pub(");
        let after = &rest[i + 3..];
        let end = after.find(';').unwrap_or(after.len());
        out.push((public, after[..end].trim().to_string()));
        rest = &after[end..];
    }
    out
}

fn find_word(text: &str, word: &str) -> Option<usize> {
    let b = text.as_bytes();
    let mut from = 0;
    while let Some(k) = text[from..].find(word) {
        let i = from + k;
        let left = i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_');
        let j = i + word.len();
        let right = j < b.len() && b[j] == b' ';
        if left && right {
            return Some(i);
        }
        from = j;
    }
    None
}

/// Inline paths that start with `crate::`, `super::`, `self::` or the name of one of
/// `children` (the file's child modules, named relative to it).
fn inline_paths(code: &str, children: &[String]) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let b = code.as_bytes();
    let mut starts: Vec<String> = ["crate::", "super::", "self::"].map(String::from).to_vec();
    starts.extend(children.iter().map(|c| format!("{c}::")));
    for start in &starts {
        let start = start.as_str();
        let mut from = 0;
        while let Some(k) = code[from..].find(start) {
            let i = from + k;
            from = i + start.len();
            if i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_' || b[i - 1] == b':') {
                continue;
            }
            let mut j = i;
            while j < b.len() && (b[j].is_ascii_alphanumeric() || b[j] == b'_' || b[j] == b':') {
                j += 1;
            }
            let path: Vec<String> = code[i..j]
                .split("::")
                .filter(|s| !s.is_empty())
                .map(str::to_string)
                .collect();
            // a path that opens a group (`crate::wind::{...}`) is a use tree, read with the uses
            if j < b.len() && b[j] == b'{' {
                continue;
            }
            if path.len() > 1 {
                out.push(path);
            }
        }
    }
    out
}

/// Makes a path absolute (from the crate root) as seen from module `here`.
fn absolute(here: &[String], path: &[String], is_mod_file: bool) -> Option<ModulePath> {
    let mut base: ModulePath;
    let mut rest = path;
    match path.first().map(String::as_str) {
        Some("crate") => {
            base = Vec::new();
            rest = &path[1..];
        }
        Some("self") => {
            base = here.to_vec();
            rest = &path[1..];
        }
        Some("super") => {
            base = here.to_vec();
            while rest.first().map(String::as_str) == Some("super") {
                base.pop()?;
                rest = &rest[1..];
            }
        }
        _ => {
            // a path relative to the module: a child module of it, or an outside crate
            let _ = is_mod_file;
            base = here.to_vec();
        }
    }
    base.extend(rest.iter().cloned());
    Some(base)
}

struct Crate {
    modules: BTreeMap<ModulePath, Source>,
    /// per module: re-exported name -> absolute path of the item
    reexports: BTreeMap<ModulePath, BTreeMap<String, ModulePath>>,
}

impl Crate {
    fn load(src: &Path) -> Crate {
        let modules = module_files(src);
        let mut reexports = BTreeMap::new();
        for (path, source) in &modules {
            let mut names = BTreeMap::new();
            for (public, tree) in use_declarations(&source.text) {
                if !public {
                    continue;
                }
                for (p, alias) in expand(&tree) {
                    let Some(abs) = absolute(path, &p, true) else {
                        continue;
                    };
                    let name = alias.unwrap_or_else(|| p.last().cloned().unwrap_or_default());
                    if name != "*" {
                        names.insert(name, abs);
                    }
                }
            }
            reexports.insert(path.clone(), names);
        }
        Crate { modules, reexports }
    }

    /// The module file that defines what `path` names (absolute), through re-exports.
    fn resolve(&self, path: &[String], depth: usize) -> Option<ModulePath> {
        let k = (0..=path.len())
            .rev()
            .find(|&k| self.modules.contains_key(&path[..k]))?;
        let module = path[..k].to_vec();
        if depth < 8 {
            if let Some(name) = path.get(k) {
                if let Some(target) = self.reexports[&module].get(name) {
                    let mut next = target.clone();
                    next.extend(path[k + 1..].iter().cloned());
                    if next != path {
                        return self.resolve(&next, depth + 1);
                    }
                }
            }
        }
        Some(module)
    }

    /// Edges file -> file (module paths), each with the path written that makes it.
    fn edges(&self) -> BTreeMap<ModulePath, BTreeMap<ModulePath, String>> {
        let mut out: BTreeMap<ModulePath, BTreeMap<ModulePath, String>> = BTreeMap::new();
        for (here, source) in &self.modules {
            let mut paths: Vec<Vec<String>> = Vec::new();
            for (_, tree) in use_declarations(&source.text) {
                paths.extend(expand(&tree).into_iter().map(|(p, _)| p));
            }
            let children: Vec<String> = self
                .modules
                .keys()
                .filter(|m| m.len() == here.len() + 1 && m.starts_with(here))
                .map(|m| m[here.len()].clone())
                .collect();
            paths.extend(inline_paths(&source.text, &children));
            let targets = out.entry(here.clone()).or_default();
            for p in paths {
                let first = p.first().map(String::as_str).unwrap_or("");
                let relative_child = !matches!(first, "crate" | "self" | "super")
                    && self
                        .modules
                        .contains_key(&[here.as_slice(), &p[..1]].concat());
                if !matches!(first, "crate" | "self" | "super") && !relative_child {
                    continue; // std, an outside crate, or a local name
                }
                let Some(abs) = absolute(here, &p, true) else {
                    continue;
                };
                let Some(target) = self.resolve(&abs, 0) else {
                    continue;
                };
                if &target != here {
                    targets.entry(target).or_insert_with(|| p.join("::"));
                }
            }
        }
        out
    }
}

fn name(m: &[String]) -> String {
    if m.is_empty() {
        "crate".to_string()
    } else {
        m.join("::")
    }
}

fn load() -> Crate {
    Crate::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"))
}

/// The import circles between the files of `krate`, in words (empty: none).
fn circles(krate: &Crate) -> String {
    let edges = krate.edges();
    // Tarjan's strongly connected components
    struct State<'a> {
        edges: &'a BTreeMap<ModulePath, BTreeMap<ModulePath, String>>,
        index: BTreeMap<ModulePath, usize>,
        low: BTreeMap<ModulePath, usize>,
        stack: Vec<ModulePath>,
        on_stack: BTreeSet<ModulePath>,
        components: Vec<Vec<ModulePath>>,
    }
    fn connect(s: &mut State, v: &ModulePath) {
        let i = s.index.len();
        s.index.insert(v.clone(), i);
        s.low.insert(v.clone(), i);
        s.stack.push(v.clone());
        s.on_stack.insert(v.clone());
        let next: Vec<ModulePath> = s
            .edges
            .get(v)
            .map(|m| m.keys().cloned().collect())
            .unwrap_or_default();
        for w in next {
            if !s.index.contains_key(&w) {
                connect(s, &w);
                let lw = s.low[&w];
                let lv = s.low.get_mut(v).unwrap();
                *lv = (*lv).min(lw);
            } else if s.on_stack.contains(&w) {
                let iw = s.index[&w];
                let lv = s.low.get_mut(v).unwrap();
                *lv = (*lv).min(iw);
            }
        }
        if s.low[v] == s.index[v] {
            let mut component = Vec::new();
            loop {
                let w = s.stack.pop().unwrap();
                s.on_stack.remove(&w);
                let done = &w == v;
                component.push(w);
                if done {
                    break;
                }
            }
            if component.len() > 1 {
                s.components.push(component);
            }
        }
    }
    let mut s = State {
        edges: &edges,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on_stack: BTreeSet::new(),
        components: Vec::new(),
    };
    for v in krate.modules.keys() {
        if !s.index.contains_key(v) {
            connect(&mut s, v);
        }
    }
    let mut report = String::new();
    for component in &s.components {
        let members: BTreeSet<&ModulePath> = component.iter().collect();
        report.push_str("circle:\n");
        for v in &members {
            for (w, written) in &edges[*v] {
                if members.contains(w) {
                    report.push_str(&format!(
                        "  {} -> {}  ({written} in {})\n",
                        name(v),
                        name(w),
                        krate.modules[*v].file.display()
                    ));
                }
            }
        }
    }
    report
}

#[test]
fn no_import_circle_between_the_files_of_the_library() {
    let report = circles(&load());
    assert!(
        report.is_empty(),
        "import circles between files of src/:\n{report}"
    );
}

/// The references of `krate` upward or sideways between `layers`, in words (empty: none).
fn upward(krate: &Crate, layers: &[&[&str]]) -> Vec<String> {
    let layer_of = |top: &str| layers.iter().position(|l| l.contains(&top));
    let mut problems = Vec::new();
    for top in krate.modules.keys().filter(|m| m.len() == 1) {
        if layer_of(&top[0]).is_none() {
            problems.push(format!(
                "{} is in no layer of tests/project/architecture.rs",
                top[0]
            ));
        }
    }
    for (from, targets) in krate.edges() {
        let Some(from_top) = from.first() else {
            continue;
        }; // the crate root
        let Some(lf) = layer_of(from_top) else {
            continue;
        };
        for (to, written) in targets {
            let Some(to_top) = to.first() else {
                problems.push(format!("{} names the crate root ({written})", name(&from)));
                continue;
            };
            let Some(lt) = layer_of(to_top) else { continue };
            if to_top != from_top && lt >= lf {
                problems.push(format!(
                    "{} (layer {lf}) -> {} (layer {lt}): {written} in {}",
                    name(&from),
                    name(&to),
                    krate.modules[&from].file.display()
                ));
            }
        }
    }
    problems
}

#[test]
fn no_reference_upward_between_the_layers() {
    let problems = upward(&load(), LAYERS);
    assert!(
        problems.is_empty(),
        "references upward or sideways:\n{}",
        problems.join("\n")
    );
}

/// The checks themselves, on a crate made for them: `low/mod.rs` re-exports `low/a.rs`,
/// `low/a.rs` names `low/b.rs` through the parent's re-export and `low/b.rs` names
/// `low/a.rs` back (a circle through a re-export and an inline path), and `low/b.rs`
/// names the `high` layer above it (`high` names nothing, or the upward reference would
/// close a circle of three). Both findings must appear, and nothing else.
#[test]
fn the_checks_find_a_circle_through_a_reexport_and_a_reference_upward() {
    let dir = std::env::temp_dir().join(format!("lvwind-architecture-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let files = [
        ("lib.rs", "pub mod high;\npub mod low;\n"),
        ("low/mod.rs", "mod a;\nmod b;\npub use a::Alpha;\npub use b::beta;\n"),
        ("low/a.rs", "pub struct Alpha;\nfn f() { super::beta(); }\n"),
        (
            "low/b.rs",
            "use super::a::Alpha;\npub fn beta() -> crate::high::Gamma { let _ = Alpha; todo!() }\n",
        ),
        ("high/mod.rs", "pub struct Gamma;\n"),
    ];
    for (f, text) in files {
        let path = dir.join("src").join(f);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(path, text).unwrap();
    }
    let krate = Crate::load(&dir.join("src"));
    let report = circles(&krate);
    assert!(
        report.contains("low::a -> low::b") && report.contains("low::b -> low::a"),
        "{report}"
    );
    assert_eq!(report.matches(" -> ").count(), 2, "{report}");
    let problems = upward(&krate, &[&["low"], &["high"]]);
    assert_eq!(problems.len(), 1, "{problems:?}");
    assert!(
        problems[0].starts_with("low::b (layer 0) -> high (layer 1)"),
        "{problems:?}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The oracle of the parser itself: a use tree with groups, nesting, `self` and an alias.
#[test]
fn the_use_trees_expand_as_rust_reads_them() {
    let got = expand("crate::a::{b, c::{self, d as e}, f::*}");
    let want: Vec<(Vec<String>, Option<String>)> = vec![
        (vec!["crate", "a", "b"], None),
        (vec!["crate", "a", "c"], None),
        (vec!["crate", "a", "c", "d"], Some("e")),
        (vec!["crate", "a", "f", "*"], None),
    ]
    .into_iter()
    .map(|(p, a)| {
        (
            p.into_iter().map(String::from).collect(),
            a.map(String::from),
        )
    })
    .collect();
    assert_eq!(got, want);
    assert_eq!(
        code_only("a // crate::x\nb \"crate::y\" /* crate::z */ c"),
        "a \nb \"\"  c"
    );
}

/// The README's table of layers (after its `<!-- layers -->` marker) is the tree: every
/// top-level module of `src/` listed once, in the layer this file checks it against.
#[test]
fn the_readmes_table_of_layers_is_the_tree_of_src() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let table = readme
        .split("<!-- layers")
        .nth(1)
        .expect("README.md has no <!-- layers --> marker");
    let mut listed: BTreeMap<String, usize> = BTreeMap::new();
    for row in table.lines().skip(1).take_while(|l| l.starts_with('|')) {
        let cells: Vec<&str> = row.split('|').map(str::trim).collect();
        let Ok(layer) = cells[1].parse::<usize>() else {
            continue; // the header and its rule
        };
        for name in cells[2].split(',') {
            let name = name.trim().trim_matches('`');
            let module = name
                .trim_end_matches('/')
                .trim_end_matches(".rs")
                .to_string();
            assert!(
                listed.insert(module.clone(), layer).is_none(),
                "README.md lists {name} twice"
            );
        }
    }
    let tree: BTreeSet<String> = load()
        .modules
        .keys()
        .filter(|m| m.len() == 1)
        .map(|m| m[0].clone())
        .collect();
    let in_readme: BTreeSet<String> = listed.keys().cloned().collect();
    assert_eq!(
        in_readme, tree,
        "README.md's table of layers and src/ differ"
    );
    for (module, layer) in &listed {
        let checked = LAYERS.iter().position(|l| l.contains(&module.as_str()));
        assert_eq!(
            checked,
            Some(*layer),
            "README.md puts {module} in layer {layer}, this file in {checked:?}"
        );
    }
}
