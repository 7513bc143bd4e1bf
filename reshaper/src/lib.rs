//! Scenes, trajectories and the reshaping model.
