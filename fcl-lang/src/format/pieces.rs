//! The text of small pieces of syntax: conditions with the parentheses their tree needs, and
//! number literals as written.

use crate::ast::{Expr, HedgeWord};

/// A condition as written, with the parentheses that keep its tree: an `and` or `or` inside an
/// `and`, and an `or` inside an `or`.
pub(super) fn expr_text(e: &Expr) -> String {
    match e {
        Expr::Is {
            variable,
            hedges,
            term,
            ..
        } => {
            let mut words = vec![variable.text.clone(), "is".to_string()];
            words.extend(hedges.iter().map(|(h, _)| hedge_word(*h)));
            words.push(term.text.clone());
            words.join(" ")
        }
        Expr::And(items, _) => items
            .iter()
            .map(|item| match item {
                Expr::And(..) | Expr::Or(..) => format!("({})", expr_text(item)),
                Expr::Is { .. } | Expr::Not(..) => expr_text(item),
            })
            .collect::<Vec<_>>()
            .join(" and "),
        Expr::Or(items, _) => items
            .iter()
            .map(|item| match item {
                Expr::Or(..) => format!("({})", expr_text(item)),
                Expr::Is { .. } | Expr::And(..) | Expr::Not(..) => expr_text(item),
            })
            .collect::<Vec<_>>()
            .join(" or "),
        Expr::Not(inner, _) => format!("not ({})", expr_text(inner)),
    }
}

pub(super) fn hedge_word(h: HedgeWord) -> String {
    match h {
        HedgeWord::Not => "not".into(),
        HedgeWord::Very => "very".into(),
        HedgeWord::Somewhat => "somewhat".into(),
        HedgeWord::Extremely => "extremely".into(),
        HedgeWord::Seldom => "seldom".into(),
        HedgeWord::Power(p) => format!("power({})", crate::display::number(p)),
    }
}

/// The number literal starting at `start`: sign, digits, fraction, exponent.
pub(super) fn number_literal(text: &str, start: usize) -> &str {
    let bytes = text.as_bytes();
    let mut end = start;
    if matches!(bytes.get(end), Some(b'+' | b'-')) {
        end += 1;
    }
    while bytes
        .get(end)
        .is_some_and(|b| b.is_ascii_digit() || *b == b'.')
    {
        end += 1;
    }
    if matches!(bytes.get(end), Some(b'e' | b'E')) {
        let mut exp = end + 1;
        if matches!(bytes.get(exp), Some(b'+' | b'-')) {
            exp += 1;
        }
        if bytes.get(exp).is_some_and(u8::is_ascii_digit) {
            end = exp;
            while bytes.get(end).is_some_and(u8::is_ascii_digit) {
                end += 1;
            }
        }
    }
    &text[start..end]
}
