//! Scene errors in one style: `<field path> must be <rule>, got <value>`, and when the scene
//! came from a TOML text, ` (<file>:<line>)` with the source line and a caret under the value.
//! Serde's wording (`invalid value: integer `-1`, expected usize`, `invalid type: string "a",
//! expected f64`) is rewritten in the user's words (`must be a positive integer, got -1`,
//! `must be a number, got "a"`); an unknown field names the closest known one.

use crate::error::AncfError;
use toml::de::{DeTable, DeValue};

/// One step of a field path: a key or an array index.
#[derive(Debug, Clone, PartialEq)]
enum Seg {
    Key(String),
    Index(usize),
}

/// The field path a scene message starts with (`body[0] (holder).velocity[1] must be ...` ->
/// `body[0].velocity[1]` as segments), or None when the message names no field. The names in
/// parentheses (a body's, a joint's) are skipped.
fn leading_path(msg: &str) -> Option<Vec<Seg>> {
    let b = msg.as_bytes();
    let mut i = 0;
    let mut segs = Vec::new();
    let ident = |i: &mut usize| {
        let s = *i;
        while *i < b.len() && (b[*i].is_ascii_alphanumeric() || b[*i] == b'_') {
            *i += 1;
        }
        (*i > s).then(|| msg[s..*i].to_string())
    };
    loop {
        segs.push(Seg::Key(ident(&mut i)?));
        while i < b.len() && b[i] == b'[' {
            let s = i + 1;
            let e = msg[s..].find(']').map(|e| s + e)?;
            segs.push(Seg::Index(msg[s..e].parse().ok()?));
            i = e + 1;
        }
        if msg[i..].starts_with(" (") {
            let e = msg[i..].find(')').map(|e| i + e)?;
            i = e + 1;
        }
        if i < b.len() && b[i] == b'.' && i + 1 < b.len() && b[i + 1].is_ascii_alphabetic() {
            i += 1;
            continue;
        }
        break;
    }
    // a path is followed by a space, a colon or the end (not "foo bar" prose of one word)
    let next = msg[i..].chars().next();
    let named =
        segs.len() > 1 || matches!(segs.first(), Some(Seg::Key(k)) if TOP.contains(&k.as_str()));
    (named && matches!(next, None | Some(' ') | Some(':'))).then_some(segs)
}

/// The scene file's sections (a one-word path must be one of these).
const TOP: [&str; 13] = [
    "mesh",
    "material",
    "clamp",
    "loads",
    "static",
    "output",
    "dynamics",
    "driver",
    "constraints",
    "body",
    "joint",
    "probe",
    "container",
];

/// The span of the deepest part of `path` present in the TOML `text`.
fn span_of(text: &str, path: &[Seg]) -> Option<std::ops::Range<usize>> {
    let root = DeTable::parse(text).ok()?;
    let mut span = None;
    let mut cur: DeValue<'_> = DeValue::Table(root.into_inner());
    for seg in path {
        let next = match seg {
            Seg::Key(k) => cur.get(k.as_str()),
            Seg::Index(n) => cur.get(*n),
        };
        let Some(next) = next else { break };
        let s = next.span();
        if s.end > s.start {
            span = Some(s);
        }
        cur = next.get_ref().clone();
    }
    span
}

/// ` (file:line)` and the line with a caret under `span`.
fn cite(text: &str, file: &str, span: std::ops::Range<usize>) -> String {
    let start = span.start.min(text.len());
    let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
    let line_end = text[start..].find('\n').map_or(text.len(), |i| start + i);
    let line_no = text[..start].matches('\n').count() + 1;
    let src = text[line_start..line_end].trim_end_matches('\r');
    let col = text[line_start..start].chars().count();
    let width = text[start..span.end.min(line_end).max(start)]
        .chars()
        .count()
        .max(1);
    let gutter = " ".repeat(line_no.to_string().len());
    format!(
        " ({file}:{line_no})\n{gutter} |\n{line_no} | {src}\n{gutter} | {}{}",
        " ".repeat(col),
        "^".repeat(width)
    )
}

/// `msg` (a scene message starting with a field path) with the field's file, line and caret,
/// when the path is found in the TOML `text`.
pub(crate) fn locate_message(msg: &str, text: &str, file: &str) -> String {
    if msg.contains(&format!("({file}:")) {
        return msg.to_string();
    }
    match leading_path(msg).and_then(|p| span_of(text, &p)) {
        Some(span) => format!("{msg}{}", cite(text, file, span)),
        None => msg.to_string(),
    }
}

/// A scene error with the field's file, line and caret (see `locate_message`); other errors
/// pass through.
pub fn locate(e: AncfError, text: &str, file: &str) -> AncfError {
    match e {
        AncfError::Scene(m) => AncfError::Scene(locate_message(&m, text, file)),
        other => other,
    }
}

/// A TOML scene parsed with the failing field's path, the value in the user's words, and the
/// file, line and caret.
pub(crate) fn parse_toml(text: &str, file: &str) -> Result<super::Scene, AncfError> {
    let de = toml::Deserializer::parse(text).map_err(|e| {
        // not TOML at all: toml's own message and place
        let msg = e.message().trim_end().to_string();
        let at = e.span().map_or(String::new(), |s| cite(text, file, s));
        AncfError::Scene(format!("{file} is not valid TOML: {msg}{at}"))
    })?;
    let res: Result<super::Scene, _> = serde_path_to_error::deserialize(de);
    let err = match res {
        Ok(mut s) => {
            s.resolve_grids();
            return Ok(s);
        }
        Err(e) => e,
    };
    let path = path_string(err.path());
    let inner = err.into_inner();
    let msg = user_words(&path, inner.message().trim_end());
    // the message's field when it is deeper than serde's path (a material's parameter: the
    // tagged table is parsed as a whole), else the span toml gives
    let deeper = (!path.is_empty() && msg.starts_with(&format!("{path}.")))
        .then(|| leading_path(&msg).and_then(|p| span_of(text, &p)))
        .flatten();
    let at = match (deeper, inner.span()) {
        (Some(s), _) => cite(text, file, s),
        (None, Some(s)) if s.end > s.start => cite(text, file, s),
        _ => leading_path(&msg)
            .and_then(|p| span_of(text, &p))
            .map_or(String::new(), |s| cite(text, file, s)),
    };
    Err(AncfError::Scene(format!("{msg}{at}")))
}

/// serde_path_to_error's path without the root's ".".
pub(crate) fn path_string(p: &serde_path_to_error::Path) -> String {
    let s = p.to_string();
    if s == "." {
        String::new()
    } else {
        s
    }
}

/// A serde message about the field at `path` in the user's words (see the module doc).
pub(crate) fn user_words(path: &str, msg: &str) -> String {
    let at = |rest: String| {
        if path.is_empty() {
            rest
        } else {
            format!("{path} {rest}")
        }
    };
    let msg = msg
        .split(" at line ")
        .next()
        .unwrap_or(msg)
        .trim_end()
        .to_string();
    if !path.is_empty() && msg.starts_with(&format!("{path}.")) {
        // already in the user's words, naming a field inside `path` (a material's parameter)
        return msg;
    }
    if let Some(rest) = msg
        .strip_prefix("invalid type: ")
        .or_else(|| msg.strip_prefix("invalid value: "))
    {
        if let Some((got, want)) = rest.split_once(", expected ") {
            return at(format!(
                "must be {}, got {}",
                expected_words(path, want),
                got_words(got)
            ));
        }
    }
    if let Some(rest) = msg.strip_prefix("invalid length ") {
        if let Some((n, want)) = rest.split_once(", expected ") {
            return at(format!(
                "must be {}, got {n} value{}",
                expected_words(path, want),
                if n == "1" { "" } else { "s" }
            ));
        }
    }
    if let Some(rest) = msg.strip_prefix("unknown field `") {
        let (name, known) = rest.split_once('`').unwrap_or((rest, ""));
        let known = names(known);
        // the path ends with the unknown key (serde_path_to_error records it)
        let parent = path
            .strip_suffix(name)
            .unwrap_or(path)
            .trim_end_matches('.');
        let full = if parent.is_empty() {
            name.to_string()
        } else {
            format!("{parent}.{name}")
        };
        let table = if parent.is_empty() {
            "a scene".to_string()
        } else {
            format!("[{}]", strip_indices(parent))
        };
        return format!(
            "{full} is not a field of {table}{}; known: {}",
            suggestion(name, &known),
            known.join(", ")
        );
    }
    if let Some(rest) = msg.strip_prefix("unknown variant `") {
        let (name, known) = rest.split_once('`').unwrap_or((rest, ""));
        let known = names(known);
        return at(format!(
            "must be one of {}, got {name:?}{}",
            known
                .iter()
                .map(|k| format!("{k:?}"))
                .collect::<Vec<_>>()
                .join(", "),
            suggestion(name, &known)
        ));
    }
    if let Some(rest) = msg.strip_prefix("missing field `") {
        let name = rest.trim_end_matches('`');
        return if path.is_empty() {
            format!("[{name}] is required (the scene has none)")
        } else {
            format!("{path}.{name} is required (missing)")
        };
    }
    if msg.contains("did not match any variant of untagged enum InertiaSpec") {
        return at("must be principal moments [I1, I2, I3] or a 3x3 tensor".into());
    }
    if msg.starts_with("must be ") {
        return at(msg);
    }
    let msg = super::validate::clean_message(&msg);
    if path.is_empty() {
        msg
    } else {
        format!("{path}: {msg}")
    }
}

/// serde's "expected ..." in words.
fn expected_words(path: &str, want: &str) -> String {
    let last = path
        .rsplit('.')
        .next()
        .unwrap_or(path)
        .split('[')
        .next()
        .unwrap_or("");
    match want {
        "usize" | "u64" | "u32" | "u16" | "u8" | "i64" | "i32" => match last {
            "cells" | "output_every" | "max_iterations" | "load_steps" | "quadrature"
            | "vtu_subdivisions" => "a positive integer".into(),
            "axis" => "0, 1 or 2".into(),
            "tets_per_cell" => "5 or 6".into(),
            _ => "a non-negative integer".into(),
        },
        "f64" | "f32" => "a number".into(),
        "a boolean" => "true or false".into(),
        "a string" | "a borrowed string" => "a string".into(),
        "a sequence" => "an array".into(),
        w if w.starts_with("struct ") || w.starts_with("enum ") || w == "a map" => "a table".into(),
        w if w.starts_with("an array of length ") => {
            format!("an array of {} values", &w["an array of length ".len()..])
        }
        w => super::validate::clean_message(w),
    }
}

/// serde's "unexpected" value in words: `integer `-1`` -> `-1`, `string "a"` -> `"a"`.
fn got_words(got: &str) -> String {
    for p in [
        "integer ",
        "floating point ",
        "boolean ",
        "string ",
        "char ",
    ] {
        if let Some(v) = got.strip_prefix(p) {
            return v.trim_matches('`').to_string();
        }
    }
    match got {
        "sequence" => "an array".into(),
        "map" => "a table".into(),
        g => g.to_string(),
    }
}

/// The names of serde's "expected one of `a`, `b`" / "expected `a`".
pub(crate) fn names(known: &str) -> Vec<String> {
    known
        .split('`')
        .skip(1)
        .step_by(2)
        .map(String::from)
        .collect()
}

fn strip_indices(p: &str) -> String {
    let mut out = String::new();
    let mut depth = 0;
    for c in p.chars() {
        match c {
            '[' => depth += 1,
            ']' => depth -= 1,
            _ if depth == 0 => out.push(c),
            _ => {}
        }
    }
    out
}

/// ` (did you mean `x`?)` for the closest known name, if one is close.
pub(crate) fn suggestion(name: &str, known: &[String]) -> String {
    let best = known
        .iter()
        .map(|k| (edit_distance(name, k), k))
        .min_by_key(|(d, _)| *d);
    match best {
        Some((d, k)) if d <= 2.max(name.len() / 3) => format!(" (did you mean `{k}`?)"),
        _ => String::new(),
    }
}

/// Levenshtein distance.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != *cb))
                .min(prev[j + 1] + 1)
                .min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_are_read_from_messages() {
        assert_eq!(
            leading_path("body[0] (holder).velocity[1] must be finite"),
            Some(vec![
                Seg::Key("body".into()),
                Seg::Index(0),
                Seg::Key("velocity".into()),
                Seg::Index(1)
            ])
        );
        assert_eq!(
            leading_path("dynamics.dt must be positive, got 0"),
            Some(vec![Seg::Key("dynamics".into()), Seg::Key("dt".into())])
        );
        assert_eq!(leading_path("the scene has no [dynamics] section"), None);
    }

    #[test]
    fn serde_words_are_replaced() {
        assert_eq!(
            user_words(
                "mesh.cells[0]",
                "invalid value: integer `-1`, expected usize"
            ),
            "mesh.cells[0] must be a positive integer, got -1"
        );
        assert_eq!(
            user_words("body[0].mass", "invalid type: string \"a\", expected f64"),
            "body[0].mass must be a number, got \"a\""
        );
        let m = user_words(
            "dynamics.dtt",
            "unknown field `dtt`, expected one of `t_end`, `dt`, `rho_inf`",
        );
        assert!(
            m.starts_with("dynamics.dtt is not a field of [dynamics]"),
            "{m}"
        );
        assert!(m.contains("did you mean `dt`?"), "{m}");
        assert_eq!(edit_distance("densty", "density"), 1);
    }

    #[test]
    fn the_caret_points_at_the_value() {
        let text = "[mesh]\nx = 1\n[dynamics]\nt_end = 1.0\ndt = 0\n";
        let m = locate_message("dynamics.dt must be positive, got 0", text, "s.toml");
        assert!(
            m.starts_with("dynamics.dt must be positive, got 0 (s.toml:5)"),
            "{m}"
        );
        assert!(m.contains("5 | dt = 0\n  |      ^"), "{m}");
    }
}
