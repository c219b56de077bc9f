//! `eval_lanes`: the scalar statements rewritten to run on N lanes at once.
//!
//! The statements of `eval_traced` are reused, not generated a second time: each one is
//! rewritten token by token (a slot `s0[k]` becomes `s0[k][l]`, `input.field` becomes
//! `inputs[i][l]`, the branch-free helpers become plain ones) and wrapped in a loop over the
//! lanes, which LLVM vectorises statement by statement. The scalar code is left untouched.

use proc_macro2::{Delimiter, Group, Ident, Literal, Punct, Spacing, TokenStream, TokenTree};
use quote::{format_ident, quote};

use super::emit::SLOTS_PER_ARRAY;
use super::Float;

/// Slots per lane array. Much smaller than the scalar arrays: LLVM splits small arrays into
/// registers quickly, while long arrays of lane vectors made the build time grow faster than the
/// statement count (45 s for 1,200 statements with 256 slots per array).
const LANE_SLOTS: usize = 4;

/// The lane array and index of a scalar slot.
fn lane_slot(array: usize, index: usize) -> (Ident, Literal) {
    let global = array * SLOTS_PER_ARRAY + index;
    (
        format_ident!("l{}", global / LANE_SLOTS),
        Literal::usize_unsuffixed(global % LANE_SLOTS),
    )
}

/// The lane arrays for `slots` slots, as `(name, length)`.
pub(super) fn lane_arrays(slots: usize) -> Vec<(Ident, usize)> {
    (0..slots.div_ceil(LANE_SLOTS))
        .map(|a| {
            (
                format_ident!("l{}", a),
                LANE_SLOTS.min(slots - a * LANE_SLOTS),
            )
        })
        .collect()
}

/// What a rewrite indexes.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Mode {
    /// Slots, flags and inputs of lane `l`.
    Lane,
    /// Slots as whole lane arrays.
    Arrays,
    /// Helper names only.
    Helper,
}

/// How the scalar tokens map to lane tokens.
pub(super) struct Rewriter<'a> {
    /// The input struct's field names, in declaration order.
    pub inputs: &'a [Ident],
    pub float: Float,
    /// Whether `x / constant` becomes `x * (1 / constant)`.
    pub reciprocals: bool,
}

/// Scalar helper names and their lane counterparts.
const RENAMES: [(&str, &str); 8] = [
    ("select", "lane_select"),
    ("at_most", "lane_at_most"),
    ("at_least", "lane_at_least"),
    ("__sqrt", "__sqrt_lanes"),
    // The curved terms' and power hedges' libm calls, each a call per lane that keeps the lane
    // loop scalar: straight-line versions ([`lane_helpers`]).
    ("exp", "lane_exp"),
    ("ln", "lane_ln"),
    ("powf", "lane_powf"),
    ("cos", "lane_cos"),
];

impl Rewriter<'_> {
    /// `tokens` with slots, flags and input fields indexed by the lane `l`, helpers renamed and
    /// (if enabled) divisions by literals turned into multiplications.
    pub fn statement(&self, tokens: TokenStream) -> TokenStream {
        self.rewrite(tokens, Mode::Lane)
    }

    /// A slot as its lane array, `[F; N]`.
    pub fn value(&self, tokens: TokenStream) -> TokenStream {
        self.rewrite(tokens, Mode::Arrays)
    }

    /// `tokens` with the helpers renamed only (for the helper functions themselves).
    pub fn helper(&self, tokens: TokenStream) -> TokenStream {
        self.rewrite(tokens, Mode::Helper)
    }

    fn rewrite(&self, tokens: TokenStream, mode: Mode) -> TokenStream {
        let index = mode == Mode::Lane;
        let lane = || quote!([l]);
        let trees: Vec<TokenTree> = tokens.into_iter().collect();
        let mut out = TokenStream::new();
        let mut i = 0;
        while i < trees.len() {
            match &trees[i] {
                TokenTree::Ident(id) if index && id == "input" && is_dot(trees.get(i + 1)) => {
                    if let Some(TokenTree::Ident(field)) = trees.get(i + 2) {
                        let position = self
                            .inputs
                            .iter()
                            .position(|f| f == field)
                            .expect("every field the statements read is an input");
                        let position = Literal::usize_unsuffixed(position);
                        out.extend(quote!(inputs[#position][l]));
                        i += 3;
                        continue;
                    }
                    out.extend([trees[i].clone()]);
                }
                TokenTree::Ident(id) if mode != Mode::Helper && is_numbered(id, "s") => {
                    // A slot: `sA[k]` moves to its lane array and gains the lane index.
                    let slot = match trees.get(i + 1) {
                        Some(TokenTree::Group(g)) if g.delimiter() == Delimiter::Bracket => {
                            g.stream().to_string().parse::<usize>().ok()
                        }
                        _ => None,
                    };
                    let array = id.to_string()[1..].parse::<usize>().ok();
                    if let (Some(array), Some(slot)) = (array, slot) {
                        let (name, k) = lane_slot(array, slot);
                        out.extend(if index {
                            quote!(#name[#k][l])
                        } else {
                            quote!(#name[#k])
                        });
                        i += 2;
                        continue;
                    }
                    out.extend([trees[i].clone()]);
                }
                // A controller's last values (`default = hold(v)`): `__last[k]` of lane `l`.
                TokenTree::Ident(id) if index && id == super::emit::LAST => {
                    out.extend([trees[i].clone()]);
                    if let Some(TokenTree::Group(g)) = trees.get(i + 1) {
                        out.extend([TokenTree::Group(g.clone())]);
                        out.extend(lane());
                        i += 2;
                        continue;
                    }
                }
                TokenTree::Ident(id) if index && is_numbered(id, "ok") => {
                    out.extend([trees[i].clone()]);
                    out.extend(lane());
                }
                TokenTree::Ident(id) => {
                    let renamed = RENAMES
                        .iter()
                        .find(|(from, _)| id == from)
                        .map(|(_, to)| Ident::new(to, id.span()));
                    out.extend([TokenTree::Ident(renamed.unwrap_or_else(|| id.clone()))]);
                }
                TokenTree::Punct(p)
                    if self.reciprocals && p.as_char() == '/' && p.spacing() == Spacing::Alone =>
                {
                    // `/ c` or `/ -c` with a literal c.
                    let negated =
                        matches!(trees.get(i + 1), Some(TokenTree::Punct(m)) if m.as_char() == '-');
                    let at = if negated { i + 2 } else { i + 1 };
                    let reciprocal = match trees.get(at) {
                        Some(TokenTree::Literal(lit)) => self.reciprocal(lit, negated),
                        // `/ (params.b - params.a)`: the same for every lane, so its reciprocal
                        // is computed once, out of the lane loop.
                        Some(TokenTree::Group(g))
                            if !negated
                                && g.delimiter() == Delimiter::Parenthesis
                                && lane_invariant(&g.stream()) =>
                        {
                            let one = match self.float {
                                Float::F64 => quote!(1f64),
                                Float::F32 => quote!(1f32),
                            };
                            Some(quote!((#one / #g)))
                        }
                        _ => None,
                    };
                    match reciprocal {
                        Some(r) => {
                            out.extend([TokenTree::Punct(Punct::new('*', Spacing::Alone))]);
                            out.extend(r);
                            i = at + 1;
                            continue;
                        }
                        None => out.extend([trees[i].clone()]),
                    }
                }
                TokenTree::Group(g) => {
                    let mut inner = Group::new(g.delimiter(), self.rewrite(g.stream(), mode));
                    inner.set_span(g.span());
                    out.extend([TokenTree::Group(inner)]);
                }
                other => out.extend([other.clone()]),
            }
            i += 1;
        }
        out
    }

    /// `1 / lit` (negated if asked) rounded to nearest in the float type, as a literal; `None`
    /// when the literal is not a float or its reciprocal is not a normal number.
    fn reciprocal(&self, lit: &Literal, negated: bool) -> Option<TokenStream> {
        let text = lit.to_string();
        let digits = text
            .strip_suffix("f64")
            .or_else(|| text.strip_suffix("f32"))?;
        let value: f64 = digits.parse().ok()?;
        let value = if negated { -value } else { value };
        let (reciprocal, normal) = match self.float {
            Float::F64 => {
                let r = 1.0 / value;
                (r, r.is_normal())
            }
            Float::F32 => {
                let r = 1.0 / value as f32;
                (f64::from(r), r.is_normal())
            }
        };
        if !normal {
            return None;
        }
        let literal = match self.float {
            Float::F64 => Literal::f64_suffixed(reciprocal.abs()),
            Float::F32 => Literal::f32_suffixed(reciprocal.abs() as f32),
        };
        // Parenthesised so that a negative reciprocal binds as one factor.
        Some(if reciprocal < 0.0 {
            quote!((-#literal))
        } else {
            quote!(#literal)
        })
    }
}

/// Whether an expression reads only the parameter struct and literals (`params.b - params.a`,
/// `(params.e - params.i).abs()`), so that it is the same on every lane.
fn lane_invariant(tokens: &TokenStream) -> bool {
    let trees: Vec<TokenTree> = tokens.clone().into_iter().collect();
    !trees.is_empty()
        && trees.iter().enumerate().all(|(i, tree)| match tree {
            TokenTree::Ident(id) => id == "params" || (i > 0 && is_dot(trees.get(i - 1))),
            TokenTree::Punct(p) => matches!(p.as_char(), '.' | '+' | '-' | '*'),
            TokenTree::Literal(_) => true,
            TokenTree::Group(g) => {
                g.delimiter() == Delimiter::Parenthesis
                    && (g.stream().is_empty() || lane_invariant(&g.stream()))
            }
        })
}

fn is_dot(tree: Option<&TokenTree>) -> bool {
    matches!(tree, Some(TokenTree::Punct(p)) if p.as_char() == '.')
}

/// Whether `id` is `prefix` followed by decimal digits only, such as `s0` or `ok12`.
fn is_numbered(id: &Ident, prefix: &str) -> bool {
    let text = id.to_string();
    text.strip_prefix(prefix)
        .is_some_and(|rest| !rest.is_empty() && rest.bytes().all(|b| b.is_ascii_digit()))
}

/// The lane versions of `select`, `at_most` and `at_least`: plain comparisons and selects of
/// values, which LLVM turns into blends and `minpd` / `maxpd` in a vectorised loop. The scalar
/// helpers' `asm!` barrier and `_mm_min_sd` would force one lane at a time. Also `exp`, `ln`,
/// `powf` and `cos` in straight-line arithmetic ([`lane_math`]), for curved terms.
pub(super) fn lane_helpers(float: &TokenStream, statements: &[TokenStream]) -> TokenStream {
    let select = quote! {
        #[inline(always)]
        #[allow(dead_code)]
        fn lane_select(condition: bool, a: #float, b: #float) -> #float {
            if condition { a } else { b }
        }
    };
    let min_max = quote! {
        #[inline(always)]
        fn lane_at_most(self, bound: Self) -> Self {
            if self < bound { self } else { bound }
        }
        #[inline(always)]
        fn lane_at_least(self, bound: Self) -> Self {
            if self > bound { self } else { bound }
        }
    };
    if !statements.iter().any(|s| calls_libm(s.clone())) {
        return quote! {
            #select
            /// `min` / `max` with `minpd` / `maxpd` semantics: a NaN receiver yields the bound,
            /// as the scalar `BranchFree` does.
            #[allow(dead_code)]
            trait Lanewise {
                fn lane_at_most(self, bound: Self) -> Self;
                fn lane_at_least(self, bound: Self) -> Self;
            }
            impl Lanewise for #float {
                #min_max
            }
        };
    }
    let math = lane_math();
    let (exp, ln, powf, cos) = if float.to_string() == "f32" {
        // f32 goes through the f64 functions: rounded once to f32, within an ulp of libm's.
        (
            quote!((lane_exp64(self as f64)) as f32),
            quote!((lane_ln64(self as f64)) as f32),
            quote!((lane_powf64(self as f64, p as f64)) as f32),
            quote!((lane_cos64(self as f64)) as f32),
        )
    } else {
        (
            quote!(lane_exp64(self)),
            quote!(lane_ln64(self)),
            quote!(lane_powf64(self, p)),
            quote!(lane_cos64(self)),
        )
    };
    quote! {
        #select
        /// `min` / `max` with `minpd` / `maxpd` semantics: a NaN receiver yields the bound, as
        /// the scalar `BranchFree` does; `exp`, `ln`, `powf` and `cos` that vectorise.
        #[allow(dead_code)]
        trait Lanewise {
            fn lane_at_most(self, bound: Self) -> Self;
            fn lane_at_least(self, bound: Self) -> Self;
            fn lane_exp(self) -> Self;
            fn lane_ln(self) -> Self;
            fn lane_powf(self, p: Self) -> Self;
            fn lane_cos(self) -> Self;
        }
        impl Lanewise for #float {
            #min_max
            #[inline(always)]
            fn lane_exp(self) -> Self { #exp }
            #[inline(always)]
            fn lane_ln(self) -> Self { #ln }
            #[inline(always)]
            fn lane_powf(self, p: Self) -> Self { #powf }
            #[inline(always)]
            fn lane_cos(self) -> Self { #cos }
        }
        #math
    }
}

/// Whether `tokens` call one of the libm functions [`lane_math`] replaces (a method named
/// `exp`, `ln`, `powf` or `cos`), at any depth: only then are the lane versions emitted.
fn calls_libm(tokens: TokenStream) -> bool {
    tokens.into_iter().any(|tree| match tree {
        TokenTree::Ident(id) => ["exp", "ln", "powf", "cos"].iter().any(|f| id == f),
        TokenTree::Group(g) => calls_libm(g.stream()),
        _ => false,
    })
}

/// A series coefficient as a literal, computed here: `1 / k!`.
fn inverse_factorial(k: u32) -> Literal {
    let factorial: f64 = (2..=k).map(f64::from).product();
    Literal::f64_suffixed(1.0 / factorial)
}

/// `exp`, `ln`, `powf` and `cos` for `f64` lanes in straight-line arithmetic (bit moves,
/// comparisons that become blends, a Taylor series after an exact reduction), within 2 ulps of
/// libm on the ranges membership functions use: `tests/tests/lanes.rs` flies
/// `tests/fz/curved_lanes.fz`, whose `membership_probes` outputs are single memberships, against
/// `eval` (1.5 epsilon at worst) and the engine. The generated code needs no `std`.
fn lane_math() -> TokenStream {
    // e^r = sum r^k / k!, k = 0..13 (|r| <= ln2 / 2: the first term left out is 4e-18).
    let exp_terms: Vec<Literal> = (0..14).map(inverse_factorial).collect();
    let exp_top = &exp_terms[13];
    let exp_rest = exp_terms[..13].iter().rev();
    // ln m = 2 atanh s = 2 (s + s^3/3 + ... ), eleven terms past s (|s| <= 0.1716).
    let ln_terms: Vec<Literal> = (1..12)
        .map(|k| Literal::f64_suffixed(1.0 / f64::from(2 * k + 1)))
        .collect();
    let ln_top = &ln_terms[10];
    let ln_rest = ln_terms[..10].iter().rev();
    // cos r = sum (-1)^k r^2k / (2k)!, sin r = sum (-1)^k r^(2k+1) / (2k+1)!, |r| <= pi/4.
    let signed = |n: u32| {
        let l = inverse_factorial(n);
        if (n / 2).is_multiple_of(2) {
            quote!(#l)
        } else {
            quote!((-#l))
        }
    };
    let cos_terms: Vec<TokenStream> = (1..9).map(|k| signed(2 * k)).collect();
    let sin_terms: Vec<TokenStream> = (1..8).map(|k| signed(2 * k + 1)).collect();
    let cos_top = &cos_terms[7];
    let cos_rest = cos_terms[..7].iter().rev();
    let sin_top = &sin_terms[6];
    let sin_rest = sin_terms[..6].iter().rev();
    quote! {
        /// 1.5 x 2^52: `(x + R) - R` rounds |x| < 2^51 to an integer, ties to even.
        #[allow(dead_code)]
        const LANE_ROUNDER: f64 = 6755399441055744.0;
        /// ln 2 in two parts, the first with 32 zero bits (fdlibm's `ln2_hi`, `ln2_lo`).
        #[allow(dead_code)]
        const LANE_LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
        #[allow(dead_code)]
        const LANE_LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);

        /// `e^x`: 0 below -708, infinity above 709, NaN for NaN.
        #[inline(always)]
        #[allow(dead_code)]
        fn lane_exp64(x: f64) -> f64 {
            let c = if x < -708.0 { -708.0 } else if x > 709.0 { 709.0 } else { x };
            let n = (c * ::core::f64::consts::LOG2_E + LANE_ROUNDER) - LANE_ROUNDER;
            let r = (c - n * LANE_LN2_HI) - n * LANE_LN2_LO;
            let mut s = #exp_top;
            #( s = #exp_rest + r * s; )*
            let scale = f64::from_bits(((n + (1023.0 + 4503599627370496.0)).to_bits() & 0x7ff) << 52);
            let y = s * scale;
            let y = if x > 709.0 { f64::INFINITY } else { y };
            let y = if x < -708.0 { 0.0 } else { y };
            if x != x { x } else { y }
        }

        /// `ln x`: -infinity at 0, NaN below 0 or for NaN, infinity at infinity.
        #[inline(always)]
        #[allow(dead_code)]
        fn lane_ln64(x: f64) -> f64 {
            // Subnormals scaled into the normal range first.
            let tiny = x < f64::MIN_POSITIVE;
            let v = if tiny { x * 18014398509481984.0 } else { x };
            let bits = v.to_bits();
            let m = f64::from_bits((bits & 0x000f_ffff_ffff_ffff) | 0x3ff0_0000_0000_0000);
            let e = f64::from_bits(0x4330_0000_0000_0000 | ((bits >> 52) & 0x7ff))
                - (4503599627370496.0 + 1023.0);
            let e = if tiny { e - 54.0 } else { e };
            let big = m > ::core::f64::consts::SQRT_2;
            let m = if big { m * 0.5 } else { m };
            let e = if big { e + 1.0 } else { e };
            let f = m - 1.0;
            let s = f / (2.0 + f);
            let z = s * s;
            let mut series = #ln_top;
            #( series = #ln_rest + z * series; )*
            let y = e * LANE_LN2_HI + ((2.0 * s + 2.0 * s * z * series) + e * LANE_LN2_LO);
            let y = if x == 0.0 { f64::NEG_INFINITY } else { y };
            let y = if x == f64::INFINITY { x } else { y };
            if x < 0.0 || x != x { f64::NAN } else { y }
        }

        /// `x^p`: the whole powers 1, 2, 3, 4, 6 and 8 by multiplying (any sign of `x`), others
        /// `e^(p ln x)` with libm's values at 0, infinity and NaN (and NaN for negative `x`,
        /// which curved terms and hedges never pass). `p` is the same in every lane (a
        /// constant or a parameter), so its tests are not per-lane branches.
        #[inline(always)]
        #[allow(dead_code)]
        fn lane_powf64(x: f64, p: f64) -> f64 {
            if p == 1.0 {
                return x;
            }
            if p == 2.0 {
                return x * x;
            }
            if p == 3.0 {
                return x * x * x;
            }
            if p == 4.0 {
                let y = x * x;
                return y * y;
            }
            if p == 6.0 {
                let y = x * x * x;
                return y * y;
            }
            if p == 8.0 {
                let y = x * x;
                let y = y * y;
                return y * y;
            }
            let y = lane_exp64(p * lane_ln64(x));
            let at_zero = if p > 0.0 { 0.0 } else { f64::INFINITY };
            let y = if x == 0.0 { at_zero } else { y };
            let y = if x != x || p != p { f64::NAN } else { y };
            if p == 0.0 { 1.0 } else { y }
        }

        /// `cos x` for |x| < 1e6 (reduced by pi/2 in two parts, Cody and Waite, fdlibm's
        /// `pio2_1` and `pio2_1t`); NaN for NaN and infinity.
        #[inline(always)]
        #[allow(dead_code)]
        fn lane_cos64(x: f64) -> f64 {
            let q = (x * ::core::f64::consts::FRAC_2_PI + LANE_ROUNDER) - LANE_ROUNDER;
            let r = (x - q * f64::from_bits(0x3ff9_21fb_5440_0000))
                - q * f64::from_bits(0x3dd0_b461_1a62_6331);
            let quarter = q - 4.0 * ((q * 0.25 + LANE_ROUNDER) - LANE_ROUNDER);
            let r2 = r * r;
            let mut c = #cos_top;
            #( c = #cos_rest + r2 * c; )*
            let c = 1.0 + r2 * c;
            let mut s = #sin_top;
            #( s = #sin_rest + r2 * s; )*
            let s = r + r * r2 * s;
            // cos(r + quarter pi/2) for quarter in -2..=2.
            let y = if quarter == 1.0 { -s } else if quarter == -1.0 { s } else { c };
            if quarter == 2.0 || quarter == -2.0 { -c } else { y }
        }
    }
}

/// The parts `eval_lanes` is made of.
#[derive(Clone)]
pub(super) struct LaneBody<'a> {
    pub float: &'a TokenStream,
    pub input_ty: &'a Ident,
    pub n_inputs: usize,
    pub n_outputs: usize,
    /// The scratch arrays as `(name, length)`.
    pub arrays: Vec<(Ident, usize)>,
    pub statements: &'a [TokenStream],
    /// The slots holding the outputs.
    pub results: &'a [TokenStream],
    /// Whether the statements run lane by lane as vector code (otherwise `eval` once a lane).
    pub vectorised: bool,
    pub doc: String,
    /// For `eval_lanes_with`: the parameter struct's type (the lanes share one parameter set).
    pub params: Option<&'a Ident>,
    /// The controller's state, if it holds outputs.
    pub state: &'a super::state::State,
}

/// `eval_lanes`: the rewritten statements for straight-line controllers, otherwise `eval` once
/// per lane.
pub(super) fn eval_lanes(rw: &Rewriter<'_>, b: &LaneBody<'_>) -> TokenStream {
    let float = b.float;
    let input_ty = b.input_ty;
    let mut doc = b.doc.clone();
    if b.state.holds() {
        doc.push_str(
            "\n\nThe controller has state (`default = hold(v)`): `last[k][l]` is output `k`'s last \
             value in lane `l`, each lane a sequence of its own. Start it at `lanes_start()` and \
             pass the same array at every step.",
        );
    }
    let doc = doc.lines().map(|line| {
        let line = format!(" {line}");
        quote!(#[doc = #line])
    });
    let zero = match rw.float {
        Float::F64 => quote!(0f64),
        Float::F32 => quote!(0f32),
    };
    let (n_in, n_out) = (
        Literal::usize_unsuffixed(b.n_inputs),
        Literal::usize_unsuffixed(b.n_outputs),
    );
    let (name, params, call) = match b.params {
        Some(ty) => (
            quote!(eval_lanes_with),
            quote!(params: &#ty,),
            quote!(eval_with(params, &input)),
        ),
        None => (quote!(eval_lanes), quote!(), quote!(eval(&input))),
    };
    let scalar = b.state.one_lane(&call);
    let state = b.state.lane_parameter();
    let signature = quote! {
        #(#doc)*
        #[inline(always)]
        #[allow(clippy::all, unused_variables, unused_mut, non_snake_case)]
        pub fn #name<const N: usize>(#params #state inputs: [[#float; N]; #n_in]) -> [[#float; N]; #n_out]
    };
    if !b.vectorised {
        return quote! {
            #signature {
                let mut outputs = [[#zero; N]; #n_out];
                for l in 0..N {
                    let input = #input_ty::from(::core::array::from_fn::<#float, #n_in, _>(|i| inputs[i][l]));
                    let lane: [#float; #n_out] = #scalar.into();
                    for (output, value) in outputs.iter_mut().zip(lane) {
                        output[l] = value;
                    }
                }
                outputs
            }
        };
    }
    let arrays = b.arrays.iter().map(|(name, len)| {
        let len = Literal::usize_unsuffixed(*len);
        quote!(let mut #name: [[#float; N]; #len] = [[#zero; N]; #len];)
    });
    let flags = (0..b.n_inputs).map(|i| {
        let ok = format_ident!("ok{}", i);
        let i = Literal::usize_unsuffixed(i);
        quote!(let #ok: [#float; N] = ::core::array::from_fn(|l| (inputs[#i][l] == inputs[#i][l]) as u8 as #float);)
    });
    let statements = b.statements.iter().map(|s| {
        let s = rw.statement(s.clone());
        quote!(for l in 0..N { #s })
    });
    let results = b.results.iter().map(|r| rw.value(r.clone()));
    let prologue = b.state.lane_prologue();
    let result = match b.state.holds() {
        false => quote!([#(#results),*]),
        true => {
            let outputs = format_ident!("__outputs");
            let epilogue = b.state.lane_epilogue(&outputs);
            quote! {
                let #outputs = [#(#results),*];
                #epilogue
                #outputs
            }
        }
    };
    quote! {
        #signature {
            #prologue
            #(#arrays)*
            #(#flags)*
            #(#statements)*
            #result
        }
    }
}
