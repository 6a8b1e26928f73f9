//! The code's shape, checked as a new engineer would read it:
//!
//! * **Imports run one way.** Every file of `src/` imports only files below
//!   it: the file-level import graph has no cycle. A module file that only
//!   declares and re-exports its children (`pub use child::Item`) is a
//!   facade: naming `crate::gpu::GpuContext` depends on the file that
//!   defines `GpuContext`, not on `gpu/mod.rs`.
//! * **No function over 100 lines** (rustfmt's layout: a function ends at
//!   the first `}` at its own indentation).
//! * **One error style:** no `Result<_, String>` outside the binary's `main`.
//!
//! The reader is a small lexer, not a Rust parser: comments, strings and
//! character literals are blanked first, then `use` trees, paths that start
//! at `crate`, `super`, `self` or a child module, and inline `mod name {}`
//! blocks are read from what is left. It is tested on itself below.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

type ModulePath = Vec<String>;

/// The most lines a function of `src/` may have.
const MAX_FUNCTION_LINES: usize = 100;

/// Every `.rs` file under `root` with its module path (`gpu/mod.rs` is
/// `gpu`, `lib.rs` the crate root); the binary's `main.rs` is left out.
fn source_files(root: &Path) -> BTreeMap<ModulePath, PathBuf> {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for entry in std::fs::read_dir(dir).expect("src/ is readable") {
            let path = entry.expect("a directory entry").path();
            if path.is_dir() {
                walk(&path, out);
            } else if path.extension().is_some_and(|e| e == "rs") {
                out.push(path);
            }
        }
    }
    let mut paths = Vec::new();
    walk(root, &mut paths);
    let mut files = BTreeMap::new();
    for path in paths {
        let relative = path.strip_prefix(root).unwrap().with_extension("");
        let mut module: ModulePath = relative
            .components()
            .map(|c| c.as_os_str().to_string_lossy().into_owned())
            .collect();
        match module.last().map(String::as_str) {
            Some("main") if module.len() == 1 => continue,
            Some("lib") if module.len() == 1 => module.clear(),
            Some("mod") => {
                module.pop();
            }
            _ => {}
        }
        files.insert(module, path);
    }
    files
}

/// `source` with comments, string literals and character literals replaced
/// by spaces (newlines kept, so line numbers and indentation survive).
fn blank_literals(source: &str) -> String {
    let bytes = source.as_bytes();
    let mut out = bytes.to_vec();
    let mut i = 0;
    let blank = |out: &mut Vec<u8>, from: usize, to: usize| {
        for b in &mut out[from..to] {
            if *b != b'\n' {
                *b = b' ';
            }
        }
    };
    while i < bytes.len() {
        let rest = &bytes[i..];
        if rest.starts_with(b"//") {
            let end = rest
                .iter()
                .position(|&b| b == b'\n')
                .map_or(bytes.len(), |n| i + n);
            blank(&mut out, i, end);
            i = end;
        } else if rest.starts_with(b"/*") {
            let (mut depth, mut j) = (0usize, i);
            while j < bytes.len() {
                if bytes[j..].starts_with(b"/*") {
                    depth += 1;
                    j += 2;
                } else if bytes[j..].starts_with(b"*/") {
                    depth -= 1;
                    j += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    j += 1;
                }
            }
            blank(&mut out, i, j);
            i = j;
        } else if rest.starts_with(b"r\"") || rest.starts_with(b"r#") {
            let hashes = rest[1..].iter().take_while(|&&b| b == b'#').count();
            if rest.get(1 + hashes) != Some(&b'"') {
                i += 1;
                continue;
            }
            let mut close = vec![b'"'];
            close.extend(std::iter::repeat_n(b'#', hashes));
            let body = i + 2 + hashes;
            let end = bytes[body..]
                .windows(close.len())
                .position(|w| w == close.as_slice())
                .map_or(bytes.len(), |n| body + n + close.len());
            blank(&mut out, i + 1, end);
            i = end;
        } else if rest[0] == b'"' {
            let mut j = i + 1;
            while j < bytes.len() && bytes[j] != b'"' {
                j += if bytes[j] == b'\\' { 2 } else { 1 };
            }
            blank(&mut out, i + 1, j.min(bytes.len()));
            i = j + 1;
        } else if rest[0] == b'\'' {
            // A character literal ('x', '\n', '\u{..}'), else a lifetime.
            let literal_end = if rest.get(1) == Some(&b'\\') {
                rest[2..].iter().position(|&b| b == b'\'').map(|n| n + 3)
            } else {
                let width = std::str::from_utf8(&rest[1..rest.len().min(5)])
                    .ok()
                    .or_else(|| std::str::from_utf8(&rest[1..rest.len().min(2)]).ok())
                    .and_then(|s| s.chars().next())
                    .map_or(1, char::len_utf8);
                (rest.get(1 + width) == Some(&b'\'')).then_some(width + 2)
            };
            match literal_end {
                Some(n) => {
                    blank(&mut out, i + 1, i + n - 1);
                    i += n;
                }
                None => i += 1,
            }
        } else {
            i += 1;
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// Drops a trailing `#[cfg(test)] mod tests { ... }`: its `super` is the
/// file itself, and tests are not part of the layering.
fn without_tests(code: &str) -> &str {
    code.find("#[cfg(test)]\nmod tests")
        .map_or(code, |at| &code[..at])
}

fn is_ident_byte(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

/// The paths a `use` tree names (`a::{b, c::d}` is `a::b` and `a::c::d`);
/// `x as y` keeps `x`, and the alias is returned beside it.
fn expand_use_tree(tree: &str) -> Vec<(Vec<String>, String)> {
    let tree: String = tree.chars().filter(|c| !c.is_whitespace()).collect();
    let mut out = Vec::new();
    fn walk(prefix: &[String], tree: &str, out: &mut Vec<(Vec<String>, String)>) {
        let Some(open) = tree.find('{') else {
            let mut path = prefix.to_vec();
            let (name, alias) = match tree.split_once("as") {
                Some((name, alias))
                    if !name.contains("::") || name.ends_with(|c: char| c != ':') =>
                {
                    (name.to_string(), alias.to_string())
                }
                _ => (tree.to_string(), String::new()),
            };
            path.extend(name.split("::").filter(|s| !s.is_empty()).map(String::from));
            let alias = if alias.is_empty() {
                path.last().cloned().unwrap_or_default()
            } else {
                alias
            };
            out.push((path, alias));
            return;
        };
        let mut path = prefix.to_vec();
        path.extend(
            tree[..open]
                .split("::")
                .filter(|s| !s.is_empty())
                .map(String::from),
        );
        let inner = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
        let (mut depth, mut start) = (0, 0);
        for (k, c) in inner.char_indices() {
            match c {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    walk(&path, &inner[start..k], out);
                    start = k + 1;
                }
                _ => {}
            }
        }
        if start < inner.len() {
            walk(&path, &inner[start..], out);
        }
    }
    walk(&[], &tree, &mut out);
    // `as` inside an identifier (`assert`, `has`) is not an alias: only a
    // split that leaves two identifiers counts.
    out.into_iter()
        .map(|(path, alias)| {
            if path.iter().all(|s| s.bytes().all(is_ident_byte)) && alias.bytes().all(is_ident_byte)
            {
                (path, alias)
            } else {
                let joined = path.join("::");
                (
                    joined.split("::").map(String::from).collect(),
                    String::new(),
                )
            }
        })
        .collect()
}

/// One file, read: the paths it names (with the inline module each is
/// named in) and what it re-exports.
struct ReadFile {
    /// (module the path is written in, the path as written).
    paths: Vec<(ModulePath, Vec<String>)>,
    /// `pub use` items: exported name -> path as written, in the file's module.
    reexports: BTreeMap<String, Vec<String>>,
}

fn read_file(module: &ModulePath, code: &str) -> ReadFile {
    let code = without_tests(code);
    let bytes = code.as_bytes();
    // Inline modules: (name, brace depth inside it).
    let mut inline: Vec<(String, usize)> = Vec::new();
    let mut depth = 0usize;
    let mut paths = Vec::new();
    let mut reexports = BTreeMap::new();
    let mut i = 0;
    let current = |inline: &[(String, usize)]| {
        let mut m = module.clone();
        m.extend(inline.iter().map(|(n, _)| n.clone()));
        m
    };
    while i < bytes.len() {
        let b = bytes[i];
        let word_start = i == 0 || !is_ident_byte(bytes[i - 1]);
        if b == b'{' {
            depth += 1;
            i += 1;
            continue;
        }
        if b == b'}' {
            if inline.last().is_some_and(|(_, d)| *d == depth) {
                inline.pop();
            }
            depth = depth.saturating_sub(1);
            i += 1;
            continue;
        }
        if !word_start || !is_ident_byte(b) {
            i += 1;
            continue;
        }
        let end = i + bytes[i..].iter().take_while(|&&b| is_ident_byte(b)).count();
        let word = &code[i..end];
        let after = code[end..].trim_start();
        if word == "mod" {
            let name: String = after
                .chars()
                .take_while(|&c| c.is_alphanumeric() || c == '_')
                .collect();
            if code[end..].trim_start()[name.len()..]
                .trim_start()
                .starts_with('{')
            {
                inline.push((name, depth + 1));
            }
            i = end;
        } else if word == "use" {
            let stop = code[end..].find(';').map_or(code.len(), |n| end + n);
            let public =
                code[..i].trim_end().ends_with("pub") || code[..i].trim_end().ends_with(')');
            for (path, alias) in expand_use_tree(&code[end..stop]) {
                if public && alias != "*" && alias != "self" && !alias.is_empty() {
                    reexports.insert(alias, path.clone());
                }
                paths.push((current(&inline), path));
            }
            i = stop;
        } else if after.starts_with("::") && !code[..i].ends_with("::") {
            // A path: `word::a::b`.
            let mut path = vec![word.to_string()];
            let mut k = end;
            while code[k..].starts_with("::") {
                let seg_start = k + 2;
                let seg_end = seg_start
                    + bytes[seg_start..]
                        .iter()
                        .take_while(|&&b| is_ident_byte(b))
                        .count();
                if seg_end == seg_start {
                    break;
                }
                path.push(code[seg_start..seg_end].to_string());
                k = seg_end;
            }
            paths.push((current(&inline), path));
            i = k;
        } else {
            i = end;
        }
    }
    ReadFile { paths, reexports }
}

/// The import graph of `src/`: file -> files it depends on.
struct Graph {
    files: BTreeMap<ModulePath, PathBuf>,
    edges: BTreeMap<ModulePath, BTreeSet<ModulePath>>,
}

impl Graph {
    fn of(root: &Path) -> Graph {
        let files = source_files(root);
        let read: BTreeMap<ModulePath, ReadFile> = files
            .iter()
            .map(|(m, p)| {
                let code = blank_literals(&std::fs::read_to_string(p).unwrap());
                (m.clone(), read_file(m, &code))
            })
            .collect();
        let mut edges: BTreeMap<ModulePath, BTreeSet<ModulePath>> = BTreeMap::new();
        for (module, file) in &read {
            for (at, path) in &file.paths {
                if let Some(target) = resolve(&files, &read, at, path, 0) {
                    if &target != module {
                        edges.entry(module.clone()).or_default().insert(target);
                    }
                }
            }
        }
        Graph { files, edges }
    }

    /// Strongly connected components of more than one file.
    fn cycles(&self) -> Vec<Vec<ModulePath>> {
        // Tarjan's algorithm, iteratively deep enough for a few hundred files.
        struct State<'a> {
            graph: &'a Graph,
            index: BTreeMap<&'a ModulePath, usize>,
            low: BTreeMap<&'a ModulePath, usize>,
            stack: Vec<&'a ModulePath>,
            on_stack: BTreeSet<&'a ModulePath>,
            found: Vec<Vec<ModulePath>>,
        }
        fn visit<'a>(s: &mut State<'a>, v: &'a ModulePath) {
            let n = s.index.len();
            s.index.insert(v, n);
            s.low.insert(v, n);
            s.stack.push(v);
            s.on_stack.insert(v);
            for w in s.graph.edges.get(v).into_iter().flatten() {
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
                    component.push(w.clone());
                    if w == v {
                        break;
                    }
                }
                if component.len() > 1 {
                    s.found.push(component);
                }
            }
        }
        let mut state = State {
            graph: self,
            index: BTreeMap::new(),
            low: BTreeMap::new(),
            stack: Vec::new(),
            on_stack: BTreeSet::new(),
            found: Vec::new(),
        };
        for v in self.files.keys() {
            if !state.index.contains_key(v) {
                visit(&mut state, v);
            }
        }
        state.found
    }
}

/// The path as an absolute module path, from the module it is written in.
fn absolute(
    at: &ModulePath,
    path: &[String],
    files: &BTreeMap<ModulePath, PathBuf>,
) -> Option<ModulePath> {
    let (first, rest) = path.split_first()?;
    let mut base = match first.as_str() {
        "crate" => return Some(rest.to_vec()),
        "self" => at.clone(),
        "super" => {
            let mut base = at.clone();
            base.pop();
            let mut rest = rest;
            while rest.first().map(String::as_str) == Some("super") {
                base.pop();
                rest = &rest[1..];
            }
            base.extend(rest.iter().cloned());
            return Some(base);
        }
        _ => {
            // A bare path names a child module of the module it is in.
            let mut child = at.clone();
            child.push(first.clone());
            let child_file = files.keys().any(|m| m.starts_with(&child));
            if !child_file {
                return None;
            }
            at.clone()
        }
    };
    base.extend(path.iter().skip(usize::from(first == "self")).cloned());
    Some(base)
}

/// The file that defines what `path` names, following re-exports.
fn resolve(
    files: &BTreeMap<ModulePath, PathBuf>,
    read: &BTreeMap<ModulePath, ReadFile>,
    at: &ModulePath,
    path: &[String],
    depth: usize,
) -> Option<ModulePath> {
    let full = absolute(at, path, files)?;
    let file = (0..=full.len())
        .rev()
        .map(|k| full[..k].to_vec())
        .find(|m| files.contains_key(m))?;
    let rest = &full[file.len()..];
    if depth < 8 {
        if let Some(target) = rest
            .first()
            .and_then(|item| read[&file].reexports.get(item))
        {
            return resolve(files, read, &file, target, depth + 1).or(Some(file));
        }
    }
    Some(file)
}

fn show(module: &ModulePath) -> String {
    if module.is_empty() {
        "lib".into()
    } else {
        module.join("/")
    }
}

fn src() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

#[test]
fn imports_run_one_way() {
    let graph = Graph::of(&src());
    assert!(graph.files.len() > 20, "read {} files", graph.files.len());
    let cycles = graph.cycles();
    let mut report = String::new();
    for cycle in &cycles {
        let members: BTreeSet<&ModulePath> = cycle.iter().collect();
        report.push_str(&format!(
            "cycle: {}\n",
            cycle.iter().map(show).collect::<Vec<_>>().join(", ")
        ));
        for from in cycle {
            for to in graph.edges.get(from).into_iter().flatten() {
                if members.contains(to) {
                    report.push_str(&format!("    {} -> {}\n", show(from), show(to)));
                }
            }
        }
    }
    assert!(
        cycles.is_empty(),
        "file-level import cycles in src/:\n{report}"
    );
}

/// (lines, file, first line, name) of every function longer than `limit`.
fn long_functions(root: &Path, limit: usize) -> Vec<(usize, String, usize, String)> {
    let mut long = Vec::new();
    for path in source_files(root).into_values() {
        let code = blank_literals(&std::fs::read_to_string(&path).unwrap());
        let lines: Vec<&str> = code.lines().collect();
        for (i, line) in lines.iter().enumerate() {
            let trimmed = line.trim_start();
            let indent = &line[..line.len() - trimmed.len()];
            let signature = trimmed
                .trim_start_matches("pub ")
                .trim_start_matches("pub(crate) ")
                .trim_start_matches("pub(super) ")
                .trim_start_matches("const ")
                .trim_start_matches("async ")
                .trim_start_matches("unsafe ");
            let Some(name) = signature.strip_prefix("fn ") else {
                continue;
            };
            let name: String = name
                .chars()
                .take_while(|&c| c.is_alphanumeric() || c == '_')
                .collect();
            // The body opens on the signature's last line; a declaration
            // without a body (a trait's) ends with `;` first.
            let Some(open) = (i..lines.len()).find(|&k| {
                let l = lines[k].trim_end();
                l.ends_with('{') || l.ends_with(';')
            }) else {
                continue;
            };
            if lines[open].trim_end().ends_with(';') || lines[open].trim_end().ends_with("}") {
                continue;
            }
            let close = format!("{indent}}}");
            let Some(end) = (open + 1..lines.len()).find(|&k| lines[k].trim_end() == close) else {
                continue;
            };
            let count = end - i + 1;
            if count > limit {
                long.push((count, path.display().to_string(), i + 1, name));
            }
        }
    }
    long.sort_by(|a, b| b.cmp(a));
    long
}

#[test]
fn no_function_is_over_a_hundred_lines() {
    let long = long_functions(&src(), MAX_FUNCTION_LINES);
    let report: Vec<String> = long
        .iter()
        .map(|(n, file, line, name)| format!("{file}:{line} {name}: {n} lines"))
        .collect();
    assert!(
        long.is_empty(),
        "functions over {MAX_FUNCTION_LINES} lines:\n{}",
        report.join("\n")
    );
}

#[test]
fn library_errors_are_types_not_strings() {
    let mut found = Vec::new();
    for path in source_files(&src()).into_values() {
        let code = blank_literals(&std::fs::read_to_string(&path).unwrap());
        for (i, line) in code.lines().enumerate() {
            let compact: String = line.chars().filter(|c| !c.is_whitespace()).collect();
            if compact.contains(",String>") && compact.contains("Result<") {
                found.push(format!("{}:{}: {}", path.display(), i + 1, line.trim()));
            }
        }
    }
    assert!(
        found.is_empty(),
        "Result<_, String> in src/:\n{}",
        found.join("\n")
    );
}

/// Every preset key's dotted name (`"curl.rotations"`) is written once in
/// `src/`: in the key table that validation, the overlay and the URL read.
#[test]
fn each_preset_key_is_named_once() {
    let sources: Vec<(PathBuf, String)> = source_files(&src())
        .into_values()
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p, text)
        })
        .collect();
    let keys = hairmesh::preset::preset_keys();
    assert!(keys.len() > 30, "{} keys", keys.len());
    let mut problems = Vec::new();
    for key in keys.iter().filter(|k| k.contains('.')) {
        let quoted = format!("\"{key}\"");
        let places: Vec<String> = sources
            .iter()
            .filter(|(_, text)| text.contains(&quoted))
            .map(|(p, text)| format!("{} ({}x)", p.display(), text.matches(&quoted).count()))
            .collect();
        let count: usize = sources
            .iter()
            .map(|(_, t)| t.matches(&quoted).count())
            .sum();
        if count != 1 {
            problems.push(format!("{key}: {count} times: {}", places.join(", ")));
        }
    }
    assert!(
        problems.is_empty(),
        "preset keys not named exactly once:\n{}",
        problems.join("\n")
    );
}

/// The checks above, on a tree written for them: a cycle through a child
/// and its parent's definitions is found, one through a facade is not; a
/// long function is found, a string that looks like code is not.
#[test]
fn the_checks_find_what_they_look_for() {
    let root = std::env::temp_dir().join(format!("hairmesh-structure-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(root.join("a")).unwrap();
    std::fs::create_dir_all(root.join("b")).unwrap();
    let write = |name: &str, text: &str| std::fs::write(root.join(name), text).unwrap();
    write("lib.rs", "pub mod a;\npub mod b;\npub mod c;\n");
    // a/mod.rs is a facade; a/x.rs uses c through it, c uses a::x through it.
    write("a/mod.rs", "pub mod x;\npub use x::Thing;\n");
    write(
        "a/x.rs",
        "pub struct Thing;\nfn f() { let _ = \"crate::b::Y\"; let _ = '{'; }\n",
    );
    write("c.rs", "use crate::a::Thing;\n");
    // b/mod.rs defines Y and uses its child; the child uses Y: a cycle.
    let body: String = (0..120)
        .map(|k| format!("    let _v{k} = {k};\n"))
        .collect();
    write(
        "b/mod.rs",
        &format!("pub mod z;\npub struct Y;\nfn long() {{\n{body}    z::g();\n}}\n"),
    );
    write(
        "b/z.rs",
        "use super::Y;\npub fn g() -> Result<(), String> { let _ = Y; Ok(()) }\n",
    );
    let graph = Graph::of(&root);
    let cycles = graph.cycles();
    assert_eq!(cycles.len(), 1, "{:?}", cycles);
    let mut members: Vec<String> = cycles[0].iter().map(show).collect();
    members.sort();
    assert_eq!(members, ["b", "b/z"]);
    let long = long_functions(&root, MAX_FUNCTION_LINES);
    assert_eq!(long.len(), 1, "{long:?}");
    assert_eq!(long[0].3, "long");
    std::fs::remove_dir_all(&root).unwrap();
}
