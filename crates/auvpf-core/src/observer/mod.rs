//! Reduced-order extended state observers, Eq. (6a–d).

mod eso;
pub use eso::ReducedOrderEso;
