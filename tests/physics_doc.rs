//! `docs/PHYSICS.md` is the project's statement of the physics it implements: every `PHYSICS §n`
//! (or `PHYSICS §n.m`, `PHYSICS.md §n`, `` `docs/PHYSICS.md` §n ``) that the code, tests, benches,
//! examples, data and the top-level documents cite must be a heading there, with a body. Lists
//! (`§4, §8`) and ranges (`§2–3`, `§7-8`) cite each of their sections.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// Where citations are looked for, relative to the package root: directories (walked) and files.
const SCANNED_DIRS: &[&str] = &[
    "src", "crates", "tests", "benches", "examples", "data", "docs",
];
const SCANNED_FILES: &[&str] = &["README.md", "ARCHITECTURE.md"];
const EXTENSIONS: &[&str] = &["rs", "toml", "md"];
/// Fewer citations than this means the scanner is broken, not that the code stopped citing.
const MIN_CITATIONS: usize = 50;
/// Least non-blank characters of prose a cited section must hold (its subsections included).
const MIN_BODY_CHARS: usize = 200;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn document_path() -> PathBuf {
    root().join("docs").join("PHYSICS.md")
}

/// A numbered heading of the document: its level (number of `#`) and section number ("4", "1.2").
#[derive(Debug, Clone)]
struct Heading {
    level: usize,
    number: String,
    line: usize,
}

/// The section number a heading starts with: `## 4. Woven geometry`, `### §4.2 Springs`,
/// `## 8 Cases` give "4", "4.2", "8"; an unnumbered heading gives None.
fn heading_number(title: &str) -> Option<String> {
    let t = title.trim_start().trim_start_matches('§').trim_start();
    let end = t
        .char_indices()
        .find(|&(_, c)| !(c.is_ascii_digit() || c == '.'))
        .map_or(t.len(), |(i, _)| i);
    let n = t[..end].trim_end_matches('.');
    let well_formed = !n.is_empty()
        && n.split('.')
            .all(|p| !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit()));
    // the number must end the token: "4. Woven", "4 Woven", "4.2 Springs", not "4x"
    let rest = &t[end..];
    let separated = rest.is_empty() || rest.starts_with(char::is_whitespace);
    (well_formed && separated).then(|| n.to_string())
}

/// The document's lines outside fenced code blocks, numbered from 1, with a flag for headings.
fn prose_lines(text: &str) -> Vec<(usize, &str, bool)> {
    let mut out = Vec::new();
    let mut fenced = false;
    for (i, line) in text.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            out.push((i + 1, line, false));
            continue;
        }
        let heading = !fenced && line.starts_with('#');
        out.push((i + 1, line, heading));
    }
    out
}

fn headings(text: &str) -> Vec<Heading> {
    prose_lines(text)
        .into_iter()
        .filter(|&(_, _, h)| h)
        .filter_map(|(line, l, _)| {
            let level = l.bytes().take_while(|&b| b == b'#').count();
            heading_number(&l[level..]).map(|number| Heading {
                level,
                number,
                line,
            })
        })
        .collect()
}

/// Non-blank characters below heading `h` up to the next heading of the same or a higher level
/// (`whole`: subsections included) or up to the next heading of any level (`!whole`).
fn body_chars(text: &str, h: &Heading, whole: bool) -> usize {
    let mut n = 0;
    for (line, l, is_heading) in prose_lines(text) {
        if line <= h.line {
            continue;
        }
        if is_heading {
            let level = l.bytes().take_while(|&b| b == b'#').count();
            if !whole || level <= h.level {
                break;
            }
            continue;
        }
        n += l.chars().filter(|c| !c.is_whitespace()).count();
    }
    n
}

/// One citation: the section cited and where.
#[derive(Debug, Clone, PartialEq)]
struct Citation {
    section: String,
    file: String,
    line: usize,
}

/// A section number at the start of `s` ("4", "1.2"; a trailing '.' is not part of it), with the
/// rest of `s`.
fn leading_number(s: &str) -> Option<(String, &str)> {
    let end = s
        .char_indices()
        .find(|&(_, c)| !(c.is_ascii_digit() || c == '.'))
        .map_or(s.len(), |(i, _)| i);
    let n = s[..end].trim_end_matches('.');
    if n.is_empty() || !n.split('.').all(|p| !p.is_empty()) {
        return None;
    }
    Some((n.to_string(), &s[n.len()..]))
}

/// Every section cited in one line: `PHYSICS §n`, `PHYSICS.md §n`, with `, §m` lists and `–m` ranges.
fn cited_sections(line: &str) -> Vec<String> {
    let mut out = Vec::new();
    for (i, _) in line.match_indices("PHYSICS") {
        let mut rest = &line[i + "PHYSICS".len()..];
        rest = rest.strip_prefix(".md").unwrap_or(rest);
        // `docs/PHYSICS.md` §n: the file name in code quotes
        rest = rest.strip_prefix('`').unwrap_or(rest);
        let Some(after) = rest.trim_start().strip_prefix('§') else {
            continue;
        };
        let Some((first, mut rest)) = leading_number(after.trim_start()) else {
            continue;
        };
        out.push(first.clone());
        let mut last = first;
        loop {
            // a range: §2–3, §7-8 (whole sections only)
            let range = rest.strip_prefix('–').or_else(|| rest.strip_prefix('-'));
            if let Some(r) = range {
                if let Some((to, r2)) = leading_number(r) {
                    if let (Ok(a), Ok(b)) = (last.parse::<u32>(), to.parse::<u32>()) {
                        out.extend((a + 1..=b).map(|k| k.to_string()));
                        last = to;
                        rest = r2;
                        continue;
                    }
                }
                break;
            }
            // a list: §4, §8 or §4 and §8
            let next = rest
                .strip_prefix(", §")
                .or_else(|| rest.strip_prefix(" and §"))
                .or_else(|| rest.strip_prefix(",§"));
            match next.and_then(|r| leading_number(r.trim_start())) {
                Some((n, r2)) => {
                    out.push(n.clone());
                    last = n;
                    rest = r2;
                }
                None => break,
            }
        }
    }
    out
}

fn walk(dir: &Path, files: &mut Vec<PathBuf>) {
    let Ok(entries) = fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<_> = entries.filter_map(|e| e.ok()).map(|e| e.path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            walk(&p, files);
        } else if p
            .extension()
            .and_then(|e| e.to_str())
            .is_some_and(|e| EXTENSIONS.contains(&e))
        {
            files.push(p);
        }
    }
}

/// Every citation in the scanned files (the document itself excluded).
fn citations() -> Vec<Citation> {
    let root = root();
    let mut files = Vec::new();
    for d in SCANNED_DIRS {
        walk(&root.join(d), &mut files);
    }
    files.extend(SCANNED_FILES.iter().map(|f| root.join(f)));
    let doc = document_path();
    let mut out = Vec::new();
    for f in files.into_iter().filter(|f| *f != doc) {
        let text = fs::read_to_string(&f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let rel = f.strip_prefix(&root).unwrap_or(&f).display().to_string();
        for (i, line) in text.lines().enumerate() {
            for section in cited_sections(line) {
                out.push(Citation {
                    section,
                    file: rel.clone(),
                    line: i + 1,
                });
            }
        }
    }
    out
}

fn document() -> String {
    fs::read_to_string(document_path()).expect("docs/PHYSICS.md exists")
}

#[test]
fn every_cited_section_is_a_heading_of_the_physics_document() {
    let text = document();
    let numbers: BTreeSet<String> = headings(&text).into_iter().map(|h| h.number).collect();
    let cites = citations();
    assert!(
        cites.len() > MIN_CITATIONS,
        "only {} citations of PHYSICS § found: the scanner is broken",
        cites.len()
    );
    println!("{} citations of PHYSICS § checked", cites.len());
    let missing: Vec<String> = cites
        .iter()
        .filter(|c| !numbers.contains(&c.section))
        .map(|c| format!("{}:{}: PHYSICS §{}", c.file, c.line, c.section))
        .collect();
    assert!(
        missing.is_empty(),
        "{} of {} citations name no heading of docs/PHYSICS.md (headings: {:?}):\n{}",
        missing.len(),
        cites.len(),
        numbers,
        missing.join("\n")
    );
}

#[test]
fn every_cited_section_has_a_body() {
    let text = document();
    let hs = headings(&text);
    let cited: BTreeSet<String> = citations().into_iter().map(|c| c.section).collect();
    let mut thin = Vec::new();
    for n in &cited {
        if let Some(h) = hs.iter().find(|h| &h.number == n) {
            let chars = body_chars(&text, h, true);
            if chars < MIN_BODY_CHARS {
                thin.push(format!("§{n} (line {}): {chars} characters", h.line));
            }
        }
    }
    assert!(
        thin.is_empty(),
        "cited sections with less than {MIN_BODY_CHARS} characters of text:\n{}",
        thin.join("\n")
    );
}

#[test]
fn the_document_keeps_the_numbering_of_the_specification() {
    let text = document();
    let hs = headings(&text);
    // every numbered heading is unique and has text of its own before the next heading
    let mut seen = BTreeMap::new();
    for h in &hs {
        if let Some(first) = seen.insert(h.number.clone(), h.line) {
            panic!(
                "§{} is a heading twice (lines {first} and {})",
                h.number, h.line
            );
        }
        assert!(
            body_chars(&text, h, false) > 0,
            "§{} (line {}) has no text before the next heading",
            h.number,
            h.line
        );
    }
    // the top-level sections 0–8 of the specification, in order, and a subsection is inside its section
    let top: Vec<u32> = hs
        .iter()
        .filter(|h| !h.number.contains('.'))
        .map(|h| h.number.parse().expect("a whole number"))
        .collect();
    for k in 0..=8 {
        assert!(top.contains(&k), "no section §{k}: {top:?}");
    }
    assert!(
        top.windows(2).all(|w| w[0] < w[1]),
        "sections out of order: {top:?}"
    );
    let mut current: Option<&str> = None;
    for h in &hs {
        match h.number.split_once('.') {
            None => current = Some(&h.number),
            Some((parent, _)) => assert_eq!(
                Some(parent),
                current,
                "§{} (line {}) is not under §{parent}",
                h.number,
                h.line
            ),
        }
    }
    // sources and departures are part of the statement
    for needle in ["LGH97", "Ikuta", "Churchill", "Departures"] {
        assert!(text.contains(needle), "docs/PHYSICS.md never says {needle}");
    }
}

#[test]
fn the_citation_scanner_reads_lists_ranges_and_subsections() {
    // built at run time so that this file's own text cites nothing that does not exist
    let s = |t: &str| t.replace('$', "§");
    assert_eq!(cited_sections(&s("[PHYSICS $4, exact]")), ["4"]);
    assert_eq!(cited_sections(&s("(PHYSICS $1.2).")), ["1.2"]);
    assert_eq!(cited_sections(&s("PHYSICS $2–3")), ["2", "3"]);
    assert_eq!(cited_sections(&s("PHYSICS.md $7-8;")), ["7", "8"]);
    assert_eq!(cited_sections(&s("[PHYSICS $4, $8 \"max\"]")), ["4", "8"]);
    assert_eq!(
        cited_sections(&s("PHYSICS$6 and PHYSICS.md $5.")),
        ["6", "5"]
    );
    assert_eq!(cited_sections(&s("PHYSICS $1 with h = 0")), ["1"]);
    assert_eq!(cited_sections(&s("in `docs/PHYSICS.md` $8;")), ["8"]);
    assert!(cited_sections(&s("LGH97 $4.1, PHYSICS.md, $3")).is_empty());
    assert_eq!(heading_number("## 4. Woven geometry"), None);
    assert_eq!(heading_number(" 4. Woven geometry").as_deref(), Some("4"));
    assert_eq!(heading_number(" §4.2 Springs").as_deref(), Some("4.2"));
    assert_eq!(heading_number(" 10 cases").as_deref(), Some("10"));
    assert_eq!(heading_number(" Departures"), None);
    assert_eq!(heading_number(" 4x"), None);
}

#[test]
fn the_architecture_and_the_configuration_reference_cite_only_documents_in_the_repository() {
    // a `NAME.md` these documents mention is a file at the root, in docs/ or at its path
    for doc in ["ARCHITECTURE.md", "docs/CONFIG.md"] {
        let text = fs::read_to_string(root().join(doc)).unwrap();
        let mut cited = 0;
        for (at, _) in text.match_indices(".md") {
            let start = text[..at]
                .rfind(|c: char| !(c.is_ascii_alphanumeric() || "_-./".contains(c)))
                .map_or(0, |i| i + 1);
            let name = &text[start..at + 3];
            if name == ".md" {
                continue;
            }
            cited += 1;
            let found = [root().join(name), root().join("docs").join(name)]
                .iter()
                .any(|p| p.is_file());
            assert!(found, "{doc} cites {name}, which is not in the repository");
        }
        assert!(cited > 0, "{doc}: the scanner found no document names");
    }
}
