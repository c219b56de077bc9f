//! IR to Rust: the code generator behind `fuzzy_controller!` (feature `codegen`).
//!
//! The generated `eval` is straight-line code: arithmetic, `min`/`max` and selects between
//! values already computed. Piecewise-linear Mamdani outputs are defuzzified exactly: the range
//! is cut at compile time at the terms' vertices; inside each cut, the crossings of the terms'
//! lines (fixed) and the points that depend on the activations (clip points, crossings of scaled
//! sets, clamped into the cut) are ordered by a sorting network of `min`/`max`; between
//! consecutive points the aggregated set is linear, so each piece's area and moment are exact
//! trapezoids. Outputs with `resolution = N` (or `samples = N`) are sampled on their grid: a
//! centroid over continuous straight-line terms is summed per piece in closed form (straight-line
//! code), anything else in fixed-count loops.
//! The generated code names only `core` items; curved membership functions call `exp`/`powf`
//! in `eval` and so need `std` (`eval_lanes` computes them in straight-line arithmetic of its
//! own, which vectorises).

mod emit;
mod lanes;
mod mamdani;
mod shapes;
mod state;
mod tunable;

use proc_macro2::{Ident, Span, TokenStream};
use quote::{format_ident, quote};

use crate::ir::Controller;
use emit::Emitter;

/// The float type of the generated code.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Float {
    /// `f64` (the default).
    #[default]
    F64,
    /// `f32`.
    F32,
}

/// What to generate and how to name it.
#[derive(Debug, Clone)]
pub struct Options {
    /// The name of the generated type, such as `Tipper`.
    pub type_name: String,
    /// The visibility of the generated items, such as `pub` (empty for private).
    pub visibility: TokenStream,
    /// The float type.
    pub float: Float,
    /// The rule file's absolute path, tied to the build with `include_bytes!` when given.
    pub source_path: Option<String>,
    /// Whether to generate `eval_lanes` too. Off by default: it is a second copy of the body
    /// for the compiler to optimise, which a large controller pays for in build time.
    pub lanes: bool,
    /// Whether to generate the parameter struct `{type_name}Params` and `eval_with` (and
    /// `eval_lanes_with` with `lanes`): the file's tunable numbers read at run time.
    pub tunable: bool,
}

/// Why a controller cannot be compiled to code.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CodegenError {
    /// A construct the generator does not handle yet.
    #[error("output `{output}` of controller `{controller}`: {what}")]
    Unsupported {
        /// The controller.
        controller: String,
        /// The output.
        output: String,
        /// What is missing.
        what: String,
    },
    /// The type name given is not a Rust identifier.
    #[error("`{0}` is not a valid type name")]
    BadName(String),
}

fn ident(name: &str) -> Result<Ident, CodegenError> {
    syn_free_ident(name).ok_or_else(|| CodegenError::BadName(name.to_string()))
}

/// An identifier, or `None` if `name` is not one (raw identifiers for Rust keywords).
fn syn_free_ident(name: &str) -> Option<Ident> {
    let mut chars = name.chars();
    let first = chars.next()?;
    if !(first.is_ascii_alphabetic() || first == '_')
        || !chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
    {
        return None;
    }
    const KEYWORDS: &[&str] = &[
        "as", "break", "const", "continue", "crate", "else", "enum", "extern", "false", "fn",
        "for", "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub", "ref",
        "return", "self", "Self", "static", "struct", "super", "trait", "true", "type", "unsafe",
        "use", "where", "while", "async", "await", "dyn", "abstract", "become", "box", "do",
        "final", "macro", "override", "priv", "typeof", "unsized", "virtual", "yield", "try",
        "gen",
    ];
    if matches!(name, "self" | "Self" | "super" | "crate" | "_") {
        return None;
    }
    Some(if KEYWORDS.contains(&name) {
        Ident::new_raw(name, Span::call_site())
    } else {
        Ident::new(name, Span::call_site())
    })
}

fn doc_attrs(doc: &[String]) -> TokenStream {
    let lines = doc.iter().map(|line| {
        let text = format!(" {line}");
        quote!(#[doc = #text])
    });
    quote!(#(#lines)*)
}

/// Generates the controller type, its input and output structs and `eval`.
pub fn generate(controller: &Controller, options: &Options) -> Result<TokenStream, CodegenError> {
    let ty = ident(&options.type_name)?;
    let input_ty = format_ident!("{}Input", ty);
    let output_ty = format_ident!("{}Output", ty);
    let vis = &options.visibility;
    let mut e = Emitter::new(options.float);
    let float = e.float_type();

    let input_fields: Vec<Ident> = controller
        .inputs
        .iter()
        .map(|v| ident(&v.name))
        .collect::<Result<_, _>>()?;
    let output_fields: Vec<Ident> = controller
        .outputs
        .iter()
        .map(|o| ident(&o.variable.name))
        .collect::<Result<_, _>>()?;

    let body = e.body(controller, &input_fields)?;
    let tunable = match options.tunable {
        true => Some(tunable::TunableBody::build(
            controller,
            options.float,
            &ty,
            &input_fields,
        )?),
        false => None,
    };
    if let Some(t) = &tunable {
        // One `__sqrt` helper serves both bodies.
        e.needs_sqrt_with(&t.emitter);
    }
    let results = &body.outputs;
    let strengths = &body.strengths;
    let state = state::State::new(controller.holds(), &float, controller.outputs.len());
    let bits = match options.float {
        Float::F64 => quote!(u64),
        Float::F32 => quote!(u32),
    };
    let (x86_min, x86_max) = match options.float {
        Float::F64 => (
            quote!(_mm_cvtsd_f64(_mm_min_sd(
                _mm_set_sd(self),
                _mm_set_sd(bound)
            ))),
            quote!(_mm_cvtsd_f64(_mm_max_sd(
                _mm_set_sd(self),
                _mm_set_sd(bound)
            ))),
        ),
        Float::F32 => (
            quote!(_mm_cvtss_f32(_mm_min_ss(
                _mm_set_ss(self),
                _mm_set_ss(bound)
            ))),
            quote!(_mm_cvtss_f32(_mm_max_ss(
                _mm_set_ss(self),
                _mm_set_ss(bound)
            ))),
        ),
    };
    let statements = &e.statements;
    let declarations = e.declarations();
    let flags = &e.flags;
    let helpers = e.helpers();

    let count = proc_macro2::Literal::usize_unsuffixed;
    let n_rules = count(controller.rules.len());
    let n_inputs = count(controller.inputs.len());
    let n_outputs = count(controller.outputs.len());
    let input_names = controller.inputs.iter().map(|v| v.name.as_str());
    let output_names = controller.outputs.iter().map(|o| o.variable.name.as_str());
    let input_ranges = controller.inputs.iter().map(|v| {
        let (lo, hi) = (e.lit(v.range.lo), e.lit(v.range.hi));
        quote!((#lo, #hi))
    });
    let output_ranges = controller.outputs.iter().map(|o| {
        let (lo, hi) = (e.lit(o.variable.range.lo), e.lit(o.variable.range.hi));
        quote!((#lo, #hi))
    });
    let input_docs = controller
        .inputs
        .iter()
        .map(|v| field_doc(&v.doc, &v.name, v.range.lo, v.range.hi, v.unit.as_deref()));
    let output_docs = controller.outputs.iter().map(|o| {
        field_doc(
            &o.variable.doc,
            &o.variable.name,
            o.variable.range.lo,
            o.variable.range.hi,
            o.variable.unit.as_deref(),
        )
    });
    let type_doc = if controller.doc.is_empty() {
        let text = format!(" The fuzzy controller `{}`.", controller.name);
        quote!(#[doc = #text])
    } else {
        doc_attrs(&controller.doc)
    };
    let input_doc = format!(" Inputs of [`{ty}`].");
    let output_doc = format!(" Outputs of [`{ty}`].");
    let dependency = options.source_path.as_ref().map(|path| {
        quote!(
            const _: &[u8] = include_bytes!(#path);
        )
    });
    let rule_texts = controller
        .rules
        .iter()
        .map(|r| crate::display::rule_text(controller, r));
    // Curved terms call `exp`/`powf`; sampled outputs loop unless their sums have a closed
    // form: everything else is straight-line.
    let sampled_in_closed_form = controller.outputs.iter().all(|o| {
        o.resolution.is_none()
            || o.defuzzifier.is_weighted()
            || mamdani::sampled_in_closed_form(controller, o)
    });
    // Lanes are vector code wherever no output loops over samples and no output term is curved:
    // curved inputs' and hedges' `exp`, `powf` and `cos` have lane versions
    // (`lanes::lane_helpers`). A curved Tsukamoto term is inverted near full activation, where
    // an ulp of activation (the lanes multiply by reciprocals where `eval` divides) moves the
    // output by 1e-8 of its range: those outputs keep `eval` per lane.
    let vectorised_lanes = sampled_in_closed_form
        && controller
            .outputs
            .iter()
            .flat_map(|o| &o.variable.terms)
            .all(|t| {
                t.shape.is_piecewise_linear()
                    || t.shape.is_sugeno()
                    || matches!(t.shape, crate::ir::Shape::Singleton { .. })
            });
    let straight_line = controller
        .inputs
        .iter()
        .chain(controller.outputs.iter().map(|o| &o.variable))
        .flat_map(|v| &v.terms)
        .all(|t| {
            t.shape.is_piecewise_linear()
                || t.shape.is_sugeno()
                || matches!(t.shape, crate::ir::Shape::Singleton { .. })
        })
        && sampled_in_closed_form;
    let (lane_helpers, lane_methods) = if options.lanes {
        let lane_body = lanes::LaneBody {
            float: &float,
            input_ty: &input_ty,
            n_inputs: controller.inputs.len(),
            n_outputs: controller.outputs.len(),
            arrays: lanes::lane_arrays(e.arrays().iter().map(|(_, len)| len).sum()),
            statements: &e.statements,
            results,
            vectorised: vectorised_lanes,
            doc: String::new(),
            params: None,
            state: &state,
        };
        let lanes = lane_items(&e, &lane_body, &input_fields);
        let with = tunable.as_ref().map(|t| {
            let template = lanes::LaneBody {
                doc: lane_doc(vectorised_lanes, e.float()),
                ..lane_body.clone()
            };
            t.lane_method(&lane_rewriter(&e, &input_fields), &template)
        });
        let methods = lanes.methods;
        (lanes.helpers, quote!(#methods #with))
    } else {
        (TokenStream::new(), TokenStream::new())
    };
    let (params_items, tunable_methods) = match &tunable {
        Some(t) => (
            t.params_items(controller, &ty, vis),
            t.methods(
                &input_ty,
                &output_ty,
                &output_fields,
                controller.rules.len(),
                &state,
            ),
        ),
        None => (TokenStream::new(), TokenStream::new()),
    };

    let (receiver, call, prologue) = (state.receiver(), state.call(), state.prologue());
    let epilogue = state.epilogue(&quote!([#(output.#output_fields),*]));
    let holds = state.holds();
    let (type_item, state_items) = match holds {
        false => (
            quote! {
                #type_doc
                #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
                #vis struct #ty;
            },
            TokenStream::new(),
        ),
        true => (
            quote! {
                #type_doc
                ///
                /// It has state: an output with `default = hold(v)` keeps its last value where
                /// no rule fires (`v` before it has one), so `eval` takes `&mut self`.
                #[derive(Debug, Clone, Copy, PartialEq)]
                #vis struct #ty {
                    /// Each output's last value that is not NaN (NaN before it has one).
                    last: [#float; #n_outputs],
                }

                impl ::core::default::Default for #ty {
                    fn default() -> Self {
                        Self::new()
                    }
                }
            },
            quote! {
                /// A controller with no last value yet, as at the start of a sequence.
                pub const fn new() -> Self {
                    #ty { last: [#float::NAN; #n_outputs] }
                }

                /// Forgets the last values, as at the start of a sequence.
                pub fn reset(&mut self) {
                    *self = Self::new();
                }

                /// Each output's last value that is not NaN (NaN before it has one), in
                /// declaration order.
                pub fn last(&self) -> [#float; #n_outputs] {
                    self.last
                }

                /// The state of `N` lanes at the start of a sequence, for `eval_lanes`.
                pub const fn lanes_start<const N: usize>() -> [[#float; N]; #n_outputs] {
                    [[#float::NAN; N]; #n_outputs]
                }
            },
        ),
    };
    let eval_doc = doc_attrs(&match holds {
        false => vec![
            "Evaluates the controller. NaN inputs have no membership in any term; inputs".into(),
            "outside their range are clamped; outputs no rule reaches take their default.".into(),
        ],
        true => vec![
            "Evaluates the controller, one step of a sequence. NaN inputs have no membership"
                .into(),
            "in any term; inputs outside their range are clamped; outputs no rule reaches take"
                .into(),
            "their default, or with `default = hold(v)` their last value that was not NaN (`v`"
                .into(),
            "before they have one).".into(),
        ],
    });
    // The result, kept as the new state first where the controller has one.
    let result = match holds {
        false => quote!((#output_ty { #( #output_fields: #results, )* }, [#(#strengths),*])),
        true => quote! {
            let output = #output_ty { #( #output_fields: #results, )* };
            #epilogue
            (output, [#(#strengths),*])
        },
    };

    Ok(quote! {
        #type_item

        #[doc = #input_doc]
        #[derive(Debug, Clone, Copy, PartialEq, Default)]
        #vis struct #input_ty {
            #( #input_docs pub #input_fields: #float, )*
        }

        #[doc = #output_doc]
        #[derive(Debug, Clone, Copy, PartialEq, Default)]
        #vis struct #output_ty {
            #( #output_docs pub #output_fields: #float, )*
        }

        #params_items

        // A scope for the helper trait, so that several controllers can share a module.
        const _: () = {
        /// `if condition { a } else { b }` as a masked merge of the bits. On x86 the mask passes
        /// through an empty `asm!` so that LLVM cannot turn the merge back into a select of
        /// floats, which it may lower to a branch; elsewhere (`fcsel` on Arm) a select is fine.
        #[inline(always)]
        fn select(condition: bool, a: #float, b: #float) -> #float {
            #[allow(unused_mut)]
            let mut mask = (condition as #bits).wrapping_neg();
            #[cfg(any(target_arch = "x86", target_arch = "x86_64"))]
            // SAFETY: an empty instruction sequence that only claims to read and write `mask`.
            unsafe {
                ::core::arch::asm!("/* {0} */", inout(reg) mask, options(pure, nomem, nostack, preserves_flags));
            }
            #float::from_bits((a.to_bits() & mask) | (b.to_bits() & !mask))
        }
        /// `min` / `max` that compile to one `minsd` / `maxsd` and no branch (the standard
        /// `min` adds a NaN check that LLVM may turn into one); a NaN receiver yields the bound.
        trait BranchFree {
            fn at_most(self, bound: Self) -> Self;
            fn at_least(self, bound: Self) -> Self;
            /// `at_most` as a plain comparison, for loops LLVM should vectorise.
            fn min_plain(self, bound: Self) -> Self;
            /// `at_least` as a plain comparison, for loops LLVM should vectorise.
            fn max_plain(self, bound: Self) -> Self;
        }
        /// `select` as a plain conditional, for loops LLVM should vectorise.
        #[allow(dead_code)]
        #[inline(always)]
        fn select_plain(condition: bool, a: #float, b: #float) -> #float {
            if condition { a } else { b }
        }
        impl BranchFree for #float {
            #[inline(always)]
            fn min_plain(self, bound: Self) -> Self {
                if self < bound { self } else { bound }
            }
            #[inline(always)]
            fn max_plain(self, bound: Self) -> Self {
                if self > bound { self } else { bound }
            }
            #[inline(always)]
            fn at_most(self, bound: Self) -> Self {
                #[cfg(target_arch = "x86_64")]
                {
                    use ::core::arch::x86_64::*;
                    // SAFETY: SSE2 is part of every x86_64 target.
                    unsafe { #x86_min }
                }
                #[cfg(not(target_arch = "x86_64"))]
                {
                    select(self < bound, self, bound)
                }
            }
            #[inline(always)]
            fn at_least(self, bound: Self) -> Self {
                #[cfg(target_arch = "x86_64")]
                {
                    use ::core::arch::x86_64::*;
                    // SAFETY: SSE2 is part of every x86_64 target.
                    unsafe { #x86_max }
                }
                #[cfg(not(target_arch = "x86_64"))]
                {
                    select(self > bound, self, bound)
                }
            }
        }
        #lane_helpers

        // The numbers are the rule file's: one near pi is not an approximation of it.
        #[allow(clippy::approx_constant)]
        impl #ty {
            /// The number of inputs.
            pub const INPUT_COUNT: usize = #n_inputs;
            /// The number of outputs.
            pub const OUTPUT_COUNT: usize = #n_outputs;
            /// The inputs' names, in declaration order.
            pub const INPUTS: [&'static str; #n_inputs] = [#(#input_names),*];
            /// The outputs' names, in declaration order.
            pub const OUTPUTS: [&'static str; #n_outputs] = [#(#output_names),*];
            /// The inputs' ranges `(lo, hi)`; inputs are clamped to them.
            pub const INPUT_RANGES: [(#float, #float); #n_inputs] = [#(#input_ranges),*];
            /// The outputs' ranges `(lo, hi)`.
            pub const OUTPUT_RANGES: [(#float, #float); #n_outputs] = [#(#output_ranges),*];
            /// The number of rules (table cells count one each).
            pub const RULE_COUNT: usize = #n_rules;
            /// Whether every term is piecewise linear (or a Sugeno value) and no output is
            /// sampled in a loop: then `eval` is straight-line code without a conditional jump.
            pub const STRAIGHT_LINE: bool = #straight_line;
            /// Whether `eval_lanes` runs as vector code (no output sampled in a loop, no curved
            /// output term); otherwise it calls `eval` once a lane.
            pub const LANES_VECTORISED: bool = #vectorised_lanes;
            /// The rules as text, in the order of `eval_traced`'s strengths.
            pub const RULES: [&'static str; #n_rules] = [#(#rule_texts),*];

            /// Whether an output has `default = hold(v)`: then the controller has state and
            /// `eval` takes `&mut self`.
            pub const HOLDS: bool = #holds;

            #state_items

            #eval_doc
            #[inline]
            pub fn eval(#receiver input: &#input_ty) -> #output_ty {
                #call eval_traced(input).0
            }

            /// Evaluates the controller and returns each rule's firing strength too.
            #[inline]
            #[allow(clippy::all, unused_variables, unused_mut, non_snake_case)]
            pub fn eval_traced(#receiver input: &#input_ty) -> (#output_ty, [#float; #n_rules]) {
                #prologue
                #declarations
                #( #flags )*
                #( #statements )*
                #result
            }

            #helpers
            #lane_methods
            #tunable_methods
        }
        };

        impl ::core::convert::From<[#float; #n_inputs]> for #input_ty {
            /// Inputs in declaration order.
            fn from(values: [#float; #n_inputs]) -> Self {
                let [#(#input_fields),*] = values;
                #input_ty { #(#input_fields),* }
            }
        }

        impl ::core::convert::From<#output_ty> for [#float; #n_outputs] {
            /// Outputs in declaration order.
            fn from(output: #output_ty) -> Self {
                [#(output.#output_fields),*]
            }
        }

        #dependency
    })
}

/// The rewriter of scalar statements into lane statements.
fn lane_rewriter<'a>(e: &Emitter, input_fields: &'a [Ident]) -> lanes::Rewriter<'a> {
    // Reciprocals everywhere: the maxima defuzzifiers compare with the height to 4 ulps, and the
    // lane tests find them within the same bound as the other outputs (tests/tests/lanes.rs).
    lanes::Rewriter {
        inputs: input_fields,
        float: e.float(),
        reciprocals: true,
    }
}

/// The documentation of `eval_lanes`.
fn lane_doc(straight_line: bool, float: Float) -> String {
    let (wide, narrow, name) = match float {
        Float::F64 => ("8", "4", "f64"),
        Float::F32 => ("16", "8", "f32"),
    };
    if straight_line {
        LANES_DOC
            .replace("WIDE", wide)
            .replace("NARROW", narrow)
            .replace("FLOAT", name)
    } else {
        LANES_FALLBACK_DOC.to_string()
    }
}

/// The items behind `eval_lanes`: helpers for the `const _` scope and methods for the impl.
struct LaneItems {
    helpers: TokenStream,
    methods: TokenStream,
}

fn lane_items(e: &Emitter, body: &lanes::LaneBody<'_>, input_fields: &[Ident]) -> LaneItems {
    let rewriter = lane_rewriter(e, input_fields);
    let doc = lane_doc(body.vectorised, e.float());
    let method = lanes::eval_lanes(
        &rewriter,
        &lanes::LaneBody {
            doc,
            ..body.clone()
        },
    );
    if !body.vectorised {
        return LaneItems {
            helpers: TokenStream::new(),
            methods: method,
        };
    }
    let sqrt = rewriter.helper(e.helpers());
    LaneItems {
        helpers: lanes::lane_helpers(body.float, body.statements),
        methods: quote!(#method #sqrt),
    }
}

const LANES_DOC: &str = "Evaluates N independent input sets at once, lane by lane (SIMD-friendly): \
`inputs[i][l]` is input `i` (declaration order, as in `INPUTS`) of lane `l`, and the result's \
`[k][l]` output `k` of lane `l`.

Every statement of `eval` becomes a loop over the lanes that LLVM vectorises. The function is \
`#[inline(always)]` so that it is compiled with the caller's target features: call it from a \
function with `#[target_feature(enable = \"avx512f\")]` (or `\"avx2\"`) to get WIDE (or NARROW) `FLOAT` \
lanes per instruction.

Divisions by constants are multiplications by their reciprocals (rounded to nearest) here, so \
lane `l` agrees with `eval` on lane `l`'s inputs to within a few ulps, not bit for bit: \
measured at most 1.6 epsilon times the output range (tests/tests/lanes.rs). Divisions by \
computed values (the weighted average's sum, the centroid's area) stay divisions.";

const LANES_FALLBACK_DOC: &str = "Evaluates N independent input sets at once: \
`inputs[i][l]` is input `i` (declaration order, as in `INPUTS`) of lane `l`, and the result's \
`[k][l]` output `k` of lane `l`.

This controller is not straight-line code (a curved term or a sampled output loops), so this \
calls `eval` once per lane; the results are exactly `eval`'s.";

fn field_doc(doc: &[String], name: &str, lo: f64, hi: f64, unit: Option<&str>) -> TokenStream {
    let mut lines = doc.to_vec();
    let unit = unit.map_or(String::new(), |u| format!(" {u}"));
    lines.push(format!("`{name}` in [{lo}, {hi}]{unit}."));
    doc_attrs(&lines)
}

/// A `compile_error!` with this message, for the macro to emit instead of code.
pub fn compile_error(message: &str) -> TokenStream {
    quote!(::core::compile_error!(#message);)
}

/// A stub of the items the macro would have generated, emitted beside a `compile_error!` so
/// that uses of the type do not add a cascade of "not found" errors.
pub fn stub(type_name: &str, visibility: &TokenStream) -> TokenStream {
    stub_with_fields(type_name, visibility, &[], &[], Float::F64)
}

/// [`stub`] whose input and output structs have the controller's fields (names that are not
/// Rust identifiers left out), so that the uses of the type raise no errors of their own after
/// a rule-file error.
pub fn stub_with_fields(
    type_name: &str,
    visibility: &TokenStream,
    inputs: &[&str],
    outputs: &[&str],
    float: Float,
) -> TokenStream {
    let Some(ty) = syn_free_ident(type_name) else {
        return TokenStream::new();
    };
    let input_ty = format_ident!("{}Input", ty);
    let output_ty = format_ident!("{}Output", ty);
    let float = match float {
        Float::F64 => quote!(f64),
        Float::F32 => quote!(f32),
    };
    let fields = |names: &[&str]| -> Vec<Ident> {
        let mut seen: Vec<Ident> = Vec::new();
        for name in names {
            if let Some(id) = syn_free_ident(name) {
                if !seen.contains(&id) {
                    seen.push(id);
                }
            }
        }
        seen
    };
    let input_fields = fields(inputs);
    let output_fields = fields(outputs);
    quote! {
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
        #visibility struct #ty;
        #[derive(Debug, Clone, Copy, PartialEq, Default)]
        #visibility struct #input_ty { #( pub #input_fields: #float, )* }
        #[derive(Debug, Clone, Copy, PartialEq, Default)]
        #visibility struct #output_ty { #( pub #output_fields: #float, )* }
        impl #ty {
            /// Stub: the rule file did not compile.
            pub fn eval(_: &#input_ty) -> #output_ty {
                ::core::unreachable!()
            }
        }
    }
}
