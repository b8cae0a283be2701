//! Architecture check of `src/`: the parts (top-level module folders) and the one direction
//! between them, import cycles, and file length. `scripts/architecture` prints the report.
//!
//! A hand-written scanner (no syn): it drops comments, string and char literals and
//! `#[cfg(test)]` items, then resolves `use` trees and `crate::` / `super::` / `self::` /
//! child-module paths to the longest prefix that is a module of the crate (`crate::Name` through
//! lib.rs's re-exports). Imports of the root itself are no edges: it declares every module.

use std::cmp::Reverse;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Known violations while the move is under way: (from module, to module). It may only shrink:
/// an entry that is no longer a violation fails the test.
const ALLOWED: &[(&str, &str)] = &[];

/// The parts, bottom first, each with the parts it may import.
const RULES: &[(&str, &[&str])] = &[
    ("language", &[]),
    ("engine", &[]),
    ("kinds", &["language", "engine"]),
    ("scenario", &["kinds", "language", "engine"]),
    ("runs", &["scenario", "kinds", "language", "engine"]),
];
/// Modules every part may import besides its rules: the language's error type and number
/// format, which the engine's own messages use (a divergence names its time and value; a signal
/// validates its parameters with key paths). Nothing else of the language reaches the engine.
const SHARED: &[&str] = &["language::error"];
/// Files directly in `src/` (lib.rs too) belong to no part yet: their imports are not checked.
const FLAT: &str = "(flat)";
/// A longer file needs `Length: <reason>` in its first 5 lines.
const MAX_LINES: usize = 800;
/// Around the report, for `scripts/architecture`.
const BEGIN: &str = "==== architecture report ====";
const END: &str = "==== end of architecture report ====";

type Graph = BTreeMap<String, BTreeSet<String>>;

fn is_word(t: &str) -> bool {
    t.starts_with(|c: char| c.is_alphanumeric() || c == '_')
}

/// Tokens: words (identifiers, keywords, numbers), `::` and single punctuation characters.
/// Comments (nested block comments too), strings (raw, byte) and char literals are dropped.
fn lex(src: &str) -> Vec<String> {
    let c: Vec<char> = src.chars().collect();
    let at = |i: usize| c.get(i).copied().unwrap_or('\0');
    let (mut out, mut i) = (Vec::new(), 0);
    while i < c.len() {
        let start = i;
        i += 1;
        match (c[start], at(i)) {
            ('/', '/') => i = find(&c, i, '\n'),
            ('/', '*') => {
                let (mut depth, mut j) = (1, i + 1);
                while depth > 0 && j < c.len() {
                    match (c[j], at(j + 1)) {
                        ('/', '*') => (depth, j) = (depth + 1, j + 2),
                        ('*', '/') => (depth, j) = (depth - 1, j + 2),
                        _ => j += 1,
                    }
                }
                i = j;
            }
            ('"', _) => i = skip_string(&c, i, None),
            // '\n', '\'', '\u{..}'; a lifetime's quote falls through to the punctuation
            ('\'', '\\') => i = find(&c, i + 2, '\'') + 1,
            ('\'', _) if at(i + 1) == '\'' => i += 2,
            (':', ':') => {
                out.push("::".to_string());
                i += 1;
            }
            (ch, _) if ch.is_alphanumeric() || ch == '_' => {
                while at(i).is_alphanumeric() || at(i) == '_' {
                    i += 1;
                }
                let word: String = c[start..i].iter().collect();
                let hashes = c[i..].iter().take_while(|&&h| h == '#').count();
                if matches!(word.as_str(), "r" | "br" | "cr") && at(i + hashes) == '"' {
                    i = skip_string(&c, i + hashes + 1, Some(hashes));
                } else {
                    out.push(word); // `b`/`c` before a string or char: a harmless stray word
                }
            }
            ('$', _) => {} // `$crate::x` in a macro is `crate::x`
            (ch, _) if !ch.is_whitespace() => out.push(ch.to_string()),
            _ => {}
        }
    }
    out
}

/// The index of the first `ch` from `i` on, or the end.
fn find(c: &[char], i: usize, ch: char) -> usize {
    c.iter()
        .skip(i)
        .position(|&x| x == ch)
        .map_or(c.len(), |n| i + n)
}

/// From after an opening quote to after the closing one; a raw string (`hashes` given) has no
/// escapes and ends at a quote followed by as many `#`.
fn skip_string(c: &[char], mut i: usize, raw: Option<usize>) -> usize {
    while i < c.len() {
        match (c[i], raw) {
            ('\\', None) => i += 2,
            ('"', None) => return i + 1,
            ('"', Some(n)) if c[i + 1..].iter().take(n).filter(|&&h| h == '#').count() == n => {
                return i + 1 + n
            }
            _ => i += 1,
        }
    }
    i
}

/// What one file refers to.
#[derive(Default)]
struct Scan {
    /// Paths below the crate root, each with the name its `use` binds ("" for a path in code).
    paths: Vec<(Vec<String>, String)>,
    /// Children declared `#[cfg(test)] mod name;`: left out of the graph.
    test_mods: Vec<String>,
}

/// `here`: the file's module; `children`: the names of its child modules.
fn scan(t: &[String], here: &[String], children: &BTreeSet<String>) -> Scan {
    let tok = |i: usize| t.get(i).map_or("", String::as_str);
    let (mut s, mut i, mut depth) = (Scan::default(), 0, 0);
    let mut inline: Vec<(String, i32)> = Vec::new(); // open `mod name {`, at their depth
    while i < t.len() {
        let mut cur = here.to_vec();
        cur.extend(inline.iter().map(|m| m.0.clone()));
        // A path as written → below the root; None: another crate, a type, a local name.
        let resolve = |written: &[String]| -> Option<Vec<String>> {
            let mut abs = match written[0].as_str() {
                "crate" => vec![],
                "self" | "super" => cur.clone(),
                w if inline.is_empty() && children.contains(w) => cur.clone(),
                _ => return None,
            };
            for seg in written {
                match seg.as_str() {
                    "super" => {
                        abs.pop()?;
                    }
                    "self" | "crate" => {}
                    _ => abs.push(seg.clone()),
                }
            }
            Some(abs)
        };
        let cfg_test = ["[", "cfg", "(", "test", ")", "]"];
        if tok(i) == "#" && t[i + 1..].iter().take(6).map(String::as_str).eq(cfg_test) {
            // Skip the item: to its `;` (`,` for a field), past the `}` closing its first block, or
            // to the `}` closing the block it is in.
            let (mut j, mut d) = (i + 7, 0);
            while j < t.len() && !(d == 0 && matches!(tok(j), ";" | "," | "}")) {
                match tok(j) {
                    "(" | "[" | "{" => d += 1,
                    ")" | "]" | "}" => d -= 1,
                    _ => {}
                }
                j += 1;
                if d == 0 && tok(j - 1) == "}" {
                    break;
                }
            }
            if tok(j) == ";" && tok(j - 2) == "mod" {
                s.test_mods.push(t[j - 1].clone());
            }
            i = j;
        } else if tok(i) == "mod" && tok(i + 2) == "{" {
            inline.push((t[i + 1].clone(), depth));
            i += 2;
        } else if tok(i) == "{" || tok(i) == "}" {
            depth += if tok(i) == "{" { 1 } else { -1 };
            if inline.last().is_some_and(|m| m.1 == depth) {
                inline.pop();
            }
            i += 1;
        } else if tok(i) == "use" {
            let (leaves, next) = use_tree(t, i + 1);
            s.paths.extend(
                leaves
                    .into_iter()
                    .filter_map(|(p, n)| Some((resolve(&p)?, n))),
            );
            i = next;
        } else if is_word(tok(i))
            && tok(i + 1) == "::"
            && !matches!(tok(i.wrapping_sub(1)), "::" | ".")
        {
            // A path's first segment (not in `<T>::f`, `::std::x` or a method's `.f::<T>`).
            let mut written = vec![t[i].clone()];
            while tok(i + 1) == "::" && is_word(tok(i + 2)) {
                written.push(t[i + 2].clone());
                i += 2;
            }
            s.paths
                .extend(resolve(&written).map(|p| (p, String::new())));
            i += 1;
        } else {
            i += 1;
        }
    }
    s
}

/// The leaves of the use tree from `i` (paths as written, the names they bind), and the index
/// after its `;`.
fn use_tree(t: &[String], mut i: usize) -> (Vec<(Vec<String>, String)>, usize) {
    let (mut out, mut path, mut open, mut name) = (vec![], Vec::<String>::new(), vec![], None);
    while i < t.len() {
        match t[i].as_str() {
            "{" => {
                open.push(path.len());
                name = None;
            }
            "," | "}" | ";" => {
                out.extend(name.take().map(|n| (path.clone(), n)));
                if t[i] == "}" {
                    open.pop();
                }
                path.truncate(open.last().copied().unwrap_or(0));
                if t[i] == ";" {
                    break;
                }
            }
            "as" => (name, i) = (t.get(i + 1).cloned(), i + 1),
            "*" => name = Some(String::new()),
            "self" if !path.is_empty() => name = path.last().cloned(),
            "::" if path.is_empty() => path.push("::".to_string()), // `::name`: another crate
            "::" => {}
            w => {
                path.push(w.to_string());
                name = Some(w.to_string());
            }
        }
        i += 1;
    }
    (out, i + 1)
}

/// Strongly connected components (Kosaraju), largest first, each sorted.
fn sccs(g: &Graph) -> Vec<Vec<String>> {
    fn dfs<'a>(
        g: &BTreeMap<&'a str, Vec<&'a str>>,
        v: &'a str,
        seen: &mut BTreeSet<&'a str>,
        out: &mut Vec<&'a str>,
    ) {
        if seen.insert(v) {
            for &w in &g[v] {
                dfs(g, w, seen, out);
            }
            out.push(v);
        }
    }
    let fwd: BTreeMap<&str, Vec<&str>> = g
        .iter()
        .map(|(v, ds)| (v.as_str(), ds.iter().map(String::as_str).collect()))
        .collect();
    let mut rev: BTreeMap<&str, Vec<&str>> = g.keys().map(|v| (v.as_str(), vec![])).collect();
    for (v, ds) in &fwd {
        for w in ds {
            rev.get_mut(w).expect("every node is a key").push(v);
        }
    }
    let (mut seen, mut order) = (BTreeSet::new(), Vec::new());
    for v in fwd.keys() {
        dfs(&fwd, v, &mut seen, &mut order);
    }
    seen.clear();
    let mut out: Vec<Vec<String>> = Vec::new();
    for v in order.iter().rev() {
        let mut comp = Vec::new();
        dfs(&rev, v, &mut seen, &mut comp);
        comp.sort();
        out.extend((!comp.is_empty()).then(|| comp.iter().map(|m| m.to_string()).collect()));
    }
    out.sort_by_key(|c| Reverse(c.len()));
    out
}

/// A file's part: the part folder it lies in under `src/`, else `FLAT` (`src/scenario.rs` is flat,
/// `src/scenario/mod.rs` is not).
fn part(file: &str) -> &str {
    let dir = file.split_once('/').map_or("", |(dir, _)| dir);
    RULES.iter().find(|r| r.0 == dir).map_or(FLAT, |r| r.0)
}

fn rs_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for path in std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()) {
        if path.is_dir() {
            rs_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

#[test]
fn parts_import_downwards_without_cycles_and_files_stay_short() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut paths = Vec::new();
    rs_files(&src, &mut paths);
    paths.sort();
    // (module, file, text): src/a/b.rs → a::b, src/a/mod.rs → a, src/lib.rs → the root ([]).
    let files: Vec<(Vec<String>, String, String)> = paths
        .iter()
        .map(|p| {
            let rel = p.strip_prefix(&src).unwrap();
            let mut segs: Vec<String> = rel
                .with_extension("")
                .iter()
                .map(|s| s.to_string_lossy().into())
                .collect();
            if segs.last().is_some_and(|s| s == "mod") || segs == ["lib"] {
                segs.pop();
            }
            (
                segs,
                rel.to_string_lossy().replace('\\', "/"),
                std::fs::read_to_string(p).unwrap(),
            )
        })
        .collect();
    let all: BTreeSet<&[String]> = files.iter().map(|f| f.0.as_slice()).collect();
    let scans: Vec<Scan> = files
        .iter()
        .map(|(segs, _, text)| {
            let children = all
                .iter()
                .filter(|m| m.len() == segs.len() + 1 && m.starts_with(segs));
            scan(
                &lex(text),
                segs,
                &children.map(|m| m[segs.len()].clone()).collect(),
            )
        })
        .collect();
    let root = files
        .iter()
        .position(|f| f.0.is_empty())
        .expect("src/lib.rs");
    let reexports: BTreeMap<&str, &[String]> = scans[root]
        .paths
        .iter()
        .map(|(p, n)| (n.as_str(), &p[..]))
        .collect();
    let longest = |p: &[String]| {
        (0..=p.len())
            .rev()
            .map(|k| p[..k].to_vec())
            .find(|m| all.contains(&m[..]))
    };
    let owner = |p: &[String]| match longest(p).unwrap_or_default() {
        m if m.is_empty() && !p.is_empty() => reexports.get(p[0].as_str()).and_then(|q| longest(q)),
        m => Some(m),
    };
    let test_only: Vec<Vec<String>> = files
        .iter()
        .zip(&scans)
        .flat_map(|((segs, ..), s)| {
            s.test_mods
                .iter()
                .map(|m| [&segs[..], std::slice::from_ref(m)].concat())
        })
        .collect();
    let counted = |m: &[String]| !m.is_empty() && !test_only.iter().any(|t| m.starts_with(t));

    // module → (file, lines, whether its first 5 lines give a `Length:` reason, imports).
    let mut modules: BTreeMap<String, (String, usize, bool, BTreeSet<String>)> = BTreeMap::new();
    for ((segs, file, text), s) in files.iter().zip(&scans) {
        if segs.is_empty() || counted(segs) {
            let deps = s
                .paths
                .iter()
                .filter_map(|(p, _)| owner(p))
                .filter(|m| m != segs && counted(m));
            let why = |l: &str| {
                l.split_once("Length:")
                    .is_some_and(|(_, why)| !why.trim().is_empty())
            };
            let name = if segs.is_empty() {
                "crate".to_string()
            } else {
                segs.join("::")
            };
            let deps = deps.map(|m| m.join("::")).collect();
            modules.insert(
                name,
                (
                    file.clone(),
                    text.lines().count(),
                    text.lines().take(5).any(why),
                    deps,
                ),
            );
        }
    }

    // Checks: part directions (flat files unchecked), part cycles, stale allowlist, length.
    let allowed: BTreeSet<(String, String)> = ALLOWED
        .iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect();
    let (mut failures, mut violations) = (Vec::new(), BTreeSet::new());
    let mut part_edges: BTreeMap<(&str, &str), usize> = BTreeMap::new();
    let mut part_graph = Graph::new();
    for (m, (.., deps)) in &modules {
        for d in deps {
            let (pm, pd) = (part(&modules[m].0), part(&modules[d].0));
            let edge = (m.clone(), d.clone());
            if pm == pd {
                continue;
            }
            *part_edges.entry((pm, pd)).or_default() += 1;
            if pm == FLAT || pd == FLAT {
                continue;
            }
            if !SHARED.contains(&d.as_str())
                && !RULES.iter().any(|r| r.0 == pm && r.1.contains(&pd))
            {
                if !allowed.contains(&edge) {
                    failures.push(format!(
                        "{m} ({pm}) imports {d} ({pd}): {pm} may not import {pd}"
                    ));
                }
                violations.insert(edge.clone());
            }
            if !allowed.contains(&edge) {
                part_graph.entry(pd.into()).or_default();
                part_graph.entry(pm.into()).or_default().insert(pd.into());
            }
        }
    }
    for (a, b) in allowed.difference(&violations) {
        failures.push(format!(
            "ALLOWED holds (\"{a}\", \"{b}\"), which is no longer a violation: remove it"
        ));
    }
    for cycle in sccs(&part_graph).into_iter().filter(|c| c.len() > 1) {
        failures.push(format!("parts in an import cycle: {}", cycle.join(", ")));
    }
    for (file, lines, _, _) in modules.values().filter(|m| m.1 > MAX_LINES && !m.2) {
        failures.push(format!("src/{file}: {lines} lines; split it, or give `//! Length: <reason>` in its first 5 lines"));
    }

    println!("{BEGIN}");
    let total: usize = modules.values().map(|m| m.1).sum();
    let imports: usize = modules.values().map(|m| m.3.len()).sum();
    println!(
        "crates/slidemode-sim/src: {} files, {total} lines, {imports} module imports",
        modules.len()
    );
    println!("\nParts          files   lines");
    for p in RULES.iter().map(|r| r.0).chain([FLAT]) {
        let of: Vec<usize> = modules
            .iter()
            .filter(|(_, m)| part(&m.0) == p)
            .map(|(_, m)| m.1)
            .collect();
        println!("  {p:<12} {:>5} {:>7}", of.len(), of.iter().sum::<usize>());
    }
    println!("\nImports between parts (module pairs)");
    for ((a, b), n) in &part_edges {
        println!("  {a} -> {b}: {n}");
    }
    println!("\nLargest files");
    let mut by_size: Vec<_> = modules.values().collect();
    by_size.sort_by_key(|m| Reverse(m.1));
    for (file, lines, ..) in by_size.iter().take(10) {
        println!("  {lines:>5}  src/{file}");
    }
    println!("\nImport cycles (module SCCs with more than one member)");
    let graph: Graph = modules
        .iter()
        .map(|(m, i)| (m.clone(), i.3.clone()))
        .collect();
    let all_cycles: Vec<Vec<String>> = sccs(&graph).into_iter().filter(|c| c.len() > 1).collect();
    // A family of kinds is one registry module and its kind files: the registry declares each
    // kind, each kind implements the registry's trait. That cycle is the design, listed apart.
    let family = |c: &Vec<String>| {
        c.iter().any(|head| {
            c.iter()
                .all(|m| m == head || m.starts_with(&format!("{head}::")))
        })
    };
    let (families, cycles): (Vec<_>, Vec<_>) = all_cycles.into_iter().partition(family);
    println!(
        "  families of kinds (a registry and its kind files, one unit by design): {}",
        families
            .iter()
            .map(|c| format!("{} ({} kinds)", c[0], c.len() - 1))
            .collect::<Vec<_>>()
            .join(", ")
    );
    for (k, c) in cycles.iter().enumerate() {
        let lines: usize = c.iter().map(|m| modules[m].1).sum();
        println!("  {}: {} modules, {lines} lines:", k + 1, c.len());
        let mut row = String::new();
        for m in c {
            if row.len() + m.len() > 90 {
                println!("    {}", row.trim_end());
                row.clear();
            }
            row += &format!("{m}, ");
        }
        println!("    {}", row.trim_end_matches([',', ' ']));
    }
    if cycles.is_empty() {
        println!("  none");
    }
    let left_out: Vec<String> = test_only.iter().map(|m| m.join("::")).collect();
    println!(
        "\nLeft out (declared #[cfg(test)]): {}",
        left_out.join(", ")
    );
    match failures.is_empty() {
        true => println!("\nResult: ok"),
        false => println!("\nResult: FAILED\n  - {}", failures.join("\n  - ")),
    }
    println!("{END}");
    assert!(
        failures.is_empty(),
        "architecture check failed:\n{}",
        failures.join("\n")
    );
}
