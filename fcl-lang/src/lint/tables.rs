//! FZW0501: rule tables with cells that hold no rule (`-`, or rows and columns left out);
//! FZW0503 (opt-in): tables whose conclusions do not rise or fall steadily with the ordered
//! terms of their inputs.

use super::{list, Lint, LintCode};
use crate::ast;
use crate::ir::{Controller, Shape, Variable};
use crate::span::Span;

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
        found.extend(monotone(c, t, rows, columns));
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

/// Where a term sits on its variable's axis: the middle of the points where it is highest
/// (its value for a singleton or constant); `None` for a linear Sugeno term.
fn centre(shape: &Shape, v: &Variable) -> Option<f64> {
    match shape {
        Shape::Singleton { x } => return Some(*x),
        Shape::Constant { value } => return Some(*value),
        Shape::Linear { .. } => return None,
        _ => {}
    }
    let (lo, hi) = (v.range.lo, v.range.hi);
    let mut xs: Vec<f64> = (0..=400)
        .map(|i| lo + (hi - lo) * i as f64 / 400.0)
        .collect();
    xs.extend(
        shape
            .breakpoints()
            .into_iter()
            .filter(|x| (lo..=hi).contains(x)),
    );
    xs.sort_by(f64::total_cmp);
    let top = xs.iter().map(|&x| shape.membership(x)).fold(0.0, f64::max);
    let high: Vec<f64> = xs
        .into_iter()
        .filter(|&x| top > 0.0 && shape.membership(x) >= top)
        .collect();
    Some(0.5 * (high.first()? + high.last()?))
}

/// Each term's rank along its variable (0 the leftmost), or `None` if some term has no place.
fn ranks(v: &Variable) -> Option<Vec<usize>> {
    let centres: Vec<f64> = v
        .terms
        .iter()
        .map(|t| centre(&t.shape, v))
        .collect::<Option<_>>()?;
    let mut order: Vec<usize> = (0..centres.len()).collect();
    order.sort_by(|&a, &b| centres[a].total_cmp(&centres[b]));
    let mut rank = vec![0; centres.len()];
    for (r, &t) in order.iter().enumerate() {
        rank[t] = r;
    }
    Some(rank)
}

/// A filled cell: the output term's rank, its name and where it is written.
type Filled<'t> = (usize, &'t str, Span);

/// One step between neighbouring filled cells of a row or a column, in rank order.
struct Step {
    /// +1 rising, -1 falling.
    sign: i32,
    /// The cell the step ends at.
    span: Span,
    /// The two cells' output terms and the input terms the step goes between.
    text: String,
}

/// The steps between neighbouring filled cells of one row or column (in rank order) whose
/// output terms differ; `between(i, j)` says where the step is, by the cells' ranks.
fn steps(filled: &[(usize, &Filled<'_>)], between: impl Fn(usize, usize) -> String) -> Vec<Step> {
    filled
        .windows(2)
        .filter(|pair| pair[0].1 .0 != pair[1].1 .0)
        .map(|pair| {
            let ((i, a), (j, b)) = (pair[0], pair[1]);
            Step {
                sign: if b.0 > a.0 { 1 } else { -1 },
                span: b.2,
                text: format!("from `{}` to `{}` where {}", a.1, b.1, between(i, j)),
            }
        })
        .collect()
}

/// FZW0503: along each input, the conclusions of a table move one way (rising or falling)
/// in every row and every column, with the terms of the inputs and of the output each in
/// the order of their peaks.
fn monotone(c: &Controller, t: &ast::Table, rows: &Variable, columns: &Variable) -> Option<Lint> {
    let output = c
        .outputs
        .iter()
        .find(|o| o.variable.name == t.output.text)?;
    let (row_rank, column_rank, output_rank) =
        (ranks(rows)?, ranks(columns)?, ranks(&output.variable)?);
    // grid[row rank][column rank] = (output rank, output term, cell span)
    let mut grid: Vec<Vec<Option<Filled<'_>>>> =
        vec![vec![None; columns.terms.len()]; rows.terms.len()];
    for row in &t.rows {
        let r = row_rank[rows.term(&row.label.text)?.index()];
        for (cell, column) in row.cells.iter().zip(&t.columns) {
            let ast::Cell::Term(name) = cell else {
                continue;
            };
            let k = column_rank[columns.term(&column.text)?.index()];
            let o = output.variable.term(&name.text)?;
            grid[r][k] = Some((output_rank[o.index()], name.text.as_str(), name.span));
        }
    }
    let rank_name = |v: &Variable, ranks: &[usize], r: usize| -> String {
        let t = ranks.iter().position(|&x| x == r).unwrap_or(0);
        v.terms[t].name.clone()
    };
    // Steps along the columns (within a row), then along the rows (within a column).
    let mut along: [(Vec<Step>, &Variable); 2] = [(Vec::new(), columns), (Vec::new(), rows)];
    for (r, line) in grid.iter().enumerate() {
        let filled: Vec<(usize, &Filled<'_>)> = line
            .iter()
            .enumerate()
            .filter_map(|(k, cell)| cell.as_ref().map(|x| (k, x)))
            .collect();
        along[0].0.extend(steps(&filled, |k0, k1| {
            format!(
                "`{}` goes from `{}` to `{}` (row `{}`)",
                columns.name,
                rank_name(columns, &column_rank, k0),
                rank_name(columns, &column_rank, k1),
                rank_name(rows, &row_rank, r)
            )
        }));
    }
    for k in 0..columns.terms.len() {
        let filled: Vec<(usize, &Filled<'_>)> = grid
            .iter()
            .enumerate()
            .filter_map(|(r, line)| line[k].as_ref().map(|x| (r, x)))
            .collect();
        along[1].0.extend(steps(&filled, |r0, r1| {
            format!(
                "`{}` goes from `{}` to `{}` (column `{}`)",
                rows.name,
                rank_name(rows, &row_rank, r0),
                rank_name(rows, &row_rank, r1),
                rank_name(columns, &column_rank, k)
            )
        }));
    }
    for (steps, v) in &along {
        let trend: i32 = steps.iter().map(|s| s.sign).sum();
        let direction = if trend >= 0 { 1 } else { -1 };
        let against: Vec<&Step> = steps.iter().filter(|s| s.sign != direction).collect();
        let Some(first) = against.first() else {
            continue;
        };
        let (with, word) = if direction > 0 {
            ("rises", "falls")
        } else {
            ("falls", "rises")
        };
        return Some(
            Lint::new(
                LintCode::TableNotMonotone,
                format!(
                    "table `{}({}, {})` is not monotone in `{}`: it {with} with `{}` elsewhere, \
                     but {word} {} ({} such step{})",
                    t.output.text,
                    t.row_input.text,
                    t.column_input.text,
                    v.name,
                    v.name,
                    first.text,
                    against.len(),
                    if against.len() == 1 { "" } else { "s" }
                ),
                first.span,
            )
            .with_primary(format!("{word} against the table's trend"))
            .with_help(
                "with the terms in the order of their peaks, a monotone controller's table \
                 changes one way along each input; check this cell, or allow FZW0503 with a \
                 reason if the surface is meant to turn there",
            ),
        );
    }
    None
}
