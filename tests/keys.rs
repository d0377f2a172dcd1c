//! Every configuration key is spelled in one source file, the schema: all other code names a key
//! through its handle (`key::drive::source_resistance`), which is made from the key's
//! declaration and so cannot be misspelt. Scans the text (string literals and comments) of every
//! non-test Rust source of the workspace for the dotted key of every declared key and of the
//! antagonist's copies.

use std::path::{Path, PathBuf};

const SCHEMA: &str = "crates/smasim-config/src/config/schema.rs";

/// The `.rs` files under `dir`, recursively.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// Every non-test source: `src/`, each crate's `src/` and the Python bindings' `src/`.
fn sources(root: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    rust_files(&root.join("src"), &mut files);
    rust_files(&root.join("python/src"), &mut files);
    for c in std::fs::read_dir(root.join("crates"))
        .expect("crates/")
        .flatten()
    {
        rust_files(&c.path().join("src"), &mut files);
    }
    files.sort();
    files
}

/// `src` without its `#[cfg(test)] mod NAME { … }` blocks (braces inside strings, chars and
/// comments are skipped by [`text_of`]'s lexer, so the block ends at its own closing brace).
fn without_tests(src: &str) -> String {
    let mut out = String::new();
    let mut rest = src;
    while let Some(at) = rest.find("#[cfg(test)]") {
        let after = rest[at + "#[cfg(test)]".len()..].trim_start();
        let after = after.strip_prefix("pub ").unwrap_or(after).trim_start();
        if !after.starts_with("mod ") {
            out.push_str(&rest[..at + 1]);
            rest = &rest[at + 1..];
            continue;
        }
        out.push_str(&rest[..at]);
        let open = rest[at..]
            .find('{')
            .map(|i| at + i)
            .expect("a test module's brace");
        let mut depth = 0usize;
        let mut end = rest.len();
        for (i, piece) in pieces(&rest[open..]) {
            if let Piece::Code(c) = piece {
                depth = match c {
                    '{' => depth + 1,
                    '}' => depth - 1,
                    _ => depth,
                };
                if depth == 0 {
                    end = open + i + 1;
                    break;
                }
            }
        }
        rest = &rest[end..];
    }
    out.push_str(rest);
    out
}

enum Piece<'a> {
    Code(char),
    /// A string literal's or a comment's text.
    Text(&'a str),
}

/// The code characters, string literals and comments of Rust source, with their byte offsets.
fn pieces(src: &str) -> Vec<(usize, Piece<'_>)> {
    let b = src.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let rest = &src[i..];
        if rest.starts_with("//") {
            let end = rest.find('\n').map_or(src.len(), |e| i + e);
            out.push((i, Piece::Text(&src[i..end])));
            i = end;
        } else if rest.starts_with("/*") {
            let end = rest.find("*/").map_or(src.len(), |e| i + e + 2);
            out.push((i, Piece::Text(&src[i..end])));
            i = end;
        } else if b[i] == b'r'
            && (rest.starts_with("r\"") || rest.starts_with("r#"))
            && (i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_'))
        {
            let hashes = rest[1..].bytes().take_while(|&c| c == b'#').count();
            if rest.as_bytes().get(1 + hashes) != Some(&b'"') {
                out.push((i, Piece::Code('r')));
                i += 1;
                continue;
            }
            let close = format!("\"{}", "#".repeat(hashes));
            let body = i + 2 + hashes;
            let end = src[body..].find(&close).map_or(src.len(), |e| body + e);
            out.push((i, Piece::Text(&src[body..end])));
            i = end + close.len();
        } else if b[i] == b'"' {
            let mut j = i + 1;
            while j < b.len() && b[j] != b'"' {
                j += if b[j] == b'\\' { 2 } else { 1 };
            }
            out.push((i, Piece::Text(&src[i + 1..j.min(b.len())])));
            i = j + 1;
        } else if b[i] == b'\'' {
            // a char literal ('x', '\n', '\u{7f}', '"'), or a lifetime ('a)
            if rest[1..].starts_with('\\') {
                i += 2 + rest[2..].find('\'').map_or(0, |e| e + 1);
            } else if let Some(c) = rest[1..].chars().next() {
                let n = c.len_utf8();
                i += if rest[1 + n..].starts_with('\'') {
                    2 + n
                } else {
                    1
                };
            } else {
                i += 1;
            }
        } else {
            let c = rest.chars().next().expect("a char");
            out.push((i, Piece::Code(c)));
            i += c.len_utf8();
        }
    }
    out
}

/// The string literals and comments of `src`, one per line.
fn text_of(src: &str) -> String {
    pieces(src)
        .into_iter()
        .filter_map(|(_, p)| match p {
            Piece::Text(t) => Some(t),
            Piece::Code(_) => None,
        })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Whether `text` holds `key` as a whole dotted key (not inside a longer name or path).
fn spells(text: &str, key: &str) -> bool {
    let word = |c: char| c.is_ascii_alphanumeric() || c == '_' || c == '.';
    text.match_indices(key).any(|(at, _)| {
        let before = text[..at].chars().next_back();
        let after = text[at + key.len()..].chars().next();
        !before.is_some_and(word) && !after.is_some_and(|c| c.is_ascii_alphanumeric() || c == '_')
    })
}

#[test]
fn the_lexer_sees_strings_and_comments_but_not_code_or_tests() {
    let src = "let c = '\"'; let l: &'a str = \"drive.kind\"; // load.force\nlet m = material.density;\n\
               #[cfg(test)]\nmod tests { fn f() { let s = \"{\"; g(\"actuator.gap\"); } }\nconst X: &str = r#\"load.mass\"#;";
    let text = text_of(&without_tests(src));
    assert!(spells(&text, "drive.kind"), "{text}");
    assert!(spells(&text, "load.force"), "{text}");
    assert!(spells(&text, "load.mass"), "{text}");
    // a field access is code, and a test module is cut
    assert!(!spells(&text, "material.density"), "{text}");
    assert!(!spells(&text, "actuator.gap"), "{text}");
    // a longer key or a path holding it is not the key
    assert!(!spells("drive.kind_x", "drive.kind"));
    assert!(!spells("antagonist_drive.kind", "drive.kind"));
    assert!(spells("(drive.kind)", "drive.kind"));
}

#[test]
fn every_key_is_spelled_in_the_schema_alone() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let files = sources(root);
    assert!(
        files.len() > 50 && files.iter().any(|f| f.ends_with(SCHEMA)),
        "the scan found {} files",
        files.len()
    );
    let keys: Vec<&str> = smasim::config::schema().iter().map(|d| d.key).collect();
    // the schema holds the declarations and the antagonist's generated copies
    for k in [
        "drive.source_resistance",
        "environment.heat_transfer",
        "simulation.max_temperature",
        "simulation.output_interval",
        "antagonist.paths",
        "antagonist_drive.source_resistance",
    ] {
        assert!(keys.contains(&k), "{k} is declared");
    }
    let schema = text_of(&std::fs::read_to_string(root.join(SCHEMA)).expect("schema.rs"));
    assert!(
        spells(&schema, "simulation.max_temperature"),
        "the schema's own text is scanned the same way"
    );
    let mut found = Vec::new();
    for f in &files {
        if f.ends_with(SCHEMA) {
            continue;
        }
        let src = std::fs::read_to_string(f).expect("a source file");
        let text = text_of(&without_tests(&src));
        for k in &keys {
            if spells(&text, k) {
                found.push(format!(
                    "{}: {k}",
                    f.strip_prefix(root).unwrap_or(f).display()
                ));
            }
        }
    }
    assert!(
        found.is_empty(),
        "keys spelled outside {SCHEMA} (name them by their handle, key::TABLE::NAME):\n{}",
        found.join("\n")
    );
}
