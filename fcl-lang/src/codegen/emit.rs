//! Straight-line statements for one `eval`: inputs, memberships, rule strengths, Sugeno outputs.

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

use super::shapes::{membership, Value};
use super::{CodegenError, Float};
use crate::formula::Operand;
use crate::ir::{
    Aggregation, Consequent, Controller, Expr, Hedge, Implication, InputId, Operators, Output,
    OutputId, SNorm, Shape, Site, TNorm, TermId,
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
    /// The numbers read at run time (`eval_with`): where each lives, its expression and bounds.
    params: Vec<(Site, TokenStream, f64, f64)>,
    /// Per output with `default = hold(v)`, by name: the slot of the value it takes where no
    /// rule fires (its last value, read from `__last`, else `v`).
    held: Vec<(String, Slot)>,
    /// Per input, its clamped value with NaN kept (what a formula term reads), where the
    /// controller has formula terms.
    formula_inputs: Vec<Slot>,
    /// The outputs computed so far, in order (what a formula term of a later one reads).
    computed: Vec<Slot>,
}

/// The local array of each output's last value that is not NaN, which the statements of a
/// controller with `default = hold(v)` read (NaN before there is one).
pub(super) const LAST: &str = "__last";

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
            params: Vec::new(),
            held: Vec::new(),
            formula_inputs: Vec::new(),
            computed: Vec::new(),
        }
    }

    /// The value an output takes where no rule reaches it: its default, or for an output with
    /// `default = hold(v)` its last value (`v` before it has one).
    pub fn fallback(&self, o: &Output) -> TokenStream {
        match self.held.iter().find(|(name, _)| *name == o.variable.name) {
            Some((_, slot)) => quote!(#slot),
            None => self.lit(o.default),
        }
    }

    /// An emitter whose numbers at these sites are read at run time, from `expression`
    /// (such as `params.e_zero_a`), each within its bounds.
    pub fn with_params(float: Float, params: Vec<(Site, TokenStream, f64, f64)>) -> Self {
        Emitter {
            params,
            ..Emitter::new(float)
        }
    }

    /// Whether any number of the output is read at run time.
    pub fn has_params_in(&self, output: OutputId) -> bool {
        self.params
            .iter()
            .any(|(site, ..)| matches!(site, Site::Output { variable, .. } if *variable == output))
    }

    /// The number at a site with the value written in the file.
    fn number_at(&self, site: Site, nominal: f64) -> Value {
        match self.params.iter().find(|(s, ..)| *s == site) {
            Some((_, tokens, lo, hi)) => Value::Run {
                tokens: tokens.clone(),
                nominal,
                lo: *lo,
                hi: *hi,
            },
            None => Value::Known(nominal),
        }
    }

    /// A shape's numbers, in slot order, with `site` naming the place of each slot.
    fn shape_values(&self, shape: &Shape, site: impl Fn(usize) -> Site) -> Vec<Value> {
        shape
            .parameters()
            .into_iter()
            .enumerate()
            .map(|(slot, nominal)| self.number_at(site(slot), nominal))
            .collect()
    }

    /// Whether `sqrt` helpers are needed by either emitter (they share one `impl`).
    pub fn needs_sqrt_with(&mut self, other: &Emitter) {
        self.needs_sqrt |= other.needs_sqrt;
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
        let last = format_ident!("{}", LAST);
        for (k, o) in c.outputs.iter().enumerate().filter(|(_, o)| o.hold) {
            let (k, default) = (Literal::usize_unsuffixed(k), self.lit(o.default));
            let slot = self.bind(quote!(select(#last[#k] == #last[#k], #last[#k], #default)));
            self.held.push((o.variable.name.clone(), slot));
        }
        // Inputs: NaN flag, clamped value, memberships (0 for NaN).
        let has_formulas = c
            .outputs
            .iter()
            .flat_map(|o| &o.variable.terms)
            .any(|t| matches!(t.shape, Shape::Function(_)));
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
            if has_formulas {
                let nan = quote!(#ty::NAN);
                let half = self.lit(0.5);
                let kept = self.bind(quote!(select(#ok > #half, #x, #nan)));
                self.formula_inputs.push(kept);
            }
            let mut terms = Vec::new();
            for (k, t) in v.terms.iter().enumerate() {
                let p = self.shape_values(&t.shape, |slot| Site::Input {
                    variable: InputId(index as u32),
                    term: TermId(k as u32),
                    slot,
                });
                let m = membership(self, &t.shape, &p, &quote!(#x), (v.range.lo, v.range.hi));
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
        for (k, r) in c.rules.iter().enumerate() {
            let s = self.expr(&r.antecedent, &memberships, &concluded, c.operators);
            let s = self.bind(s);
            if chained {
                let mut rule_activations = Vec::new();
                for (j, q) in r.consequents.iter().enumerate() {
                    let degree = self.activation(q, &s, weight_site(k, j));
                    let slot = &mut concluded[q.output.index()][q.term.index()];
                    let sum = match slot.take() {
                        None => quote!(#degree),
                        Some(so_far) => self.aggregate(
                            c.outputs[q.output.index()]
                                .operators(c.operators)
                                .aggregation,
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
                        None => self.activation(q, s, weight_site(k, j)),
                    };
                    conclusions.push((q.term.index(), degree));
                }
            }
            let value = if o.defuzzifier.is_weighted() {
                self.sugeno(
                    o,
                    index,
                    &conclusions,
                    o.operators(c.operators).aggregation,
                    &linear_inputs,
                )
            } else if self.has_params_in(OutputId(index as u32)) {
                return Err(CodegenError::Unsupported {
                    controller: c.name.clone(),
                    output: o.variable.name.clone(),
                    what: "tunable numbers in the terms of an output defuzzified by area or \
                           maximum are not compiled yet: tune its input terms and weights, or \
                           use a weighted output"
                        .to_string(),
                });
            } else {
                super::mamdani::generate(self, c, o, &conclusions)?
            };
            self.computed.push(value);
            outputs.push(quote!(#value));
        }
        Ok(Body {
            outputs,
            strengths: strengths.iter().map(|s| quote!(#s)).collect(),
        })
    }

    /// A conclusion's activation: its rule's strength times the weight, then its hedges,
    /// innermost (last written) first, as the engine.
    fn activation(&mut self, q: &Consequent, strength: &Slot, site: Site) -> Slot {
        let degree = match self.number_at(site, q.weight) {
            Value::Known(1.0) => quote!(#strength),
            weight => {
                let w = self.value(&weight);
                quote!(#strength * #w)
            }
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
    fn tsukamoto(&mut self, shape: &Shape, p: &[Value], w: &Slot) -> TokenStream {
        let one = self.lit(1.0);
        let half = self.lit(0.5);
        let w = self.bind(quote!(#w.at_most(#one)));
        match shape {
            Shape::Ramp { .. } => {
                let (s, d) = (self.value(&p[0]), self.value(&self.minus(&p[1], &p[0])));
                quote!(#s + #w * #d)
            }
            Shape::S { .. } | Shape::Z { .. } => {
                let rising = matches!(shape, Shape::S { .. });
                let (s, e) = (self.value(&p[0]), self.value(&p[1]));
                let d = self.value(&self.minus(&p[1], &p[0]));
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
            Shape::Concave { .. } => {
                let (inflection, end) = (&p[0], &p[1]);
                let base = self.derive(
                    &[end, inflection],
                    |v| 2.0 * v[0] - v[1],
                    |t| {
                        let (end, inflection) = (&t[0], &t[1]);
                        quote!(2.0 * #end - #inflection)
                    },
                );
                let reach = self.derive(
                    &[end, inflection],
                    |v| (v[0] - v[1]).abs(),
                    |t| {
                        let (end, inflection) = (&t[0], &t[1]);
                        quote!((#end - #inflection).abs())
                    },
                );
                let (base, reach) = (self.value(&base), self.value(&reach));
                // The side is fixed by the bounds (inflection and end cannot meet).
                if inflection.nominal() <= end.nominal() {
                    quote!(#base - #reach / #w)
                } else {
                    quote!(#base + #reach / #w)
                }
            }
            Shape::Sigmoid { .. } => {
                // The slope's sign is fixed by the bounds (they exclude 0). At 1 (and 0) the
                // inverse is infinite (`Shape::tsukamoto`).
                let (at_one, at_zero) = if p[1].nominal() >= 0.0 {
                    (f64::INFINITY, f64::NEG_INFINITY)
                } else {
                    (f64::NEG_INFINITY, f64::INFINITY)
                };
                let (c, a) = (self.value(&p[0]), self.value(&p[1]));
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
        index: usize,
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
            let p = self.shape_values(&term.shape, |slot| Site::Output {
                variable: OutputId(index as u32),
                term: TermId(t as u32),
                slot,
            });
            let value = match &term.shape {
                Shape::Constant { .. } | Shape::Singleton { .. } => self.value(&p[0]),
                Shape::Linear { coefficients, .. } => {
                    let c0 = self.value(&p[coefficients.len()]);
                    let mut acc = quote!(#c0);
                    for (c, x) in p.iter().zip(inputs) {
                        if c.known() != Some(0.0) {
                            let c = self.value(c);
                            acc = quote!(#c * #x + (#acc));
                        }
                    }
                    acc
                }
                shape if shape.is_monotonic() => {
                    let z = self.tsukamoto(shape, &p, &w);
                    quote!(select(#w > #zero, #z, #zero))
                }
                Shape::Function(f) => {
                    let nan = self.lit(f64::NAN);
                    let (inputs, computed) = (&self.formula_inputs, &self.computed);
                    super::shapes::formula(self, f, &|op| match op {
                        Operand::Input(i) => {
                            let slot = inputs[i.index()];
                            quote!(#slot)
                        }
                        Operand::Output(k) => {
                            let slot = computed[k.index()];
                            quote!(#slot)
                        }
                        // Refused by `check`: a weighted output's formula does not read `x`.
                        Operand::X => nan.clone(),
                    })
                }
                _ => quote!(#zero),
            };
            let value = self.bind(value);
            weight_sum = self.bind(quote!(#weight_sum + #w));
            // A formula's value may be NaN: a term that did not fire adds nothing (`engine`).
            weighted = match term.shape {
                Shape::Function(_) => {
                    self.bind(quote!(#weighted + select(#w > #zero, #w * #value, #zero)))
                }
                _ => self.bind(quote!(#weighted + #w * #value)),
            };
        }
        let (lo, hi, default) = (
            self.lit(o.variable.range.lo),
            self.lit(o.variable.range.hi),
            self.fallback(o),
        );
        let result = match o.defuzzifier {
            crate::ir::Defuzzifier::WeightedSum => quote!(#weighted),
            _ => quote!(#weighted / #weight_sum),
        };
        let result = self.bind(result);
        // A NaN value (a formula's, or opposite infinities of sigmoids at weight 1) takes the
        // default, as in the engine.
        let may_be_nan = o
            .variable
            .terms
            .iter()
            .any(|t| matches!(t.shape, Shape::Function(_) | Shape::Sigmoid { .. }));
        let fired = match may_be_nan {
            true => quote!((#weight_sum > #zero) & (#result == #result)),
            false => quote!(#weight_sum > #zero),
        };
        if !o.clamp {
            return self.bind(quote!(select(#fired, #result, #default)));
        }
        self.bind(quote!(select(#fired, #result.at_least(#lo).at_most(#hi), #default)))
    }
}

/// The site of a conclusion's weight.
fn weight_site(rule: usize, consequent: usize) -> Site {
    Site::Weight {
        rule: crate::ir::RuleId(rule as u32),
        consequent,
    }
}
