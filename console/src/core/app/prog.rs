//! The Prog interface: the optimiser's cost weights, set with the keyboard (or a script).

use super::{App, Update};
use crate::pipeline::interface_paths::{CostWeights, ManualInput};

impl App {
    pub(super) fn step_field(&mut self, steps: isize) -> Update {
        self.state.prog.field = self.state.prog.field.step(steps);
        Update::default()
    }

    pub(super) fn adjust_weight(&mut self, steps: i32) -> Update {
        let objects = self.state.scene.objects.len();
        self.state.prog.adjust(steps, objects);
        Update::default()
    }

    pub(super) fn set_weights(&mut self, weights: CostWeights) -> Update {
        self.state.prog.weights = weights;
        Update::default()
    }

    pub(super) fn optimise(&mut self) -> Update {
        let weights = self.state.prog.weights;
        let description = weights.describe(&self.state.scene);
        self.request_plan(ManualInput::Weights(weights), description)
    }
}
