//! `plant.scale.*`: the true plant as the nominal one times a multiplier per coefficient.
//! The keys are the serde names of the vehicle's own coefficient type, so a coefficient
//! added to a model is scalable with no second declaration.

use crate::error::ScenarioError;
use auvpf_core::model::VehicleParams;
use auvpf_core::ParamError;
use serde::{Deserialize, Serialize};

/// Multipliers of named model coefficients, in the model's own key order: the true
/// plant's coefficient = nominal × multiplier. The keys are those of the model
/// ([`Scale::ones`]), so a coefficient added to the model is scalable with no second
/// declaration.
#[derive(Debug, Clone, PartialEq)]
pub struct Scale(pub Vec<(String, f64)>);

impl Scale {
    /// Multiplier 1 for every key of `model`'s serialization.
    pub fn ones<T: Serialize>(model: &T) -> Self {
        let table = match toml::Value::try_from(model) {
            Ok(toml::Value::Table(t)) => t,
            _ => toml::Table::new(),
        };
        Self(table.keys().map(|k| (k.clone(), 1.0)).collect())
    }

    /// `model` with each named coefficient multiplied; the error is the first key that
    /// is not a numeric field of `model`.
    pub fn apply<T: Serialize + serde::de::DeserializeOwned>(
        &self,
        model: &T,
    ) -> Result<T, String> {
        let Ok(toml::Value::Table(mut table)) = toml::Value::try_from(model) else {
            return Err("the model does not serialize to a table".into());
        };
        for (key, factor) in &self.0 {
            match table.get_mut(key) {
                Some(toml::Value::Float(x)) => *x *= factor,
                _ => return Err(key.clone()),
            }
        }
        toml::Value::Table(table)
            .try_into()
            .map_err(|e: toml::de::Error| e.to_string())
    }
}

impl Default for Scale {
    fn default() -> Self {
        Self::ones(&VehicleParams::table2())
    }
}

impl Serialize for Scale {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

impl<'de> Deserialize<'de> for Scale {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Visitor;
        impl<'de> serde::de::Visitor<'de> for Visitor {
            type Value = Scale;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a table of multipliers")
            }
            fn visit_map<A: serde::de::MapAccess<'de>>(self, mut a: A) -> Result<Scale, A::Error> {
                let mut entries = Vec::new();
                while let Some((k, v)) = a.next_entry::<String, f64>()? {
                    entries.push((k, v));
                }
                Ok(Scale(entries))
            }
        }
        d.deserialize_map(Visitor)
    }
}

impl Scale {
    /// `model` × these multipliers, checked by `validate` (the model's own check); a
    /// multiplier that is not a coefficient of `model`, or that makes one impossible, is
    /// refused under its `plant.scale.*` key.
    pub fn apply_checked<T: Serialize + serde::de::DeserializeOwned>(
        &self,
        model: &T,
        validate: impl FnOnce(&T) -> Result<(), ParamError>,
    ) -> Result<T, ScenarioError> {
        let truth = self.apply(model).map_err(|key| {
            ScenarioError::invalid(
                format!("plant.scale.{key}"),
                "not a coefficient of this vehicle",
            )
        })?;
        validate(&truth).map_err(scale_error)?;
        Ok(truth)
    }
}

/// A core error about a coefficient of the true plant, reported under its
/// `plant.scale.*` multiplier.
pub fn scale_error(e: ParamError) -> ScenarioError {
    let name = e
        .key
        .strip_prefix("vehicle.")
        .or_else(|| e.key.strip_prefix("remus100."))
        .unwrap_or(e.key);
    ScenarioError::invalid(
        format!("plant.scale.{name}"),
        format!(
            "makes the true plant's {name} = {}, which {}",
            e.value, e.violation
        ),
    )
}
