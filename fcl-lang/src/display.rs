//! Rules written back as `.fz` text from the IR, for traces and messages.

use crate::ir::{Controller, Expr, Hedge, Rule, Variable};

/// The one number format of messages and written files: Rust's shortest round-trip form, with
/// an exponent for magnitudes from 1e16 up or below 1e-5 (`1e308`, not 309 digits), which the
/// `.fz`, FCL and FLL readers all take back.
pub fn number(x: f64) -> String {
    let magnitude = x.abs();
    if magnitude != 0.0 && magnitude.is_finite() && !(1e-5..1e16).contains(&magnitude) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// [`number`] as a `Display` value, for `format!` arguments.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl std::fmt::Display for Num {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&number(self.0))
    }
}

/// The rule as one line of `.fz` text: `if ... then ...`.
pub fn rule_text(controller: &Controller, rule: &Rule) -> String {
    let conclusions: Vec<String> = rule
        .consequents
        .iter()
        .map(|q| {
            let output = &controller.outputs[q.output.index()].variable;
            let term = &output.terms[q.term.index()].name;
            let hedged: String = q.hedges.iter().map(|h| hedge_word(*h) + " ").collect();
            let term = format!("{hedged}{term}");
            if q.weight == 1.0 {
                format!("{} is {term}", output.name)
            } else {
                format!("{} is {term} with {}", output.name, Num(q.weight))
            }
        })
        .collect();
    format!(
        "if {} then {}",
        expr_text(controller, &rule.antecedent),
        conclusions.join(", ")
    )
}

/// `variable is [hedges] term`.
fn proposition_text(variable: &Variable, hedges: &[Hedge], term: usize) -> String {
    let mut words = vec![variable.name.clone(), "is".to_string()];
    words.extend(hedges.iter().map(|h| hedge_word(*h)));
    words.push(variable.terms[term].name.clone());
    words.join(" ")
}

/// A condition as `.fz` text, with parentheses only where `or` sits inside `and`.
pub fn expr_text(controller: &Controller, expr: &Expr) -> String {
    match expr {
        Expr::Is {
            input,
            hedges,
            term,
            ..
        } => proposition_text(&controller.inputs[input.index()], hedges, term.index()),
        Expr::Concluded {
            output,
            hedges,
            term,
            ..
        } => proposition_text(
            &controller.outputs[output.index()].variable,
            hedges,
            term.index(),
        ),
        Expr::And(items, _) => items
            .iter()
            .map(|e| match e {
                Expr::Or(..) => format!("({})", expr_text(controller, e)),
                _ => expr_text(controller, e),
            })
            .collect::<Vec<_>>()
            .join(" and "),
        Expr::Or(items, _) => items
            .iter()
            .map(|e| expr_text(controller, e))
            .collect::<Vec<_>>()
            .join(" or "),
        Expr::Not(inner, _) => format!("not ({})", expr_text(controller, inner)),
    }
}

fn hedge_word(hedge: Hedge) -> String {
    match hedge {
        Hedge::Not => "not".into(),
        Hedge::Very => "very".into(),
        Hedge::Somewhat => "somewhat".into(),
        Hedge::Extremely => "extremely".into(),
        Hedge::Seldom => "seldom".into(),
        Hedge::Power(p) => format!("power({})", Num(p)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{compile, SourceFile};

    #[test]
    fn rules_read_back_as_written() {
        let text = "controller c {
            input a in [0, 1] { lo = ramp(1, 0)  hi = ramp(0, 1) }
            input b in [0, 1] { lo = ramp(1, 0)  hi = ramp(0, 1) }
            output y in [0, 1] { o = triangle(0, 0.5, 1)  p = triangle(0.5, 1, 1.5) }
            rules {
                if (a is lo or b is not very hi) and not (a is hi and b is lo) then y is o with 0.5
            }
            table y(a, b) { lo hi  lo: o -  hi: - p }
        }";
        let c = &compile(&SourceFile::new("t.fz", text)).unwrap()[0];
        let lines: Vec<String> = c.rules.iter().map(|r| rule_text(c, r)).collect();
        assert_eq!(
            lines,
            [
                "if (a is lo or b is not very hi) and not (a is hi and b is lo) then y is o with 0.5",
                "if a is lo and b is lo then y is o",
                "if a is hi and b is hi then y is p",
            ]
        );
    }
}
