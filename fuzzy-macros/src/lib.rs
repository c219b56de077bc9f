//! `fuzzy_controller!`: compiles a `.fz` rule file into branch-free Rust at build time.
//!
//! ```text
//! fuzzy_controller!(pub Tipper = "rules/tipper.fz");              // the file's only controller
//! fuzzy_controller!(pub Pd32 = "rules/pd.fz" :: pd, f32);          // a named controller, in f32
//! fuzzy_controller!(pub Many = "rules/pd.fz", lanes);             // with eval_lanes::<N> too
//! fuzzy_controller!(pub Tuned = "tuned.fz", tunable);             // with TunedParams, eval_with
//! ```
//!
//! Paths are relative to the invoking crate's `CARGO_MANIFEST_DIR`; `.fcl` and `.fll` files are
//! imported (IEC 61131-7 FCL, fuzzylite's FLL) like `fuzzc convert` does. All the work is done by
//! `fcl_lang::codegen`; this crate parses the invocation and reports errors.

use proc_macro::TokenStream;
use syn::parse::{Parse, ParseStream};
use syn::{Ident, LitStr, Token, Visibility};

/// `VIS NAME = "PATH" [:: CONTROLLER] [, f32 | f64] [, lanes] [, tunable]`.
struct Invocation {
    visibility: Visibility,
    name: Ident,
    path: LitStr,
    controller: Option<Ident>,
    /// The flags after the path: a float type, `lanes` and/or `tunable`.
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
///
/// The file's lints for that controller run too: each warning becomes a compiler warning at the
/// invocation, and a lint the file denies (`// fuzzc: deny(CODE)`) a compile error.
#[proc_macro]
pub fn fuzzy_controller(input: TokenStream) -> TokenStream {
    let invocation = syn::parse_macro_input!(input as Invocation);
    let vis = &invocation.visibility;
    let visibility = quote::quote!(#vis);
    match expand(&invocation, &visibility) {
        Ok(tokens) => tokens.into(),
        Err(failure) => {
            let error = syn::Error::new(failure.span, failure.message).to_compile_error();
            let inputs: Vec<&str> = failure.inputs.iter().map(String::as_str).collect();
            let outputs: Vec<&str> = failure.outputs.iter().map(String::as_str).collect();
            let stub = fcl_lang::codegen::stub_with_fields(
                &invocation.name.to_string(),
                &visibility,
                &inputs,
                &outputs,
                failure.float,
            );
            quote::quote!(#error #stub).into()
        }
    }
}

/// Why the expansion failed, and what the stub needs to keep the uses of the type quiet.
struct Failure {
    span: proc_macro2::Span,
    message: String,
    /// The controller's input and output names, when the file got far enough to know them.
    inputs: Vec<String>,
    outputs: Vec<String>,
    float: fcl_lang::codegen::Float,
}

impl Failure {
    fn new(span: proc_macro2::Span, message: impl Into<String>) -> Self {
        Failure {
            span,
            message: message.into(),
            inputs: Vec::new(),
            outputs: Vec::new(),
            float: fcl_lang::codegen::Float::F64,
        }
    }

    /// The names of the controller `wanted` (or the file's only one) from the syntax tree, which
    /// exists whenever the file parses, even with errors found later.
    fn with_names(mut self, file: &fcl_lang::SourceFile, wanted: Option<&Ident>) -> Self {
        let Ok(syntax) = fcl_lang::parse::parse(file) else {
            return self;
        };
        let controller = match wanted {
            Some(name) => syntax.controllers.iter().find(|c| *name == c.name.text),
            None if syntax.controllers.len() == 1 => syntax.controllers.first(),
            None => None,
        };
        for item in controller.map(|c| c.items.as_slice()).unwrap_or_default() {
            if let fcl_lang::ast::Item::Variable(v) = item {
                let names = match v.kind {
                    fcl_lang::ast::VarKind::Input => &mut self.inputs,
                    fcl_lang::ast::VarKind::Output => &mut self.outputs,
                };
                names.push(v.name.text.clone());
            }
        }
        self
    }
}

/// A compiler warning at `span` carrying `text`, on stable Rust: the use of a deprecated
/// constant, whose note rustc prints (the technique of the `proc-macro-warning` crate).
fn warning(span: proc_macro2::Span, text: &str) -> proc_macro2::TokenStream {
    let name = quote::format_ident!("fuzzc_lint", span = span);
    quote::quote_spanned! {span=>
        const _: () = {
            #[deprecated(note = #text)]
            #[allow(non_upper_case_globals)]
            const fuzzc_lint: () = ();
            #name
        };
    }
}

/// One line for a lint: code, name, place, message and help.
fn lint_line(file: &fcl_lang::SourceFile, lint: &fcl_lang::lint::Lint) -> String {
    let (line, column) = file.line_col(lint.span.start);
    let help = lint
        .help
        .as_deref()
        .map(|h| format!("; help: {h}"))
        .unwrap_or_default();
    format!(
        "fuzzc {} ({}) at {}:{line}:{column}: {}{help} (allow it in the file with `// fuzzc: \
         allow({}) reason`)",
        lint.code,
        lint.code.name(),
        file.name,
        lint.message,
        lint.code
    )
}

fn expand(
    inv: &Invocation,
    visibility: &proc_macro2::TokenStream,
) -> Result<proc_macro2::TokenStream, Failure> {
    let mut float = None;
    let mut lanes = false;
    let mut tunable = false;
    for flag in &inv.flags {
        let chosen = match flag.to_string().as_str() {
            "f64" => fcl_lang::codegen::Float::F64,
            "f32" => fcl_lang::codegen::Float::F32,
            "lanes" if !lanes => {
                lanes = true;
                continue;
            }
            "tunable" if !tunable => {
                tunable = true;
                continue;
            }
            other => {
                return Err(Failure::new(
                    flag.span(),
                    format!(
                        "expected `f32`, `f64`, `lanes` or `tunable` (each at most once), found `{other}`"
                    ),
                ))
            }
        };
        if float.replace(chosen).is_some() {
            return Err(Failure::new(flag.span(), "the float type is given twice"));
        }
    }
    let float = float.unwrap_or_default();
    let root = std::env::var("CARGO_MANIFEST_DIR").unwrap_or_else(|_| ".".to_string());
    let path = std::path::Path::new(&root).join(inv.path.value());
    let shown = inv.path.value();
    let text = std::fs::read_to_string(&path).map_err(|e| {
        Failure::new(
            inv.path.span(),
            format!("cannot read rule file `{}`: {e}", path.display()),
        )
    })?;
    let file = fcl_lang::SourceFile::new(shown.clone(), text);
    let failure = |span: proc_macro2::Span, message: String| {
        let mut f = Failure::new(span, message).with_names(&file, inv.controller.as_ref());
        f.float = float;
        f
    };
    // `.fz`, or FCL and FLL by the file's extension.
    let controllers = fcl_lang::formats::read_any(&file).map_err(|errors| {
        failure(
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
                Failure::new(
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
                return Err(Failure::new(inv.path.span(), format!("`{shown}` has several controllers ({}); name one with `\"{shown}\" :: NAME`", names.join(", "))));
            }
        },
    };
    // Lints: denied ones are errors, warnings are compiler warnings, notes stay with `fuzzc check`.
    let lints = fcl_lang::lint::check_controller(
        &file,
        &controller.name,
        &fcl_lang::lint::Options::default(),
    )
    .unwrap_or_default();
    let denied: Vec<String> = lints
        .iter()
        .filter(|l| l.severity == fcl_lang::diag::Severity::Error)
        .map(|l| l.render_plain(&file))
        .collect();
    if !denied.is_empty() {
        return Err(failure(inv.path.span(), denied.concat()));
    }
    let warnings = lints
        .iter()
        .filter(|l| l.severity == fcl_lang::diag::Severity::Warning)
        .map(|l| warning(inv.path.span(), &lint_line(&file, l)));
    let options = fcl_lang::codegen::Options {
        type_name: inv.name.to_string(),
        visibility: visibility.clone(),
        float,
        lanes,
        tunable,
        source_path: Some(path.display().to_string()),
    };
    let generated = fcl_lang::codegen::generate(controller, &options)
        .map_err(|e| failure(inv.path.span(), e.to_string()))?;
    Ok(quote::quote!(#generated #(#warnings)*))
}
