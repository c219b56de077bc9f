//! The state of a controller with `default = hold(v)` outputs: each output's last value that is
//! not NaN, kept in the controller value (`eval(&mut self, ...)`) or, for `eval_lanes`, in an
//! array per lane that the caller owns.
//!
//! The statements read the last values from a local `__last` ([`super::emit::LAST`]) that the
//! methods copy in before them; after them, each output's new value replaces its last one
//! unless it is NaN (a select, no branch).

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

/// How the generated methods take and keep the state; all empty for a stateless controller.
pub(super) struct State {
    holds: bool,
    float: TokenStream,
    n_outputs: Literal,
}

impl State {
    pub fn new(holds: bool, float: &TokenStream, n_outputs: usize) -> Self {
        State {
            holds,
            float: float.clone(),
            n_outputs: Literal::usize_unsuffixed(n_outputs),
        }
    }

    /// Whether the controller has state.
    pub fn holds(&self) -> bool {
        self.holds
    }

    fn last(&self) -> Ident {
        format_ident!("{}", super::emit::LAST)
    }

    /// The receiver of a scalar method: `&mut self,` (nothing without state).
    pub fn receiver(&self) -> TokenStream {
        match self.holds {
            true => quote!(&mut self,),
            false => TokenStream::new(),
        }
    }

    /// How a scalar method calls another: `self.` or `Self::`.
    pub fn call(&self) -> TokenStream {
        match self.holds {
            true => quote!(self.),
            false => quote!(Self::),
        }
    }

    /// Before a scalar method's statements: the last values as the local they read.
    pub fn prologue(&self) -> TokenStream {
        if !self.holds {
            return TokenStream::new();
        }
        let (last, float, n) = (self.last(), &self.float, &self.n_outputs);
        quote!(let #last: [#float; #n] = self.last;)
    }

    /// After a scalar method's statements: keep each value of `outputs` (an array expression of
    /// the outputs in order) that is not NaN.
    pub fn epilogue(&self, outputs: &TokenStream) -> TokenStream {
        if !self.holds {
            return TokenStream::new();
        }
        let (last, n) = (self.last(), &self.n_outputs);
        quote! {
            let __values: [_; #n] = #outputs;
            for k in 0..__values.len() {
                self.last[k] = select(__values[k] == __values[k], __values[k], #last[k]);
            }
        }
    }

    /// The parameter of a lane method that holds the lanes' state.
    pub fn lane_parameter(&self) -> TokenStream {
        if !self.holds {
            return TokenStream::new();
        }
        let (float, n) = (&self.float, &self.n_outputs);
        quote!(last: &mut [[#float; N]; #n],)
    }

    /// Before a vectorised lane method's statements: the lanes' last values as their local.
    pub fn lane_prologue(&self) -> TokenStream {
        if !self.holds {
            return TokenStream::new();
        }
        let (local, float, n) = (self.last(), &self.float, &self.n_outputs);
        quote!(let #local: [[#float; N]; #n] = *last;)
    }

    /// After a vectorised lane method's statements: keep each lane's value of `outputs` (a
    /// local `[[F; N]; OUTPUTS]`) that is not NaN.
    pub fn lane_epilogue(&self, outputs: &Ident) -> TokenStream {
        if !self.holds {
            return TokenStream::new();
        }
        let local = self.last();
        quote! {
            for k in 0..#outputs.len() {
                for l in 0..N {
                    let v = #outputs[k][l];
                    last[k][l] = select_plain(v == v, v, #local[k][l]);
                }
            }
        }
    }

    /// A one-lane evaluation in the lane method that calls `eval` once a lane: `call` (such as
    /// `eval(&input)`) on a controller holding lane `l`'s state, which is then written back.
    pub fn one_lane(&self, call: &TokenStream) -> TokenStream {
        let n = &self.n_outputs;
        match self.holds {
            false => quote!(Self::#call),
            true => quote!({
                let mut one = Self { last: ::core::array::from_fn::<_, #n, _>(|k| last[k][l]) };
                let value = one.#call;
                for k in 0..#n {
                    last[k][l] = one.last[k];
                }
                value
            }),
        }
    }
}
