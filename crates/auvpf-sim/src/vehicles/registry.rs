//! The vehicle registry: every `vehicle.preset`, listed once in `vehicles!` with its
//! name and its spec (a [`VehicleSpec`] in `crate::vehicles`). From the list come
//! [`VehicleConfig`] (the `[vehicle]` table, tagged by `preset`), the preset names with
//! did-you-mean, and the dispatch to each spec.

use crate::vehicles::paper::PaperVehicle;
use crate::vehicles::remus100::Remus100Vehicle;
use crate::vehicles::remus100_6dof::Remus100SixDofVehicle;
use crate::vehicles::VehicleSpec;
use serde::{Deserialize, Serialize};

macro_rules! vehicles {
    (
        $(#[$cmeta:meta])*
        pub enum $config:ident {
            $( $(#[doc = $vdoc:literal])* $name:literal => $variant:ident($spec:ty) ),* $(,)?
        }
    ) => {
        $(#[$cmeta])*
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        #[serde(tag = "preset")]
        pub enum $config {
            $( $(#[doc = $vdoc])* #[serde(rename = $name)] $variant($spec), )*
        }

        impl $config {
            /// Every preset with its defaults; the first is the scenario default.
            pub fn presets() -> Vec<$config> {
                vec![$( $config::$variant(<$spec>::default()) ),*]
            }

            /// The `preset` key's value.
            pub fn preset(&self) -> &'static str {
                match self {
                    $( $config::$variant(_) => $name, )*
                }
            }

            /// The preset's spec.
            pub fn spec(&self) -> &(dyn VehicleSpec + 'static) {
                match self {
                    $( $config::$variant(v) => v, )*
                }
            }

            /// The preset's spec, to change it.
            pub fn spec_mut(&mut self) -> &mut (dyn VehicleSpec + 'static) {
                match self {
                    $( $config::$variant(v) => v, )*
                }
            }
        }
    };
}

vehicles! {
    /// `[vehicle]`, tagged by `preset`: the controller's nominal model (`vehicle.m11` …
    /// `vehicle.L`, the paper's form of Eq. 2), the force limits (`[vehicle.limits]`) and,
    /// on a vehicle with a propeller and stern planes, their dynamics and limits
    /// (`[vehicle.actuators]`).
    pub enum VehicleConfig {
        /// The paper's vehicle (Table 2): forces act directly, within the limits.
        "paper" => Paper(PaperVehicle),
        /// The REMUS 100 (Prestero 2001, SPEC §10): propeller and stern planes with lag,
        /// rate and angle limits, a force→actuator allocation in the controller.
        "remus100" => Remus100(Remus100Vehicle),
        /// The REMUS 100 in 6 DOF (Prestero 2001, SPEC §17): propeller, stern plane and
        /// rudder; its runs are 3-D.
        "remus100-6dof" => Remus100SixDof(Remus100SixDofVehicle),
    }
}

impl VehicleConfig {
    /// The 6-DOF vehicle (SPEC §17), whose runs are 3-D ([`crate::three_d`]).
    pub fn six_dof(&self) -> Option<&Remus100SixDofVehicle> {
        match self {
            VehicleConfig::Remus100SixDof(v) => Some(v),
            _ => None,
        }
    }
}

impl Default for VehicleConfig {
    fn default() -> Self {
        Self::presets().swap_remove(0)
    }
}

impl std::ops::Deref for VehicleConfig {
    type Target = dyn VehicleSpec;

    /// The preset's spec: `s.vehicle.model()`, `s.vehicle.limits()`, ….
    fn deref(&self) -> &(dyn VehicleSpec + 'static) {
        self.spec()
    }
}

impl std::ops::DerefMut for VehicleConfig {
    fn deref_mut(&mut self) -> &mut (dyn VehicleSpec + 'static) {
        self.spec_mut()
    }
}
