//! A DisNet model as one list of numbers: the form in which the page hands the shipped weights
//! to the engine (`web/js/disnet-weights.js`, generated from `models/disnet.json` by
//! `tests/page_tables.rs`), so that the walking path's WASM module needs no decoder for the
//! weights file's JSON (one, through serde, was 5 KiB of the module's gzipped size).
//!
//! Layout, every entry an `f64`:
//! `[FLAT_VERSION, L, units₀, act₀, …, units_{L−1}, act_{L−1}, input_mean (6), input_sd (6),
//! output_scale_m, rel_sigma]`, then each layer's weights (row-major, `units × inputs`, the
//! inputs being the previous layer's units, [`FEATURES`] for the first) followed by its biases.
//! Activation codes: 0 `tanh`, 1 `relu`, 2 linear. The provenance stays with the file.
//!
//! Reading the list checks what [`DisNetModel::validate`] checks, on the list itself (the shapes
//! hold by construction), so that the walking path's module needs no validation of the
//! decoded layers either.

use super::{
    Activation, DisNet, DisNetModel, Layer, Provenance, FEATURES, FORMAT, MAX_UNITS, VERSION,
};
use crate::error::SightlineError;

/// The version of the flat layout, its first number.
pub const FLAT_VERSION: f64 = 1.0;
/// Most layers a flat model may declare (keeps a malformed list from allocating without bound).
pub const MAX_LAYERS: usize = 16;

/// The activations in the order of their codes in the flat layout.
const ACTIVATIONS: [Activation; 3] = [Activation::Tanh, Activation::Relu, Activation::Linear];

impl DisNetModel {
    /// The model's numbers in the flat layout (module docs).
    #[must_use]
    pub fn to_flat(&self) -> Vec<f64> {
        let mut flat = vec![FLAT_VERSION, self.layers.len() as f64];
        for layer in &self.layers {
            let code = ACTIVATIONS.iter().position(|&a| a == layer.activation);
            flat.extend([layer.bias.len() as f64, code.unwrap_or_default() as f64]);
        }
        flat.extend(self.input_mean);
        flat.extend(self.input_sd);
        flat.extend([self.output_scale_m, self.rel_sigma]);
        for layer in &self.layers {
            flat.extend(layer.weights.iter().flatten());
            flat.extend(&layer.bias);
        }
        flat
    }

    /// The model from numbers in the flat layout, valid as [`DisNetModel::validate`] has it; its
    /// provenance is empty.
    ///
    /// # Errors
    /// [`SightlineError::InvalidConfig`] (field `disnet`) for a list of another version, a
    /// count or code that is not one, a length that does not match its header, a number that is
    /// not finite, a non-positive SD or scale, a negative relative SD, or a last layer of more
    /// than one unit.
    pub fn from_flat(flat: &[f64]) -> Result<Self, SightlineError> {
        if !flat.iter().all(|v| v.is_finite()) {
            return Err(malformed("finite numbers"));
        }
        let mut numbers = Numbers(flat);
        if numbers.take(1)? != [FLAT_VERSION] {
            return Err(malformed("a version-1 list"));
        }
        let layer_count = numbers.count(1, MAX_LAYERS)?;
        let mut shapes = Vec::with_capacity(layer_count);
        for _ in 0..layer_count {
            let units = numbers.count(1, MAX_UNITS)?;
            let activation = ACTIVATIONS[numbers.count(0, ACTIVATIONS.len() - 1)?];
            shapes.push((units, activation));
        }
        if shapes.last().map(|s| s.0) != Some(1) {
            return Err(malformed("a last layer of one unit"));
        }
        let mut model = Self {
            format: FORMAT.to_owned(),
            version: VERSION,
            input_mean: numbers.array()?,
            input_sd: numbers.array()?,
            output_scale_m: numbers.take(1)?[0],
            rel_sigma: numbers.take(1)?[0],
            layers: Vec::with_capacity(layer_count),
            provenance: Provenance::default(),
        };
        let mut inputs = FEATURES;
        for (units, activation) in shapes {
            let weights = numbers.take(units * inputs)?;
            model.layers.push(Layer {
                weights: weights.chunks(inputs).map(<[f64]>::to_vec).collect(),
                bias: numbers.take(units)?.to_vec(),
                activation,
            });
            inputs = units;
        }
        if !numbers.0.is_empty() {
            return Err(malformed("no numbers after the last layer's biases"));
        }
        let scales_ok = model.input_sd.iter().all(|&sd| sd > 0.0)
            && model.output_scale_m > 0.0
            && model.rel_sigma >= 0.0;
        if !scales_ok {
            return Err(malformed("positive SDs and output scale"));
        }
        Ok(model)
    }
}

impl DisNet {
    /// A DisNet ready to run from numbers in the flat layout ([`DisNetModel::from_flat`]).
    ///
    /// # Errors
    /// As [`DisNetModel::from_flat`].
    pub fn from_flat(flat: &[f64]) -> Result<Self, SightlineError> {
        DisNetModel::from_flat(flat).map(Self::ready)
    }
}

/// What is left of a flat list, taken from the front.
struct Numbers<'a>(&'a [f64]);

impl<'a> Numbers<'a> {
    /// The next `n` numbers.
    fn take(&mut self, n: usize) -> Result<&'a [f64], SightlineError> {
        if n > self.0.len() {
            return Err(malformed("as many numbers as its header says"));
        }
        let (taken, rest) = self.0.split_at(n);
        self.0 = rest;
        Ok(taken)
    }

    /// The next number as a whole count in `min..=max`.
    fn count(&mut self, min: usize, max: usize) -> Result<usize, SightlineError> {
        let v = self.take(1)?[0];
        if v.fract() == 0.0 && (min as f64..=max as f64).contains(&v) {
            Ok(v as usize)
        } else {
            Err(malformed("whole counts and codes in range"))
        }
    }

    /// The next [`FEATURES`] numbers.
    fn array(&mut self) -> Result<[f64; FEATURES], SightlineError> {
        let mut out = [0.0; FEATURES];
        out.copy_from_slice(self.take(FEATURES)?);
        Ok(out)
    }
}

/// The error for a list that does not follow the layout.
fn malformed(expected: &'static str) -> SightlineError {
    SightlineError::config("disnet", "a malformed flat model", expected)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_model_goes_flat_and_back_unchanged_but_for_its_provenance() {
        let shipped = DisNetModel::shipped().unwrap();
        let flat = shipped.to_flat();
        // 6 → 16 → 16 → 1: a header of 2 + 2 × 3, 14 scalars, 96 + 16 + 256 + 16 + 16 + 1.
        assert_eq!(flat.len(), 8 + 14 + 401);
        let back = DisNetModel::from_flat(&flat).unwrap();
        assert!(back.validate().is_ok());
        assert_eq!(back.provenance, Provenance::default());
        assert_eq!(
            back,
            DisNetModel {
                provenance: Provenance::default(),
                ..shipped
            }
        );
    }

    #[test]
    fn malformed_lists_are_errors_not_panics() {
        let flat = DisNetModel::shipped().unwrap().to_flat();
        let named = |list: &[f64]| DisNetModel::from_flat(list).map_err(|e| e.name());
        assert_eq!(named(&[]), Err("InvalidConfig"));
        assert_eq!(named(&flat[..flat.len() - 1]), Err("InvalidConfig"));
        assert_eq!(
            named(&[flat.as_slice(), &[0.0]].concat()),
            Err("InvalidConfig")
        );
        for (at, bad) in [
            (0, 2.0),                // another version
            (1, 1.5),                // a layer count that is not whole
            (1, 0.0),                // no layers
            (1, 1e9),                // more layers than allowed
            (2, f64::NAN),           // units
            (2, 0.0),                // a layer of no units
            (3, 3.0),                // no such activation
            (6, 2.0),                // a last layer of two units
            (8 + 6, 0.0),            // an input SD of 0
            (8 + 12, -1.0),          // a negative output scale
            (8 + 13, -0.1),          // a negative relative SD
            (8 + 14, f64::INFINITY), // a weight
        ] {
            let mut list = flat.clone();
            list[at] = bad;
            assert_eq!(named(&list), Err("InvalidConfig"), "{bad} at {at}");
        }
    }
}
