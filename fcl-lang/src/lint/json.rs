//! Machine-readable reports: `fuzzc check --format json` (schema in `docs/lint-json.md`,
//! version [`SCHEMA_VERSION`]) and `--format sarif` (SARIF 2.1.0).

use serde::Serialize;

use super::{FileReport, LintCode, RegionPart};
use crate::diag::{Code, Severity};
use crate::span::{SourceFile, Span};

/// The version of the JSON schema; it changes only when a field changes meaning or goes away.
pub const SCHEMA_VERSION: u32 = 2;

/// The whole JSON report.
#[derive(Debug, Serialize)]
pub struct Report {
    /// [`SCHEMA_VERSION`].
    pub version: u32,
    /// One entry per file, in the order given.
    pub files: Vec<FileEntry>,
    /// Totals over all files.
    pub summary: Summary,
}

/// One file's findings.
#[derive(Debug, Serialize)]
pub struct FileEntry {
    /// The path as given on the command line.
    pub path: String,
    /// Language errors first, then lints in file order.
    pub diagnostics: Vec<Entry>,
    /// Counts for this file.
    pub summary: Summary,
}

/// Counts by severity.
#[derive(Debug, Default, Serialize, Clone, Copy)]
pub struct Summary {
    /// Language errors and denied lints.
    pub errors: usize,
    /// Warnings.
    pub warnings: usize,
    /// Notes.
    pub notes: usize,
}

/// One diagnostic.
#[derive(Debug, Serialize)]
pub struct Entry {
    /// `FZE0105`, `FZW0101`, ...
    pub code: &'static str,
    /// The lint's kebab-case name; `null` for language errors.
    pub name: Option<&'static str>,
    /// `error`, `warning` or `note`.
    pub severity: &'static str,
    /// The one-line message.
    pub message: String,
    /// The controller concerned (lints only; `null` otherwise).
    pub controller: Option<String>,
    /// The primary location and its label.
    pub primary: Location,
    /// Secondary locations.
    pub labels: Vec<Location>,
    /// The help line, if any.
    pub help: Option<String>,
    /// The same finding at further places (copies of one rule), reported once; left out when
    /// there are none.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub also: Vec<Location>,
    /// Input values where the finding shows (`fuzzc eval` there confirms it), in input order;
    /// left out when the lint has none.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub witness: Vec<WitnessValue>,
    /// The region of the input space the finding covers, per constrained input; left out when
    /// the lint has none.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub region: Vec<RegionPart>,
}

/// One input's value in a witness.
#[derive(Debug, Clone, Serialize)]
pub struct WitnessValue {
    /// The input's name.
    pub input: String,
    /// Its value, printed in shortest round-trip form.
    pub value: f64,
}

/// A span with 1-based line and column (in characters) of both ends, and its byte offsets.
#[derive(Debug, Serialize)]
pub struct Location {
    /// First byte.
    pub start: usize,
    /// One past the last byte.
    pub end: usize,
    /// Line of `start`.
    pub line: usize,
    /// Column of `start`.
    pub column: usize,
    /// Line of `end`.
    pub end_line: usize,
    /// Column of `end`.
    pub end_column: usize,
    /// What the location says.
    pub label: String,
}

fn location(file: &SourceFile, span: Span, label: &str) -> Location {
    let (line, column) = file.line_col(span.start);
    let (end_line, end_column) = file.line_col(span.end);
    Location {
        start: span.start,
        end: span.end,
        line,
        column,
        end_line,
        end_column,
        label: label.to_string(),
    }
}

fn summary(r: &FileReport) -> Summary {
    Summary {
        errors: r.count(Severity::Error),
        warnings: r.count(Severity::Warning),
        notes: r.count(Severity::Note),
    }
}

fn entries(r: &FileReport) -> Vec<Entry> {
    let f = &r.file;
    let mut out: Vec<Entry> = r
        .errors
        .iter()
        .map(|d| Entry {
            code: d.code.as_str(),
            name: None,
            severity: Severity::Error.as_str(),
            message: d.message.clone(),
            controller: None,
            primary: location(f, d.span, &d.primary_label),
            labels: d
                .labels
                .iter()
                .map(|l| location(f, l.span, &l.message))
                .collect(),
            help: d.help.clone(),
            also: Vec::new(),
            witness: Vec::new(),
            region: Vec::new(),
        })
        .collect();
    out.extend(r.lints.iter().map(|l| {
        Entry {
            code: l.code.as_str(),
            name: Some(l.code.name()),
            severity: l.severity.as_str(),
            message: l.message.clone(),
            controller: l.controller.clone(),
            primary: location(f, l.span, &l.primary_label),
            labels: l
                .labels
                .iter()
                .map(|x| location(f, x.span, &x.message))
                .collect(),
            help: l.help.clone(),
            also: l.also.iter().map(|&s| location(f, s, "")).collect(),
            witness: l
                .witness
                .iter()
                .map(|(input, value)| WitnessValue {
                    input: input.clone(),
                    value: *value,
                })
                .collect(),
            region: l.region.clone(),
        }
    }));
    out
}

/// The JSON report of several files.
pub fn report(files: &[FileReport]) -> Report {
    let entries: Vec<FileEntry> = files
        .iter()
        .map(|r| FileEntry {
            path: r.file.name.clone(),
            diagnostics: entries(r),
            summary: summary(r),
        })
        .collect();
    let total = entries.iter().fold(Summary::default(), |acc, e| Summary {
        errors: acc.errors + e.summary.errors,
        warnings: acc.warnings + e.summary.warnings,
        notes: acc.notes + e.summary.notes,
    });
    Report {
        version: SCHEMA_VERSION,
        files: entries,
        summary: total,
    }
}

/// The JSON report as pretty-printed text.
pub fn to_json(files: &[FileReport]) -> String {
    serde_json::to_string_pretty(&report(files))
        .unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
}

/// A file that could not be read, for the SARIF log's tool notifications.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Unreadable {
    /// The path as given.
    pub path: String,
    /// Why it could not be read.
    pub reason: String,
}

/// Characters an RFC 3986 path keeps as they are; everything else is percent-encoded.
fn keeps(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b"-._~/!$&'()*+,;=:@".contains(&b)
}

fn percent_encode(path: &str) -> String {
    let mut out = String::with_capacity(path.len());
    for b in path.bytes() {
        if keeps(b) {
            out.push(b as char);
        } else {
            out.push_str(&format!("%{b:02X}"));
        }
    }
    out
}

/// A SARIF `artifactLocation` for a path as given: an absolute path becomes a `file://` URI,
/// a relative one a relative reference against `%SRCROOT%` (the working directory).
fn artifact_location(path: &str) -> serde_json::Value {
    let slashed = path.replace('\\', "/");
    if slashed.starts_with('/') {
        serde_json::json!({ "uri": format!("file://{}", percent_encode(&slashed)) })
    } else {
        let relative = slashed.trim_start_matches("./");
        // A first segment with a `:` would read as a URI scheme.
        let relative = match relative.split('/').next() {
            Some(first) if first.contains(':') => format!("./{relative}"),
            _ => relative.to_string(),
        };
        serde_json::json!({ "uri": percent_encode(&relative), "uriBaseId": "%SRCROOT%" })
    }
}

/// A SARIF `location` of a file and region.
fn sarif_location(path: &str, l: &Location) -> serde_json::Value {
    let mut location = serde_json::json!({
        "physicalLocation": {
            "artifactLocation": artifact_location(path),
            "region": {
                "startLine": l.line,
                "startColumn": l.column,
                "endLine": l.end_line,
                "endColumn": l.end_column,
            }
        }
    });
    if !l.label.is_empty() {
        location["message"] = serde_json::json!({ "text": l.label });
    }
    location
}

/// The working directory as a `file://` URI ending in `/`, the base of relative paths.
fn source_root() -> Option<String> {
    let dir = std::env::current_dir().ok()?;
    let mut text = dir.to_str()?.replace('\\', "/");
    if !text.starts_with('/') {
        text.insert(0, '/');
    }
    if !text.ends_with('/') {
        text.push('/');
    }
    Some(format!("file://{}", percent_encode(&text)))
}

/// The first paragraph of a long description, as one line.
fn first_paragraph(text: &str) -> String {
    text.split("\n\n")
        .next()
        .unwrap_or_default()
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

/// The SARIF rule of every code: language errors, then lints, in code order.
fn sarif_rules() -> Vec<serde_json::Value> {
    let mut rules: Vec<serde_json::Value> = Code::ALL
        .iter()
        .map(|c| {
            let text = super::explain::error_text(*c);
            serde_json::json!({
                "id": c.as_str(),
                "shortDescription": { "text": super::explain::error_summary(*c) },
                "fullDescription": { "text": first_paragraph(&text) },
                "help": { "text": text },
                "defaultConfiguration": { "level": "error" },
            })
        })
        .collect();
    rules.extend(LintCode::ALL.iter().map(|c| {
        let text = super::explain::explain(c.as_str()).unwrap_or_default();
        serde_json::json!({
            "id": c.as_str(),
            "name": c.name(),
            "shortDescription": { "text": c.summary() },
            "fullDescription": { "text": first_paragraph(super::explain::lint_text(*c)) },
            "help": { "text": text },
            "defaultConfiguration": { "level": c.default_severity().as_str() },
        })
    }));
    rules
}

/// Where a code is in [`sarif_rules`].
fn rule_index(code: &str) -> Option<usize> {
    Code::ALL
        .iter()
        .map(|c| c.as_str())
        .chain(LintCode::ALL.iter().map(|c| c.as_str()))
        .position(|c| c == code)
}

/// A SARIF 2.1.0 log with one run: every code as a rule, every finding as a result, and one
/// invocation that failed when a file could not be read (each such file a notification).
pub fn to_sarif(files: &[FileReport], unreadable: &[Unreadable]) -> String {
    let results: Vec<serde_json::Value> = files
        .iter()
        .flat_map(|r| {
            entries(r).into_iter().map(move |e| {
                let mut result = serde_json::json!({
                    "ruleId": e.code,
                    "ruleIndex": rule_index(e.code),
                    "level": e.severity,
                    "message": { "text": match &e.help {
                        Some(h) => format!("{} ({h})", e.message),
                        None => e.message.clone(),
                    } },
                    "locations": [sarif_location(&r.file.name, &e.primary)],
                });
                let related: Vec<serde_json::Value> = e
                    .labels
                    .iter()
                    .chain(&e.also)
                    .map(|l| sarif_location(&r.file.name, l))
                    .collect();
                if !related.is_empty() {
                    result["relatedLocations"] = related.into();
                }
                if !e.witness.is_empty() || !e.region.is_empty() {
                    result["properties"] = serde_json::json!({
                        "witness": e.witness,
                        "region": e.region,
                    });
                }
                result
            })
        })
        .collect();
    let notifications: Vec<serde_json::Value> = unreadable
        .iter()
        .map(|u| {
            serde_json::json!({
                "level": "error",
                "message": { "text": format!("cannot read {}: {}", u.path, u.reason) },
                "locations": [{ "physicalLocation": {
                    "artifactLocation": artifact_location(&u.path),
                } }],
            })
        })
        .collect();
    let mut run = serde_json::json!({
        "tool": { "driver": {
            "name": "fuzzc",
            "version": env!("CARGO_PKG_VERSION"),
            "informationUri": env!("CARGO_PKG_REPOSITORY"),
            "rules": sarif_rules(),
        } },
        "invocations": [{
            "executionSuccessful": unreadable.is_empty(),
            "toolExecutionNotifications": notifications,
        }],
        "results": results,
    });
    if let Some(root) = source_root() {
        run["originalUriBaseIds"] = serde_json::json!({ "%SRCROOT%": { "uri": root } });
    }
    let log = serde_json::json!({
        "$schema": "https://json.schemastore.org/sarif-2.1.0.json",
        "version": "2.1.0",
        "runs": [run],
    });
    serde_json::to_string_pretty(&log).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_become_uri_references() {
        assert_eq!(
            artifact_location("/tmp/a dir#1/gap file.fz")["uri"],
            "file:///tmp/a%20dir%231/gap%20file.fz"
        );
        let relative = artifact_location("./rules/100%.fz");
        assert_eq!(relative["uri"], "rules/100%25.fz");
        assert_eq!(relative["uriBaseId"], "%SRCROOT%");
        assert_eq!(artifact_location("c:x.fz")["uri"], "./c:x.fz");
        assert_eq!(artifact_location("é.fz")["uri"], "%C3%A9.fz");
    }

    #[test]
    fn every_code_has_a_rule_index() {
        let rules = sarif_rules();
        for code in Code::ALL
            .iter()
            .map(|c| c.as_str())
            .chain(LintCode::ALL.iter().map(|c| c.as_str()))
        {
            let i = rule_index(code).unwrap();
            assert_eq!(rules[i]["id"], code);
            assert!(!rules[i]["fullDescription"]["text"]
                .as_str()
                .unwrap()
                .is_empty());
        }
    }
}
