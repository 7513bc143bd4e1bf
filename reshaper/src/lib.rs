//! Scenes, trajectories, synthetic data, text encoders and the reshaping model.
//!
//! This crate knows nothing of terminals or ROS: it takes geometry and text and returns geometry.

pub mod data;
pub mod follow;
pub mod frame;
pub mod limits;
pub mod model;
pub mod motion;
pub mod reach;
pub mod refine;
pub mod scene;
pub mod text;
pub mod threads;
pub mod trajectory;

pub use frame::{FrameScale, METRES_PER_MODEL_UNIT, PlanarFrame, Point2};
pub use scene::{Axis, Object, Route, Scene, SceneError, Table, View};
pub use trajectory::{Point3, Trajectory};
