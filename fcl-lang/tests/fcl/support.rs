//! Shared by the FCL tests: the IR with every span (and other position-only data) cleared.

use fcl_lang::ir::*;
use fcl_lang::Span;

/// The controller as a value: spans zeroed, span options `None`, rule origins `Written`.
pub fn strip(c: &Controller) -> Controller {
    let mut c = c.clone();
    let zero = Span::default();
    c.name_span = zero;
    c.span = zero;
    let variable = |v: &mut Variable| {
        v.name_span = zero;
        v.range.span = zero;
        for t in &mut v.terms {
            t.name_span = zero;
            t.shape_span = zero;
        }
    };
    c.inputs.iter_mut().for_each(variable);
    for o in &mut c.outputs {
        variable(&mut o.variable);
        o.defuzzifier_span = None;
        o.default_span = None;
    }
    fn expr(e: &mut Expr) {
        match e {
            Expr::Is { span, .. } | Expr::Concluded { span, .. } => *span = Span::default(),
            Expr::And(items, span) | Expr::Or(items, span) => {
                *span = Span::default();
                items.iter_mut().for_each(expr);
            }
            Expr::Not(inner, span) => {
                *span = Span::default();
                expr(inner);
            }
        }
    }
    for r in &mut c.rules {
        r.span = zero;
        r.origin = RuleOrigin::Written;
        expr(&mut r.antecedent);
        for q in &mut r.consequents {
            q.span = zero;
        }
    }
    c
}
