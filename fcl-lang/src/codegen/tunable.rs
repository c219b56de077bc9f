//! `fuzzy_controller!(..., tunable)`: the file's tunable numbers (`in [lo, hi]`) as a parameter
//! struct, and `eval_with` / `eval_lanes_with`, a second copy of the body that reads them at
//! run time. `eval` stays the constant-folded path.

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

use super::emit::{Body, Emitter};
use super::{lanes, CodegenError, Float};
use crate::ir::{Controller, Site};

/// The run-time-parameter body of a tunable controller.
pub(super) struct TunableBody {
    /// `{Type}Params`.
    pub params_ty: Ident,
    /// The emitter holding the statements of `eval_with_traced`.
    pub emitter: Emitter,
    /// Its outputs and strengths.
    pub body: Body,
    /// The struct's field names, one per tunable.
    fields: Vec<Ident>,
}

impl TunableBody {
    /// The body with every tunable number read from `params`.
    pub fn build(
        controller: &Controller,
        float: Float,
        ty: &Ident,
        input_fields: &[Ident],
    ) -> Result<TunableBody, CodegenError> {
        let fields: Vec<Ident> = controller
            .tunables
            .iter()
            .map(|t| super::ident(&t.name))
            .collect::<Result<_, _>>()?;
        let params = controller
            .tunables
            .iter()
            .zip(&fields)
            .flat_map(|(t, field)| {
                // Every place that holds the number (or its negation: `-k`).
                t.sites.iter().map(move |p| match p.negated {
                    false => (p.site, quote!(params.#field), t.lo, t.hi),
                    true => (p.site, quote!((-params.#field)), -t.hi, -t.lo),
                })
            })
            .collect();
        let mut emitter = Emitter::with_params(float, params);
        let body = emitter.body(controller, input_fields)?;
        Ok(TunableBody {
            params_ty: format_ident!("{}Params", ty),
            emitter,
            body,
            fields,
        })
    }

    /// The parameter struct and its impls, beside the input and output structs.
    pub fn params_items(
        &self,
        controller: &Controller,
        ty: &Ident,
        vis: &TokenStream,
    ) -> TokenStream {
        let e = &self.emitter;
        let float = e.float_type();
        let params_ty = &self.params_ty;
        let fields = &self.fields;
        let n = Literal::usize_unsuffixed(fields.len());
        let names = controller.tunables.iter().map(|t| t.name.as_str());
        let values = controller.tunable_values();
        let nominal = values.iter().map(|v| e.lit(*v));
        let lower = controller.tunables.iter().map(|t| e.lit(t.lo));
        let upper = controller.tunables.iter().map(|t| e.lit(t.hi));
        let docs = controller.tunables.iter().zip(&values).map(|(t, v)| {
            let text = format!(
                " `{}` in [{}, {}], {} in the file: {}.",
                t.name,
                crate::display::number(t.lo),
                crate::display::number(t.hi),
                crate::display::number(*v),
                describe(controller, t)
            );
            quote!(#[doc = #text])
        });
        let doc = format!(
            " The tunable numbers of [`{ty}`] (written `NUMBER in [lo, hi]` in its file), for \
             [`{ty}::eval_with`]. The default is the numbers as written."
        );
        quote! {
            #[doc = #doc]
            #[derive(Debug, Clone, Copy, PartialEq)]
            #vis struct #params_ty {
                #( #docs pub #fields: #float, )*
            }

            // The numbers are the rule file's: one near pi is not an approximation of it.
            #[allow(clippy::approx_constant)]
            impl #params_ty {
                /// The number of tunable numbers.
                pub const COUNT: usize = #n;
                /// Their names, in the order written (and of `to_array`).
                pub const NAMES: [&'static str; #n] = [#(#names),*];
                /// The numbers as written in the file.
                pub const NOMINAL: Self = Self { #( #fields: #nominal, )* };
                /// Each number's lower bound.
                pub const LOWER: Self = Self { #( #fields: #lower, )* };
                /// Each number's upper bound.
                pub const UPPER: Self = Self { #( #fields: #upper, )* };

                /// The numbers in the order of `NAMES`.
                pub fn to_array(&self) -> [#float; #n] {
                    [#( self.#fields ),*]
                }

                /// Numbers in the order of `NAMES`.
                pub fn from_array(values: [#float; #n]) -> Self {
                    let [#( #fields ),*] = values;
                    Self { #( #fields ),* }
                }

                /// Each number moved into its bounds; a NaN becomes the number as written.
                pub fn clamped(&self) -> Self {
                    let (lo, hi, nominal) = (Self::LOWER, Self::UPPER, Self::NOMINAL);
                    Self { #(
                        #fields: if self.#fields.is_nan() {
                            nominal.#fields
                        } else {
                            self.#fields.clamp(lo.#fields, hi.#fields)
                        },
                    )* }
                }

                /// Whether every number lies within its bounds (false for a NaN).
                pub fn in_bounds(&self) -> bool {
                    let (lo, hi) = (Self::LOWER, Self::UPPER);
                    true #( && self.#fields >= lo.#fields && self.#fields <= hi.#fields )*
                }
            }

            impl ::core::default::Default for #params_ty {
                fn default() -> Self {
                    Self::NOMINAL
                }
            }
        }
    }

    /// `eval_with` and `eval_with_traced`, for the controller's impl.
    pub fn methods(
        &self,
        input_ty: &Ident,
        output_ty: &Ident,
        output_fields: &[Ident],
        n_rules: usize,
        state: &super::state::State,
    ) -> TokenStream {
        let e = &self.emitter;
        let float = e.float_type();
        let params_ty = &self.params_ty;
        let declarations = e.declarations();
        let flags = &e.flags;
        let statements = &e.statements;
        let results = &self.body.outputs;
        let strengths = &self.body.strengths;
        let n_rules = Literal::usize_unsuffixed(n_rules);
        let (receiver, call, prologue) = (state.receiver(), state.call(), state.prologue());
        let result = match state.holds() {
            false => quote!((#output_ty { #( #output_fields: #results, )* }, [#(#strengths),*])),
            true => {
                let epilogue = state.epilogue(&quote!([#(output.#output_fields),*]));
                quote! {
                    let output = #output_ty { #( #output_fields: #results, )* };
                    #epilogue
                    (output, [#(#strengths),*])
                }
            }
        };
        quote! {
            /// Evaluates the controller with its tunable numbers taken from `params` instead of
            /// the file: for `params` within their bounds (`LOWER` to `UPPER`), the result is
            /// that of the file with those numbers written in it (what `eval` gives for
            /// `NOMINAL`). Outside the bounds the terms may lose the order the bounds keep, and
            /// the result is unspecified (never a panic); `clamped` moves `params` inside. NaN
            /// and out-of-range inputs are handled as by `eval`.
            #[inline]
            pub fn eval_with(#receiver params: &#params_ty, input: &#input_ty) -> #output_ty {
                #call eval_with_traced(params, input).0
            }

            /// `eval_with`, with each rule's firing strength too.
            #[inline]
            #[allow(clippy::all, unused_variables, unused_mut, non_snake_case)]
            pub fn eval_with_traced(#receiver params: &#params_ty, input: &#input_ty) -> (#output_ty, [#float; #n_rules]) {
                #prologue
                #declarations
                #( #flags )*
                #( #statements )*
                #result
            }
        }
    }

    /// `eval_lanes_with`: `eval_lanes` with one parameter set for every lane.
    pub fn lane_method(
        &self,
        rewriter: &lanes::Rewriter<'_>,
        template: &lanes::LaneBody<'_>,
    ) -> TokenStream {
        let e = &self.emitter;
        let doc = format!(
            "`eval_lanes` with the tunable numbers of `params` (one set for every lane), as \
             `eval_with` takes them.\n\n{}",
            template.doc
        );
        lanes::eval_lanes(
            rewriter,
            &lanes::LaneBody {
                arrays: lanes::lane_arrays(e.arrays().iter().map(|(_, len)| len).sum()),
                statements: &e.statements,
                results: &self.body.outputs,
                doc,
                params: Some(&self.params_ty),
                ..template.clone()
            },
        )
    }
}

/// Where a tunable number lives, in words: "`a` of term `zero` (`triangle`) of input `e`".
fn describe(c: &Controller, t: &crate::ir::Tunable) -> String {
    let term = |v: &crate::ir::Variable, term: crate::ir::TermId, role: &str| {
        let found = &v.terms[term.index()];
        // An unnamed number's name is VARIABLE_TERM_PARAMETER.
        let prefix = format!("{}_{}_", v.name, found.name);
        let parameter = match t.named {
            true => "a number".to_string(),
            false => format!("`{}`", t.name.strip_prefix(&prefix).unwrap_or(&t.name)),
        };
        format!(
            "{parameter} of term `{}` (`{}`) of {role} `{}`",
            found.name,
            found.shape.keyword(),
            v.name
        )
    };
    let place = match t.sites[0].site {
        Site::Input {
            variable, term: id, ..
        } => term(&c.inputs[variable.index()], id, "input"),
        Site::Output {
            variable, term: id, ..
        } => term(&c.outputs[variable.index()].variable, id, "output"),
        Site::Weight { rule, consequent } => format!(
            "the weight of conclusion {} of `{}`",
            consequent + 1,
            crate::display::rule_text(c, &c.rules[rule.index()])
        ),
    };
    match t.sites.len() {
        1 => place,
        n => format!(
            "{place}, and {} more place{} naming it",
            n - 1,
            if n == 2 { "" } else { "s" }
        ),
    }
}
