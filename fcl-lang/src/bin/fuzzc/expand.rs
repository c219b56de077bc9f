//! `fuzzc expand`: the Rust that `fuzzy_controller!` generates for a controller, formatted.

use std::path::PathBuf;
use std::process::ExitCode;

use fcl_lang::codegen::{generate, Float, Options};

use crate::common::{load, select, EXIT_ERRORS, EXIT_USAGE};

/// Arguments of `fuzzc expand`.
#[derive(clap::Args)]
#[command(
    about = "Print the Rust code `fuzzy_controller!` generates for a controller",
    long_about = "Print the Rust code that `fuzzy_controller!` generates for a controller, \
        formatted with prettyplease.\n\n\
        The output is what `fuzzy_controller!(pub NAME = \"FILE\" :: CONTROLLER)` expands to: \
        the type NAME with its constants, `eval` and `eval_traced` (and `eval_lanes` with \
        --lanes), the NAMEInput and \
        NAMEOutput structs, and the `include_bytes!` of the file's absolute path that ties it to \
        the build.",
    after_help = "Examples:\n  \
        fuzzc expand rules/pd.fz                     type `Pd`, f64\n  \
        fuzzc expand rules/pd.fz --f32 --name Pd32   as `fuzzy_controller!(pub Pd32 = \"rules/pd.fz\", f32)`\n  \
        fuzzc expand rules/pd.fz --lanes             with `eval_lanes::<N>`\n  \
        fuzzc expand tuned.fz --tunable              with `TunedParams` and `eval_with`\n  \
        fuzzc expand many.fz --controller altitude\n\n\
        Exit codes: 0 printed, 2 the file cannot be read, has errors or uses a construct the \
        generator does not support, 64 bad arguments (unknown controller, bad type name)."
)]
pub struct Args {
    /// The `.fz` file.
    file: PathBuf,
    /// The file's format when its extension does not say (`-`: standard input).
    #[arg(long, value_enum)]
    from: Option<crate::convert::Format>,
    /// The controller to expand (required when the file has several).
    #[arg(long, short)]
    controller: Option<String>,
    /// Generate `f32` code instead of `f64`.
    #[arg(long)]
    f32: bool,
    /// Generate `eval_lanes` too (as the macro's `lanes` flag does).
    #[arg(long)]
    lanes: bool,
    /// Generate the parameter struct and `eval_with` too (as the macro's `tunable` flag does).
    #[arg(long)]
    tunable: bool,
    /// The generated type's name [default: the controller's name in UpperCamelCase].
    #[arg(long, value_name = "TYPE")]
    name: Option<String>,
}

/// Prints the formatted expansion.
pub fn run(args: &Args) -> ExitCode {
    let Some(controllers) = load(&args.file, args.from) else {
        return ExitCode::from(EXIT_ERRORS);
    };
    let controller = match select(&args.file, &controllers, args.controller.as_deref()) {
        Ok(c) => c,
        Err(code) => return code,
    };
    let type_name = args
        .name
        .clone()
        .unwrap_or_else(|| upper_camel_case(&controller.name));
    let options = Options {
        type_name,
        visibility: quote::quote!(pub),
        float: if args.f32 { Float::F32 } else { Float::F64 },
        lanes: args.lanes,
        tunable: args.tunable,
        // As the macro does: the file's absolute path, tied to the build by `include_bytes!`.
        source_path: std::fs::canonicalize(&args.file)
            .ok()
            .map(|p| p.display().to_string()),
    };
    let tokens = match generate(controller, &options) {
        Ok(tokens) => tokens,
        Err(e @ fcl_lang::codegen::CodegenError::BadName(_)) => {
            errln!("error: {e}");
            return ExitCode::from(EXIT_USAGE);
        }
        Err(e) => {
            errln!("error: {}: {e}", args.file.display());
            return ExitCode::from(EXIT_ERRORS);
        }
    };
    match syn::parse2::<syn::File>(tokens) {
        Ok(file) => {
            out!("{}", prettyplease::unparse(&file));
            ExitCode::SUCCESS
        }
        Err(e) => {
            // The generator's output always parses (its snapshot tests check it); say so if not.
            errln!("error: internal: the generated code does not parse: {e}");
            ExitCode::from(EXIT_ERRORS)
        }
    }
}

/// `altitude_hold` -> `AltitudeHold`, as a type name for a controller.
pub fn upper_camel_case(name: &str) -> String {
    name.split('_')
        .filter(|part| !part.is_empty())
        .map(|part| {
            let mut chars = part.chars();
            chars
                .next()
                .map(|first| first.to_ascii_uppercase().to_string() + chars.as_str())
                .unwrap_or_default()
        })
        .collect()
}
