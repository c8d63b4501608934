//! `#[derive(Dynamics)]`: one function forwarding to `dynsym_core::codegen::derive`.

/// Generates a robot's equations of motion from `#[dynsym(path = "…")]`; see the `dynsym` crate.
#[proc_macro_derive(Dynamics, attributes(dynsym))]
pub fn derive_dynamics(input: proc_macro::TokenStream) -> proc_macro::TokenStream {
    let manifest_dir = std::env::var("CARGO_MANIFEST_DIR").unwrap_or_default();
    dynsym_core::codegen::derive::expand(input.into(), manifest_dir.as_ref()).into()
}
