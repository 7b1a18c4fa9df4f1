//! DisNet (seed 002 §3.5, after Haseeb et al. 2018): a small multilayer perceptron from a box's
//! shape and its class's size to a distance.
//!
//! Features `v = [1/Bh, 1/Bw, 1/Bd, Ch, Cw, Cb]`: `Bh`, `Bw`, `Bd` the box's height, width and
//! diagonal, `Ch`, `Cw`, `Cb` the class's mean height, width and breadth (metres, from
//! [`crate::priors`]). The seed measures the box sides as fractions of the image; here they are
//! fractions of the **focal length** (`Bh = h_px / f_px`, the box's angular size), which is the
//! seed's feature times a constant per camera, so that weights trained on one camera (KITTI,
//! 82° across) serve another (a phone, 60–70°) through the camera model instead of silently
//! scaling every distance by the ratio of the fields of view.
//!
//! Inference runs plain loops over weights loaded once from JSON, or from the flat list the page
//! passes ([`DisNetModel::from_flat`]), into
//! activations allocated once ([`DisNet`]), so a call allocates nothing. Training lives in the lab
//! crate (`sightline_lab::train`, run by `sightline train disnet`), which uses
//! [`DisNetModel::forward_into`] too.

use serde::{Deserialize, Serialize};

use crate::error::SightlineError;
use crate::methods::{estimate, positive, Method, MethodResult, NotApplicable};
use crate::priors::SizePrior;

mod flat;
pub use flat::{FLAT_VERSION, MAX_LAYERS};

/// Number of input features.
pub const FEATURES: usize = 6;
/// Format name written into and expected in the weights file.
pub const FORMAT: &str = "sightline-disnet";
/// Version of the weights file's layout.
pub const VERSION: u32 = 1;
/// Most units in one layer (keeps a malformed file from allocating without bound).
pub const MAX_UNITS: usize = 512;

/// The feature vector `[1/Bh, 1/Bw, 1/Bd, Ch, Cw, Cb]` of a box `width_px × height_px` seen with
/// focal length `focal_px`, for a class of size `prior`.
///
/// # Errors
/// [`NotApplicable::InvalidInput`] unless the box sides and focal length are finite and positive.
pub fn features(
    width_px: f64,
    height_px: f64,
    focal_px: f64,
    prior: &SizePrior,
) -> Result<[f64; FEATURES], NotApplicable> {
    let f = positive(focal_px)?;
    let (bw, bh) = (positive(width_px)? / f, positive(height_px)? / f);
    Ok([
        1.0 / bh,
        1.0 / bw,
        1.0 / bw.hypot(bh),
        prior.height_m,
        prior.width_m,
        prior.breadth_m,
    ])
}

/// A layer's non-linearity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Activation {
    /// `tanh(x)`.
    Tanh,
    /// `max(x, 0)`.
    Relu,
    /// `x` (the output layer).
    Linear,
}

impl Activation {
    /// Applies the non-linearity.
    #[must_use]
    pub fn apply(self, x: f64) -> f64 {
        match self {
            Self::Tanh => x.tanh(),
            Self::Relu => x.max(0.0),
            Self::Linear => x,
        }
    }
}

/// One fully connected layer: `y = act(W·x + b)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Layer {
    /// Weights, one row of `inputs` values per output unit (row-major, `outputs × inputs`).
    pub weights: Vec<Vec<f64>>,
    /// Biases, one per output unit.
    pub bias: Vec<f64>,
    /// The non-linearity.
    pub activation: Activation,
}

/// What the weights were trained on and how (kept in the file so that it can be reproduced).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// The command that produced the file.
    pub command: String,
    /// The data sets and splits used.
    pub data: Vec<String>,
    /// The licence the weights inherit from their training data.
    pub licence: String,
    /// Training settings (seed, epochs, learning rate, …) as text.
    pub settings: String,
}

/// A trained DisNet: input standardisation, layers, output scale and error model.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DisNetModel {
    /// Must be [`FORMAT`].
    pub format: String,
    /// Must be [`VERSION`].
    pub version: u32,
    /// Mean of each feature over the training set (subtracted first).
    pub input_mean: [f64; FEATURES],
    /// SD of each feature over the training set (divided by next).
    pub input_sd: [f64; FEATURES],
    /// The layers, input to output; the last has one unit.
    pub layers: Vec<Layer>,
    /// The network's output times this is the distance (metres).
    pub output_scale_m: f64,
    /// Relative SD of the distance (dimensionless), from the training residuals.
    pub rel_sigma: f64,
    /// How the weights were made.
    pub provenance: Provenance,
}

impl DisNetModel {
    /// The shipped weights, [`SHIPPED_JSON`].
    ///
    /// # Errors
    /// [`SightlineError::InvalidConfig`] if the built-in file does not parse or validate (a
    /// build defect, tested).
    pub fn shipped() -> Result<Self, SightlineError> {
        let model: Self = serde_json::from_str(SHIPPED_JSON)
            .map_err(|e| SightlineError::config("disnet", e, "a sightline-disnet weights file"))?;
        model.validate()?;
        Ok(model)
    }

    /// Checks the format, the shapes (each layer's inputs are the previous layer's outputs; one
    /// output), that every number is finite, the SDs positive and the layers at most
    /// [`MAX_UNITS`] wide.
    ///
    /// # Errors
    /// [`SightlineError::InvalidConfig`] naming the first problem.
    pub fn validate(&self) -> Result<(), SightlineError> {
        if self.format != FORMAT || self.version != VERSION {
            return Err(SightlineError::config(
                "format",
                format!("{} v{}", self.format, self.version),
                "sightline-disnet v1",
            ));
        }
        let scalars_ok = [self.output_scale_m, self.rel_sigma]
            .iter()
            .chain(&self.input_mean)
            .all(|v| v.is_finite())
            && self.input_sd.iter().all(|v| v.is_finite() && *v > 0.0)
            && self.output_scale_m > 0.0
            && self.rel_sigma >= 0.0;
        if !scalars_ok {
            return Err(SightlineError::config(
                "input_sd",
                "a non-finite or non-positive scale",
                "finite numbers, positive SDs and output scale",
            ));
        }
        let mut inputs = FEATURES;
        for (i, layer) in self.layers.iter().enumerate() {
            check_layer(i, layer, inputs)?;
            inputs = layer.bias.len();
        }
        if inputs != 1 || self.layers.is_empty() {
            return Err(SightlineError::config(
                "layers",
                inputs,
                "a last layer of one unit",
            ));
        }
        Ok(())
    }

    /// Runs the network on a feature vector, writing each layer's outputs into `activations`
    /// (one buffer per layer, resized here; no allocation once they have their sizes), and
    /// returns the output (before `output_scale_m`). The model must be valid.
    ///
    /// # Panics
    /// When `activations` has fewer buffers than the model has layers.
    pub fn forward_into(&self, features: &[f64; FEATURES], activations: &mut [Vec<f64>]) -> f64 {
        let mut input = [0.0; FEATURES];
        for (i, x) in input.iter_mut().enumerate() {
            *x = (features[i] - self.input_mean[i]) / self.input_sd[i];
        }
        for (l, layer) in self.layers.iter().enumerate() {
            let (done, rest) = activations.split_at_mut(l);
            let x: &[f64] = done.last().map_or(&input[..], |v| v.as_slice());
            let out = &mut rest[0];
            out.resize(layer.bias.len(), 0.0);
            for ((o, row), b) in out.iter_mut().zip(&layer.weights).zip(&layer.bias) {
                let z = row.iter().zip(x).map(|(w, v)| w * v).sum::<f64>() + b;
                *o = layer.activation.apply(z);
            }
        }
        activations
            .get(self.layers.len().wrapping_sub(1))
            .and_then(|v| v.first())
            .copied()
            .unwrap_or(f64::NAN)
    }
}

/// Checks layer `i`'s shape against its expected number of inputs.
fn check_layer(i: usize, layer: &Layer, inputs: usize) -> Result<(), SightlineError> {
    let outputs = layer.bias.len();
    let shape_ok = (1..=MAX_UNITS).contains(&outputs)
        && layer.weights.len() == outputs
        && layer.weights.iter().all(|row| row.len() == inputs);
    if !shape_ok {
        return Err(SightlineError::config(
            "layers",
            format!(
                "layer {i}: {} rows for {outputs} biases",
                layer.weights.len()
            ),
            "rows of the previous layer's width, one per bias, at most 512",
        ));
    }
    let finite = layer
        .bias
        .iter()
        .chain(layer.weights.iter().flatten())
        .all(|v| v.is_finite());
    if !finite {
        return Err(SightlineError::config(
            "layers",
            i,
            "finite weights and biases",
        ));
    }
    Ok(())
}

/// The shipped weights (`models/disnet.json`: trained without KITTI frames ≡ 0 mod 3 and without
/// exit-sign locations a and d; see `models/README.md` for how, and for the licence they inherit
/// from KITTI, CC BY-NC-SA 3.0). The app's engine uses them for detected boxes.
pub const SHIPPED_JSON: &str = include_str!("../../models/disnet.json");

/// A DisNet ready to run: a validated model and its activations, allocated once.
#[derive(Debug, Clone)]
pub struct DisNet {
    model: DisNetModel,
    activations: Vec<Vec<f64>>,
}

impl DisNet {
    /// Wraps a model after validating it, allocating its activations.
    ///
    /// # Errors
    /// As [`DisNetModel::validate`].
    pub fn new(model: DisNetModel) -> Result<Self, SightlineError> {
        model.validate()?;
        Ok(Self::ready(model))
    }

    /// Wraps a valid model, allocating its activations.
    fn ready(model: DisNetModel) -> Self {
        let activations = model
            .layers
            .iter()
            .map(|l| vec![0.0; l.bias.len()])
            .collect();
        Self { model, activations }
    }

    /// Loads a weights file's JSON text.
    ///
    /// # Errors
    /// [`SightlineError::InvalidConfig`] for JSON that does not parse as a [`DisNetModel`] or
    /// does not validate.
    pub fn from_json(json: &str) -> Result<Self, SightlineError> {
        let model: DisNetModel = serde_json::from_str(json)
            .map_err(|e| SightlineError::config("disnet", e, "a sightline-disnet weights file"))?;
        Self::new(model)
    }

    /// The model.
    #[must_use]
    pub fn model(&self) -> &DisNetModel {
        &self.model
    }

    /// The network's distance for `features` (metres), unchecked.
    pub fn predict_m(&mut self, features: &[f64; FEATURES]) -> f64 {
        self.model.forward_into(features, &mut self.activations) * self.model.output_scale_m
    }

    /// The distance of a box with its uncertainty, `σ = rel_sigma · D`.
    ///
    /// # Errors
    /// [`NotApplicable::InvalidInput`] for non-finite features or a non-positive output,
    /// [`NotApplicable::BeyondRange`] beyond the methods' range.
    pub fn estimate(&mut self, features: &[f64; FEATURES]) -> MethodResult {
        if !features.iter().all(|v| v.is_finite()) {
            return Err(NotApplicable::InvalidInput);
        }
        let d = self.predict_m(features);
        estimate(d, d * self.model.rel_sigma, Method::Disnet)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::priors::built_in;

    /// A network computing `D = 2·(1/Bh)` through one linear hidden unit: `1/Bh` standardised
    /// with mean 0 and SD 1, hidden `h = x₀`, output `2h`.
    fn doubling() -> DisNetModel {
        DisNetModel {
            format: FORMAT.into(),
            version: VERSION,
            input_mean: [0.0; FEATURES],
            input_sd: [1.0; FEATURES],
            layers: vec![
                Layer {
                    weights: vec![vec![1.0, 0.0, 0.0, 0.0, 0.0, 0.0]],
                    bias: vec![0.0],
                    activation: Activation::Relu,
                },
                Layer {
                    weights: vec![vec![2.0]],
                    bias: vec![0.0],
                    activation: Activation::Linear,
                },
            ],
            output_scale_m: 1.0,
            rel_sigma: 0.1,
            provenance: Provenance::default(),
        }
    }

    #[test]
    fn features_are_angular_sizes_and_class_sizes() {
        let person = built_in("Person").unwrap();
        let v = features(50.0, 100.0, 1000.0, &person).unwrap();
        assert!((v[0] - 10.0).abs() < 1e-12 && (v[1] - 20.0).abs() < 1e-12);
        assert!((v[2] - 1000.0 / 50f64.hypot(100.0)).abs() < 1e-12);
        assert_eq!(&v[3..], &[1.70, 0.55, 0.30]);
        // The same box at twice the resolution (twice the focal length) gives the same features.
        assert_eq!(features(100.0, 200.0, 2000.0, &person).unwrap(), v);
        assert!(features(0.0, 100.0, 1000.0, &person).is_err());
    }

    #[test]
    fn the_shipped_weights_load_and_give_a_person_at_10_m_about_10_m() {
        let mut net = DisNet::new(DisNetModel::shipped().unwrap()).unwrap();
        // A 1.70 m person 10 m away seen with a 1000 px focal length: a 170 × 55 px box.
        let person = built_in("Person").unwrap();
        let v = features(55.0, 170.0, 1000.0, &person).unwrap();
        let e = net.estimate(&v).unwrap();
        assert!((e.distance_m - 10.0).abs() < 1.5, "{e:?}");
        assert!(e.sigma_m > 0.0);
    }

    #[test]
    fn forward_pass_and_estimate() {
        let mut net = DisNet::new(doubling()).unwrap();
        let e = net.estimate(&[3.0, 0.0, 0.0, 1.7, 0.5, 0.3]).unwrap();
        assert_eq!((e.distance_m, e.method), (6.0, Method::Disnet));
        assert!((e.sigma_m - 0.6).abs() < 1e-12);
        // ReLU clips a negative hidden unit: output 0, which is no distance.
        assert_eq!(
            net.estimate(&[-3.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
            Err(NotApplicable::InvalidInput)
        );
        assert_eq!(
            net.estimate(&[40.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
            Err(NotApplicable::BeyondRange)
        );
        assert_eq!(
            net.estimate(&[f64::NAN; FEATURES]),
            Err(NotApplicable::InvalidInput)
        );
    }

    #[test]
    fn json_round_trip_and_validation() {
        let json = serde_json::to_string(&doubling()).unwrap();
        let mut net = DisNet::from_json(&json).unwrap();
        assert_eq!(net.predict_m(&[1.5, 0.0, 0.0, 0.0, 0.0, 0.0]), 3.0);
        let mut bad = doubling();
        bad.layers[1].weights[0].push(1.0);
        assert!(DisNet::new(bad).is_err());
        let mut bad = doubling();
        bad.layers.pop();
        bad.layers[0].bias.push(0.0);
        assert!(DisNet::new(bad).is_err());
        let mut bad = doubling();
        bad.input_sd[2] = 0.0;
        assert!(DisNet::new(bad).is_err());
        let mut bad = doubling();
        bad.layers[0].bias[0] = f64::INFINITY;
        assert!(DisNet::new(bad).is_err());
        assert!(DisNet::from_json("{}").is_err());
        let other = json.replace(FORMAT, "something-else");
        assert!(DisNet::from_json(&other).is_err());
    }
}
