//! Byte offsets of a syntax tree moved from one text to another (the pieces of a long file and
//! the rest of it, parsed apart, back to the file they came from).
//!
//! Every node is taken apart field by field, with no `..`: a span added to the tree later is a
//! compile error here, not an offset left behind.

use crate::ast::*;
use crate::span::Span;

/// A syntax-tree node whose offsets can be moved.
pub(super) trait Relocate {
    /// Replaces every byte offset `p` in the node by `to(p)`.
    fn relocate(&mut self, to: &dyn Fn(usize) -> usize);
}

impl Relocate for Span {
    fn relocate(&mut self, to: &dyn Fn(usize) -> usize) {
        self.start = to(self.start);
        self.end = to(self.end);
    }
}

impl<T: Relocate> Relocate for Vec<T> {
    fn relocate(&mut self, to: &dyn Fn(usize) -> usize) {
        self.iter_mut().for_each(|x| x.relocate(to));
    }
}

impl<T: Relocate> Relocate for Option<T> {
    fn relocate(&mut self, to: &dyn Fn(usize) -> usize) {
        if let Some(x) = self {
            x.relocate(to);
        }
    }
}

impl<T: Relocate> Relocate for Box<T> {
    fn relocate(&mut self, to: &dyn Fn(usize) -> usize) {
        (**self).relocate(to);
    }
}

impl Relocate for File {
    fn relocate(&mut self, to: &dyn Fn(usize) -> usize) {
        let File { controllers } = self;
        controllers.relocate(to);
    }
}

impl Relocate for Controller {
    fn relocate(&mut self, to: &dyn Fn(usize) -> usize) {
        let Controller {
            doc: _,
            name,
            items,
            span,
        } = self;
        name.relocate(to);
        items.relocate(to);
        span.relocate(to);
    }
}

impl Relocate for Item {
    fn relocate(&mut self, to: &dyn Fn(usize) -> usize) {
        match self {
            Item::Variable(v) => v.relocate(to),
            Item::Setting(s) => s.relocate(to),
            Item::Rule(r) => r.relocate(to),
            Item::Table(t) => t.relocate(to),
        }
    }
}

impl Relocate for Name {
    fn relocate(&mut self, to: &dyn Fn(usize) -> usize) {
        let Name { text: _, span } = self;
        span.relocate(to);
    }
}

impl Relocate for Number {
    fn relocate(&mut self, to: &dyn Fn(usize) -> usize) {
        let Number {
            value: _,
            span,
            bounds,
            reference,
        } = self;
        span.relocate(to);
        bounds.relocate(to);
        reference.relocate(to);
    }
}

impl Relocate for Bounds {
    fn relocate(&mut self, to: &dyn Fn(usize) -> usize) {
        let Bounds {
            lo: _,
            hi: _,
            lo_span,
            hi_span,
            name,
            span,
        } = self;
        lo_span.relocate(to);
        hi_span.relocate(to);
        name.relocate(to);
        span.relocate(to);
    }
}

impl Relocate for Reference {
    fn relocate(&mut self, to: &dyn Fn(usize) -> usize) {
        let Reference { name, negated: _ } = self;
        name.relocate(to);
    }
}

impl Relocate for Variable {
    fn relocate(&mut self, to: &dyn Fn(usize) -> usize) {
        let Variable {
            doc: _,
            kind: _,
            name,
            lo,
            hi,
            range_span,
            unit,
            terms,
            settings,
            span,
        } = self;
        name.relocate(to);
        lo.relocate(to);
        hi.relocate(to);
        range_span.relocate(to);
        unit.relocate(to);
        terms.relocate(to);
        settings.relocate(to);
        span.relocate(to);
    }
}

impl Relocate for Term {
    fn relocate(&mut self, to: &dyn Fn(usize) -> usize) {
        let Term {
            doc: _,
            name,
            shape,
            args,
            call_span,
        } = self;
        name.relocate(to);
        shape.relocate(to);
        args.relocate(to);
        call_span.relocate(to);
    }
}

impl Relocate for Arg {
    fn relocate(&mut self, to: &dyn Fn(usize) -> usize) {
        match self {
            Arg::Point(x, y, span) => {
                x.relocate(to);
                y.relocate(to);
                span.relocate(to);
            }
            Arg::Sum(terms, span) => {
                terms.relocate(to);
                span.relocate(to);
            }
            Arg::Text(_, span) => span.relocate(to),
        }
    }
}

impl Relocate for SumTerm {
    fn relocate(&mut self, to: &dyn Fn(usize) -> usize) {
        let SumTerm {
            coefficient: _,
            number_span,
            bounds,
            negated: _,
            reference,
            variable,
            span,
        } = self;
        number_span.relocate(to);
        bounds.relocate(to);
        reference.relocate(to);
        variable.relocate(to);
        span.relocate(to);
    }
}

impl Relocate for Setting {
    fn relocate(&mut self, to: &dyn Fn(usize) -> usize) {
        let Setting { key, value, span } = self;
        key.relocate(to);
        value.relocate(to);
        span.relocate(to);
    }
}

impl Relocate for SettingValue {
    fn relocate(&mut self, to: &dyn Fn(usize) -> usize) {
        match self {
            SettingValue::Name(n) => n.relocate(to),
            SettingValue::Number(n) => n.relocate(to),
            SettingValue::Hold { initial, span } => {
                initial.relocate(to);
                span.relocate(to);
            }
        }
    }
}

impl Relocate for Rule {
    fn relocate(&mut self, to: &dyn Fn(usize) -> usize) {
        let Rule {
            doc: _,
            antecedent,
            consequents,
            span,
        } = self;
        antecedent.relocate(to);
        consequents.relocate(to);
        span.relocate(to);
    }
}

impl Relocate for (HedgeWord, Span) {
    fn relocate(&mut self, to: &dyn Fn(usize) -> usize) {
        self.1.relocate(to);
    }
}

impl Relocate for Expr {
    fn relocate(&mut self, to: &dyn Fn(usize) -> usize) {
        match self {
            Expr::Is {
                variable,
                hedges,
                term,
                span,
            } => {
                variable.relocate(to);
                hedges.relocate(to);
                term.relocate(to);
                span.relocate(to);
            }
            Expr::And(operands, span) | Expr::Or(operands, span) => {
                operands.relocate(to);
                span.relocate(to);
            }
            Expr::Not(inner, span) => {
                inner.relocate(to);
                span.relocate(to);
            }
        }
    }
}

impl Relocate for Consequent {
    fn relocate(&mut self, to: &dyn Fn(usize) -> usize) {
        let Consequent {
            variable,
            hedges,
            term,
            weight,
            span,
        } = self;
        variable.relocate(to);
        hedges.relocate(to);
        term.relocate(to);
        weight.relocate(to);
        span.relocate(to);
    }
}

impl Relocate for Table {
    fn relocate(&mut self, to: &dyn Fn(usize) -> usize) {
        let Table {
            doc: _,
            output,
            row_input,
            column_input,
            columns,
            rows,
            span,
        } = self;
        output.relocate(to);
        row_input.relocate(to);
        column_input.relocate(to);
        columns.relocate(to);
        rows.relocate(to);
        span.relocate(to);
    }
}

impl Relocate for Row {
    fn relocate(&mut self, to: &dyn Fn(usize) -> usize) {
        let Row { label, cells, span } = self;
        label.relocate(to);
        cells.relocate(to);
        span.relocate(to);
    }
}

impl Relocate for Cell {
    fn relocate(&mut self, to: &dyn Fn(usize) -> usize) {
        match self {
            Cell::Term(name) => name.relocate(to),
            Cell::Empty(span) => span.relocate(to),
        }
    }
}
