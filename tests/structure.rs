//! The structure checks itself: no file-level import cycle in either crate, every module named
//! in the architecture, no function in the core over 150 lines, threads spawned in one place.
//!
//! A small scanner over the sources (comments, strings and `#[cfg(test)]` modules removed): each
//! file is a module; a path `crate::…`, `super::…`, `self::…` or one through a child module is an
//! edge to the file that defines what it names, following a folder's `pub use` re-exports to the
//! file that holds the item.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// A crate's modules: path (`linkage::locus`) → its source, cleaned.
struct Crate {
    name: &'static str,
    modules: BTreeMap<Vec<String>, Module>,
}

struct Module {
    file: PathBuf,
    /// The source without comments, strings and test modules.
    code: String,
    /// Child modules declared with `mod`.
    children: BTreeSet<String>,
    /// Names this module re-exports (`pub use a::b::Name`): name → absolute path.
    reexports: BTreeMap<String, Vec<String>>,
    /// Every path this module uses, absolute.
    paths: Vec<Vec<String>>,
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Removes comments, string and char literals (their contents), keeping line breaks.
fn strip(src: &str) -> String {
    let b: Vec<char> = src.chars().collect();
    let mut out = String::with_capacity(src.len());
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        let next = b.get(i + 1).copied().unwrap_or('\0');
        if c == '/' && next == '/' {
            while i < b.len() && b[i] != '\n' {
                i += 1;
            }
        } else if c == '/' && next == '*' {
            let mut depth = 0;
            while i < b.len() {
                if b[i] == '/' && b.get(i + 1) == Some(&'*') {
                    depth += 1;
                    i += 2;
                } else if b[i] == '*' && b.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    if b[i] == '\n' {
                        out.push('\n');
                    }
                    i += 1;
                }
            }
        } else if c == 'r' && (next == '"' || (next == '#' && !b[i.saturating_sub(1)].is_alphanumeric())) {
            // Raw string r"…" or r#"…"#.
            let mut j = i + 1;
            let mut hashes = 0;
            while j < b.len() && b[j] == '#' {
                hashes += 1;
                j += 1;
            }
            if j < b.len() && b[j] == '"' && (i == 0 || !(b[i - 1].is_alphanumeric() || b[i - 1] == '_')) {
                j += 1;
                loop {
                    if j >= b.len() {
                        break;
                    }
                    if b[j] == '"' && (0..hashes).all(|h| b.get(j + 1 + h) == Some(&'#')) {
                        j += 1 + hashes;
                        break;
                    }
                    if b[j] == '\n' {
                        out.push('\n');
                    }
                    j += 1;
                }
                out.push_str("\"\"");
                i = j;
            } else {
                out.push(c);
                i += 1;
            }
        } else if c == '"' {
            i += 1;
            while i < b.len() && b[i] != '"' {
                if b[i] == '\\' {
                    i += 1;
                }
                if i < b.len() && b[i] == '\n' {
                    out.push('\n');
                }
                i += 1;
            }
            i += 1;
            out.push_str("\"\"");
        } else if c == '\'' {
            // A char literal ('a', '\n', '\u{..}') or a lifetime ('a).
            if next == '\\' {
                let mut j = i + 2;
                while j < b.len() && b[j] != '\'' {
                    j += 1;
                }
                i = j + 1;
                out.push_str("' '");
            } else if b.get(i + 2) == Some(&'\'') {
                i += 3;
                out.push_str("' '");
            } else {
                out.push(c);
                i += 1;
            }
        } else {
            out.push(c);
            i += 1;
        }
    }
    out
}

/// Removes `#[cfg(test)]` items (the unit tests' modules and helpers).
fn without_tests(code: &str) -> String {
    let mut out = String::new();
    let mut rest = code;
    while let Some(at) = rest.find("#[cfg(test)]") {
        out.push_str(&rest[..at]);
        let after = &rest[at..];
        // The item ends at its matching closing brace, or at a `;` before any brace.
        let bytes = after.as_bytes();
        let mut depth = 0i32;
        let mut end = after.len();
        for (k, &ch) in bytes.iter().enumerate() {
            match ch {
                b'{' => depth += 1,
                b'}' => {
                    depth -= 1;
                    if depth == 0 {
                        end = k + 1;
                        break;
                    }
                }
                b';' if depth == 0 => {
                    end = k + 1;
                    break;
                }
                _ => {}
            }
        }
        out.extend(after[..end].chars().filter(|&c| c == '\n'));
        rest = &after[end..];
    }
    out.push_str(rest);
    out
}

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Ident(String),
    Sep,
    Open,
    Close,
    Comma,
    Semi,
    Star,
    Other,
}

fn tokens(code: &str) -> Vec<Tok> {
    let b: Vec<char> = code.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        if c.is_alphabetic() || c == '_' {
            let s = i;
            while i < b.len() && (b[i].is_alphanumeric() || b[i] == '_') {
                i += 1;
            }
            let word: String = b[s..i].iter().collect();
            let word = word.strip_prefix("r#").map(str::to_string).unwrap_or(word);
            out.push(Tok::Ident(word));
            continue;
        }
        if c.is_ascii_digit() {
            while i < b.len() && (b[i].is_alphanumeric() || b[i] == '_' || b[i] == '.') {
                i += 1;
            }
            out.push(Tok::Other);
            continue;
        }
        match c {
            ':' if b.get(i + 1) == Some(&':') => {
                out.push(Tok::Sep);
                i += 2;
                continue;
            }
            '{' => out.push(Tok::Open),
            '}' => out.push(Tok::Close),
            ',' => out.push(Tok::Comma),
            ';' => out.push(Tok::Semi),
            '*' => out.push(Tok::Star),
            c if c.is_whitespace() => {}
            _ => out.push(Tok::Other),
        }
        i += 1;
    }
    out
}

/// A `use` tree from `toks[i]` (after `use`): the paths it names, relative as written.
fn use_tree(toks: &[Tok], i: &mut usize, prefix: Vec<String>, out: &mut Vec<(Vec<String>, Option<String>)>) {
    let mut path = prefix;
    loop {
        match toks.get(*i) {
            Some(Tok::Ident(w)) if w == "as" => {
                *i += 1;
                let alias = match toks.get(*i) {
                    Some(Tok::Ident(a)) => Some(a.clone()),
                    _ => None,
                };
                *i += 1;
                out.push((path, alias));
                return;
            }
            Some(Tok::Ident(w)) => {
                path.push(w.clone());
                *i += 1;
                if toks.get(*i) == Some(&Tok::Sep) {
                    *i += 1;
                    continue;
                }
                if matches!(toks.get(*i), Some(Tok::Ident(a)) if a == "as") {
                    continue;
                }
                out.push((path, None));
                return;
            }
            Some(Tok::Star) => {
                *i += 1;
                path.push("*".into());
                out.push((path, None));
                return;
            }
            Some(Tok::Open) => {
                *i += 1;
                loop {
                    match toks.get(*i) {
                        Some(Tok::Close) => {
                            *i += 1;
                            return;
                        }
                        Some(Tok::Comma) => *i += 1,
                        None => return,
                        _ => use_tree(toks, i, path.clone(), out),
                    }
                }
            }
            _ => return,
        }
    }
}

/// Makes a written path absolute from module `at`: `crate::`, `super::`, `self::`, a child
/// module, or (in a `use`) a sibling name. `None`: another crate or a local name.
fn absolute(at: &[String], path: &[String], children: &BTreeSet<String>) -> Option<Vec<String>> {
    let first = path.first()?;
    let mut base: Vec<String> = at.to_vec();
    let mut rest = path;
    match first.as_str() {
        "crate" => {
            base.clear();
            rest = &path[1..];
        }
        "self" => rest = &path[1..],
        "super" => {
            while rest.first().map(String::as_str) == Some("super") {
                base.pop()?;
                rest = &rest[1..];
            }
        }
        w if children.contains(w) => {}
        _ => return None,
    }
    base.extend(rest.iter().cloned());
    Some(base)
}

fn scan_crate(name: &'static str, src: &Path) -> Crate {
    let mut modules = BTreeMap::new();
    for (rel, p) in sources(src) {
        let mut segs: Vec<String> = rel.split('/').map(str::to_string).collect();
        let last = segs.pop().expect("a file name");
        let stem = last.trim_end_matches(".rs").to_string();
        if !(stem == "mod" || (segs.is_empty() && (stem == "lib" || stem == "main"))) {
            segs.push(stem);
        }
        if segs.is_empty() && last == "main.rs" {
            continue; // the binary: a crate of its own over the library
        }
        let text = std::fs::read_to_string(&p).expect("readable source");
        let code = without_tests(&strip(&text));
        modules.insert(
            segs,
            Module { file: p.clone(), code, children: BTreeSet::new(), reexports: BTreeMap::new(), paths: Vec::new() },
        );
    }
    let keys: Vec<Vec<String>> = modules.keys().cloned().collect();
    for key in &keys {
        let m = modules.get_mut(key).expect("a module");
        let toks = tokens(&m.code);
        for w in toks.windows(3) {
            if let [Tok::Ident(kw), Tok::Ident(child), Tok::Semi] = w
                && kw == "mod"
            {
                m.children.insert(child.clone());
            }
        }
        let mut i = 0;
        let mut paths = Vec::new();
        let mut reexports = BTreeMap::new();
        while i < toks.len() {
            if toks[i] == Tok::Ident("use".into()) {
                let public = i > 0 && toks[i - 1] == Tok::Ident("pub".into())
                    || i > 3 && toks[i - 4] == Tok::Ident("pub".into()) && toks[i - 1] == Tok::Other;
                i += 1;
                let mut tree = Vec::new();
                use_tree(&toks, &mut i, Vec::new(), &mut tree);
                for (p, alias) in tree {
                    let Some(abs) = absolute(key, &p, &m.children) else { continue };
                    let abs: Vec<String> = if abs.last().map(String::as_str) == Some("self") {
                        abs[..abs.len() - 1].to_vec()
                    } else {
                        abs
                    };
                    if public
                        && let Some(last) = alias.or_else(|| abs.last().cloned())
                        && last != "*"
                    {
                        reexports.insert(last, abs.clone());
                    }
                    paths.push(abs);
                }
                continue;
            }
            // A path in code: `crate::…`, `super::…`, `self::…`, `child::…`.
            if let Tok::Ident(w) = &toks[i]
                && toks.get(i + 1) == Some(&Tok::Sep)
                && (i == 0 || toks[i - 1] != Tok::Sep)
                && (w == "crate" || w == "super" || w == "self" || m.children.contains(w))
            {
                let mut p = vec![w.clone()];
                let mut j = i + 1;
                while toks.get(j) == Some(&Tok::Sep) {
                    match toks.get(j + 1) {
                        Some(Tok::Ident(n)) => {
                            p.push(n.clone());
                            j += 2;
                        }
                        _ => break,
                    }
                }
                if let Some(abs) = absolute(key, &p, &m.children) {
                    paths.push(abs);
                }
                i = j;
                continue;
            }
            i += 1;
        }
        m.paths = paths;
        m.reexports = reexports;
    }
    Crate { name, modules }
}

impl Crate {
    /// The file an absolute path lands in: the longest module prefix, then through re-exports.
    fn resolve(&self, path: &[String], depth: usize) -> Option<Vec<String>> {
        let n = (0..=path.len()).rev().find(|&n| self.modules.contains_key(&path[..n]))?;
        let module = path[..n].to_vec();
        if depth < 8
            && let Some(name) = path.get(n)
            && let Some(target) = self.modules[&module].reexports.get(name)
            && target.as_slice() != path
        {
            let mut t = target.clone();
            t.extend(path[n + 1..].iter().cloned());
            return self.resolve(&t, depth + 1).or(Some(module));
        }
        Some(module)
    }

    fn edges(&self) -> BTreeMap<Vec<String>, BTreeSet<Vec<String>>> {
        let mut edges: BTreeMap<Vec<String>, BTreeSet<Vec<String>>> = BTreeMap::new();
        for (key, m) in &self.modules {
            let set = edges.entry(key.clone()).or_default();
            for p in &m.paths {
                let p: Vec<String> = p.iter().filter(|s| *s != "*").cloned().collect();
                if let Some(target) = self.resolve(&p, 0)
                    && &target != key
                {
                    set.insert(target);
                }
            }
        }
        edges
    }

    /// The strongly connected components with more than one module (Tarjan).
    fn cycles(&self) -> Vec<Vec<String>> {
        let edges = self.edges();
        let names: Vec<&Vec<String>> = edges.keys().collect();
        let index_of: BTreeMap<&Vec<String>, usize> = names.iter().enumerate().map(|(i, k)| (*k, i)).collect();
        let adj: Vec<Vec<usize>> =
            names.iter().map(|k| edges[*k].iter().filter_map(|t| index_of.get(t).copied()).collect()).collect();
        let n = names.len();
        let (mut index, mut low, mut on) = (vec![usize::MAX; n], vec![0; n], vec![false; n]);
        let (mut stack, mut out, mut next) = (Vec::new(), Vec::new(), 0);
        fn visit(
            v: usize,
            adj: &[Vec<usize>],
            st: (&mut [usize], &mut [usize], &mut [bool]),
            stack: &mut Vec<usize>,
            next: &mut usize,
            out: &mut Vec<Vec<usize>>,
        ) {
            let (index, low, on) = st;
            index[v] = *next;
            low[v] = *next;
            *next += 1;
            stack.push(v);
            on[v] = true;
            for &w in &adj[v] {
                if index[w] == usize::MAX {
                    visit(w, adj, (&mut *index, &mut *low, &mut *on), stack, next, out);
                    low[v] = low[v].min(low[w]);
                } else if on[w] {
                    low[v] = low[v].min(index[w]);
                }
            }
            if low[v] == index[v] {
                let mut comp = Vec::new();
                while let Some(w) = stack.pop() {
                    on[w] = false;
                    comp.push(w);
                    if w == v {
                        break;
                    }
                }
                if comp.len() > 1 {
                    out.push(comp);
                }
            }
        }
        let mut comps = Vec::new();
        for v in 0..n {
            if index[v] == usize::MAX {
                visit(v, &adj, (&mut index, &mut low, &mut on), &mut stack, &mut next, &mut comps);
            }
        }
        for comp in comps {
            let mut c: Vec<String> = comp.iter().map(|&i| module_name(self.name, names[i])).collect();
            c.sort();
            out.push(c);
        }
        out
    }
}

fn module_name(krate: &str, path: &[String]) -> String {
    if path.is_empty() { krate.to_string() } else { format!("{krate}::{}", path.join("::")) }
}

fn crates() -> Vec<Crate> {
    vec![scan_crate("poise_core", &root().join("core/src")), scan_crate("poise_app", &root().join("app/src"))]
}

#[test]
fn no_file_level_import_cycle() {
    let mut found = Vec::new();
    for c in crates() {
        assert!(c.modules.len() > 20, "{}: the scanner found only {} modules", c.name, c.modules.len());
        for cycle in c.cycles() {
            found.push(format!("{} modules import each other: {}", cycle.len(), cycle.join(", ")));
        }
    }
    assert!(found.is_empty(), "import cycles:\n{}", found.join("\n"));
}

#[test]
fn the_scanner_sees_a_cycle() {
    // Two files that import each other, through a folder's re-export.
    let dir = std::env::temp_dir().join(format!("poise-structure-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("a")).expect("temp folder");
    std::fs::write(dir.join("lib.rs"), "pub mod a;\npub mod b;\n").expect("write");
    std::fs::write(dir.join("a/mod.rs"), "mod x;\npub use x::Thing;\n").expect("write");
    std::fs::write(dir.join("a/x.rs"), "// crate::b::Other in a comment\npub struct Thing(crate::b::Other);\n")
        .expect("write");
    std::fs::write(dir.join("b.rs"), "use crate::a::Thing;\npub struct Other;\nfn f(_: Thing) {}\n").expect("write");
    let c = scan_crate("t", &dir);
    assert_eq!(c.cycles(), vec![vec!["t::a::x".to_string(), "t::b".to_string()]]);
    // Without the use in code, none.
    std::fs::write(dir.join("a/x.rs"), "pub struct Thing;\nconst S: &str = \"crate::b::Other\";\n").expect("write");
    assert!(scan_crate("t", &dir).cycles().is_empty());
    let _ = std::fs::remove_dir_all(&dir);
}

/// The first sentence of a module's `//!` doc (its lines joined), or what it lacks.
fn module_summary(file: &Path) -> String {
    let src = std::fs::read_to_string(file).expect("module source");
    let doc: Vec<&str> = src
        .lines()
        .skip_while(|l| l.starts_with("#![") || l.trim().is_empty())
        .map_while(|l| l.trim_start().strip_prefix("//!"))
        .map(str::trim)
        .skip_while(|l| l.is_empty() || l.starts_with('#'))
        .take_while(|l| !l.is_empty())
        .collect();
    let text = doc.join(" ");
    // The sentence ends at ". " or at the doc's end (a dot inside `a.b` or `1.5` is not an end).
    let end = text.find(". ").map_or(text.len(), |i| i + 1);
    let first = text[..end].trim();
    if first.is_empty() { "(no module doc)".to_string() } else { first.to_string() }
}

/// ARCHITECTURE.md's module index: every module of both crates by its full path (not a leaf
/// name, which `panel` or `window` would share with many), with its doc's first sentence.
fn module_index() -> String {
    let mut out = String::new();
    for c in crates() {
        for (key, m) in &c.modules {
            out.push_str(&format!("- `{}` — {}\n", module_name(c.name, key), module_summary(&m.file)));
        }
    }
    out
}

const INDEX_START: &str = "<!-- module index: written by POISE_WRITE_MODULE_INDEX=1 cargo test -p poise-core --test core_suite structure::every_module -->\n";
const INDEX_END: &str = "<!-- end of the module index -->";

/// Every module is in ARCHITECTURE.md's index by its full path, and the index lists no module
/// that is gone; a module without a doc fails. The index is regenerated by the command in its
/// first line and reviewed as a diff, never patched by hand.
#[test]
fn every_module_is_named_in_the_architecture() {
    let path = root().join("ARCHITECTURE.md");
    let arch = std::fs::read_to_string(&path).expect("ARCHITECTURE.md");
    let index = module_index();
    let (Some(a), Some(b)) = (arch.find(INDEX_START), arch.find(INDEX_END)) else {
        panic!("ARCHITECTURE.md has no module index between {INDEX_START:?} and {INDEX_END:?}");
    };
    let written = &arch[a + INDEX_START.len()..b];
    if std::env::var_os("POISE_WRITE_MODULE_INDEX").is_some() {
        let new = format!("{}{}{index}{}", &arch[..a], INDEX_START, &arch[b..]);
        std::fs::write(&path, new).expect("write ARCHITECTURE.md");
        return;
    }
    let undocumented: Vec<&str> = index.lines().filter(|l| l.ends_with("(no module doc)")).collect();
    assert!(undocumented.is_empty(), "modules without a //! doc:\n{}", undocumented.join("\n"));
    let (want, have): (BTreeSet<&str>, BTreeSet<&str>) = (index.lines().collect(), written.lines().collect());
    let missing: Vec<&&str> = want.difference(&have).collect();
    let stale: Vec<&&str> = have.difference(&want).collect();
    assert!(
        missing.is_empty() && stale.is_empty(),
        "ARCHITECTURE.md's module index is not the code's (regenerate it: {}):\nmissing:\n{}\nnot in the code:\n{}",
        INDEX_START.trim_start_matches("<!-- ").trim_end_matches(" -->\n"),
        missing.iter().map(|l| l.to_string()).collect::<Vec<_>>().join("\n"),
        stale.iter().map(|l| l.to_string()).collect::<Vec<_>>().join("\n")
    );
}

#[test]
fn a_module_summary_is_its_docs_first_sentence() {
    let dir = std::env::temp_dir().join(format!("poise-summary-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp folder");
    let f = dir.join("m.rs");
    std::fs::write(&f, "//! The `a.b` of 1.5 mm, one\n//! line on. And more.\n//!\n//! Later.\nfn f() {}\n")
        .expect("write");
    assert_eq!(module_summary(&f), "The `a.b` of 1.5 mm, one line on.");
    std::fs::write(&f, "#![allow(x)]\n\n//!\n//! # Heading\n//! Only this\n").expect("write");
    assert_eq!(module_summary(&f), "Only this");
    std::fs::write(&f, "use x;\n").expect("write");
    assert_eq!(module_summary(&f), "(no module doc)");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every function of a source file with its length in lines (from its signature to the brace
/// that closes its body), parsed with `syn`: free functions, methods in `impl` blocks and
/// trait methods with a default body, in every module of the file (test modules too), whatever
/// their signature holds (`[f64; 2]`, `where` clauses, attributes). `None` where the file does
/// not parse.
fn function_lengths(code: &str) -> Option<Vec<(String, usize)>> {
    use syn::visit::Visit;
    struct Lengths(Vec<(String, usize)>);
    fn lines(span: proc_macro2::Span) -> usize {
        span.end().line + 1 - span.start().line
    }
    impl<'ast> Visit<'ast> for Lengths {
        fn visit_item_fn(&mut self, f: &'ast syn::ItemFn) {
            let span = syn::spanned::Spanned::span(&f.sig).join(syn::spanned::Spanned::span(&f.block));
            self.0.push((f.sig.ident.to_string(), span.map_or(0, lines)));
            syn::visit::visit_item_fn(self, f);
        }
        fn visit_impl_item_fn(&mut self, f: &'ast syn::ImplItemFn) {
            let span = syn::spanned::Spanned::span(&f.sig).join(syn::spanned::Spanned::span(&f.block));
            self.0.push((f.sig.ident.to_string(), span.map_or(0, lines)));
            syn::visit::visit_impl_item_fn(self, f);
        }
        fn visit_trait_item_fn(&mut self, f: &'ast syn::TraitItemFn) {
            if let Some(b) = &f.default {
                let span = syn::spanned::Spanned::span(&f.sig).join(syn::spanned::Spanned::span(b));
                self.0.push((f.sig.ident.to_string(), span.map_or(0, lines)));
            }
            syn::visit::visit_trait_item_fn(self, f);
        }
    }
    let file = syn::parse_file(code).ok()?;
    let mut v = Lengths(Vec::new());
    v.visit_file(&file);
    Some(v.0)
}

/// Every `.rs` file under `dir`, with its path relative to `dir` (`/` separated).
fn sources(dir: &Path) -> Vec<(String, PathBuf)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).expect("source folder").flatten() {
            let p = e.path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                let rel = p.strip_prefix(dir).expect("under the folder").to_string_lossy().replace('\\', "/");
                out.push((rel, p));
            }
        }
    }
    out.sort();
    out
}

/// Every source under `dir` (from the root, `/` separated) read and handed to `check`, with its
/// path relative to `dir`; the files `check` cannot parse (`None`) come back by name, so that a
/// check fails on them rather than passing them unseen.
fn each_source<T>(dir: &str, mut check: impl FnMut(&str, &str) -> Option<T>) -> (Vec<(String, T)>, Vec<String>) {
    let (mut seen, mut unparsed) = (Vec::new(), Vec::new());
    for (rel, path) in sources(&root().join(dir)) {
        let code = std::fs::read_to_string(&path).expect("readable source");
        match check(&rel, &code) {
            Some(t) => seen.push((rel, t)),
            None => unparsed.push(format!("{dir}/{rel}: does not parse")),
        }
    }
    (seen, unparsed)
}

/// Issue 38 §2: no function in either crate over 150 lines, every function seen (a file that
/// does not parse fails, rather than passing unseen).
#[test]
fn no_function_over_150_lines_in_either_crate() {
    let mut long = Vec::new();
    let mut counted = 0;
    for krate in ["core/src", "app/src"] {
        let (files, unparsed) = each_source(krate, |_, code| function_lengths(code));
        long.extend(unparsed);
        for (rel, fns) in files {
            counted += fns.len();
            long.extend(
                fns.into_iter()
                    .filter(|(_, len)| *len > 150)
                    .map(|(name, len)| format!("{krate}/{rel} {name}: {len} lines")),
            );
        }
    }
    assert!(counted > 1500, "only {counted} functions seen");
    assert!(long.is_empty(), "functions over 150 lines (split them by what they do):\n{}", long.join("\n"));
}

#[test]
fn function_lengths_count_every_signature() {
    let src = "pub fn a() {\n    let x = {\n 1 };\n}\nfn b(p: [f64; 2]) -> [f64; 2] {\n    p\n}\n\
               impl S {\n    fn c<T>(&self) where T: Copy {\n    }\n}\ntrait T {\n    fn d();\n    fn e() {}\n}\n";
    let f = function_lengths(src).expect("parses");
    assert_eq!(
        f,
        vec![("a".into(), 4), ("b".into(), 3), ("c".into(), 2), ("e".into(), 1)],
        "a function whose signature holds `;` is counted too"
    );
}

/// The tools, by their folders under `app/src/tools/`.
fn tool_names() -> BTreeSet<String> {
    std::fs::read_dir(root().join("app/src/tools"))
        .expect("app/src/tools")
        .flatten()
        .filter(|e| e.path().is_dir())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect()
}

/// Where a source names a tool: a path through `tools::NAME` (in a `use` too) or the field
/// `tools.NAME` of the registry.
fn tool_mentions(code: &str, tools: &BTreeSet<String>) -> Option<Vec<String>> {
    use syn::visit::Visit;
    struct Mentions<'a> {
        tools: &'a BTreeSet<String>,
        found: Vec<String>,
    }
    impl<'ast> Visit<'ast> for Mentions<'_> {
        fn visit_path(&mut self, p: &'ast syn::Path) {
            let segs: Vec<String> = p.segments.iter().map(|s| s.ident.to_string()).collect();
            for w in segs.windows(2) {
                if w[0] == "tools" && self.tools.contains(&w[1]) {
                    self.found.push(format!("the path {}", segs.join("::")));
                }
            }
            syn::visit::visit_path(self, p);
        }
        fn visit_use_path(&mut self, u: &'ast syn::UsePath) {
            if u.ident == "tools" {
                let mut names = Vec::new();
                let mut stack = vec![&*u.tree];
                while let Some(t) = stack.pop() {
                    match t {
                        syn::UseTree::Path(p) => names.push(p.ident.to_string()),
                        syn::UseTree::Name(n) => names.push(n.ident.to_string()),
                        syn::UseTree::Rename(r) => names.push(r.ident.to_string()),
                        syn::UseTree::Group(g) => stack.extend(g.items.iter()),
                        syn::UseTree::Glob(_) => {}
                    }
                }
                for n in names.into_iter().filter(|n| self.tools.contains(n)) {
                    self.found.push(format!("use tools::{n}"));
                }
            }
            syn::visit::visit_use_path(self, u);
        }
        fn visit_expr_field(&mut self, f: &'ast syn::ExprField) {
            if let (syn::Member::Named(m), syn::Expr::Field(inner)) = (&f.member, &*f.base)
                && matches!(&inner.member, syn::Member::Named(t) if t == "tools")
                && self.tools.contains(&m.to_string())
            {
                self.found.push(format!("the field tools.{m}"));
            }
            syn::visit::visit_expr_field(self, f);
        }
    }
    let file = syn::parse_file(code).ok()?;
    let mut v = Mentions { tools, found: Vec::new() };
    v.visit_file(&file);
    Some(v.found)
}

/// Issue 38 §1: a tool is its folder and one line in `tools/mod.rs`; no file of the app outside
/// `app/src/tools/` names one (the workbench, the panels, the menus reach tools through the
/// registry's hooks).
#[test]
fn no_file_outside_the_tools_names_a_tool() {
    let tools = tool_names();
    assert!(tools.len() >= 11, "tools found: {tools:?}");
    let (files, mut found) =
        each_source(
            "app/src",
            |rel, code| if rel.starts_with("tools/") { Some(Vec::new()) } else { tool_mentions(code, &tools) },
        );
    for (rel, mentions) in files {
        found.extend(mentions.into_iter().map(|m| format!("app/src/{rel}: {m}")));
    }
    assert!(found.is_empty(), "files outside app/src/tools/ that name a tool:\n{}", found.join("\n"));
}

#[test]
fn the_tool_check_sees_paths_uses_and_fields() {
    let tools: BTreeSet<String> = ["bands", "steel"].iter().map(|s| s.to_string()).collect();
    let code = "use crate::tools::{Tool, bands::BandsAction};\n\
                fn f(wb: &W) { let _ = crate::tools::steel::coil_name; let _ = wb.tools.bands.view; }\n\
                fn g(wb: &W) { wb.tools.overlay(); let bands = 1; }\n";
    let m = tool_mentions(code, &tools).expect("parses");
    assert_eq!(m.len(), 3, "{m:?}");
}

/// Every string literal of a source, with its line, outside test code (`#[cfg(test)]` modules,
/// `#[test]` functions): in expressions and in macro calls (`format!`, `write!`) alike.
fn string_literals(code: &str) -> Option<Vec<(usize, String)>> {
    use syn::visit::Visit;
    struct Strings(Vec<(usize, String)>);
    fn is_test(attrs: &[syn::Attribute]) -> bool {
        attrs.iter().any(|a| {
            a.path().is_ident("test")
                || (a.path().is_ident("cfg") && a.parse_args::<syn::Ident>().is_ok_and(|i| i == "test"))
        })
    }
    fn tokens(ts: proc_macro2::TokenStream, out: &mut Vec<(usize, String)>) {
        for t in ts {
            match t {
                proc_macro2::TokenTree::Group(g) => tokens(g.stream(), out),
                proc_macro2::TokenTree::Literal(l) => {
                    if let Ok(s) = syn::parse_str::<syn::LitStr>(&l.to_string()) {
                        out.push((l.span().start().line, s.value()));
                    }
                }
                _ => {}
            }
        }
    }
    impl<'ast> Visit<'ast> for Strings {
        fn visit_item_mod(&mut self, m: &'ast syn::ItemMod) {
            if !is_test(&m.attrs) {
                syn::visit::visit_item_mod(self, m);
            }
        }
        fn visit_item_fn(&mut self, f: &'ast syn::ItemFn) {
            if !is_test(&f.attrs) {
                syn::visit::visit_item_fn(self, f);
            }
        }
        fn visit_lit_str(&mut self, s: &'ast syn::LitStr) {
            self.0.push((s.span().start().line, s.value()));
        }
        fn visit_macro(&mut self, m: &'ast syn::Macro) {
            tokens(m.tokens.clone(), &mut self.0);
        }
        fn visit_attribute(&mut self, _: &'ast syn::Attribute) {}
    }
    let file = syn::parse_file(code).ok()?;
    let mut v = Strings(Vec::new());
    v.visit_file(&file);
    Some(v.0)
}

/// What in a string is the CLI's or the window's word: a flag (`--set`), a command
/// (`poise solve`), a tab or a menu (`the Measurements tab`, `File › Export`).
fn edge_words(s: &str) -> Vec<String> {
    let mut found = Vec::new();
    let b = s.as_bytes();
    for i in 0..b.len().saturating_sub(2) {
        if b[i] == b'-'
            && b[i + 1] == b'-'
            && b[i + 2].is_ascii_lowercase()
            && (i == 0 || !b[i - 1].is_ascii_alphanumeric())
        {
            let flag: String = s[i..].chars().take_while(|c| c.is_ascii_alphanumeric() || *c == '-').collect();
            found.push(flag);
        }
    }
    if let Some(at) = s.find("poise ") {
        let next: String = s[at + 6..].chars().take_while(|c| c.is_ascii_lowercase() || *c == '-').collect();
        if !next.is_empty() {
            found.push(format!("poise {next}"));
        }
    }
    for tab in ["Linkage", "Bands", "Measurements", "Subdivision", "Robustness", "Steel springs"] {
        if s.contains(&format!("{tab} tab")) {
            found.push(format!("the {tab} tab"));
        }
    }
    for menu in ["File ›", "Edit ›", "View ›", "Design ›", "Help ›"] {
        if s.contains(menu) {
            found.push(menu.to_string());
        }
    }
    found
}

/// Issue 38 §2: the core is a library anyone can script; its strings name no CLI flag, no
/// `poise` command and no window tab or menu (the CLI and the window add their own hints).
#[test]
fn no_core_string_names_the_cli_or_the_window() {
    let (files, mut found) = each_source("core/src", |_, code| string_literals(code));
    let mut strings = 0;
    for (rel, lits) in files {
        strings += lits.len();
        for (line, s) in lits {
            for w in edge_words(&s) {
                found.push(format!("core/src/{rel}:{line}: {w} in {s:?}"));
            }
        }
    }
    assert!(strings > 1000, "only {strings} strings seen");
    assert!(found.is_empty(), "core strings that name the CLI or the window:\n{}", found.join("\n"));
}

#[test]
fn the_edge_words_are_found() {
    assert_eq!(edge_words("name fewer unknowns (--set), or solve (poise solve)"), ["--set", "poise solve"]);
    assert_eq!(edge_words("import it in the Measurements tab"), ["the Measurements tab"]);
    assert!(edge_words("a range −1 to 1, x--y, 2 -- 3").is_empty());
    let code = "fn f() -> String { format!(\"see --out {}\", 1) }\n#[cfg(test)]\nmod t { const S: &str = \"--ok\"; }\n";
    let lits = string_literals(code).expect("parses");
    assert_eq!(lits.iter().map(|(_, s)| s.as_str()).collect::<Vec<_>>(), ["see --out {}"]);
}

/// Comparisons in a source against a small float literal (`x <= 1e-9 * s`, `e.abs() < 1e-12`):
/// a tolerance deciding something, with the function it is in.
fn tolerance_comparisons(code: &str) -> Option<Vec<(String, String)>> {
    use syn::visit::Visit;
    struct Finder {
        func: Vec<String>,
        found: Vec<(String, String)>,
    }
    fn small_literal(e: &syn::Expr) -> Option<String> {
        struct Lits(Vec<String>);
        impl<'ast> Visit<'ast> for Lits {
            fn visit_lit_float(&mut self, l: &'ast syn::LitFloat) {
                if l.base10_parse::<f64>().is_ok_and(|v| v > 0.0 && v <= 1e-6) {
                    self.0.push(l.to_string());
                }
            }
        }
        let mut v = Lits(Vec::new());
        v.visit_expr(e);
        v.0.into_iter().next()
    }
    impl<'ast> Visit<'ast> for Finder {
        fn visit_item_mod(&mut self, m: &'ast syn::ItemMod) {
            let test = m
                .attrs
                .iter()
                .any(|a| a.path().is_ident("cfg") && a.parse_args::<syn::Ident>().is_ok_and(|i| i == "test"));
            if !test {
                syn::visit::visit_item_mod(self, m);
            }
        }
        fn visit_item_fn(&mut self, f: &'ast syn::ItemFn) {
            self.func.push(f.sig.ident.to_string());
            syn::visit::visit_item_fn(self, f);
            self.func.pop();
        }
        fn visit_impl_item_fn(&mut self, f: &'ast syn::ImplItemFn) {
            self.func.push(f.sig.ident.to_string());
            syn::visit::visit_impl_item_fn(self, f);
            self.func.pop();
        }
        fn visit_expr_binary(&mut self, b: &'ast syn::ExprBinary) {
            use syn::BinOp::*;
            if matches!(b.op, Lt(_) | Le(_) | Gt(_) | Ge(_))
                && let Some(l) = small_literal(&b.left).or_else(|| small_literal(&b.right))
            {
                self.found.push((self.func.last().cloned().unwrap_or_default(), l));
            }
            syn::visit::visit_expr_binary(self, b);
        }
    }
    let file = syn::parse_file(code).ok()?;
    let mut v = Finder { func: Vec::new(), found: Vec::new() };
    v.visit_file(&file);
    Some(v.found)
}

/// The app's comparisons against a small literal that decide no verdict, each with why: the
/// geometry's and the view's own guards.
const APP_GUARDS: &[(&str, &str, &str)] = &[
    ("panels/editor.rs", "handle_input", "a wheel step that changes the zoom"),
    ("scene.rs", "section_axes", "a working line of zero length has no direction"),
    ("scene.rs", "section", "a part of zero extent has no major direction"),
    ("cli/arm.rs", "run", "an elevation whose sine vanishes scales no force"),
    ("cli/design.rs", "text", "a coefficient that vanishes is not written"),
    ("tools/subdivision/live.rs", "part_outline", "points of a rigid part that coincide"),
];

/// Issue 38 §2: no float tolerance literal decides a verdict in the app: the core says pass or
/// fail (`BalanceError::met`, `SubdivisionReport::exact_over_workspace`, `within_travel`, …).
#[test]
fn no_tolerance_literal_decides_a_verdict_in_the_app() {
    let (files, mut found) = each_source("app/src", |_, code| tolerance_comparisons(code));
    let mut guards_seen = BTreeSet::new();
    for (rel, cmps) in files {
        for (func, lit) in cmps {
            if let Some(g) = APP_GUARDS.iter().find(|(f, n, _)| *f == rel && *n == func) {
                guards_seen.insert(g.1);
            } else {
                found.push(format!("app/src/{rel} {func}: compares against {lit}"));
            }
        }
    }
    assert!(found.is_empty(), "tolerances that decide in the app (ask the core):\n{}", found.join("\n"));
    for (f, n, _) in APP_GUARDS {
        assert!(guards_seen.contains(n), "{f} {n} compares against no small literal now: take it off APP_GUARDS");
    }
}

/// Issue 38 §2: no module is included by `#[path]` (a file compiled into two crates under two
/// names); what the benchmarks, examples and tests share is a crate (`poise-testdata`).
/// The structs of a source file with more than `most` named fields: (name, fields).
fn wide_structs(code: &str, most: usize) -> Option<Vec<(String, usize)>> {
    use syn::visit::Visit;
    struct Wide(Vec<(String, usize)>, usize);
    impl<'ast> Visit<'ast> for Wide {
        fn visit_item_struct(&mut self, s: &'ast syn::ItemStruct) {
            if let syn::Fields::Named(f) = &s.fields
                && f.named.len() > self.1
            {
                self.0.push((s.ident.to_string(), f.named.len()));
            }
            syn::visit::visit_item_struct(self, s);
        }
    }
    let mut v = Wide(Vec::new(), most);
    v.visit_file(&syn::parse_file(code).ok()?);
    Some(v.0)
}

/// The app's state is split by what it is for: no struct of the app holds more than 15 fields
/// (the workbench, its view and its live analysis included). The CLI's output records are
/// left out: their fields are the JSON contract scripts read, flat by design.
#[test]
fn no_struct_of_the_app_holds_more_than_15_fields() {
    let (files, unparsed) =
        each_source(
            "app/src",
            |rel, code| if rel.starts_with("cli/") { Some(Vec::new()) } else { wide_structs(code, 15) },
        );
    let mut found = unparsed;
    for (rel, wide) in files {
        found.extend(wide.into_iter().map(|(name, n)| format!("app/src/{rel}: {name} has {n} fields")));
    }
    assert!(found.is_empty(), "structs over 15 fields:\n{}", found.join("\n"));
    let sixteen: String = (0..16).map(|i| format!("f{i}: u8, ")).collect();
    assert_eq!(
        wide_structs(&format!("struct S {{ {sixteen} }} struct T {{ a: [f64; 2] }}"), 15),
        Some(vec![("S".to_string(), 16)])
    );
}

#[test]
fn no_module_is_included_by_path() {
    use syn::visit::Visit;
    struct PathMods(Vec<String>);
    impl<'ast> Visit<'ast> for PathMods {
        fn visit_item_mod(&mut self, m: &'ast syn::ItemMod) {
            if m.attrs.iter().any(|a| a.path().is_ident("path")) {
                self.0.push(m.ident.to_string());
            }
            syn::visit::visit_item_mod(self, m);
        }
    }
    let mut found = Vec::new();
    for dir in ["core", "app", "tests"] {
        let (files, unparsed) = each_source(dir, |rel, code| {
            if rel.starts_with("target/") || rel.contains("/target/") {
                return Some(Vec::new());
            }
            let mut v = PathMods(Vec::new());
            v.visit_file(&syn::parse_file(code).ok()?);
            Some(v.0)
        });
        found.extend(unparsed);
        for (rel, mods) in files {
            found.extend(mods.into_iter().map(|m| format!("{dir}/{rel}: mod {m}")));
        }
    }
    assert!(found.is_empty(), "modules included by #[path]:\n{}", found.join("\n"));
}
