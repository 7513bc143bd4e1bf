//! Geometric augmentation: true rotations, uniform scaling and mirroring of the plane, applied to
//! the original path, the reshaped path and the objects together (heights and speeds are kept).
//!
//! A command's meaning must survive the transform, because its text feature is not changed:
//! distance commands (closer / further) are invariant under every similarity transform, so they
//! get a random rotation, mirror and scale; a left / right command keeps its meaning only under
//! the front-back mirror and scaling, and a front / back command only under the left-right
//! mirror and scaling, so direction commands are never rotated.

use rand::Rng;
use serde::{Deserialize, Serialize};

use super::samples::ModelSamples;
use crate::data::CommandClass;

/// Which transforms to draw, and the scale range.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Augmentation {
    /// Rotate distance commands by a uniform angle.
    pub rotate: bool,
    /// Mirror with probability 1/2 (the axis each class allows).
    pub mirror: bool,
    /// Smallest scale factor about the map centre.
    pub min_scale: f64,
    /// Largest scale factor about the map centre.
    pub max_scale: f64,
}

impl Augmentation {
    /// Rotation, mirroring and scaling by 0.8 to 1.05.
    pub fn standard() -> Augmentation {
        Augmentation { rotate: true, mirror: true, min_scale: 0.8, max_scale: 1.05 }
    }

    /// The linear map (row-major 2 × 2) drawn for one sample of `class`.
    fn draw(&self, class: CommandClass, rng: &mut impl Rng) -> [f64; 4] {
        let scale = if self.max_scale > self.min_scale {
            rng.random_range(self.min_scale..self.max_scale)
        } else {
            self.min_scale
        };
        let flip = if self.mirror && rng.random_bool(0.5) { -1.0 } else { 1.0 };
        match class {
            CommandClass::Left | CommandClass::Right => [scale, 0.0, 0.0, scale * flip],
            CommandClass::Front | CommandClass::Back => [scale * flip, 0.0, 0.0, scale],
            // Distance, height and speed commands mean the same in any rotation of the plane.
            _ => {
                let angle = if self.rotate { rng.random_range(0.0..std::f64::consts::TAU) } else { 0.0 };
                let (s, c) = angle.sin_cos();
                // R(angle) · diag(flip, 1), times the scale.
                [scale * c * flip, -scale * s, scale * s * flip, scale * c]
            }
        }
    }

    /// Transforms every sample of `batch` in place, each by its own random map.
    pub fn apply(&self, batch: &mut ModelSamples, rng: &mut impl Rng) {
        let (channels, features) = (batch.channels, batch.object_features);
        let path = channels * batch.waypoints;
        let objects = features * batch.max_objects;
        for index in 0..batch.len() {
            let [a, b, c, d] = self.draw(batch.class[index], rng);
            let scale = (a * d - b * c).abs().sqrt() as f32;
            let map = |xy: &mut [f32]| {
                let (x, y) = (xy[0] as f64, xy[1] as f64);
                xy[0] = (a * x + b * y) as f32;
                xy[1] = (c * x + d * y) as f32;
            };
            for data in [&mut batch.original, &mut batch.reshaped] {
                data[index * path..(index + 1) * path].chunks_exact_mut(channels).for_each(|p| map(&mut p[..2]));
            }
            for object in batch.objects[index * objects..(index + 1) * objects].chunks_exact_mut(features) {
                map(&mut object[..2]);
                object[2] *= scale;
            }
        }
    }
}
