//! AdamW with decoupled weight decay and global gradient-norm clipping, whose moments can be
//! saved and restored (so that a resumed run continues exactly).

use std::collections::HashMap;
use std::path::Path;

use candle_core::backprop::GradStore;
use candle_core::{Device, Tensor, Var};
use candle_nn::VarMap;

use super::ModelError;

/// AdamW over the variables of a `VarMap`, in name order.
pub(crate) struct AdamW {
    names: Vec<String>,
    vars: Vec<Var>,
    first: Vec<Tensor>,
    second: Vec<Tensor>,
    step: usize,
    weight_decay: f64,
}

const BETA1: f64 = 0.9;
const BETA2: f64 = 0.999;
const EPSILON: f64 = 1e-8;

impl AdamW {
    pub(crate) fn new(varmap: &VarMap, weight_decay: f64) -> Result<AdamW, ModelError> {
        let data = varmap.data().lock().map_err(|_| ModelError::BadTrainSetting {
            field: "variables",
            value: "a poisoned lock".into(),
            rule: "readable",
        })?;
        let mut named: Vec<(String, Var)> = data.iter().map(|(k, v)| (k.clone(), v.clone())).collect();
        named.sort_by(|a, b| a.0.cmp(&b.0));
        let zeros = |v: &Var| v.as_tensor().zeros_like();
        let first = named.iter().map(|(_, v)| zeros(v)).collect::<candle_core::Result<Vec<_>>>();
        let second = named.iter().map(|(_, v)| zeros(v)).collect::<candle_core::Result<Vec<_>>>();
        Ok(AdamW {
            first: first.map_err(ModelError::tensor("creating optimizer state"))?,
            second: second.map_err(ModelError::tensor("creating optimizer state"))?,
            names: named.iter().map(|(k, _)| k.clone()).collect(),
            vars: named.into_iter().map(|(_, v)| v).collect(),
            step: 0,
            weight_decay,
        })
    }

    /// One update with learning rate `lr`, after scaling the gradients so that their global L2
    /// norm is at most `clip` (no clipping when `clip` is 0). Returns the norm before clipping.
    pub(crate) fn step(&mut self, grads: &GradStore, lr: f64, clip: f64) -> candle_core::Result<f64> {
        let mut squared = 0.0f64;
        for var in &self.vars {
            if let Some(g) = grads.get(var) {
                squared += g.sqr()?.sum_all()?.to_scalar::<f32>()? as f64;
            }
        }
        let norm = squared.sqrt();
        let factor = if clip > 0.0 && norm > clip { clip / norm } else { 1.0 };
        self.step += 1;
        let correction1 = 1.0 - BETA1.powi(self.step as i32);
        let correction2 = 1.0 - BETA2.powi(self.step as i32);
        for (index, var) in self.vars.iter().enumerate() {
            let Some(g) = grads.get(var) else { continue };
            let g = (g * factor)?;
            let m = ((&self.first[index] * BETA1)? + (&g * (1.0 - BETA1))?)?;
            let v = ((&self.second[index] * BETA2)? + (g.sqr()? * (1.0 - BETA2))?)?;
            let update = ((&m / correction1)? / ((&v / correction2)?.sqrt()? + EPSILON)?)?;
            let decayed = (var.as_tensor() * (1.0 - lr * self.weight_decay))?;
            var.set(&(decayed - (update * lr)?)?)?;
            self.first[index] = m;
            self.second[index] = v;
        }
        Ok(norm)
    }

    /// Writes the moments and the step count to `path` (safetensors).
    pub(crate) fn save(&self, path: &Path) -> Result<(), ModelError> {
        let mut tensors: HashMap<String, Tensor> = HashMap::new();
        for (index, name) in self.names.iter().enumerate() {
            tensors.insert(format!("first.{name}"), self.first[index].clone());
            tensors.insert(format!("second.{name}"), self.second[index].clone());
        }
        let step =
            Tensor::new(&[self.step as u32], &Device::Cpu).map_err(ModelError::tensor("saving the optimizer step"))?;
        tensors.insert("step".into(), step);
        candle_core::safetensors::save(&tensors, path).map_err(ModelError::checkpoint(path))
    }

    /// Restores what [`AdamW::save`] wrote.
    pub(crate) fn load(&mut self, path: &Path) -> Result<(), ModelError> {
        let tensors = candle_core::safetensors::load(path, &Device::Cpu).map_err(ModelError::checkpoint(path))?;
        let get = |name: &str| {
            tensors
                .get(name)
                .cloned()
                .ok_or_else(|| ModelError::Checkpoint { path: path.to_path_buf(), reason: format!("no tensor {name}") })
        };
        for (index, name) in self.names.iter().enumerate() {
            self.first[index] = get(&format!("first.{name}"))?;
            self.second[index] = get(&format!("second.{name}"))?;
        }
        let step = get("step")?.to_vec1::<u32>().map_err(ModelError::checkpoint(path))?;
        self.step = step.first().copied().unwrap_or(0) as usize;
        Ok(())
    }
}
