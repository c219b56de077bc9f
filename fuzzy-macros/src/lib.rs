//! `fuzzy_controller!`: compiles a `.fz` rule file into branch-free Rust at build time.
//!
//! ```text
//! fuzzy_controller!(pub Tipper = "rules/tipper.fz");              // the file's only controller
//! fuzzy_controller!(pub Pd32 = "rules/pd.fz" :: pd, f32);          // a named controller, in f32
//! fuzzy_controller!(pub Many = "rules/pd.fz", lanes);             // with eval_lanes::<N> too
//! ```
//!
//! Paths are relative to the invoking crate's `CARGO_MANIFEST_DIR`. All the work is done by
//! `fcl_lang::codegen`; this crate parses the invocation and reports errors.

use proc_macro::TokenStream;
use syn::parse::{Parse, ParseStream};
use syn::{Ident, LitStr, Token, Visibility};

/// `VIS NAME = "PATH" [:: CONTROLLER] [, f32 | f64] [, lanes]`.
struct Invocation {
    visibility: Visibility,
    name: Ident,
    path: LitStr,
    controller: Option<Ident>,
    /// The flags after the path: a float type and/or `lanes`.
    flags: Vec<Ident>,
}

impl Parse for Invocation {
    fn parse(input: ParseStream<'_>) -> syn::Result<Self> {
        let visibility = input.parse()?;
        let name = input.parse()?;
        input.parse::<Token![=]>()?;
        let path = input.parse()?;
        let controller = if input.parse::<Option<Token![::]>>()?.is_some() {
            Some(input.parse()?)
        } else {
            None
        };
        let mut flags = Vec::new();
        while input.parse::<Option<Token![,]>>()?.is_some() {
            if input.is_empty() {
                break;
            }
            flags.push(input.parse()?);
        }
        Ok(Invocation {
            visibility,
            name,
            path,
            controller,
            flags,
        })
    }
}

/// Compiles a controller of a `.fz` file into a type with `eval` and `eval_traced`.
#[proc_macro]
pub fn fuzzy_controller(input: TokenStream) -> TokenStream {
    let invocation = syn::parse_macro_input!(input as Invocation);
    let vis = &invocation.visibility;
    let visibility = quote::quote!(#vis);
    match expand(&invocation, &visibility) {
        Ok(tokens) => tokens.into(),
        Err((span, message)) => {
            let error = syn::Error::new(span, message).to_compile_error();
            let stub = fcl_lang::codegen::stub(&invocation.name.to_string(), &visibility);
            quote::quote!(#error #stub).into()
        }
    }
}

fn expand(
    inv: &Invocation,
    visibility: &proc_macro2::TokenStream,
) -> Result<proc_macro2::TokenStream, (proc_macro2::Span, String)> {
    let mut float = None;
    let mut lanes = false;
    for flag in &inv.flags {
        let chosen = match flag.to_string().as_str() {
            "f64" => fcl_lang::codegen::Float::F64,
            "f32" => fcl_lang::codegen::Float::F32,
            "lanes" if !lanes => {
                lanes = true;
                continue;
            }
            other => {
                return Err((
                    flag.span(),
                    format!(
                        "expected `f32`, `f64` or `lanes` (each at most once), found `{other}`"
                    ),
                ))
            }
        };
        if float.replace(chosen).is_some() {
            return Err((flag.span(), "the float type is given twice".to_string()));
        }
    }
    let float = float.unwrap_or_default();
    let root = std::env::var("CARGO_MANIFEST_DIR").unwrap_or_else(|_| ".".to_string());
    let path = std::path::Path::new(&root).join(inv.path.value());
    let shown = inv.path.value();
    let text = std::fs::read_to_string(&path).map_err(|e| {
        (
            inv.path.span(),
            format!("cannot read rule file `{}`: {e}", path.display()),
        )
    })?;
    let file = fcl_lang::SourceFile::new(shown.clone(), text);
    let controllers = fcl_lang::compile(&file).map_err(|errors| {
        (
            inv.path.span(),
            fcl_lang::diag::render_all_plain(&errors, &file),
        )
    })?;
    let controller = match &inv.controller {
        Some(name) => controllers
            .iter()
            .find(|c| *name == c.name)
            .ok_or_else(|| {
                let names: Vec<&str> = controllers.iter().map(|c| c.name.as_str()).collect();
                (
                    name.span(),
                    format!(
                        "`{shown}` has no controller `{name}`; it has {}",
                        names.join(", ")
                    ),
                )
            })?,
        None => match controllers.as_slice() {
            [only] => only,
            _ => {
                let names: Vec<&str> = controllers.iter().map(|c| c.name.as_str()).collect();
                return Err((inv.path.span(), format!("`{shown}` has several controllers ({}); name one with `\"{shown}\" :: NAME`", names.join(", "))));
            }
        },
    };
    let options = fcl_lang::codegen::Options {
        type_name: inv.name.to_string(),
        visibility: visibility.clone(),
        float,
        lanes,
        source_path: Some(path.display().to_string()),
    };
    fcl_lang::codegen::generate(controller, &options).map_err(|e| (inv.path.span(), e.to_string()))
}
