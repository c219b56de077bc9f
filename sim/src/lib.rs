//! Quadrotor simulator flown by fuzzy controllers.
//!
//! Not implemented yet: the crate is an empty placeholder so the workspace has its final shape.
