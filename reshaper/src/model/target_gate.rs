//! Whether a command's object is in the scene: a linear probe on the sentence embedding says
//! whether the command names an object at all (distance commands do, direction commands do
//! not), and a similarity threshold says whether the most similar label is that object.
//!
//! Both are fitted after training: the probe on the train split's commands, the threshold on the
//! validation split (held out from the probe), where each distance command is also scored
//! against its scene with the target's label removed — an object that is not there. Operators
//! often name an object by a shorter form of its label ("the shaker" for "cocktail shaker"),
//! which the command's words tell (`names_label`, applied by the caller before the threshold),
//! so the threshold is set on present targets named in full; the caller may also score short
//! forms and other names of the present targets, which are measured.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::ModelError;
use super::intent::EmbeddedCommand;
use super::samples::ModelSamples;

/// The gate's file in a checkpoint directory.
pub const GATE_FILE: &str = "target_gate.json";

/// Largest share of present targets the threshold may flag on the calibration split.
const FALSE_ALARM_BUDGET: f64 = 0.01;
/// Gradient steps of the probe's logistic regression.
const PROBE_STEPS: usize = 300;
/// Learning rate of the probe.
const PROBE_RATE: f32 = 2.0;
/// L2 penalty of the probe.
const PROBE_L2: f32 = 1e-4;

/// How well the gate separated the calibration split.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GateCalibration {
    /// Calibration commands that name a present object.
    pub present: usize,
    /// Of those, the share flagged as absent (false alarms).
    pub present_flagged: f64,
    /// The same commands with their target removed from the scene.
    pub absent: usize,
    /// Of those, the share flagged as absent (detections).
    pub absent_flagged: f64,
    /// Share of calibration commands whose "names an object" was predicted right.
    pub probe_accuracy: f64,
    /// Calibration commands naming their target by a short form of its label.
    #[serde(default)]
    pub short_forms: usize,
    /// Of those, the share flagged as absent (false alarms) by the threshold alone.
    #[serde(default)]
    pub short_forms_flagged: f64,
    /// Calibration commands scored against their target labelled by another name that none of
    /// their words names.
    #[serde(default)]
    pub other_names: usize,
    /// Of those, the share flagged as absent (false alarms).
    #[serde(default)]
    pub other_names_flagged: f64,
}

/// A fitted gate, stored beside a checkpoint.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TargetGate {
    /// Probe weights over the sentence embedding.
    pub weights: Vec<f32>,
    /// Probe bias.
    pub bias: f32,
    /// A command that names an object whose best label similarity is below this names an
    /// object that is not in the scene.
    pub similarity_threshold: f32,
    /// Measured on the calibration split.
    pub calibration: GateCalibration,
}

impl TargetGate {
    /// The gate stored in checkpoint `dir`, if one was fitted.
    pub fn load(dir: &Path) -> Result<Option<TargetGate>, ModelError> {
        let path = dir.join(GATE_FILE);
        if !path.exists() {
            return Ok(None);
        }
        let text = std::fs::read_to_string(&path).map_err(ModelError::checkpoint(&path))?;
        serde_json::from_str(&text).map(Some).map_err(ModelError::checkpoint(&path))
    }

    /// Writes the gate into checkpoint `dir`.
    pub fn save(&self, dir: &Path) -> Result<(), ModelError> {
        let path = dir.join(GATE_FILE);
        let text = serde_json::to_string(self).map_err(ModelError::checkpoint(&path))?;
        std::fs::write(&path, text + "\n").map_err(ModelError::checkpoint(&path))
    }

    /// The probe's probability that a command with this sentence embedding names an object.
    pub fn names_object(&self, embedding: &[f32]) -> f32 {
        sigmoid(dot(&self.weights, embedding) + self.bias)
    }

    /// Whether no label with `best_similarity` to a command is similar enough to be the object
    /// it names.
    pub fn no_label_matches(&self, best_similarity: f32) -> bool {
        best_similarity < self.similarity_threshold
    }

    /// Whether a command named an object (probability `names_object`) that no label with
    /// `best_similarity` matches.
    fn missing(&self, names_object: f32, best_similarity: f32) -> bool {
        names_object >= 0.5 && self.no_label_matches(best_similarity)
    }

    /// Fits the probe on `train` and the threshold on `calibration` (both model samples of a
    /// dataset split, with text features): it flags at most [`FALSE_ALARM_BUDGET`] of the
    /// present targets there. The `extra` commands (text alone) join the train split's in
    /// fitting the probe. Two harder kinds of present target are measured: `short_forms`, the
    /// target similarities of commands naming it by a shorter form of its label (which the
    /// command's words vouch for, so the threshold need not let them through), and
    /// `other_names`, those of commands scored against their target labelled by another name
    /// no word of theirs names.
    pub fn fit(
        train: &ModelSamples,
        extra: &[EmbeddedCommand],
        calibration: &ModelSamples,
        short_forms: &[f32],
        other_names: &[f32],
    ) -> TargetGate {
        let embedding_dim = train.text_dim - train.max_objects;
        let mut rows: Vec<(&[f32], bool)> = (0..train.class.len())
            .map(|i| (&train.text[i * train.text_dim..i * train.text_dim + embedding_dim], train.class[i].has_target()))
            .collect();
        rows.extend(
            extra
                .iter()
                .filter(|c| c.embedding.len() == embedding_dim)
                .map(|c| (c.embedding.as_slice(), c.names_object)),
        );
        let (weights, bias) = fit_probe(&rows, embedding_dim);
        let mut gate = TargetGate {
            weights,
            bias,
            similarity_threshold: 0.0,
            calibration: GateCalibration {
                present: 0,
                present_flagged: 0.0,
                absent: 0,
                absent_flagged: 0.0,
                probe_accuracy: 0.0,
                short_forms: 0,
                short_forms_flagged: 0.0,
                other_names: 0,
                other_names_flagged: 0.0,
            },
        };
        let scored = score_split(calibration, embedding_dim);
        let mut present: Vec<f32> = scored.iter().filter_map(|s| s.present).collect();
        present.sort_by(f32::total_cmp);
        let index = ((present.len() as f64 * FALSE_ALARM_BUDGET).floor() as usize).min(present.len().saturating_sub(1));
        gate.similarity_threshold = present.get(index).copied().unwrap_or(0.0);
        gate.calibration = gate.measure(&scored, calibration, embedding_dim);
        let threshold = gate.similarity_threshold;
        let flagged =
            |similarities: &[f32]| share(similarities.iter().filter(|&&s| s < threshold).count(), similarities.len());
        gate.calibration.short_forms = short_forms.len();
        gate.calibration.short_forms_flagged = flagged(short_forms);
        gate.calibration.other_names = other_names.len();
        gate.calibration.other_names_flagged = flagged(other_names);
        gate
    }

    fn measure(&self, scored: &[ScoredSample], samples: &ModelSamples, embedding_dim: usize) -> GateCalibration {
        let mut counts = [0usize; 5];
        for (i, sample) in scored.iter().enumerate() {
            let embedding = &samples.text[i * samples.text_dim..i * samples.text_dim + embedding_dim];
            let names_object = self.names_object(embedding);
            counts[4] += usize::from((names_object >= 0.5) == sample.names_object);
            if let Some(similarity) = sample.present {
                counts[0] += 1;
                counts[1] += usize::from(self.missing(names_object, similarity));
            }
            if let Some(similarity) = sample.absent {
                counts[2] += 1;
                counts[3] += usize::from(self.missing(names_object, similarity));
            }
        }
        GateCalibration {
            present: counts[0],
            present_flagged: share(counts[1], counts[0]),
            absent: counts[2],
            absent_flagged: share(counts[3], counts[2]),
            probe_accuracy: share(counts[4], scored.len()),
            short_forms: 0,
            short_forms_flagged: 0.0,
            other_names: 0,
            other_names_flagged: 0.0,
        }
    }
}

fn share(hits: usize, of: usize) -> f64 {
    if of == 0 { 0.0 } else { hits as f64 / of as f64 }
}

/// One calibration sample: whether it names an object, its target's similarity, and the best
/// similarity once the target is removed from the scene (when other objects remain).
struct ScoredSample {
    names_object: bool,
    present: Option<f32>,
    absent: Option<f32>,
}

fn score_split(samples: &ModelSamples, embedding_dim: usize) -> Vec<ScoredSample> {
    (0..samples.class.len())
        .map(|i| {
            let similarities = &samples.text[i * samples.text_dim + embedding_dim..(i + 1) * samples.text_dim];
            let mask = &samples.object_mask[i * samples.max_objects..(i + 1) * samples.max_objects];
            let target = samples.target[i];
            let others = (0..samples.max_objects)
                .filter(|&slot| mask[slot] > 0.5 && Some(slot) != target)
                .map(|slot| similarities[slot])
                .fold(None, |best: Option<f32>, s| Some(best.map_or(s, |b| b.max(s))));
            ScoredSample {
                names_object: samples.class[i].has_target(),
                present: target.map(|slot| similarities[slot]),
                absent: target.and(others),
            }
        })
        .collect()
}

/// Logistic regression of "names an object" on the sentence embedding, full-batch gradient
/// descent with a small L2 penalty (the classes are balanced by weighting).
fn fit_probe(rows: &[(&[f32], bool)], embedding_dim: usize) -> (Vec<f32>, f32) {
    let n = rows.len();
    let labels: Vec<f32> = rows.iter().map(|&(_, names)| if names { 1.0 } else { 0.0 }).collect();
    let positives = labels.iter().sum::<f32>().max(1.0);
    let negatives = (n as f32 - positives).max(1.0);
    let sample_weight: Vec<f32> =
        labels.iter().map(|&y| if y > 0.5 { 0.5 / positives } else { 0.5 / negatives }).collect();
    let mut weights = vec![0f32; embedding_dim];
    let mut bias = 0f32;
    for _ in 0..PROBE_STEPS {
        let mut gradient = vec![0f32; embedding_dim];
        let mut bias_gradient = 0f32;
        for (i, &(embedding, _)) in rows.iter().enumerate() {
            let error = (sigmoid(dot(&weights, embedding) + bias) - labels[i]) * sample_weight[i];
            for (g, x) in gradient.iter_mut().zip(embedding) {
                *g += error * x;
            }
            bias_gradient += error;
        }
        for (w, g) in weights.iter_mut().zip(&gradient) {
            *w -= PROBE_RATE * (g + PROBE_L2 * *w);
        }
        bias -= PROBE_RATE * bias_gradient;
    }
    (weights, bias)
}

fn dot(a: &[f32], b: &[f32]) -> f32 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn sigmoid(x: f32) -> f32 {
    1.0 / (1.0 + (-x).exp())
}
