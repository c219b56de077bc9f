//! Membership functions as expressions, over numbers that are literals or, in a tunable
//! controller's `eval_with`, fields of its parameter struct.
//!
//! A literal gives exactly the code of a controller without parameters: derived constants
//! (`b - a`, `0.5 (start + end)`) are folded at compile time and shapes that degenerate (a
//! vertical flank, a flat segment) are simplified. A run-time number computes the same
//! expressions when the function runs, in the same order, and keeps every case a value inside
//! its bounds can reach (a flank that the bounds let become vertical is a `select`); the
//! directions the bounds fix (a sigmoid's sign, a concave's side) are taken from the number as
//! written, since `check` refuses bounds that could flip them.

use proc_macro2::TokenStream;
use quote::quote;

use super::emit::Emitter;
use crate::ir::Shape;

/// A number of the generated code.
#[derive(Debug, Clone)]
pub(super) enum Value {
    /// Known at compile time.
    Known(f64),
    /// Read when the code runs.
    Run {
        /// The expression, such as `params.e_zero_a`.
        tokens: TokenStream,
        /// The value written in the file, for the directions the bounds fix.
        nominal: f64,
        /// The lowest value it can take (`-inf` for a derived value).
        lo: f64,
        /// The highest value it can take (`inf` for a derived value).
        hi: f64,
    },
}

impl Value {
    /// The value, if it is known at compile time.
    pub fn known(&self) -> Option<f64> {
        match self {
            Value::Known(v) => Some(*v),
            Value::Run { .. } => None,
        }
    }

    /// The value as written in the file.
    pub fn nominal(&self) -> f64 {
        match self {
            Value::Known(v) => *v,
            Value::Run { nominal, .. } => *nominal,
        }
    }

    /// The interval it moves in (one point when known).
    fn interval(&self) -> (f64, f64) {
        match self {
            Value::Known(v) => (*v, *v),
            Value::Run { lo, hi, .. } => (*lo, *hi),
        }
    }

    /// Whether the two numbers can be equal: both known and equal, or intervals that meet.
    fn can_equal(&self, other: &Value) -> bool {
        let (a, b) = (self.interval(), other.interval());
        a.0 <= b.1 && b.0 <= a.1
    }
}

impl Emitter {
    /// The expression of a number: a typed literal or its run-time expression.
    pub(super) fn value(&self, v: &Value) -> TokenStream {
        match v {
            Value::Known(x) => self.lit(*x),
            Value::Run { tokens, .. } => tokens.clone(),
        }
    }

    /// A number computed from others: folded when they are all known, otherwise the
    /// expression `run` builds from theirs (`known` gives the nominal value).
    pub(super) fn derive(
        &self,
        args: &[&Value],
        known: impl Fn(&[f64]) -> f64,
        run: impl Fn(&[TokenStream]) -> TokenStream,
    ) -> Value {
        let nominal: Vec<f64> = args.iter().map(|v| v.nominal()).collect();
        if args.iter().all(|v| v.known().is_some()) {
            return Value::Known(known(&nominal));
        }
        let tokens: Vec<TokenStream> = args.iter().map(|v| self.value(v)).collect();
        let expr = run(&tokens);
        Value::Run {
            tokens: quote!((#expr)),
            nominal: known(&nominal),
            lo: f64::NEG_INFINITY,
            hi: f64::INFINITY,
        }
    }

    /// `a - b`.
    pub(super) fn minus(&self, a: &Value, b: &Value) -> Value {
        self.derive(
            &[a, b],
            |v| v[0] - v[1],
            |t| {
                let (a, b) = (&t[0], &t[1]);
                quote!(#a - #b)
            },
        )
    }

    /// `k * a` for a constant `k`.
    pub(super) fn times(&self, k: f64, a: &Value) -> Value {
        let k_lit = self.lit(k);
        self.derive(
            &[a],
            |v| k * v[0],
            |t| {
                let a = &t[0];
                quote!(#k_lit * #a)
            },
        )
    }
}

/// The membership of the non-NaN value `x` in `shape`, whose numbers (in the slot order of
/// [`Shape::parameters`]) are `p`, as an expression; `x` is known to lie in `domain` (the
/// input's range once clamped), so a vertical edge at or beyond it is a constant 1.
pub(super) fn membership(
    e: &mut Emitter,
    shape: &Shape,
    p: &[Value],
    x: &TokenStream,
    domain: (f64, f64),
) -> TokenStream {
    let (zero, one, half) = (e.lit(0.0), e.lit(1.0), e.lit(0.5));
    let v = |i: usize, e: &Emitter| e.value(&p[i]);
    // A shoulder at the range's end (`triangle(lo, lo, b)`, the usual outer term) would
    // otherwise compare the clamped value with its own bound, in every evaluation.
    let step_up = |a: &Value, e: &Emitter| {
        if a.known().is_some_and(|a| a <= domain.0) {
            return one.clone();
        }
        let a_l = e.value(a);
        quote!(select(#x >= #a_l, #one, #zero))
    };
    let step_down = |d: &Value, e: &Emitter| {
        if d.known().is_some_and(|d| d >= domain.1) {
            return one.clone();
        }
        let d_l = e.value(d);
        quote!(select(#x <= #d_l, #one, #zero))
    };
    let rising = |a: &Value, b: &Value, e: &Emitter| {
        let ramp = |e: &Emitter| {
            let (a_l, ba) = (e.value(a), e.value(&e.minus(b, a)));
            quote!((#x - #a_l) / #ba)
        };
        match (a.known(), b.known()) {
            (Some(a0), Some(b0)) if a0 == b0 => step_up(a, e),
            _ if !a.can_equal(b) || a.known().is_some() && b.known().is_some() => ramp(e),
            // The bounds let the flank become vertical: the step where it is.
            _ => {
                let (a_l, b_l, r, s) = (e.value(a), e.value(b), ramp(e), step_up(a, e));
                quote!(select(#b_l > #a_l, #r, #s))
            }
        }
    };
    let falling = |c: &Value, d: &Value, e: &Emitter| {
        let ramp = |e: &Emitter| {
            let (d_l, dc) = (e.value(d), e.value(&e.minus(d, c)));
            quote!((#d_l - #x) / #dc)
        };
        match (c.known(), d.known()) {
            (Some(c0), Some(d0)) if c0 == d0 => step_down(d, e),
            _ if !c.can_equal(d) || c.known().is_some() && d.known().is_some() => ramp(e),
            _ => {
                let (c_l, d_l, r, s) = (e.value(c), e.value(d), ramp(e), step_down(d, e));
                quote!(select(#d_l > #c_l, #r, #s))
            }
        }
    };
    match shape {
        Shape::Triangle { .. } => {
            let (r, f) = (rising(&p[0], &p[1], e), falling(&p[1], &p[2], e));
            quote!((#r).at_most(#f).at_least(#zero))
        }
        Shape::Trapezoid { .. } => {
            let (r, f) = (rising(&p[0], &p[1], e), falling(&p[2], &p[3], e));
            quote!((#r).at_most(#f).at_most(#one).at_least(#zero))
        }
        Shape::Rectangle { .. } => {
            let (s, t) = (v(0, e), v(1, e));
            quote!(select(#x >= #s, select(#x <= #t, #one, #zero), #zero))
        }
        Shape::Ramp { .. } => {
            let (s, w) = (v(0, e), e.value(&e.minus(&p[1], &p[0])));
            quote!(((#x - #s) / #w).at_least(#zero).at_most(#one))
        }
        Shape::Points(vertices) => {
            // y0 + sum of each segment's rise times the clamped fraction of it covered.
            let y0 = v(1, e);
            let mut acc = quote!(#y0);
            for k in 0..vertices.len() - 1 {
                let (x0, y0, x1, y1) = (&p[2 * k], &p[2 * k + 1], &p[2 * k + 2], &p[2 * k + 3]);
                if matches!((y0.known(), y1.known()), (Some(a), Some(b)) if a == b) {
                    continue;
                }
                let (x0_l, dx, dy) = (e.value(x0), e.minus(x1, x0), e.minus(y1, y0));
                let (dx, dy) = (e.value(&dx), e.value(&dy));
                acc = quote!(#acc + #dy * ((#x - #x0_l) / #dx).at_least(#zero).at_most(#one));
            }
            acc
        }
        Shape::Gauss { .. } => {
            let (m, s) = (v(0, e), v(1, e));
            quote!({ let z = (#x - #m) / #s; (-#half * z * z).exp() })
        }
        Shape::Gauss2 { .. } => {
            let (m1, s1, m2, s2) = (v(0, e), v(1, e), v(2, e), v(3, e));
            quote!({
                let z1 = (#x - #m1) / #s1;
                let z2 = (#x - #m2) / #s2;
                let left = select(#x < #m1, (-#half * z1 * z1).exp(), #one);
                let right = select(#x > #m2, (-#half * z2 * z2).exp(), #one);
                left * right
            })
        }
        Shape::Bell { .. } => {
            let (c, w, s) = (v(0, e), v(1, e), e.value(&e.times(2.0, &p[2])));
            quote!(#one / (#one + ((#x - #c) / #w).abs().powf(#s)))
        }
        Shape::Sigmoid { .. } => sigmoid(e, x, &p[0], &p[1]),
        Shape::DSigmoid { .. } => {
            let (a, b) = (sigmoid(e, x, &p[0], &p[1]), sigmoid(e, x, &p[3], &p[2]));
            quote!(((#a) - (#b)).abs())
        }
        Shape::PSigmoid { .. } => {
            let (a, b) = (sigmoid(e, x, &p[0], &p[1]), sigmoid(e, x, &p[3], &p[2]));
            quote!((#a) * (#b))
        }
        Shape::S { .. } => s_curve(e, x, &p[0], &p[1]),
        Shape::Z { .. } => {
            let s = s_curve(e, x, &p[0], &p[1]);
            quote!(#one - (#s))
        }
        Shape::Pi { .. } => {
            let (rise, fall) = (s_curve(e, x, &p[0], &p[1]), s_curve(e, x, &p[2], &p[3]));
            let c = v(2, e);
            quote!(select(#x <= #c, #rise, #one - (#fall)))
        }
        Shape::Concave { .. } => {
            // The same operations, in the same order, as `Shape::membership`.
            let (inflection, end) = (&p[0], &p[1]);
            let end_l = e.value(end);
            if inflection.nominal() <= end.nominal() {
                let num = e.value(&e.minus(end, inflection));
                let den = e.derive(
                    &[end, inflection],
                    |v| 2.0 * v[0] - v[1],
                    |t| {
                        let (end, inflection) = (&t[0], &t[1]);
                        quote!(2.0 * #end - #inflection)
                    },
                );
                let den = e.value(&den);
                quote!(select(#x < #end_l, #num / (#den - #x), #one))
            } else {
                let num = e.value(&e.minus(inflection, end));
                let den = e.derive(
                    &[inflection, end],
                    |v| v[0] - 2.0 * v[1],
                    |t| {
                        let (inflection, end) = (&t[0], &t[1]);
                        quote!(#inflection - 2.0 * #end)
                    },
                );
                let den = e.value(&den);
                quote!(select(#x > #end_l, #num / (#den + #x), #one))
            }
        }
        Shape::Cosine { .. } => {
            let (c, w, hw, two_pi) = (
                v(0, e),
                v(1, e),
                e.value(&e.times(0.5, &p[1])),
                e.lit(2.0 * std::f64::consts::PI),
            );
            quote!(select(
                (#x - #c).abs() > #hw,
                #zero,
                #half * (#one + (#two_pi * (#x - #c) / #w).cos())
            ))
        }
        Shape::Spike { .. } => {
            let (c, w, ten) = (v(0, e), v(1, e), e.lit(10.0));
            quote!((-((#ten * (#x - #c) / #w).abs())).exp())
        }
        Shape::Singleton { .. } => {
            let at = v(0, e);
            quote!(select(#x == #at, #one, #zero))
        }
        // As `membership::arc`: the circle where x lies between start and end, 1 past end.
        Shape::Arc { .. } => {
            let (start, end) = (v(0, e), v(1, e));
            let root = e.sqrt(quote!((r * r - (#x - #end) * (#x - #end)).at_least(#zero)));
            quote!({
                let r = #end - #start;
                let rising = r > #zero;
                let inside = (rising & (#start <= #x) & (#x <= #end))
                    | (!rising & (#end <= #x) & (#x <= #start));
                let beyond = (rising & (#x > #end)) | (!rising & (#x < #end));
                select(inside, #root / select(rising, r, -r), select(beyond, #one, #zero))
            })
        }
        // As `membership::semi_ellipse`, on the interval between the two ends.
        Shape::SemiEllipse { .. } => {
            let (a, b) = (v(0, e), v(1, e));
            let root = e.sqrt(quote!((r * r - (#x - middle) * (#x - middle)).at_least(#zero)));
            quote!({
                let (left, right) = (#a.at_most(#b), #a.at_least(#b));
                let r = #half * (right - left);
                let middle = left + r;
                select((left <= #x) & (#x <= right), #root / r, #zero)
            })
        }
        Shape::Function(f) => formula(e, f, &|_| x.clone()),
        Shape::Constant { .. } | Shape::Linear { .. } => quote!(#zero),
    }
}

/// A formula as an expression (as `formula::Formula::eval` computes it), each operand's tokens
/// given by `operand`.
pub(super) fn formula(
    e: &Emitter,
    f: &crate::formula::Formula<crate::formula::Operand>,
    operand: &dyn Fn(crate::formula::Operand) -> TokenStream,
) -> TokenStream {
    use crate::formula::{BinaryOp, Formula, Func, UnaryOp};
    let (zero, one) = (e.lit(0.0), e.lit(1.0));
    let truth = |t: TokenStream| quote!(select(#t, #one, #zero));
    match f {
        Formula::Number(n) => e.lit(*n),
        Formula::Operand(o) => operand(*o),
        Formula::Unary(op, a) => {
            let a = formula(e, a, operand);
            match op {
                UnaryOp::Neg => quote!((-(#a))),
                UnaryOp::Not => truth(quote!((#a) == #zero)),
            }
        }
        Formula::Binary(op, a, b) => {
            let (a, b) = (formula(e, a, operand), formula(e, b, operand));
            match op {
                BinaryOp::Pow => quote!((#a).powf(#b)),
                BinaryOp::Mul => quote!((#a) * (#b)),
                BinaryOp::Div => quote!((#a) / (#b)),
                // Python's remainder: `fmod` moved onto the divisor's side.
                BinaryOp::Rem => quote!({
                    let (a, b) = (#a, #b);
                    let r = a % b;
                    select((r != #zero) & ((r < #zero) != (b < #zero)), r + b, r)
                }),
                BinaryOp::Add => quote!((#a) + (#b)),
                BinaryOp::Sub => quote!((#a) - (#b)),
                BinaryOp::And => truth(quote!(((#a) != #zero) & ((#b) != #zero))),
                BinaryOp::Or => truth(quote!(((#a) != #zero) | ((#b) != #zero))),
            }
        }
        Formula::Call(func, args) => {
            let args: Vec<TokenStream> = args.iter().map(|a| formula(e, a, operand)).collect();
            let a = args.first().cloned().unwrap_or_default();
            let b = args.get(1).cloned().unwrap_or_default();
            match func {
                Func::Gt => truth(quote!((#a) > (#b))),
                Func::Ge => truth(quote!((#a) >= (#b))),
                Func::Eq => truth(quote!((#a) == (#b))),
                Func::Neq => truth(quote!((#a) != (#b))),
                Func::Le => truth(quote!((#a) <= (#b))),
                Func::Lt => truth(quote!((#a) < (#b))),
                Func::Min => quote!((#a).min(#b)),
                Func::Max => quote!((#a).max(#b)),
                Func::Pow => quote!((#a).powf(#b)),
                Func::Atan2 => quote!((#a).atan2(#b)),
                Func::Fmod => quote!((#a) % (#b)),
                Func::Abs | Func::Fabs => quote!((#a).abs()),
                one_argument => {
                    let method = proc_macro2::Ident::new(
                        match one_argument {
                            Func::Log => "ln",
                            Func::Log1p => "ln_1p",
                            Func::Round => "round_ties_even",
                            other => other.name(),
                        },
                        proc_macro2::Span::call_site(),
                    );
                    quote!((#a).#method())
                }
            }
        }
    }
}

fn sigmoid(e: &Emitter, x: &TokenStream, inflection: &Value, slope: &Value) -> TokenStream {
    let (one, c, a) = (e.lit(1.0), e.value(inflection), e.value(slope));
    quote!(#one / (#one + (-#a * (#x - #c)).exp()))
}

fn s_curve(e: &Emitter, x: &TokenStream, start: &Value, end: &Value) -> TokenStream {
    let (zero, one, two) = (e.lit(0.0), e.lit(1.0), e.lit(2.0));
    let middle = e.derive(
        &[start, end],
        |v| 0.5 * (v[0] + v[1]),
        |t| {
            let (s, n) = (&t[0], &t[1]);
            quote!(0.5 * (#s + #n))
        },
    );
    let (a, b, m, w) = (
        e.value(start),
        e.value(end),
        e.value(&middle),
        e.value(&e.minus(end, start)),
    );
    quote!({
        let t1 = (#x - #a) / #w;
        let t2 = (#x - #b) / #w;
        select(#x <= #a, #zero, select(#x >= #b, #one, select(#x <= #m, #two * t1 * t1, #one - #two * t2 * t2)))
    })
}

/// Every number of a shape as a compile-time constant.
pub(super) fn known(shape: &Shape) -> Vec<Value> {
    shape.parameters().into_iter().map(Value::Known).collect()
}
