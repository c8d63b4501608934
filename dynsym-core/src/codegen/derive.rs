//! The expansion of `#[derive(Dynamics)]`, in a normal crate so that the macro, the CLI and the
//! tests share one code path. Stages: parse the attribute, load the description, expand.
//!
//! Errors become `compile_error!`s at the span of what caused them: the attribute, the path
//! literal (for a missing file or an invalid description, with the file's line and column).

use super::Functions;
use super::rust::{Math, module_tokens_with};
use crate::expr::Pool;
use crate::kinematics::Mode;
use proc_macro2::{Span, TokenStream};
use quote::{format_ident, quote};
use std::path::{Path, PathBuf};

/// What `#[dynsym(...)]` says.
struct Attr {
    path: syn::LitStr,
    mode: Mode,
    tip: Option<syn::LitStr>,
    lock: Vec<(String, f64)>,
    lenient_inertia: bool,
    /// `snap_angles[ = TOL]`: angles within the tolerance of a multiple of π/2 taken as that
    /// multiple (default: as written, [`crate::robot::LoadOptions::snap_angles`]).
    snap_angles: Option<f64>,
    /// `exact_angles`: every angle bit for bit, even decimals of π/2.
    exact_angles: bool,
    urdf_friction: bool,
    selection: super::Selection,
    /// `frame = "LINK"` and `frame_point = "X, Y, Z"`.
    frame: Option<syn::LitStr>,
    frame_point: Option<(syn::LitStr, [f64; 3])>,
    /// `trig = "std"`: one `dynsym::math::sin_cos` per angle instead of the batched kernel.
    trig: super::rust::Trig,
    /// `symbolic_inertia`: every numeric inertial field a parameter
    /// ([`crate::robot::Robot::with_symbolic_inertia`]); `symbolic_inertia = "LINK, …"`: those
    /// of these links.
    symbolic_inertia: Option<Option<syn::LitStr>>,
}

fn parse_attr(input: &syn::DeriveInput) -> syn::Result<Attr> {
    let mut errors: Option<syn::Error> = None;
    let mut path = None;
    let mut mode = Mode::Symbolic;
    let mut tip = None;
    let mut lock = Vec::new();
    let mut lenient_inertia = false;
    let mut snap_angles = None;
    let mut exact_angles = None;
    let mut urdf_friction = false;
    let mut symbolic_inertia = None;
    let mut selection = super::Selection::default();
    let mut frame = None;
    let mut frame_point = None;
    let mut trig = super::rust::Trig::Batched;
    let mut found = false;
    for attr in input.attrs.iter().filter(|a| a.path().is_ident("dynsym")) {
        found = true;
        let result = attr.parse_nested_meta(|meta| {
            if meta.path.is_ident("path") {
                let lit: syn::LitStr = meta.value()?.parse()?;
                if path.is_some() {
                    return Err(syn::Error::new_spanned(&lit, "`path` is given twice"));
                }
                path = Some(lit);
                Ok(())
            } else if meta.path.is_ident("numeric") {
                mode = Mode::Numeric;
                Ok(())
            } else if meta.path.is_ident("lenient_inertia") {
                lenient_inertia = true;
                Ok(())
            } else if meta.path.is_ident("exact_angles") {
                // Every angle bit for bit as written, even decimals of π/2.
                exact_angles = Some(syn::spanned::Spanned::span(&meta.path));
                Ok(())
            } else if meta.path.is_ident("snap_angles") {
                // `snap_angles` or `snap_angles = 1e-4` (or `"1e-4"`).
                let tolerance = if meta.input.peek(syn::Token![=]) {
                    let value = meta.value()?;
                    let (text, span) = if value.peek(syn::LitStr) {
                        let lit: syn::LitStr = value.parse()?;
                        (lit.value(), lit.span())
                    } else {
                        let lit: syn::LitFloat = value.parse()?;
                        (lit.base10_digits().to_owned(), lit.span())
                    };
                    text.trim()
                        .parse::<f64>()
                        .ok()
                        .filter(|t| *t > 0.0 && *t <= crate::robot::MAX_SNAP_TOLERANCE)
                        .ok_or_else(|| {
                            syn::Error::new(
                                span,
                                format!(
                                    "`snap_angles` takes a tolerance in rad between 0 and {} (`snap_angles = 1e-5`, the default of `snap_angles`)",
                                    crate::robot::MAX_SNAP_TOLERANCE
                                ),
                            )
                        })?
                } else {
                    crate::robot::SNAP_TOLERANCE
                };
                snap_angles = Some(tolerance);
                Ok(())
            } else if meta.path.is_ident("urdf_friction") {
                urdf_friction = true;
                Ok(())
            } else if meta.path.is_ident("symbolic_inertia") {
                // `symbolic_inertia` or `symbolic_inertia = "LINK, …"`.
                symbolic_inertia = Some(if meta.input.peek(syn::Token![=]) {
                    Some(meta.value()?.parse::<syn::LitStr>()?)
                } else {
                    None
                });
                Ok(())
            } else if meta.path.is_ident("functions") {
                // functions = "gravity, mass_matrix"
                let lit: syn::LitStr = meta.value()?.parse()?;
                selection = super::select(&lit.value())
                    .map_err(|e| syn::Error::new_spanned(&lit, e.to_string()))?;
                Ok(())
            } else if meta.path.is_ident("frame") {
                frame = Some(meta.value()?.parse::<syn::LitStr>()?);
                Ok(())
            } else if meta.path.is_ident("frame_point") {
                // frame_point = "0, 0, 0.107"
                let lit: syn::LitStr = meta.value()?.parse()?;
                let point = super::parse_point(&lit.value())
                    .map_err(|e| syn::Error::new_spanned(&lit, format!("`frame_point`: {e}")))?;
                frame_point = Some((lit, point));
                Ok(())
            } else if meta.path.is_ident("trig") {
                let lit: syn::LitStr = meta.value()?.parse()?;
                trig = match lit.value().as_str() {
                    "batched" => super::rust::Trig::Batched,
                    "std" => super::rust::Trig::Platform,
                    _ => {
                        return Err(syn::Error::new_spanned(
                            &lit,
                            "`trig` is `\"batched\"` (default: every angle by one vectorised sin_cos) or `\"std\"` (one `dynsym::math::sin_cos` per angle)",
                        ));
                    }
                };
                Ok(())
            } else if meta.path.is_ident("tip") {
                tip = Some(meta.value()?.parse::<syn::LitStr>()?);
                Ok(())
            } else if meta.path.is_ident("lock") {
                // lock = "joint=value"
                let lit: syn::LitStr = meta.value()?.parse()?;
                let text = lit.value();
                let parsed = text
                    .split_once('=')
                    .and_then(|(j, v)| Some((j.trim().to_owned(), v.trim().parse::<f64>().ok().filter(|v| v.is_finite())?)))
                    .filter(|(j, _)| !j.is_empty());
                match parsed {
                    Some(l) => {
                        lock.push(l);
                        Ok(())
                    }
                    None => Err(syn::Error::new_spanned(&lit, "`lock` is written `lock = \"JOINT=VALUE\"`")),
                }
            } else {
                Err(meta.error(
                    "unknown option of `dynsym`; expected `path = \"…\"`, `numeric`, `functions = \"NAME, …\"`, `tip = \"LINK\"`, `lock = \"JOINT=VALUE\"`, `frame = \"LINK\"`, `frame_point = \"X, Y, Z\"`, `trig = \"std\"`, `symbolic_inertia[ = \"LINK, …\"]`, `lenient_inertia`, `snap_angles[ = TOL]`, `exact_angles` or `urdf_friction`",
                ))
            }
        });
        if let Err(e) = result {
            match &mut errors {
                Some(all) => all.combine(e),
                None => errors = Some(e),
            }
        }
    }
    if let Some(e) = errors {
        return Err(e);
    }
    if !found {
        return Err(syn::Error::new(
            Span::call_site(),
            "`#[derive(Dynamics)]` needs `#[dynsym(path = \"robot.yaml\")]` naming the robot description",
        ));
    }
    if let (Some(span), Some(_)) = (exact_angles, snap_angles) {
        return Err(syn::Error::new(
            span,
            "`exact_angles` (every angle as written) and `snap_angles` contradict each other: choose one",
        ));
    }
    if symbolic_inertia.is_some() && mode == Mode::Numeric {
        return Err(syn::Error::new(
            Span::call_site(),
            "`symbolic_inertia` makes the inertial fields parameters and `numeric` folds every parameter into the code: choose one",
        ));
    }
    match path {
        Some(path) => Ok(Attr {
            path,
            mode,
            tip,
            lock,
            lenient_inertia,
            snap_angles,
            exact_angles: exact_angles.is_some(),
            urdf_friction,
            symbolic_inertia,
            selection,
            frame,
            frame_point,
            trig,
        }),
        None => Err(syn::Error::new(
            Span::call_site(),
            "`#[dynsym(...)]` needs `path = \"robot.yaml\"`",
        )),
    }
}

/// Expands the derive on `input`, resolving the description's path against `manifest_dir`.
pub fn expand(input: TokenStream, manifest_dir: &Path) -> TokenStream {
    match try_expand(input, manifest_dir) {
        Ok(tokens) => tokens,
        Err(e) => e.into_compile_error(),
    }
}

fn try_expand(input: TokenStream, manifest_dir: &Path) -> syn::Result<TokenStream> {
    let input: syn::DeriveInput = syn::parse2(input)?;
    if !input.generics.params.is_empty() {
        return Err(syn::Error::new_spanned(
            &input.generics,
            "`Dynamics` cannot be derived for a generic type",
        ));
    }
    let attr = parse_attr(&input)?;
    let relative = attr.path.value();
    let file: PathBuf = manifest_dir.join(&relative);
    let options = crate::robot::LoadOptions {
        tip: attr.tip.as_ref().map(syn::LitStr::value),
        lock: attr.lock.clone(),
        lenient_inertia: attr.lenient_inertia,
        snap_angles: attr.snap_angles,
        exact_angles: attr.exact_angles,
        joint_friction: attr.urdf_friction,
        whole_tree: false,
    };
    let loaded = crate::robot::load_reporting(&file, &options, false).map_err(|e| {
        let message = match &e {
            crate::robot::Error::Io { source, .. } => format!(
                "cannot read the robot description `{relative}` (a path relative to the crate's Cargo.toml): {source}"
            ),
            // Name the file as the attribute does, not by its absolute path.
            other => other.to_string().replace(&file.display().to_string(), &relative),
        };
        syn::Error::new_spanned(&attr.path, message)
    })?;
    // Angles kept as written that `snap_angles` would take as exact: said in the docs.
    let angles_doc = super::angles::kept_angles_note(
        &loaded.robot,
        &loaded.angles.kept,
        attr.mode,
        "the option `snap_angles`",
    )
    .map(|note| format!(" Angles of `{relative}`: {note}."));
    let robot = loaded.robot;
    let robot = match &attr.symbolic_inertia {
        None => robot,
        Some(None) => robot.with_symbolic_inertia(),
        Some(Some(lit)) => {
            let value = lit.value();
            let names: Vec<&str> = value.split(',').map(str::trim).collect();
            robot.with_symbolic_inertia_of(&names).map_err(|e| {
                syn::Error::new_spanned(lit, format!("`symbolic_inertia`: {relative}: {e}"))
            })?
        }
    };
    let point = attr.frame_point.as_ref().map_or([0.0; 3], |(_, p)| *p);
    let frame = match &attr.frame {
        Some(lit) => Some(
            super::Frame::named(&robot, &lit.value(), point)
                .map_err(|e| syn::Error::new_spanned(lit, format!("`frame`: {relative}: {e}")))?,
        ),
        None => attr.frame_point.as_ref().map(|_| super::Frame {
            point,
            ..super::Frame::tip(&robot)
        }),
    };
    let mut pool = Pool::new();
    let options = super::Options {
        selection: attr.selection.clone(),
        frame,
        ..super::Options::new(attr.mode)
    };
    let generated = Functions::with(&mut pool, &robot, &options).and_then(|functions| {
        Ok((
            module_tokens_with(
                &pool,
                &functions,
                super::rust::Emit {
                    math: Math::Dynsym,
                    trig: attr.trig,
                },
            )?,
            functions,
        ))
    });
    let (items, functions) =
        generated.map_err(|e| syn::Error::new_spanned(&attr.path, format!("{relative}: {e}")))?;
    let name = &input.ident;
    let vis = &input.vis;
    let module = format_ident!("__dynsym_{}", name);
    let params = format_ident!("{}Params", name);
    let n = proc_macro2::Literal::usize_unsuffixed(functions.dof);
    let file_text = file.display().to_string();
    let params_doc = if functions.params.is_empty() {
        format!(
            " The parameters of [`{name}`]: none (numeric: every value is folded into the code)."
        )
    } else {
        format!(
            " The parameters of [`{name}`] as its functions read them: built from [`{name}ParamValues`] by `{name}Params::new` (what depends on the parameters alone computed once); `Default` gives the values of `{relative}`."
        )
    };
    let values_alias = (!functions.params.is_empty()).then(|| {
        let values = format_ident!("{}ParamValues", name);
        let doc = format!(
            " The values of [`{name}`]'s parameters, fields changeable at run time; `Default` gives those of `{relative}`."
        );
        quote! {
            #[doc = #doc]
            #vis type #values = #module::ParamValues;
        }
    });
    let angles_doc = angles_doc.map(|doc| quote! { #[doc = ""] #[doc = #doc] });
    let mut inherent = Vec::new();
    let mut trait_impls = Vec::new();
    for f in &functions.functions {
        let fname = format_ident!("{}", f.name);
        let doc = format!(" {}", f.doc);
        let args: Vec<_> = f
            .args
            .iter()
            .map(|a| format_ident!("{}", a.name()))
            .collect();
        let lens: Vec<_> = f
            .args
            .iter()
            .map(|a| proc_macro2::Literal::usize_unsuffixed(a.len(functions.sizes())))
            .collect();
        let ret = f.shape.rust_type(functions.sizes());
        inherent.push(quote! {
            #[doc = #doc]
            #[must_use]
            #[inline]
            pub fn #fname(#(#args: &[f64; #lens],)* p: &#params) -> #ret {
                #module::#fname(#(#args,)* p)
            }
        });
        let trait_name = format_ident!("{}", f.trait_name);
        let associated = identification_items(f, functions.sizes());
        trait_impls.push(quote! {
            impl ::dynsym::#trait_name<#n> for #name {
                #associated
                fn #fname(#(#args: &[f64; #lens],)* p: &#params) -> #ret {
                    #module::#fname(#(#args,)* p)
                }
            }
        });
    }
    Ok(quote! {
        #[doc(hidden)]
        #[allow(non_snake_case, missing_docs, unreachable_pub)]
        #vis mod #module {
            // Rebuild when the description changes.
            const _: &[u8] = include_bytes!(#file_text);
            #items
        }
        #[doc = #params_doc]
        #vis type #params = #module::Params;
        #values_alias
        impl #name {
            /// Degrees of freedom.
            #angles_doc
            pub const DOF: usize = #n;
            #(#inherent)*
        }
        impl ::dynsym::Model<#n> for #name {
            type Params = #params;
        }
        #(#trait_impls)*
    })
}

/// The associated items of an identification function's trait, whose sizes `N` alone cannot
/// give: `PARAMETERS`, the count of the standard (`P`) or base (`B`) parameters its result or
/// `beta` is over, and the type that count sizes (`Output`, the result; `Beta`, the argument).
/// Nothing for the other functions.
fn identification_items(f: &super::Function, sizes: super::Sizes) -> proc_macro2::TokenStream {
    use super::{Arg, Dim, Shape};
    let dims: Vec<Dim> = match f.shape {
        Shape::Array(dims) => dims.to_vec(),
        Shape::Tuple(parts) => parts.iter().flat_map(|p| p.iter().copied()).collect(),
    };
    let count = if dims.contains(&Dim::Standard) {
        sizes.standard
    } else if dims.contains(&Dim::Base) || f.args.contains(&Arg::Beta) {
        sizes.base
    } else {
        return proc_macro2::TokenStream::new();
    };
    let count = proc_macro2::Literal::usize_unsuffixed(count);
    if f.args.contains(&Arg::Beta) {
        quote! {
            const PARAMETERS: usize = #count;
            type Beta = [f64; #count];
        }
    } else {
        let ret = f.shape.rust_type(sizes);
        quote! {
            const PARAMETERS: usize = #count;
            type Output = #ret;
        }
    }
}
