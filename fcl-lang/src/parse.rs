//! Text to syntax tree: the pest parser and the translation of its errors into plain words.

use pest::iterators::Pair;
use pest::{Parser as _, Token};

use crate::ast::*;
use crate::diag::{Code, Diagnostic};
use crate::span::{SourceFile, Span};

mod grammar {
    #![allow(missing_docs)]
    #[derive(pest_derive::Parser)]
    #[grammar = "grammar.pest"]
    pub(super) struct FzParser;
}
use grammar::{FzParser, Rule};

/// How deeply groups may nest inside a condition: the limit all readers share.
pub use crate::limits::MAX_NESTING;

mod pieces;
mod relocate;

/// Parses a whole file, or returns the first syntax error.
///
/// A long file's rule blocks are cut into runs of rules parsed apart, on every core
/// (`pieces`); whatever that path cannot parse is parsed again whole, so the answer and every
/// error are the same as a parse in one piece.
pub fn parse(file: &SourceFile) -> Result<File, Diagnostic> {
    if file.text.len() >= pieces::MIN_FILE_BYTES {
        if let Some(parsed) = pieces::parse(&file.text, pieces::PIECE_BYTES) {
            return Ok(parsed);
        }
    }
    parse_whole(file)
}

/// [`parse`] in one piece.
fn parse_whole(file: &SourceFile) -> Result<File, Diagnostic> {
    let mut pairs = FzParser::parse(Rule::file, &file.text).map_err(|e| syntax_error(file, &e))?;
    let root = pairs.next().expect("the file rule always yields one pair");
    check_nesting(&file.text, &root)?;
    file_from(&file.text, root)
}

/// The syntax tree of a parsed `file` pair.
fn file_from(text: &str, root: Pair<'_, Rule>) -> Result<File, Diagnostic> {
    let controllers = root
        .into_inner()
        .filter(|p| p.as_rule() == Rule::controller)
        .map(controller)
        .collect::<Vec<_>>();
    if controllers.is_empty() {
        let end = text.len();
        return Err(Diagnostic::new(
            Code::Syntax,
            "no controller in this file",
            Span::new(end, end),
        )
        .with_primary("the file ends without a controller")
        .with_help("a file holds one or more `controller NAME { ... }` blocks"));
    }
    Ok(File { controllers })
}

/// Rejects conditions nested deeper than [`MAX_NESTING`], without recursing.
fn check_nesting(text: &str, root: &Pair<'_, Rule>) -> Result<(), Diagnostic> {
    // The whole condition is one `expr`; each group inside it opens another.
    let mut depth = 0usize;
    for token in root.clone().tokens() {
        match token {
            Token::Start {
                rule: Rule::expr,
                pos,
            } => {
                depth += 1;
                if depth > MAX_NESTING + 1 {
                    let open = text[..pos.pos()].rfind('(').unwrap_or(pos.pos());
                    return Err(crate::limits::too_deep(
                        Span::new(open, open + 1),
                        depth - 1,
                    ));
                }
            }
            Token::End {
                rule: Rule::expr, ..
            } => depth -= 1,
            _ => {}
        }
    }
    Ok(())
}

/// The pair's span without its leading `///` lines: what a snippet of the item should show.
fn span_after_docs(pair: &Pair<'_, Rule>) -> Span {
    let start = pair
        .clone()
        .into_inner()
        .find(|p| p.as_rule() != Rule::doc)
        .map_or(pair.as_span().start(), |p| p.as_span().start());
    Span::new(start, pair.as_span().end())
}

fn name(pair: Pair<'_, Rule>) -> Name {
    Name {
        text: pair.as_str().to_string(),
        span: pair.as_span().into(),
    }
}

fn number(pair: Pair<'_, Rule>) -> Number {
    // The grammar only admits decimal literals, which Rust's parser always accepts.
    let value = pair.as_str().parse().unwrap_or(f64::NAN);
    Number::plain(value, pair.as_span().into())
}

/// `in [lo, hi]`.
fn bounds(pair: Pair<'_, Rule>) -> Bounds {
    let mut span: Span = pair.as_span().into();
    let mut range = None;
    let mut declared = None;
    for p in pair.into_inner() {
        match p.as_rule() {
            Rule::range => range = Some(p),
            Rule::ident => declared = Some(name(p)),
            _ => {}
        }
    }
    let range = range.expect("grammar requires a range");
    let range_end = range.as_span().end();
    let mut ends = range.into_inner().map(number);
    let lo = ends.next().expect("grammar requires lo");
    let hi = ends.next().expect("grammar requires hi");
    // Ends at `]` or the name, not at the blanks the pair runs on over.
    span.end = declared.as_ref().map_or(range_end, |n: &Name| n.span.end);
    Bounds {
        lo: lo.value,
        hi: hi.value,
        lo_span: lo.span,
        hi_span: hi.span,
        name: declared,
        span,
    }
}

/// `NAME` or `-NAME` where a number goes: a number whose value lowering resolves.
fn reference(pair: Pair<'_, Rule>) -> Number {
    let span: Span = pair.as_span().into();
    let mut negated = false;
    let mut referred = None;
    for p in pair.into_inner() {
        match p.as_rule() {
            Rule::negative => negated = true,
            Rule::ident => referred = Some(name(p)),
            _ => {}
        }
    }
    Number {
        value: f64::NAN,
        span,
        bounds: None,
        reference: Some(Box::new(Reference {
            name: referred.expect("grammar requires a name"),
            negated,
        })),
    }
}

/// Numbers each with the `in [lo, hi]` that follows it, if any.
fn numbers_with_bounds<'i>(pairs: impl Iterator<Item = Pair<'i, Rule>>) -> Vec<Number> {
    let mut out: Vec<Number> = Vec::new();
    for p in pairs {
        match p.as_rule() {
            Rule::number => out.push(number(p)),
            Rule::reference => out.push(reference(p)),
            Rule::bounds => {
                if let Some(last) = out.last_mut() {
                    last.bounds = Some(Box::new(bounds(p)));
                }
            }
            _ => {}
        }
    }
    out
}

fn doc_text(pair: Pair<'_, Rule>) -> String {
    let text = pair.into_inner().next().map_or("", |t| t.as_str());
    text.strip_prefix(' ')
        .unwrap_or(text)
        .trim_end()
        .to_string()
}

fn controller(pair: Pair<'_, Rule>) -> Controller {
    let span = span_after_docs(&pair);
    let mut doc = Vec::new();
    let mut controller_name = None;
    let mut items = Vec::new();
    for p in pair.into_inner() {
        match p.as_rule() {
            Rule::doc => doc.push(doc_text(p)),
            Rule::ident => controller_name = Some(name(p)),
            Rule::variable => items.push(Item::Variable(variable(p))),
            Rule::setting => items.push(Item::Setting(setting(p))),
            Rule::rule_block => items.extend(
                p.into_inner()
                    .filter(|r| r.as_rule() == Rule::if_rule)
                    .map(|r| Item::Rule(rule(r))),
            ),
            Rule::table => items.push(Item::Table(table(p))),
            _ => {}
        }
    }
    Controller {
        doc,
        name: controller_name.expect("grammar requires a name"),
        items,
        span,
    }
}

fn variable(pair: Pair<'_, Rule>) -> Variable {
    let span = span_after_docs(&pair);
    let mut doc = Vec::new();
    let mut kind = VarKind::Input;
    let mut var_name = None;
    let mut range = None;
    let mut unit = None;
    let mut terms = Vec::new();
    let mut settings = Vec::new();
    for p in pair.into_inner() {
        match p.as_rule() {
            Rule::doc => doc.push(doc_text(p)),
            Rule::var_kind => {
                kind = if p.as_str() == "input" {
                    VarKind::Input
                } else {
                    VarKind::Output
                }
            }
            Rule::ident => var_name = Some(name(p)),
            Rule::range => {
                let range_span: Span = p.as_span().into();
                let mut ends = p.into_inner().map(number);
                let lo = ends.next().expect("grammar requires lo");
                let hi = ends.next().expect("grammar requires hi");
                range = Some((lo, hi, range_span));
            }
            Rule::unit => unit = Some(name(p)),
            Rule::term => terms.push(term(p)),
            Rule::setting => settings.push(setting(p)),
            _ => {}
        }
    }
    let (lo, hi, range_span) = range.expect("grammar requires a range");
    Variable {
        doc,
        kind,
        name: var_name.expect("grammar requires a name"),
        lo,
        hi,
        range_span,
        unit,
        terms,
        settings,
        span,
    }
}

fn term(pair: Pair<'_, Rule>) -> Term {
    let mut doc = Vec::new();
    let mut term_name = None;
    let mut call = None;
    for p in pair.into_inner() {
        match p.as_rule() {
            Rule::doc => doc.push(doc_text(p)),
            Rule::ident => term_name = Some(name(p)),
            Rule::shape => call = Some(p),
            _ => {}
        }
    }
    let call = call.expect("grammar requires a shape");
    let call_span = call.as_span().into();
    let mut inner = call.into_inner();
    let shape = name(inner.next().expect("grammar requires a shape name"));
    let args = inner.map(arg).collect();
    Term {
        doc,
        name: term_name.expect("grammar requires a name"),
        shape,
        args,
        call_span,
    }
}

fn arg(pair: Pair<'_, Rule>) -> Arg {
    let span: Span = pair.as_span().into();
    match pair.as_rule() {
        Rule::point => {
            let mut coords = numbers_with_bounds(pair.into_inner()).into_iter();
            let x = coords.next().expect("grammar requires x");
            let y = coords.next().expect("grammar requires y");
            Arg::Point(x, y, span)
        }
        Rule::text => {
            let quoted = pair.as_str();
            Arg::Text(quoted[1..quoted.len() - 1].to_string(), span)
        }
        _ => {
            let mut terms: Vec<SumTerm> = Vec::new();
            let mut negate = false;
            for p in pair.into_inner() {
                match p.as_rule() {
                    Rule::add_op => negate = p.as_str() == "-",
                    Rule::linear_term => {
                        let parts: Vec<_> = p.into_inner().collect();
                        let variable = parts
                            .iter()
                            .find(|p| p.as_rule() == Rule::ident)
                            .cloned()
                            .map(name);
                        let coefficient = numbers_with_bounds(parts.into_iter())
                            .pop()
                            .expect("grammar requires a number");
                        // Ends at the number or name, not at the blanks the pair runs on over.
                        let term_span = variable
                            .as_ref()
                            .map_or(coefficient.span, |v| coefficient.span.join(v.span));
                        let sign = if negate { -1.0 } else { 1.0 };
                        let tunable =
                            coefficient.bounds.is_some() || coefficient.reference.is_some();
                        terms.push(SumTerm {
                            coefficient: sign * coefficient.value,
                            number_span: coefficient.span,
                            bounds: coefficient.bounds,
                            negated: negate && tunable,
                            reference: coefficient.reference,
                            variable,
                            span: term_span,
                        });
                    }
                    _ => {}
                }
            }
            let span = match (terms.first(), terms.last()) {
                (Some(first), Some(last)) => first.span.join(last.span),
                _ => span,
            };
            Arg::Sum(terms, span)
        }
    }
}

fn setting(pair: Pair<'_, Rule>) -> Setting {
    let span = pair.as_span().into();
    let mut inner = pair.into_inner();
    let key = name(inner.next().expect("grammar requires a key"));
    let value = inner.next().expect("grammar requires a value");
    Setting {
        key,
        value: setting_value(value),
        span,
    }
}

fn setting_value(pair: Pair<'_, Rule>) -> SettingValue {
    match pair.as_rule() {
        Rule::number => SettingValue::Number(number(pair)),
        Rule::held => {
            let span = pair.as_span().into();
            let initial = pair.into_inner().next().expect("grammar requires a value");
            SettingValue::Hold {
                initial: Box::new(setting_value(initial)),
                span,
            }
        }
        _ => SettingValue::Name(name(pair)),
    }
}

fn rule(pair: Pair<'_, Rule>) -> crate::ast::Rule {
    let mut span = span_after_docs(&pair);
    let mut doc = Vec::new();
    let mut antecedent = None;
    let mut consequents = Vec::new();
    for p in pair.into_inner() {
        match p.as_rule() {
            Rule::doc => doc.push(doc_text(p)),
            Rule::expr => antecedent = Some(expr(p)),
            Rule::consequent => consequents.push(consequent(p)),
            _ => {}
        }
    }
    // The pair's own span runs on over the blanks and comments after the last conclusion.
    if let Some(last) = consequents.last() {
        span.end = last.span.end;
    }
    crate::ast::Rule {
        doc,
        antecedent: antecedent.expect("grammar requires a condition"),
        consequents,
        span,
    }
}

fn expr(pair: Pair<'_, Rule>) -> Expr {
    let span: Span = pair.as_span().into();
    match pair.as_rule() {
        Rule::expr | Rule::conjunction => {
            let is_or = pair.as_rule() == Rule::expr;
            let mut inner = pair
                .into_inner()
                .filter(|p| !matches!(p.as_rule(), Rule::kw_or | Rule::kw_and))
                .map(expr);
            let first = inner.next().expect("grammar requires an operand");
            // Most conditions are one conjunction: no list for a single operand.
            let Some(second) = inner.next() else {
                return first;
            };
            let mut operands = vec![first, second];
            operands.extend(inner);
            // The pair's own span runs on over the blanks and comments after the last operand.
            let span = match (operands.first(), operands.last()) {
                (Some(first), Some(last)) => first.span().join(last.span()),
                _ => span,
            };
            if is_or {
                Expr::Or(operands, span)
            } else {
                Expr::And(operands, span)
            }
        }
        Rule::negation => {
            let inner = pair
                .into_inner()
                .find(|p| p.as_rule() == Rule::expr)
                .expect("grammar requires a group");
            Expr::Not(Box::new(expr(inner)), span)
        }
        _ => {
            let mut parts = pair.into_inner().filter(|p| p.as_rule() != Rule::kw_is);
            let variable = name(parts.next().expect("grammar requires a variable"));
            let mut hedges = Vec::new();
            let mut term = None;
            for p in parts {
                if p.as_rule() == Rule::hedge {
                    let word = match p.as_str() {
                        "not" => HedgeWord::Not,
                        "very" => HedgeWord::Very,
                        "somewhat" => HedgeWord::Somewhat,
                        "seldom" => HedgeWord::Seldom,
                        _ => HedgeWord::Extremely,
                    };
                    hedges.push((word, p.as_span().into()));
                } else if p.as_rule() == Rule::power_hedge {
                    hedges.push(power_hedge(p));
                } else {
                    term = Some(name(p));
                }
            }
            Expr::Is {
                variable,
                hedges,
                term: term.expect("grammar requires a term"),
                span,
            }
        }
    }
}

/// `power(p)` and its span (the exponent's range is checked when lowering).
fn power_hedge(pair: Pair<'_, Rule>) -> (HedgeWord, Span) {
    let span = pair.as_span().into();
    let exponent = pair
        .into_inner()
        .find(|p| p.as_rule() == Rule::number)
        .map(number)
        .expect("grammar requires an exponent");
    (HedgeWord::Power(exponent.value), span)
}

fn consequent(pair: Pair<'_, Rule>) -> Consequent {
    let mut variable = None;
    let mut term = None;
    let mut weight = None;
    let mut hedges = Vec::new();
    for p in pair.into_inner() {
        match p.as_rule() {
            Rule::conclusion_hedge => {
                let word = match p.as_str() {
                    "very" => HedgeWord::Very,
                    "somewhat" => HedgeWord::Somewhat,
                    "seldom" => HedgeWord::Seldom,
                    _ => HedgeWord::Extremely,
                };
                hedges.push((word, p.as_span().into()));
            }
            Rule::power_hedge => hedges.push(power_hedge(p)),
            Rule::ident if variable.is_none() => variable = Some(name(p)),
            Rule::ident => term = Some(name(p)),
            Rule::number => weight = Some(number(p)),
            Rule::reference => weight = Some(reference(p)),
            Rule::bounds => {
                if let Some(w) = weight.as_mut() {
                    w.bounds = Some(Box::new(bounds(p)));
                }
            }
            _ => {}
        }
    }
    let variable = variable.expect("grammar requires an output");
    let term = term.expect("grammar requires a term");
    // Ends at the term or weight, not at the blanks and comments the pair runs on over.
    let span = variable
        .span
        .join(weight.as_ref().map_or(term.span, |w: &Number| {
            w.bounds.as_ref().map_or(w.span, |b| b.span)
        }));
    Consequent {
        variable,
        hedges,
        term,
        weight,
        span,
    }
}

fn table(pair: Pair<'_, Rule>) -> Table {
    let span = span_after_docs(&pair);
    let mut doc = Vec::new();
    let mut names = Vec::new();
    let mut columns = Vec::new();
    let mut rows = Vec::new();
    for p in pair.into_inner() {
        match p.as_rule() {
            Rule::doc => doc.push(doc_text(p)),
            Rule::ident => names.push(name(p)),
            Rule::table_header => {
                columns = p
                    .into_inner()
                    .filter_map(|c| c.into_inner().next())
                    .map(name)
                    .collect()
            }
            Rule::table_row => {
                let mut inner = p.into_inner();
                let label = name(inner.next().expect("grammar requires a row label"));
                let cells = inner
                    .map(|cell| {
                        let content = cell
                            .into_inner()
                            .next()
                            .expect("a cell holds a term or `-`");
                        match content.as_rule() {
                            Rule::no_rule => Cell::Empty(content.as_span().into()),
                            _ => Cell::Term(name(content)),
                        }
                    })
                    .collect::<Vec<_>>();
                // From the label to the last cell, not over the blanks after it.
                let row_span = cells.last().map_or(label.span, |c| match c {
                    Cell::Term(n) => label.span.join(n.span),
                    Cell::Empty(s) => label.span.join(*s),
                });
                rows.push(Row {
                    label,
                    cells,
                    span: row_span,
                });
            }
            _ => {}
        }
    }
    let mut names = names.into_iter();
    let output = names.next().expect("grammar requires an output");
    let row_input = names.next().expect("grammar requires a row input");
    let column_input = names.next().expect("grammar requires a column input");
    Table {
        doc,
        output,
        row_input,
        column_input,
        columns,
        rows,
        span,
    }
}

/// Human words for what a grammar rule stands for, used in "expected ..." messages.
fn describe(rule: Rule) -> &'static str {
    match rule {
        Rule::EOI => "end of file",
        Rule::controller | Rule::kw_controller => "`controller NAME { ... }`",
        Rule::doc => "a `///` doc comment",
        Rule::variable | Rule::var_kind => "an `input` or `output` block",
        Rule::range => "a range such as `[-1, 1]`",
        Rule::unit => "a unit such as `m/s`",
        Rule::term => "a term such as `cold = triangle(0, 10, 20)`",
        Rule::shape => "a term shape such as `triangle(a, b, c)`",
        Rule::point => "a point `(x, y)`",
        Rule::text => "a quoted formula such as `\"sin(x) / x\"`",
        Rule::bounds => "`in [lo, hi]`",
        Rule::reference | Rule::negative => "a tunable number's name",
        Rule::coordinate => "a number",
        Rule::kw_as => "`as`",
        Rule::linear | Rule::linear_term => "a number",
        // Only reported after a shape parameter, where `,` and `)` (which pest does not list) fit.
        Rule::add_op => "`,` or `)`",
        Rule::setting | Rule::setting_key => "a setting such as `and = min`",
        Rule::rule_block | Rule::kw_rules => "`rules { ... }`",
        Rule::if_rule | Rule::kw_if => "a rule `if ... then ...`",
        Rule::expr | Rule::conjunction | Rule::proposition => {
            "a condition such as `error is small`"
        }
        Rule::negation | Rule::kw_not => "`not (...)`",
        Rule::hedge => "a hedge (`not`, `very`, `somewhat`, `extremely`, `seldom`)",
        Rule::conclusion_hedge => {
            "a hedge on a conclusion (`very`, `somewhat`, `extremely`, `seldom`)"
        }
        Rule::power_hedge => "a power hedge (`power(3)`)",
        Rule::consequent => "a conclusion such as `power is high`",
        Rule::table | Rule::kw_table => "`table OUTPUT(ROW_INPUT, COLUMN_INPUT) { ... }`",
        Rule::table_header | Rule::column_label => "column labels (terms of the column input)",
        Rule::table_row => "a table row such as `small: low high -`",
        Rule::table_cell | Rule::no_rule => "an output term or `-`",
        Rule::number => "a number",
        Rule::held => "`hold(v)`",
        Rule::ident => "a name",
        Rule::kw_in => "`in`",
        Rule::kw_then => "`then`",
        Rule::kw_is => "`is`",
        Rule::kw_and => "`and`",
        Rule::kw_or => "`or`",
        Rule::kw_with => "`with`",
        Rule::file
        | Rule::rule_run
        | Rule::WHITESPACE
        | Rule::COMMENT
        | Rule::doc_text
        | Rule::controller_item
        | Rule::variable_item
        | Rule::shape_arg
        | Rule::setting_value
        | Rule::factor
        | Rule::ident_char
        | Rule::keyword => "more input",
    }
}

/// The words of the language, which cannot be names.
pub const KEYWORDS: [&str; 25] = [
    "controller",
    "input",
    "output",
    "in",
    "as",
    "rules",
    "table",
    "if",
    "then",
    "is",
    "and",
    "or",
    "not",
    "very",
    "somewhat",
    "extremely",
    "seldom",
    "with",
    "implication",
    "aggregation",
    "defuzzify",
    "default",
    "resolution",
    "samples",
    "clamp",
];

/// Whether a rule pest reports starts an item of a `{ ... }` block, so that `}` is also valid there.
fn starts_block_item(rule: Rule) -> bool {
    matches!(
        rule,
        Rule::variable
            | Rule::var_kind
            | Rule::setting
            | Rule::setting_key
            | Rule::table
            | Rule::kw_table
            | Rule::rule_block
            | Rule::kw_rules
            | Rule::term
            | Rule::if_rule
            | Rule::kw_if
            | Rule::table_row
    )
}

fn syntax_error(file: &SourceFile, error: &pest::error::Error<Rule>) -> Diagnostic {
    let start = match error.location {
        pest::error::InputLocation::Pos(p) => p,
        pest::error::InputLocation::Span((s, _)) => s,
    };
    let rest = file.text.get(start..).unwrap_or("");
    // An unclosed `/*` cannot be skipped as a comment, so the parse stops right at it.
    if rest.starts_with("/*") && !rest.contains("*/") {
        return Diagnostic::new(
            Code::Syntax,
            "unterminated block comment",
            Span::new(start, start + 2),
        )
        .with_primary("this `/*` is never closed")
        .with_help("end the comment with `*/`");
    }
    let found = token_at(&file.text, start);
    let span = Span::new(start, start + found.len());
    let after = rest[found.len()..].trim_start();
    let (message, help) = match &error.variant {
        pest::error::ErrorVariant::ParsingError { positives, .. } => {
            let mut unique = Vec::new();
            for w in positives.iter().map(|r| describe(*r)) {
                if !unique.contains(&w) {
                    unique.push(w);
                }
            }
            // pest reports rules, not punctuation: add the closers the grammar also allows here.
            if positives.contains(&Rule::kw_or) && !positives.contains(&Rule::kw_then) {
                // `and`/`or` without `then` means inside `( ... )` or `not ( ... )`.
                unique.push("`)`");
            }
            if positives.iter().any(|r| starts_block_item(*r)) {
                unique.push("`}`");
            }
            (
                format!("expected {}", join_or(&unique)),
                help_for(positives, found, after),
            )
        }
        // pest's own limits ("stack limit reached", "call limit reached") on very deep nesting.
        pest::error::ErrorVariant::CustomError { message }
            if message.ends_with("limit reached") =>
        {
            (
                "text nested too deeply to parse".to_string(),
                Some(format!(
                    "groups `( ... )` and `not ( ... )` may nest at most {MAX_NESTING} deep"
                )),
            )
        }
        pest::error::ErrorVariant::CustomError { message } => (message.clone(), None),
    };
    let primary = match &error.variant {
        pest::error::ErrorVariant::ParsingError { positives, .. }
            if positives.contains(&Rule::shape)
                && crate::lower::SHAPES.iter().any(|(k, _)| *k == found)
                && !after.starts_with('(') =>
        {
            format!("`{found}` without `(...)`")
        }
        _ if found.is_empty() => "found end of file".to_string(),
        _ => format!("found `{found}`"),
    };
    let mut d = Diagnostic::new(Code::Syntax, message, span).with_primary(primary);
    if let Some(help) = help {
        d = d.with_help(help);
    }
    d
}

/// A hint for the error; `found` is the token where parsing stopped, `after` the text after it.
fn help_for(positives: &[Rule], found: &str, after: &str) -> Option<String> {
    if KEYWORDS.contains(&found) {
        if positives.contains(&Rule::ident) || after.starts_with('=') {
            return Some(format!(
                "`{found}` is a keyword and cannot be used as a name"
            ));
        }
        let opens_item = matches!(found, "controller" | "input" | "output" | "rules" | "table");
        if opens_item && positives.iter().any(|r| starts_block_item(*r)) {
            return Some(format!(
                "`{found}` cannot appear here: is the `}}` of the block before it missing?"
            ));
        }
    }
    if found == "if" && positives.contains(&Rule::kw_rules) {
        return Some("rules are written inside a `rules { ... }` block".into());
    }
    if found.is_empty() && positives.iter().any(|r| starts_block_item(*r)) {
        return Some("the file ends inside a `{ ... }` block: is a closing `}` missing?".into());
    }
    if found.starts_with(|c: char| !c.is_ascii()) && found.starts_with(char::is_alphanumeric) {
        return Some(format!(
            "names are written with ASCII letters, digits and `_` only; `{}` cannot appear in one",
            found.chars().next().unwrap_or_default()
        ));
    }
    let help = if positives.contains(&Rule::shape) {
        if crate::lower::SHAPES.iter().any(|(k, _)| *k == found) || after.starts_with('(') {
            "a term is written `name = shape(parameters)`, for example `cold = triangle(0, 10, 20)`"
        } else {
            "a term is written `name = shape(parameters)`, for example `cold = triangle(0, 10, 20)`; \
             the settings are `and`, `or`, `implication`, `aggregation`, `defuzzify`, `default`, `resolution`, `samples` and `clamp`"
        }
    } else if positives.contains(&Rule::add_op) {
        "shape parameters are numbers separated by commas, as in `triangle(0, 5, 10)`"
    } else if positives.contains(&Rule::range) {
        "a variable is written `input NAME in [lo, hi] UNIT { terms }`"
    } else if positives.contains(&Rule::kw_then) {
        "a rule is written `if INPUT is TERM and ... then OUTPUT is TERM`"
    } else if positives.contains(&Rule::consequent) {
        "a conclusion is written `OUTPUT is TERM` or `OUTPUT is TERM with 0.5`"
    } else if positives.contains(&Rule::proposition) || positives.contains(&Rule::expr) {
        "a condition is written `INPUT is [not|very|somewhat|extremely] TERM`, joined by `and` / `or`"
    } else if positives.contains(&Rule::table_cell) || positives.contains(&Rule::table_row) {
        "a table row is a row term, `:`, then one output term or `-` per column"
    } else if positives.contains(&Rule::controller) {
        "a file holds `controller NAME { ... }` blocks"
    } else if positives.contains(&Rule::variable) || positives.contains(&Rule::setting) {
        "a controller holds `input`/`output` blocks, settings such as `and = min`, `rules { ... }` and `table` blocks"
    } else {
        return None;
    };
    Some(help.to_string())
}

fn join_or(items: &[&str]) -> String {
    match items {
        [] => "something else".to_string(),
        [one] => one.to_string(),
        [init @ .., last] => format!("{} or {last}", init.join(", ")),
    }
}

/// The token starting at `offset`: a word, or one character, or nothing at the end.
fn token_at(text: &str, offset: usize) -> &str {
    let rest = &text[offset.min(text.len())..];
    let word_len: usize = rest
        .chars()
        .take_while(|c| c.is_alphanumeric() || *c == '_')
        .map(char::len_utf8)
        .sum();
    if word_len > 0 {
        &rest[..word_len]
    } else {
        rest.chars().next().map_or("", |c| &rest[..c.len_utf8()])
    }
}
