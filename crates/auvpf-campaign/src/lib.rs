//! # auvpf-campaign
//!
//! Everything above one closed-loop run of [`auvpf_sim`]: writing a run directory as one
//! unit ([`output`], [`integrity`]), running one scenario once per controller
//! ([`compare`]), Monte Carlo and grid campaigns that shard and resume ([`sweep`]), and
//! CMA-ES gain tuning over those campaigns ([`tune`]). The physics and the closed loop
//! stay in `auvpf-sim`, which knows nothing of this crate.
//!
//! ```
//! use auvpf_campaign::output;
//! use auvpf_sim::{builtin, Scenario};
//!
//! let source = builtin::resolve("uncertain").unwrap();
//! let (scenario, _warnings) = Scenario::load(&source, &["duration=1".into()]).unwrap();
//! let dir = std::env::temp_dir().join(format!("auvpf-campaign-doc-{}", std::process::id()));
//! let outcome = output::run_to_dir(&scenario, &dir, 100).unwrap();
//! assert_eq!(outcome.status(), "ok");
//! assert!(dir.join("manifest.json").exists());
//! # std::fs::remove_dir_all(&dir).unwrap();
//! ```

pub mod compare;
pub mod integrity;
pub mod output;
pub mod sweep;
pub mod tune;
