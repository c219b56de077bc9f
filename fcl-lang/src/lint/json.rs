//! Machine-readable reports: `fuzzc check --format json` (schema in `docs/lint-json.md`,
//! version [`SCHEMA_VERSION`]) and `--format sarif` (SARIF 2.1.0).

use serde::Serialize;

use super::{FileReport, LintCode};
use crate::diag::{Code, Severity};
use crate::span::{SourceFile, Span};

/// The version of the JSON schema; it changes only when a field changes meaning or goes away.
pub const SCHEMA_VERSION: u32 = 1;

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
    /// `E0105`, `W0101`, ...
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

/// A SARIF `location` of a file and region.
fn sarif_location(uri: &str, l: &Location) -> serde_json::Value {
    serde_json::json!({
        "physicalLocation": {
            "artifactLocation": { "uri": uri },
            "region": {
                "startLine": l.line,
                "startColumn": l.column,
                "endLine": l.end_line,
                "endColumn": l.end_column,
            }
        }
    })
}

/// A SARIF 2.1.0 log with one run, every code as a rule, every finding as a result.
pub fn to_sarif(files: &[FileReport]) -> String {
    let mut rules: Vec<serde_json::Value> = Code::ALL
        .iter()
        .map(|c| {
            serde_json::json!({
                "id": c.as_str(),
                "shortDescription": { "text": super::explain::error_summary(*c) },
                "defaultConfiguration": { "level": "error" },
            })
        })
        .collect();
    rules.extend(LintCode::ALL.iter().map(|c| {
        serde_json::json!({
            "id": c.as_str(),
            "name": c.name(),
            "shortDescription": { "text": c.summary() },
            "defaultConfiguration": { "level": c.default_severity().as_str() },
        })
    }));
    let results: Vec<serde_json::Value> = files
        .iter()
        .flat_map(|r| {
            entries(r).into_iter().map(move |e| {
                let mut result = serde_json::json!({
                    "ruleId": e.code,
                    "level": e.severity,
                    "message": { "text": match &e.help {
                        Some(h) => format!("{} ({h})", e.message),
                        None => e.message.clone(),
                    } },
                    "locations": [sarif_location(&r.file.name, &e.primary)],
                });
                if !e.also.is_empty() {
                    result["relatedLocations"] = e
                        .also
                        .iter()
                        .map(|l| sarif_location(&r.file.name, l))
                        .collect();
                }
                result
            })
        })
        .collect();
    let log = serde_json::json!({
        "$schema": "https://json.schemastore.org/sarif-2.1.0.json",
        "version": "2.1.0",
        "runs": [{
            "tool": { "driver": {
                "name": "fuzzc",
                "version": env!("CARGO_PKG_VERSION"),
                "rules": rules,
            } },
            "results": results,
        }],
    });
    serde_json::to_string_pretty(&log).unwrap_or_default()
}
