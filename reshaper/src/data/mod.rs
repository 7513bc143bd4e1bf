//! Synthetic training data: random scenes, A* originals, CHOMP reshapes, language labels.
//!
//! Everything is in the model's planar frame: model +x is the operator's right, +y the
//! operator's front, so the directions are left (-1, 0), right (1, 0), front (0, 1) and back
//! (0, -1). Objects are discs. In the **metric** frame (generator 2's default,
//! [`FrameScale::Metric`](crate::FrameScale)) one model unit is 0.6 m on every table and each
//! scene draws its own table (0.4–1.2 m a side, so the bounds vary per sample); in the **table**
//! frame (generator 1) the table fills [-0.5, 0.5]².
//!
//! # On-disk format (`sayshape-synthetic/1`)
//! A dataset directory holds
//! * `manifest.json` — [`Manifest`]: format, generator version, every parameter (seed, frame,
//!   waypoints `N`, scene, planner and CHOMP settings, split fractions), per-split and per-class
//!   counts, rejection counts, vocabulary sizes, the template ids and counts and the effect
//!   sizes per class × intensity;
//! * for each split `train`, `validation`, `test`, `novel`, `phrasing`:
//!   * `<split>.safetensors` with `original` f32 (n, N, 2), `reshaped` f32 (n, N, 2),
//!     `objects` f32 (n, max_objects, 3) = (x, y, radius) zero-padded, `object_count` u32 (n),
//!     `bounds` f32 (n, 4) = the table's min x, min y, max x, max y (absent in generator-1
//!     files: [-0.5, 0.5]²), `target` i64 (n) (object index, -1 for direction commands),
//!     `class` u32 (n) (index into [`CommandClass::ALL`]: closer, further, left, right, front,
//!     back, then higher, lower, slower, faster) and `intensity` f32 (n) (the intensity's
//!     weight, [`Intensity::weight`]); `original_motion` and `reshaped_motion` f32 (n, N, 2) =
//!     each waypoint's height (model units above the table) and speed factor (1.0 = the robot's
//!     default), and `object_heights` f32 (n, max_objects) (absent in generator-2 files: the
//!     path and every object 15 cm high, the default speed);
//!   * `<split>.jsonl`, one [`SampleRecord`] per line in the same order: scene index, text,
//!     class, intensity, target index and label, all labels, template id, novel phrasing flag.
//!
//! Height and speed samples (`--motion-samples`, metric frame) come after the planar ones, on
//! scenes of their own: each keeps the planar path and changes its heights or speeds as
//! [`crate::motion`]'s edit does for a sentence of the height and speed grammars; every scene's
//! object heights and original profile are drawn from a stream of their own, so the planar
//! samples are exactly those of a dataset made without them.
//!
//! Splits are by scene (map): every sample of a scene is in one split. The novel split uses
//! object names that never occur in the other splits and, about half the time, the held-out
//! phrasing grammar; the phrasing split uses training object names and only the held-out
//! grammar, whose verbs, intensity words and patterns never occur in the training grammar. The
//! same configuration gives byte-identical files, whatever the thread count. A sixth split exists
//! only in evaluation: [`SplitSource::Fresh`], the phrasing split re-worded by a second held-out
//! grammar whose words the word readers do not know either ([`rephrase`]).

mod astar;
mod chomp;
mod dataset;
mod fresh_phrasing;
mod generate;
mod geometry;
mod heldout_phrasing;
mod language;
mod motion_phrasing;
mod motion_samples;
mod plot;
mod probe_phrasing;
mod split;
mod vocabulary;

use std::path::Path;

pub use astar::{
    DEFAULT_ROUTE_WAYPOINTS, GridPlanner, MAX_GRID_CELLS, MAX_PLAN_POINTS, PlanError, plan_route, planar_scene,
    planar_scene_scaled,
};
pub use chomp::{Chomp, ChompError, ChompOutcome, ChompParams, SemanticGoal, SemanticWeights};
pub use dataset::{
    Dataset, EffectSize, FORMAT, GENERATOR_VERSION, Manifest, SampleRecord, SplitData, SplitSummary, SplitTensors,
    effect_sizes,
};
pub use fresh_phrasing::{
    FRESH_INTENSITY_WORDS, FRESH_MOTION_WORDS, FRESH_OTHER_WORDS, FRESH_SEED, FRESH_VERBS, SplitSource, rephrase,
};
pub use generate::{
    Generator, GeneratorConfig, Rejections, Sample, SceneParams, SceneSamples, StageTimes, draw_scene, effect, safe,
    satisfies,
};
pub(crate) use geometry::hypot_at_least;
pub use geometry::{
    Bounds, MAP_HALF_SIZE, PlanarObject, PlanarScene, centroid, closest_on_segment, distance2, mean_displacement,
    min_clearance_to, min_dense_clearance_to, resample_polyline, resample_spline, segment_clearance,
};
pub use heldout_phrasing::{HELD_OUT_INTENSITY_WORDS, HELD_OUT_OTHER_WORDS, HELD_OUT_VERBS};
pub use language::{
    Channel, CommandClass, Intensity, LabelGenerator, Phrase, Phrasing, TemplateCounts, command_words, template_counts,
    training_template_count,
};
pub use motion_phrasing::{HELD_OUT_MOTION_WORDS, motion_commands, motion_grammar_size};
pub use motion_samples::world_scene;
pub use plot::{draw_contact_sheet, draw_sample};
pub use probe_phrasing::{LabelledCommand, probe_commands, probe_grammar_size};
pub use split::{Split, SplitFractions};
pub use vocabulary::{IMAGENET_CLASS_NAMES, Vocabulary, VocabularyError};

/// What went wrong making, writing, reading or drawing a dataset.
#[derive(Debug, thiserror::Error)]
pub enum DataError {
    /// A generator parameter is out of range.
    #[error("generator parameter {name} = {value} is out of range ({expected})")]
    BadParameter {
        /// The parameter.
        name: &'static str,
        /// The value given.
        value: f64,
        /// What is allowed.
        expected: &'static str,
    },
    /// The planner rejected its parameters.
    #[error(transparent)]
    Plan(#[from] PlanError),
    /// CHOMP rejected its parameters.
    #[error(transparent)]
    Chomp(#[from] ChompError),
    /// No acceptable scene was found.
    #[error("scene {scene}: no usable scene in {attempts} attempts; loosen the scene parameters")]
    Exhausted {
        /// The scene index.
        scene: usize,
        /// Attempts made.
        attempts: usize,
    },
    /// A file could not be read or written.
    #[error("{path}: {reason}")]
    Io {
        /// The file.
        path: String,
        /// The operating system's reason.
        reason: String,
    },
    /// A file is not in the dataset format.
    #[error("{path} is not a valid dataset file: {reason}")]
    Format {
        /// The file.
        path: String,
        /// What is wrong.
        reason: String,
    },
    /// A split name that does not exist.
    #[error("unknown split {0:?}; expected train, validation, test, novel or phrasing")]
    UnknownSplit(String),
    /// A sample index beyond the split.
    #[error("sample {index} does not exist: the {split} split has {len} samples")]
    NoSuchSample {
        /// The split.
        split: Split,
        /// The index asked for.
        index: usize,
        /// The split's size.
        len: usize,
    },
    /// Drawing failed.
    #[error("cannot draw {path}: {reason}")]
    Plot {
        /// The image file.
        path: String,
        /// What failed.
        reason: String,
    },
}

impl DataError {
    fn io(path: &Path, error: impl std::fmt::Display) -> DataError {
        DataError::Io { path: path.display().to_string(), reason: error.to_string() }
    }

    fn format(path: &Path, error: impl std::fmt::Display) -> DataError {
        DataError::Format { path: path.display().to_string(), reason: error.to_string() }
    }
}
