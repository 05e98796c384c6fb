//! OpenSim storage files (`.sto`, `.mot`): read into a [`Table`], write from one.
//!
//! A storage file is a header, the line `endheader`, a line of column labels whose first is
//! `time`, then one whitespace-separated row of numbers per sample. Two header styles are read:
//!
//! * OpenSim's `Storage` style: a first line naming the table, then `key=value` lines
//!   (`version=1`, `nRows=`, `nColumns=` (time included), `inDegrees=yes|no`, any others),
//!   optionally free-text lines;
//! * the older SIMM motion style: `name …`, `datacolumns N`, `datarows M`, `range a b`, and the
//!   SIMM keywords `wrap`, `enforce_loops`, `enforce_constraints`, `calc_derivatives`.
//!
//! The header line classes are decided as OpenSim's `Storage::parseHeaders` does: the first
//! non-blank line is the table's name unless it is an entry (`key=value` or a SIMM keyword);
//! `nRows`/`datarows` and `nColumns`/`datacolumns` are checked against the data; `inDegrees`
//! becomes [`Table::in_degrees`] (when absent, a line `Angles are in degrees.` or `… radians.`
//! decides, else radians); `version` and `range` are dropped (a writer derives them); a
//! `DataType` other than `double` is refused; every other entry is kept in order in
//! [`Table::header`], every other line in [`Table::description`].
//!
//! CRLF line ends, trailing tabs, runs of spaces or tabs, blank lines and a UTF-8 byte-order
//! mark are tolerated. The label of the time column is matched case-insensitively (`Time`).
//!
//! Writing produces the `Storage` style with `version=1`, `nRows`, `nColumns` (time included)
//! and `inDegrees`, tab-separated, every number in the shortest form that parses back to the
//! same `f64` bit for bit (plain decimals for magnitudes in [1e-5, 1e16), exponent form
//! outside; `NaN`, `inf`, `-inf` as Rust spells them).
//!
//! Values are stored as read: degrees stay degrees (see [`Table::degrees_to_radians`]).

use crate::error::{IoError, TableError};
use crate::table::Table;
use std::fmt::Write as _;
use std::path::Path;

/// Keys the reader interprets rather than keeps.
const KNOWN_KEYS: [&str; 11] =
    ["version", "nRows", "nr", "datarows", "nColumns", "nc", "datacolumns", "inDegrees", "name", "range", "DataType"];

/// SIMM motion-file keywords, written `keyword value` (no `=`).
const SIMM_KEYWORDS: [&str; 8] =
    ["name", "datacolumns", "datarows", "range", "wrap", "enforce_loops", "enforce_constraints", "calc_derivatives"];

/// Reads a storage file.
pub fn read_storage(path: impl AsRef<Path>) -> Result<Table, IoError> {
    let path = path.as_ref();
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| IoError::Read { path: shown.clone(), source })?;
    let mut table = parse_storage(&text, &shown)?;
    table.set_source(Some(shown));
    Ok(table)
}

/// Writes `table` as a storage file (see [`format_storage`]).
pub fn write_storage(path: impl AsRef<Path>, table: &Table) -> Result<(), IoError> {
    let path = path.as_ref();
    std::fs::write(path, format_storage(table))
        .map_err(|source| IoError::Write { path: path.display().to_string(), source })
}

/// A header line, trimmed and non-blank, classified.
#[derive(Debug, PartialEq)]
enum Line<'a> {
    EndHeader,
    /// `key=value`, or a SIMM keyword and the rest of the line.
    Entry {
        key: &'a str,
        value: &'a str,
    },
    Text,
}

fn classify(line: &str) -> Line<'_> {
    let first = line.split([' ', '\t', '=']).next().unwrap_or("");
    if first == "endheader" {
        return Line::EndHeader;
    }
    if let Some(eq) = line.find('=') {
        let key = line[..eq].trim();
        if !key.is_empty() && !key.contains(char::is_whitespace) {
            return Line::Entry { key, value: line[eq + 1..].trim() };
        }
    }
    let mut parts = line.splitn(2, [' ', '\t']);
    let token = parts.next().unwrap_or("");
    if SIMM_KEYWORDS.contains(&token) {
        return Line::Entry { key: token, value: parts.next().unwrap_or("").trim() };
    }
    Line::Text
}

/// Whether a reader would take `line` for a header entry or the end of the header (so it can
/// be neither a table name nor a free-text line).
pub(crate) fn is_reserved_line(line: &str) -> bool {
    classify(line.trim()) != Line::Text
}

/// A key that [`Table::set_header_value`] accepts: one token, no `=`, not interpreted.
pub(crate) fn check_header_key(key: &str) -> Result<(), TableError> {
    let reason = if key.is_empty() {
        "a header key cannot be empty"
    } else if key.contains(char::is_whitespace) || key.contains('=') {
        "a header key is one token without '='"
    } else if KNOWN_KEYS.contains(&key) || key == "endheader" {
        "this key is derived from the table when it is written"
    } else {
        return Ok(());
    };
    Err(TableError::InvalidHeaderKey { key: key.into(), reason })
}

/// A line that [`Table::set_description`] accepts.
pub(crate) fn check_description_line(line: &str) -> Result<(), TableError> {
    let reason = if line.contains(['\n', '\r']) {
        "a description line is one line"
    } else if line.trim().is_empty() {
        "a description line cannot be blank"
    } else if is_reserved_line(line) {
        "a reader would take this line for a header entry"
    } else {
        return Ok(());
    };
    Err(TableError::InvalidHeaderText { text: line.into(), reason })
}

/// A declared count (`nRows`, `nColumns`, …): where, under which key, and its value.
struct Declared<'a> {
    line: usize,
    key: &'a str,
    value: usize,
}

/// Parses storage-file text; `origin` names it in errors (a path, or `<string>`).
pub fn parse_storage(text: &str, origin: &str) -> Result<Table, IoError> {
    let path = || origin.to_string();
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim()));

    // --- header ---
    let mut name = String::new();
    let mut in_degrees: Option<bool> = None;
    let mut angles_line: Option<bool> = None;
    let mut rows_declared: Vec<Declared> = Vec::new();
    let mut cols_declared: Vec<Declared> = Vec::new();
    let mut header: Vec<(String, String)> = Vec::new();
    let mut description: Vec<String> = Vec::new();
    let mut first = true;
    let mut end_line = None;
    let mut last_line = 0;
    for (ln, line) in lines.by_ref() {
        last_line = ln;
        if line.is_empty() {
            continue;
        }
        let class = classify(line);
        match class {
            Line::EndHeader => {
                end_line = Some(ln);
                break;
            }
            Line::Entry { key, value } if KNOWN_KEYS.contains(&key) => {
                let count = |expected: &'static str| {
                    value.parse::<usize>().map_err(|_| IoError::HeaderValue {
                        path: path(),
                        line: ln,
                        key: key.into(),
                        value: value.into(),
                        expected,
                    })
                };
                match key {
                    "version" => {
                        count("an integer")?;
                    }
                    "nRows" | "nr" | "datarows" => {
                        rows_declared.push(Declared { line: ln, key, value: count("a number of rows")? })
                    }
                    "nColumns" | "nc" | "datacolumns" => {
                        cols_declared.push(Declared { line: ln, key, value: count("a number of columns")? })
                    }
                    "inDegrees" => {
                        in_degrees = Some(match value.to_ascii_lowercase().as_str() {
                            "yes" | "y" | "true" | "1" => true,
                            "no" | "n" | "false" | "0" => false,
                            _ => {
                                return Err(IoError::HeaderValue {
                                    path: path(),
                                    line: ln,
                                    key: key.into(),
                                    value: value.into(),
                                    expected: "yes or no",
                                })
                            }
                        })
                    }
                    "name" => name = value.to_string(),
                    "DataType" if !value.eq_ignore_ascii_case("double") => {
                        return Err(IoError::HeaderValue {
                            path: path(),
                            line: ln,
                            key: key.into(),
                            value: value.into(),
                            expected: "double (only scalar columns are supported)",
                        })
                    }
                    // `range` and `DataType=double`: derived from the data when written.
                    _ => {}
                }
            }
            Line::Text if first => name = line.to_string(),
            Line::Entry { key, value } => header.push((key.to_string(), value.to_string())),
            Line::Text => {
                match line {
                    "Angles are in degrees." => angles_line = Some(true),
                    "Angles are in radians." => angles_line = Some(false),
                    _ => {}
                }
                description.push(line.to_string());
            }
        }
        first = false;
    }
    let Some(end_line) = end_line else {
        return Err(IoError::MissingEndHeader { path: path(), lines: last_line });
    };

    // --- labels ---
    let (label_line, label_text) =
        lines.by_ref().find(|(_, l)| !l.is_empty()).ok_or(IoError::NoLabels { path: path(), line: end_line + 1 })?;
    let all_labels: Vec<&str> = label_text.split_whitespace().collect();
    if !all_labels[0].eq_ignore_ascii_case("time") {
        return Err(IoError::NoTimeColumn { path: path(), line: label_line, found: all_labels[0].into() });
    }
    {
        let mut seen: std::collections::HashMap<String, usize> = std::collections::HashMap::new();
        for (j, l) in all_labels.iter().enumerate() {
            // `time` compares case-insensitively, as the first column does.
            let key = if l.eq_ignore_ascii_case("time") { "time".to_string() } else { l.to_string() };
            if let Some(first) = seen.insert(key, j + 1) {
                return Err(IoError::DuplicateLabel {
                    path: path(),
                    line: label_line,
                    label: l.to_string(),
                    first,
                    second: j + 1,
                });
            }
        }
    }
    let ntotal = all_labels.len();
    for d in &cols_declared {
        if d.value != ntotal {
            return Err(IoError::HeaderMismatch {
                path: path(),
                line: d.line,
                key: d.key.into(),
                declared: d.value,
                found: ntotal,
                what: "columns (time included) in its label line",
            });
        }
    }

    // --- rows ---
    let capacity = rows_declared.first().map_or(0, |d| d.value);
    let mut time: Vec<f64> = Vec::with_capacity(capacity);
    let mut columns: Vec<Vec<f64>> = (1..ntotal).map(|_| Vec::with_capacity(capacity)).collect();
    let mut tokens: Vec<&str> = Vec::with_capacity(ntotal);
    for (ln, line) in lines {
        if line.is_empty() {
            continue;
        }
        tokens.clear();
        tokens.extend(line.split_whitespace());
        if tokens.len() != ntotal {
            let column = all_labels[tokens.len().min(ntotal - 1)].to_string();
            return Err(IoError::WrongValueCount {
                path: path(),
                line: ln,
                expected: ntotal,
                found: tokens.len(),
                column,
            });
        }
        for (j, tok) in tokens.iter().enumerate() {
            let x = parse_number(tok).ok_or_else(|| IoError::BadNumber {
                path: path(),
                line: ln,
                column: all_labels[j].into(),
                token: tok.to_string(),
            })?;
            if j == 0 {
                if !x.is_finite() {
                    return Err(IoError::NonFiniteTime { path: path(), line: ln, token: tok.to_string() });
                }
                if let Some(&previous) = time.last() {
                    if x <= previous {
                        return Err(IoError::TimeNotIncreasing { path: path(), line: ln, previous, time: x });
                    }
                }
                time.push(x);
            } else {
                columns[j - 1].push(x);
            }
        }
    }
    for d in &rows_declared {
        if d.value != time.len() {
            return Err(IoError::HeaderMismatch {
                path: path(),
                line: d.line,
                key: d.key.into(),
                declared: d.value,
                found: time.len(),
                what: "data rows",
            });
        }
    }

    let labels = all_labels[1..].iter().map(|s| s.to_string()).collect();
    let data = columns.into_iter().flatten().collect();
    let mut table =
        Table::from_column_major(name, time, labels, data).map_err(|source| IoError::Table { path: path(), source })?;
    table.set_metadata_unchecked(in_degrees.or(angles_line).unwrap_or(false), header, description);
    Ok(table)
}

/// A number as Rust parses it, plus the spellings C runtimes print for NaN and infinity.
fn parse_number(tok: &str) -> Option<f64> {
    if let Ok(x) = tok.parse::<f64>() {
        return Some(x);
    }
    let t = tok.to_ascii_lowercase();
    let (neg, body) = match t.strip_prefix('-') {
        Some(b) => (true, b),
        None => (false, t.strip_prefix('+').unwrap_or(&t)),
    };
    let x = match body {
        "nan" | "nan(ind)" | "1.#ind" | "1.#qnan" | "nan(snan)" | "1.#snan" => f64::NAN,
        "1.#inf" => f64::INFINITY,
        _ => return None,
    };
    Some(if neg { -x } else { x })
}

/// Appends `x` in the shortest form that parses back to the same `f64`.
fn push_number(out: &mut String, x: f64) {
    let a = x.abs();
    // `{}` and `{:e}` both print the shortest round-trip digits; `{}` never uses an exponent,
    // which would spell 1e-300 with 300 zeros.
    let _ =
        if a == 0.0 || !a.is_finite() || (1e-5..1e16).contains(&a) { write!(out, "{x}") } else { write!(out, "{x:e}") };
}

/// The storage-file text of `table` (OpenSim's `Storage` style, tab-separated).
pub fn format_storage(table: &Table) -> String {
    let (n, m) = (table.nrows(), table.ncols());
    let mut s = String::with_capacity(256 + (n + 1) * (m + 1) * 20);
    if !table.name().is_empty() {
        s.push_str(table.name());
        s.push('\n');
    }
    let _ = write!(
        s,
        "version=1\nnRows={n}\nnColumns={}\ninDegrees={}\n",
        m + 1,
        if table.in_degrees() { "yes" } else { "no" }
    );
    for (k, v) in table.header() {
        let _ = writeln!(s, "{k}={v}");
    }
    for l in table.description() {
        s.push_str(l);
        s.push('\n');
    }
    s.push_str("endheader\ntime");
    for l in table.labels() {
        s.push('\t');
        s.push_str(l);
    }
    s.push('\n');
    let data = table.data();
    for (i, &t) in table.time().iter().enumerate() {
        push_number(&mut s, t);
        for j in 0..m {
            s.push('\t');
            push_number(&mut s, data[j * n + i]);
        }
        s.push('\n');
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classify_lines() {
        assert_eq!(classify("endheader"), Line::EndHeader);
        assert_eq!(classify("nRows=211"), Line::Entry { key: "nRows", value: "211" });
        assert_eq!(classify("datacolumns 24"), Line::Entry { key: "datacolumns", value: "24" });
        assert_eq!(classify("Units are S.I. units (second, meters, Newtons, ...)"), Line::Text);
        assert_eq!(classify("Inverse Dynamics Generalized Forces"), Line::Text);
    }

    #[test]
    fn numbers_round_trip_bit_for_bit() {
        let mut state = 0x1234_5678_9abc_def0u64;
        let mut xs = vec![
            0.0,
            -0.0,
            1e-300,
            -1e300,
            5e-324,
            f64::MAX,
            f64::MIN_POSITIVE,
            0.1,
            1.0 / 3.0,
            1e-5,
            1e16,
            123456.789,
        ];
        for _ in 0..20000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let x = f64::from_bits(state);
            if x.is_finite() {
                xs.push(x);
            }
        }
        let mut s = String::new();
        for x in xs {
            s.clear();
            push_number(&mut s, x);
            let y = parse_number(&s).unwrap();
            assert_eq!(x.to_bits(), y.to_bits(), "{x:e} printed as {s}");
        }
        for (tok, bits) in
            [("NaN", None), ("inf", Some(f64::INFINITY)), ("-inf", Some(f64::NEG_INFINITY)), ("-nan(ind)", None)]
        {
            let y = parse_number(tok).unwrap();
            match bits {
                None => assert!(y.is_nan()),
                Some(b) => assert_eq!(y, b),
            }
        }
    }
}
