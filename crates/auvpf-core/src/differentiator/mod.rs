//! Han's nonlinear tracking differentiator, Eq. (15).

mod ntd;
pub use ntd::{fhan, Ntd};
