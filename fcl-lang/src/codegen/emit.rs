//! Straight-line statements for one `eval`: inputs, memberships, rule strengths, Sugeno outputs.

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

use super::{CodegenError, Float};
use crate::ir::{
    Aggregation, Consequent, Controller, Expr, Hedge, Implication, Operators, Output, SNorm, Shape,
    TNorm,
};

/// Values per scratch array: small enough for LLVM to keep every slot in a register.
pub(super) const SLOTS_PER_ARRAY: usize = 256;

/// A computed value: one slot of the scratch arrays.
///
/// Values live in arrays rather than in `let` bindings because rustc recurses once per nested
/// `let` scope, and a large controller has thousands of values.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Slot(usize);

impl quote::ToTokens for Slot {
    fn to_tokens(&self, tokens: &mut TokenStream) {
        let array = format_ident!("s{}", self.0 / SLOTS_PER_ARRAY);
        let index = Literal::usize_unsuffixed(self.0 % SLOTS_PER_ARRAY);
        tokens.extend(quote!(#array[#index]));
    }
}

/// Accumulates assignments to fresh slots.
pub(super) struct Emitter {
    float: Float,
    next: usize,
    /// The statements of `eval_traced`, in order.
    pub statements: Vec<TokenStream>,
    /// `let` statements of the inputs' NaN flags, to come before the statements.
    pub flags: Vec<TokenStream>,
    needs_sqrt: bool,
    /// Slots holding a value known at compile time ([`Emitter::bind_constant`]).
    constants: Vec<(Slot, f64)>,
}

/// What the body computes, as expressions over its statements' names.
pub(super) struct Body {
    /// One expression per output.
    pub outputs: Vec<TokenStream>,
    /// One expression per rule.
    pub strengths: Vec<TokenStream>,
}

impl Emitter {
    pub fn new(float: Float) -> Self {
        Emitter {
            float,
            next: 0,
            statements: Vec::new(),
            flags: Vec::new(),
            needs_sqrt: false,
            constants: Vec::new(),
        }
    }

    pub fn float(&self) -> Float {
        self.float
    }

    pub fn float_type(&self) -> TokenStream {
        match self.float {
            Float::F64 => quote!(f64),
            Float::F32 => quote!(f32),
        }
    }

    /// A typed literal.
    pub fn lit(&self, value: f64) -> TokenStream {
        let ty = self.float_type();
        if value.is_nan() {
            return quote!(#ty::NAN);
        }
        if value.is_infinite() {
            return if value > 0.0 {
                quote!(#ty::INFINITY)
            } else {
                quote!(#ty::NEG_INFINITY)
            };
        }
        let literal = match self.float {
            Float::F64 => Literal::f64_suffixed(value),
            Float::F32 => Literal::f32_suffixed(value as f32),
        };
        quote!(#literal)
    }

    /// A name no other item of the body has, for a `const` table.
    pub fn fresh_item(&mut self, prefix: &str) -> proc_macro2::Ident {
        self.next += 1;
        quote::format_ident!("{prefix}_{}", self.next)
    }

    /// Stores `value` in a fresh slot and returns the slot.
    pub fn bind(&mut self, value: TokenStream) -> Slot {
        let slot = Slot(self.next);
        self.next += 1;
        self.statements.push(quote!(#slot = #value;));
        slot
    }

    /// Stores a value known at compile time in a fresh slot, remembering it ([`Self::constant`]).
    pub fn bind_constant(&mut self, value: f64) -> Slot {
        let literal = self.lit(value);
        let slot = self.bind(literal);
        self.constants.push((slot, value));
        slot
    }

    /// The value of a slot bound with [`Self::bind_constant`].
    pub fn constant(&self, slot: Slot) -> Option<f64> {
        self.constants
            .iter()
            .find(|(s, _)| *s == slot)
            .map(|(_, v)| *v)
    }

    /// The declarations of the scratch arrays, to come before the statements.
    pub fn declarations(&self) -> TokenStream {
        let ty = self.float_type();
        let zero = self.lit(0.0);
        let arrays = (0..self.next.div_ceil(SLOTS_PER_ARRAY)).map(|a| {
            let name = format_ident!("s{}", a);
            let len =
                Literal::usize_unsuffixed(SLOTS_PER_ARRAY.min(self.next - a * SLOTS_PER_ARRAY));
            quote!(let mut #name: [#ty; #len] = [#zero; #len];)
        });
        quote!(#(#arrays)*)
    }

    /// The scratch arrays' names and lengths, for declarations of another element type.
    pub fn arrays(&self) -> Vec<(Ident, usize)> {
        (0..self.next.div_ceil(SLOTS_PER_ARRAY))
            .map(|a| {
                let len = SLOTS_PER_ARRAY.min(self.next - a * SLOTS_PER_ARRAY);
                (format_ident!("s{}", a), len)
            })
            .collect()
    }

    /// `sqrt(x)` for `x >= 0` without `std`.
    pub fn sqrt(&mut self, x: TokenStream) -> TokenStream {
        self.needs_sqrt = true;
        quote!(Self::__sqrt(#x))
    }

    /// Private helper functions the statements call.
    pub fn helpers(&self) -> TokenStream {
        if !self.needs_sqrt {
            return TokenStream::new();
        }
        let ty = self.float_type();
        // Reciprocal square root from the exponent bits, then Newton steps: full precision in
        // a fixed number of operations, and `core` has no `sqrt`.
        let (bits, magic, steps) = match self.float {
            Float::F64 => (quote!(u64), quote!(0x5FE6_EB50_C7B5_37A9u64), 4),
            Float::F32 => (quote!(u32), quote!(0x5F37_59DFu32), 3),
        };
        let newton = (0..steps).map(|_| quote!(let y = y * (1.5 - 0.5 * x * y * y);));
        quote! {
            #[inline(always)]
            fn __sqrt(x: #ty) -> #ty {
                let positive = x > 0.0;
                let x = select(positive, x, 1.0);
                let y = #ty::from_bits(#magic - (x.to_bits() >> 1) as #bits);
                #(#newton)*
                let r = x * y;
                let r = r + 0.5 * y * (x - r * r);
                select(positive, r, 0.0)
            }
        }
    }

    pub fn body(&mut self, c: &Controller, fields: &[Ident]) -> Result<Body, CodegenError> {
        // Inputs: NaN flag, clamped value, memberships (0 for NaN).
        let mut memberships: Vec<Vec<Slot>> = Vec::new();
        let mut linear_inputs: Vec<Slot> = Vec::new();
        for (index, (v, field)) in c.inputs.iter().zip(fields).enumerate() {
            let (lo, hi) = (self.lit(v.range.lo), self.lit(v.range.hi));
            let raw = self.bind(quote!(input.#field));
            let ok = format_ident!("ok{}", index);
            // 1 for a number, 0 for NaN. Memberships are multiplied by it (they are finite, as
            // the clamped value is) because LLVM turns a select shared by many values into a
            // branch.
            let ty = self.float_type();
            self.flags
                .push(quote!(let #ok: #ty = (input.#field == input.#field) as u8 as #ty;));
            // `max` maps NaN to `lo`; the flag masks it.
            let x = self.bind(quote!(#raw.at_least(#lo).at_most(#hi)));
            linear_inputs.push(self.bind(quote!(#x * #ok)));
            let mut terms = Vec::new();
            for t in &v.terms {
                let m = membership(self, &t.shape, &quote!(#x), (v.range.lo, v.range.hi));
                terms.push(self.bind(quote!((#m) * #ok)));
            }
            memberships.push(terms);
        }
        let chained = c.reads_outputs();
        // Chained rules: each output term's activation so far (`None`: 0), and each
        // conclusion's activation computed where its rule fires, before the rules below read it.
        let mut concluded: Vec<Vec<Option<Slot>>> = c
            .outputs
            .iter()
            .map(|o| vec![None; o.variable.terms.len()])
            .collect();
        let mut activations: Vec<Vec<Slot>> = Vec::new();
        let mut strengths = Vec::new();
        for r in &c.rules {
            let s = self.expr(&r.antecedent, &memberships, &concluded, c.operators);
            let s = self.bind(s);
            if chained {
                let mut rule_activations = Vec::new();
                for q in &r.consequents {
                    let degree = self.activation(q, &s);
                    let slot = &mut concluded[q.output.index()][q.term.index()];
                    let sum = match slot.take() {
                        None => quote!(#degree),
                        Some(so_far) => self.aggregate(
                            c.operators.aggregation,
                            &quote!(#so_far),
                            &quote!(#degree),
                        ),
                    };
                    *slot = Some(self.bind(sum));
                    rule_activations.push(degree);
                }
                activations.push(rule_activations);
            }
            strengths.push(s);
        }
        let mut outputs = Vec::new();
        for (index, o) in c.outputs.iter().enumerate() {
            // Each conclusion for this output: (term index, activation).
            let mut conclusions = Vec::new();
            for (k, (r, s)) in c.rules.iter().zip(&strengths).enumerate() {
                for (j, q) in r.consequents.iter().enumerate() {
                    if q.output.index() != index {
                        continue;
                    }
                    let degree = match activations.get(k) {
                        Some(rule_activations) => rule_activations[j],
                        None => self.activation(q, s),
                    };
                    conclusions.push((q.term.index(), degree));
                }
            }
            let value = if o.defuzzifier.is_weighted() {
                self.sugeno(o, &conclusions, c.operators.aggregation, &linear_inputs)
            } else {
                super::mamdani::generate(self, c, o, &conclusions)?
            };
            outputs.push(quote!(#value));
        }
        Ok(Body {
            outputs,
            strengths: strengths.iter().map(|s| quote!(#s)).collect(),
        })
    }

    /// A conclusion's activation: its rule's strength times the weight, then its hedges,
    /// innermost (last written) first, as the engine.
    fn activation(&mut self, q: &Consequent, strength: &Slot) -> Slot {
        let degree = if q.weight == 1.0 {
            quote!(#strength)
        } else {
            let w = self.lit(q.weight);
            quote!(#strength * #w)
        };
        let mut degree = self.bind(degree);
        for h in q.hedges.iter().rev() {
            let hedged = self.hedge(*h, &degree);
            degree = self.bind(hedged);
        }
        degree
    }

    fn expr(
        &mut self,
        e: &Expr,
        m: &[Vec<Slot>],
        concluded: &[Vec<Option<Slot>>],
        ops: Operators,
    ) -> TokenStream {
        let (and, or) = (ops.and, ops.or);
        match e {
            Expr::Is {
                input,
                hedges,
                term,
                ..
            } => {
                let base = &m[input.index()][term.index()];
                self.hedged(quote!(#base), hedges)
            }
            Expr::Concluded {
                output,
                hedges,
                term,
                ..
            } => {
                let value = match &concluded[output.index()][term.index()] {
                    Some(so_far) => quote!(#so_far),
                    None => self.lit(0.0),
                };
                self.hedged(value, hedges)
            }
            Expr::And(items, _) | Expr::Or(items, _) => {
                let is_and = matches!(e, Expr::And(..));
                let mut acc = {
                    let first = self.expr(&items[0], m, concluded, ops);
                    self.bind(first)
                };
                for item in &items[1..] {
                    let next = self.expr(item, m, concluded, ops);
                    let next = self.bind(next);
                    let combined = if is_and {
                        self.tnorm(and, &acc, &next)
                    } else {
                        self.snorm(or, &acc, &next)
                    };
                    acc = self.bind(combined);
                }
                quote!(#acc)
            }
            Expr::Not(inner, _) => {
                let v = self.expr(inner, m, concluded, ops);
                let one = self.lit(1.0);
                quote!(#one - (#v))
            }
        }
    }

    /// A proposition's degree under its hedges, innermost (last written) first.
    fn hedged(&mut self, degree: TokenStream, hedges: &[Hedge]) -> TokenStream {
        let mut value = degree;
        for h in hedges.iter().rev() {
            let v = self.bind(value);
            value = self.hedge(*h, &v);
        }
        value
    }

    fn hedge(&mut self, h: Hedge, m: &Slot) -> TokenStream {
        let (one, two, half) = (self.lit(1.0), self.lit(2.0), self.lit(0.5));
        match h {
            Hedge::Not => quote!(#one - #m),
            Hedge::Very => quote!(#m * #m),
            Hedge::Somewhat => self.sqrt(quote!(#m)),
            Hedge::Extremely => {
                let low = self.bind(quote!(#two * #m * #m));
                let r = self.bind(quote!(#one - #m));
                let high = self.bind(quote!(#one - #two * #r * #r));
                quote!(select(#m <= #half, #low, #high))
            }
            Hedge::Seldom => {
                let low = self.sqrt(quote!(#half * #m));
                let low = self.bind(low);
                let high = self.sqrt(quote!(#half * (#one - #m)));
                let high = self.bind(quote!(#one - #high));
                quote!(select(#m <= #half, #low, #high))
            }
            // Small whole powers multiply (branch-free, no `std`); a half is `sqrt`; any
            // other power calls `powf` (like curved terms, it needs `std`).
            Hedge::Power(p) if p == p.trunc() && (1.0..=8.0).contains(&p) => {
                let mut product = quote!(#m);
                for _ in 1..p as usize {
                    product = quote!(#product * #m);
                }
                quote!((#product))
            }
            Hedge::Power(0.5) => self.sqrt(quote!(#m)),
            Hedge::Power(p) => {
                let p = self.lit(p);
                quote!(#m.powf(#p))
            }
        }
    }

    pub fn tnorm(&mut self, t: TNorm, a: &Slot, b: &Slot) -> TokenStream {
        let (zero, one, two) = (self.lit(0.0), self.lit(1.0), self.lit(2.0));
        match t {
            TNorm::Min => quote!(#a.at_most(#b)),
            TNorm::Prod => quote!(#a * #b),
            TNorm::Lukasiewicz => quote!((#a + #b - #one).at_least(#zero)),
            TNorm::Drastic => {
                quote!(select(#b == #one, #a, select(#a == #one, #b, #zero)))
            }
            TNorm::Einstein => quote!(#a * #b / (#two - (#a + #b - #a * #b))),
            TNorm::Hamacher => {
                let den = self.bind(quote!(#a + #b - #a * #b));
                let q = self.bind(quote!(#a * #b / #den));
                quote!(select(#den == #zero, #zero, #q))
            }
            TNorm::Nilpotent => {
                let m = self.bind(quote!(#a.at_most(#b)));
                quote!(select(#a + #b > #one, #m, #zero))
            }
        }
    }

    pub fn snorm(&mut self, s: SNorm, a: &Slot, b: &Slot) -> TokenStream {
        let (zero, one, two) = (self.lit(0.0), self.lit(1.0), self.lit(2.0));
        match s {
            SNorm::Max => quote!(#a.at_least(#b)),
            SNorm::ProbSum => quote!(#a + #b - #a * #b),
            SNorm::BoundedSum => quote!((#a + #b).at_most(#one)),
            SNorm::DrasticSum => {
                quote!(select(#b == #zero, #a, select(#a == #zero, #b, #one)))
            }
            SNorm::EinsteinSum => quote!((#a + #b) / (#one + #a * #b)),
            SNorm::HamacherSum => {
                let den = self.bind(quote!(#one - #a * #b));
                let q = self.bind(quote!((#a + #b - #two * #a * #b) / #den));
                quote!(select(#den == #zero, #one, #q))
            }
            SNorm::NilpotentMax => {
                let m = self.bind(quote!(#a.at_least(#b)));
                quote!(select(#a + #b < #one, #m, #one))
            }
        }
    }

    /// Combines two implied degrees with the aggregation operator.
    pub fn aggregate(&self, agg: Aggregation, a: &TokenStream, b: &TokenStream) -> TokenStream {
        let one = self.lit(1.0);
        match agg {
            Aggregation::Max => quote!((#a).at_least(#b)),
            Aggregation::Sum => quote!(#a + #b),
            Aggregation::ProbSum => quote!(#a + #b - (#a) * (#b)),
            Aggregation::BoundedSum => quote!((#a + #b).at_most(#one)),
            Aggregation::DrasticSum => self.snorm_inline(SNorm::DrasticSum, a, b),
            Aggregation::EinsteinSum => self.snorm_inline(SNorm::EinsteinSum, a, b),
            Aggregation::HamacherSum => self.snorm_inline(SNorm::HamacherSum, a, b),
            Aggregation::NilpotentMax => self.snorm_inline(SNorm::NilpotentMax, a, b),
        }
    }

    /// An s-norm of two expressions as one block expression (each operand evaluated once).
    fn snorm_inline(&self, s: SNorm, a: &TokenStream, b: &TokenStream) -> TokenStream {
        let ty = self.float_type();
        let (zero, one, two) = (self.lit(0.0), self.lit(1.0), self.lit(2.0));
        let value = match s {
            SNorm::Max => quote!(a.at_least(b)),
            SNorm::ProbSum => quote!(a + b - a * b),
            SNorm::BoundedSum => quote!((a + b).at_most(#one)),
            SNorm::DrasticSum => quote!(select(b == #zero, a, select(a == #zero, b, #one))),
            SNorm::EinsteinSum => quote!((a + b) / (#one + a * b)),
            SNorm::HamacherSum => quote!({
                let den: #ty = #one - a * b;
                select(den == #zero, #one, (a + b - #two * a * b) / den)
            }),
            SNorm::NilpotentMax => quote!(select(a + b < #one, a.at_least(b), #one)),
        };
        quote!({ let a: #ty = #a; let b: #ty = #b; #value })
    }

    /// The implied degree of a term with membership `m` under activation `d`.
    pub fn implied(
        &self,
        implication: Implication,
        d: &TokenStream,
        m: &TokenStream,
    ) -> TokenStream {
        let ty = self.float_type();
        let (zero, one, two) = (self.lit(0.0), self.lit(1.0), self.lit(2.0));
        let value = match implication.tnorm() {
            TNorm::Min => quote!(a.at_most(b)),
            TNorm::Prod => quote!(a * b),
            TNorm::Lukasiewicz => quote!((a + b - #one).at_least(#zero)),
            TNorm::Drastic => quote!(select(b == #one, a, select(a == #one, b, #zero))),
            TNorm::Einstein => quote!(a * b / (#two - (a + b - a * b))),
            TNorm::Hamacher => quote!({
                let den: #ty = a + b - a * b;
                select(den == #zero, #zero, a * b / den)
            }),
            TNorm::Nilpotent => quote!(select(a + b > #one, a.at_most(b), #zero)),
        };
        quote!({ let a: #ty = #d; let b: #ty = #m; #value })
    }

    /// Tsukamoto: where a monotonic term's membership equals its weight `w` (at most 1), as
    /// [`Shape::tsukamoto`] computes it; the caller masks the value where `w` is 0.
    fn tsukamoto(&mut self, shape: &Shape, w: &Slot, range: crate::ir::Range) -> TokenStream {
        let one = self.lit(1.0);
        let half = self.lit(0.5);
        let w = self.bind(quote!(#w.at_most(#one)));
        match *shape {
            Shape::Ramp { start, end } => {
                let (s, d) = (self.lit(start), self.lit(end - start));
                quote!(#s + #w * #d)
            }
            Shape::S { start, end } | Shape::Z { start, end } => {
                let rising = matches!(shape, Shape::S { .. });
                let (s, e, d) = (self.lit(start), self.lit(end), self.lit(end - start));
                let low = self.sqrt(quote!(#half * #w));
                let low = self.bind(low);
                let high = self.sqrt(quote!(#half * (#one - #w)));
                let high = self.bind(high);
                if rising {
                    quote!(select(#w <= #half, #s + #d * #low, #e - #d * #high))
                } else {
                    quote!(select(#w >= #half, #s + #d * #high, #e - #d * #low))
                }
            }
            Shape::Concave { inflection, end } => {
                let base = self.lit(2.0 * end - inflection);
                let reach = self.lit((end - inflection).abs());
                if inflection <= end {
                    quote!(#base - #reach / #w)
                } else {
                    quote!(#base + #reach / #w)
                }
            }
            Shape::Sigmoid { inflection, slope } => {
                let (at_one, at_zero) = if slope >= 0.0 {
                    (range.hi, range.lo)
                } else {
                    (range.lo, range.hi)
                };
                let (c, a) = (self.lit(inflection), self.lit(slope));
                let (at_one, at_zero) = (self.lit(at_one), self.lit(at_zero));
                let zero = self.lit(0.0);
                let inner = self.bind(quote!(#c - (#one / #w - #one).ln() / #a));
                quote!(select(#w >= #one, #at_one, select(#w <= #zero, #at_zero, #inner)))
            }
            _ => self.lit(0.0),
        }
    }

    fn sugeno(
        &mut self,
        o: &Output,
        conclusions: &[(usize, Slot)],
        agg: Aggregation,
        inputs: &[Slot],
    ) -> Slot {
        let zero = self.lit(0.0);
        let mut weight_sum = self.bind(quote!(#zero));
        let mut weighted = self.bind(quote!(#zero));
        for (t, term) in o.variable.terms.iter().enumerate() {
            let mut w = self.bind(quote!(#zero));
            for (_, d) in conclusions.iter().filter(|(ti, _)| *ti == t) {
                let combined = self.aggregate(agg, &quote!(#w), &quote!(#d));
                w = self.bind(combined);
            }
            let value = match &term.shape {
                Shape::Constant { value } => self.lit(*value),
                Shape::Singleton { x } => self.lit(*x),
                Shape::Linear {
                    coefficients,
                    constant,
                } => {
                    let c0 = self.lit(*constant);
                    let mut acc = quote!(#c0);
                    for (c, x) in coefficients.iter().zip(inputs) {
                        if *c != 0.0 {
                            let c = self.lit(*c);
                            acc = quote!(#c * #x + (#acc));
                        }
                    }
                    acc
                }
                shape if shape.is_monotonic() => {
                    let z = self.tsukamoto(shape, &w, o.variable.range);
                    quote!(select(#w > #zero, #z, #zero))
                }
                _ => quote!(#zero),
            };
            let value = self.bind(value);
            weight_sum = self.bind(quote!(#weight_sum + #w));
            weighted = self.bind(quote!(#weighted + #w * #value));
        }
        let (lo, hi, default) = (
            self.lit(o.variable.range.lo),
            self.lit(o.variable.range.hi),
            self.lit(o.default),
        );
        let result = match o.defuzzifier {
            crate::ir::Defuzzifier::WeightedSum => quote!(#weighted),
            _ => quote!(#weighted / #weight_sum),
        };
        let result = self.bind(result);
        if !o.clamp {
            return self.bind(quote!(select(#weight_sum > #zero, #result, #default)));
        }
        self.bind(quote!(select(#weight_sum > #zero, #result.at_least(#lo).at_most(#hi), #default)))
    }
}

/// The membership of the non-NaN value `x` in `shape`, as an expression; `x` is known to lie in
/// `domain` (the input's range once clamped), so a vertical edge at or beyond it is a constant 1.
pub(super) fn membership(
    e: &mut Emitter,
    shape: &Shape,
    x: &TokenStream,
    domain: (f64, f64),
) -> TokenStream {
    let l = |v: f64| e.lit(v);
    let (zero, one, half) = (l(0.0), l(1.0), l(0.5));
    // A shoulder at the range's end (`triangle(lo, lo, b)`, the usual outer term) would
    // otherwise compare the clamped value with its own bound, in every evaluation.
    let step_up = |a: f64, e: &Emitter| {
        if a <= domain.0 {
            return one.clone();
        }
        let a_l = e.lit(a);
        quote!(select(#x >= #a_l, #one, #zero))
    };
    let rising = |a: f64, b: f64, e: &Emitter| {
        if a == b {
            step_up(a, e)
        } else {
            let (a, ba) = (e.lit(a), e.lit(b - a));
            quote!((#x - #a) / #ba)
        }
    };
    let falling = |c: f64, d: f64, e: &Emitter| {
        if c == d {
            if d >= domain.1 {
                return one.clone();
            }
            let d = e.lit(d);
            quote!(select(#x <= #d, #one, #zero))
        } else {
            let (d_l, dc) = (e.lit(d), e.lit(d - c));
            quote!((#d_l - #x) / #dc)
        }
    };
    match *shape {
        Shape::Triangle { a, b, c } => {
            let (r, f) = (rising(a, b, e), falling(b, c, e));
            quote!((#r).at_most(#f).at_least(#zero))
        }
        Shape::Trapezoid { a, b, c, d } => {
            let (r, f) = (rising(a, b, e), falling(c, d, e));
            quote!((#r).at_most(#f).at_most(#one).at_least(#zero))
        }
        Shape::Rectangle { start, end } => {
            let (s, t) = (l(start), l(end));
            quote!(select(#x >= #s, select(#x <= #t, #one, #zero), #zero))
        }
        Shape::Ramp { start, end } => {
            let (s, w) = (l(start), l(end - start));
            quote!(((#x - #s) / #w).at_least(#zero).at_most(#one))
        }
        Shape::Points(ref p) => {
            // y0 + sum of each segment's rise times the clamped fraction of it covered.
            let y0 = l(p[0].1);
            let mut acc = quote!(#y0);
            for w in p.windows(2) {
                let ((x0, y0), (x1, y1)) = (w[0], w[1]);
                if y1 == y0 {
                    continue;
                }
                let (x0, dx, dy) = (l(x0), l(x1 - x0), l(y1 - y0));
                acc = quote!(#acc + #dy * ((#x - #x0) / #dx).at_least(#zero).at_most(#one));
            }
            acc
        }
        Shape::Gauss { mean, sigma } => {
            let (m, s) = (l(mean), l(sigma));
            quote!({ let z = (#x - #m) / #s; (-#half * z * z).exp() })
        }
        Shape::Gauss2 {
            mean1,
            sigma1,
            mean2,
            sigma2,
        } => {
            let (m1, s1, m2, s2) = (l(mean1), l(sigma1), l(mean2), l(sigma2));
            quote!({
                let z1 = (#x - #m1) / #s1;
                let z2 = (#x - #m2) / #s2;
                let left = select(#x < #m1, (-#half * z1 * z1).exp(), #one);
                let right = select(#x > #m2, (-#half * z2 * z2).exp(), #one);
                left * right
            })
        }
        Shape::Bell {
            center,
            width,
            slope,
        } => {
            let (c, w, s) = (l(center), l(width), l(2.0 * slope));
            quote!(#one / (#one + ((#x - #c) / #w).abs().powf(#s)))
        }
        Shape::Sigmoid { inflection, slope } => sigmoid(e, x, inflection, slope),
        Shape::DSigmoid {
            left,
            rising,
            falling,
            right,
        } => {
            let (a, b) = (sigmoid(e, x, left, rising), sigmoid(e, x, right, falling));
            quote!(((#a) - (#b)).abs())
        }
        Shape::PSigmoid {
            left,
            rising,
            falling,
            right,
        } => {
            let (a, b) = (sigmoid(e, x, left, rising), sigmoid(e, x, right, falling));
            quote!((#a) * (#b))
        }
        Shape::S { start, end } => s_curve(e, x, start, end),
        Shape::Z { start, end } => {
            let s = s_curve(e, x, start, end);
            quote!(#one - (#s))
        }
        Shape::Pi { a, b, c, d } => {
            let (rise, fall) = (s_curve(e, x, a, b), s_curve(e, x, c, d));
            let c = l(c);
            quote!(select(#x <= #c, #rise, #one - (#fall)))
        }
        Shape::Concave { inflection, end } => {
            // The same operations, in the same order, as `Shape::membership`.
            let end_l = l(end);
            if inflection <= end {
                let (num, den) = (l(end - inflection), l(2.0 * end - inflection));
                quote!(select(#x < #end_l, #num / (#den - #x), #one))
            } else {
                let (num, den) = (l(inflection - end), l(inflection - 2.0 * end));
                quote!(select(#x > #end_l, #num / (#den + #x), #one))
            }
        }
        Shape::Cosine { center, width } => {
            let (c, w, hw, two_pi) = (
                l(center),
                l(width),
                l(0.5 * width),
                l(2.0 * std::f64::consts::PI),
            );
            quote!(select(
                (#x - #c).abs() > #hw,
                #zero,
                #half * (#one + (#two_pi * (#x - #c) / #w).cos())
            ))
        }
        Shape::Spike { center, width } => {
            let (c, w, ten) = (l(center), l(width), l(10.0));
            quote!((-((#ten * (#x - #c) / #w).abs())).exp())
        }
        Shape::Singleton { x: at } => {
            let at = l(at);
            quote!(select(#x == #at, #one, #zero))
        }
        Shape::Constant { .. } | Shape::Linear { .. } => quote!(#zero),
    }
}

fn sigmoid(e: &Emitter, x: &TokenStream, inflection: f64, slope: f64) -> TokenStream {
    let (one, c, a) = (e.lit(1.0), e.lit(inflection), e.lit(slope));
    quote!(#one / (#one + (-#a * (#x - #c)).exp()))
}

fn s_curve(e: &Emitter, x: &TokenStream, start: f64, end: f64) -> TokenStream {
    let (zero, one, two) = (e.lit(0.0), e.lit(1.0), e.lit(2.0));
    let (a, b, m, w) = (
        e.lit(start),
        e.lit(end),
        e.lit(0.5 * (start + end)),
        e.lit(end - start),
    );
    quote!({
        let t1 = (#x - #a) / #w;
        let t2 = (#x - #b) / #w;
        select(#x <= #a, #zero, select(#x >= #b, #one, select(#x <= #m, #two * t1 * t1, #one - #two * t2 * t2)))
    })
}
