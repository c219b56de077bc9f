//! FZW0501: rule tables with cells that hold no rule (`-`, or rows and columns left out).

use super::{list, Lint, LintCode};
use crate::ast;
use crate::ir::Controller;

/// FZW0501 for every table of the controller.
pub(crate) fn lint(c: &Controller, syntax: &ast::Controller) -> Vec<Lint> {
    let mut found = Vec::new();
    for item in &syntax.items {
        let ast::Item::Table(t) = item else { continue };
        let (Some(rows), Some(columns)) =
            (c.input(&t.row_input.text), c.input(&t.column_input.text))
        else {
            continue;
        };
        let (rows, columns) = (&c.inputs[rows.index()], &c.inputs[columns.index()]);
        let mut filled = vec![vec![false; columns.terms.len()]; rows.terms.len()];
        let mut empty_cells = Vec::new();
        for row in &t.rows {
            let Some(r) = rows.term(&row.label.text) else {
                continue;
            };
            for (cell, column) in row.cells.iter().zip(&t.columns) {
                match cell {
                    ast::Cell::Term(_) => {
                        if let Some(k) = columns.term(&column.text) {
                            filled[r.index()][k.index()] = true;
                        }
                    }
                    ast::Cell::Empty(span) => empty_cells.push(*span),
                }
            }
        }
        let missing: Vec<String> = rows
            .terms
            .iter()
            .enumerate()
            .flat_map(|(r, rt)| {
                let filled = &filled;
                columns
                    .terms
                    .iter()
                    .enumerate()
                    .filter(move |(k, _)| !filled[r][*k])
                    .map(move |(_, ct)| format!("{}/{}", rt.name, ct.name))
            })
            .collect();
        if missing.is_empty() {
            continue;
        }
        let total = rows.terms.len() * columns.terms.len();
        let mut shown: Vec<String> = missing.iter().take(4).map(|m| format!("`{m}`")).collect();
        if missing.len() > 4 {
            shown.push(format!("{} more", missing.len() - 4));
        }
        let primary = empty_cells.first().copied().unwrap_or(t.output.span);
        let mut lint = Lint::new(
            LintCode::TableMissingCells,
            format!(
                "table `{}({}, {})` has no rule for {} of its {total} cells: {}",
                t.output.text,
                t.row_input.text,
                t.column_input.text,
                missing.len(),
                list(&shown)
            ),
            primary,
        )
        .with_primary(if empty_cells.is_empty() {
            "rows or columns left out"
        } else {
            "no rule"
        })
        .with_help(
            "fill the cells, or allow FZW0501 with a reason if the default (or another rule) \
             is meant there",
        );
        for span in empty_cells.iter().skip(1).take(5) {
            lint = lint.with_label(*span, "no rule");
        }
        found.push(lint);
    }
    found
}
