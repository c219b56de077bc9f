//! `fuzzy_controller!`, the compile-time code generator for `.fz` rule files.
//!
//! Not implemented yet: this crate exports no macro. It exists so the workspace has its final
//! shape; the generator itself will live in `fcl_lang::codegen` and this crate will stay a shim.
