//! Deterministic, seeded parameter initialisation for a `VarMap` (candle's CPU generator cannot
//! be seeded): each tensor's values depend only on the seed and the tensor's name.

use candle_core::{DType, Device, Result, Shape, Tensor, Var};
use candle_nn::{Init, VarBuilder, VarMap, var_builder::SimpleBackend};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A `VarBuilder` backend that creates missing variables in `varmap` from a seeded generator.
struct SeededBackend {
    varmap: VarMap,
    seed: u64,
}

/// A training `VarBuilder` whose new variables land in `varmap`, initialised from `seed`.
pub fn seeded_var_builder(varmap: &VarMap, seed: u64, device: &Device) -> VarBuilder<'static> {
    let backend = SeededBackend { varmap: varmap.clone(), seed };
    VarBuilder::from_backend(Box::new(backend), DType::F32, device.clone())
}

impl SeededBackend {
    fn sample(&self, shape: &Shape, name: &str, init: Init) -> Vec<f32> {
        let mut rng = ChaCha8Rng::seed_from_u64(self.seed ^ fnv1a(name));
        let count = shape.elem_count();
        let fan_in = shape.dims().last().copied().unwrap_or(1).max(1) as f64;
        let (mean, stdev, uniform) = match init {
            Init::Const(value) => return vec![value as f32; count],
            Init::Randn { mean, stdev } => (mean, stdev, None),
            Init::Uniform { lo, up } => (0.0, 0.0, Some((lo, up))),
            Init::Kaiming { .. } => (0.0, (2.0 / fan_in).sqrt(), None),
        };
        (0..count)
            .map(|_| match uniform {
                Some((lo, up)) => rng.random_range(lo..up) as f32,
                None => (mean + stdev * standard_normal(&mut rng)) as f32,
            })
            .collect()
    }
}

/// The 64-bit FNV-1a hash of a name (stable across Rust versions, unlike `DefaultHasher`).
fn fnv1a(name: &str) -> u64 {
    name.bytes().fold(0xcbf2_9ce4_8422_2325, |hash, byte| (hash ^ u64::from(byte)).wrapping_mul(0x0100_0000_01b3))
}

/// One standard normal sample (Box-Muller).
pub(crate) fn standard_normal(rng: &mut impl Rng) -> f64 {
    let u1: f64 = rng.random_range(f64::EPSILON..1.0);
    let u2: f64 = rng.random();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

impl SimpleBackend for SeededBackend {
    fn get(&self, shape: Shape, name: &str, init: Init, dtype: DType, device: &Device) -> Result<Tensor> {
        let mut data =
            self.varmap.data().lock().map_err(|_| candle_core::Error::Msg("variable map lock poisoned".into()))?;
        if let Some(var) = data.get(name) {
            if var.shape() != &shape {
                candle_core::bail!("shape mismatch on {name}: {shape:?} <> {:?}", var.shape());
            }
            return Ok(var.as_tensor().clone());
        }
        let values = Tensor::from_vec(self.sample(&shape, name, init), shape, device)?.to_dtype(dtype)?;
        let var = Var::from_tensor(&values)?;
        let tensor = var.as_tensor().clone();
        data.insert(name.to_string(), var);
        Ok(tensor)
    }

    fn get_unchecked(&self, name: &str, dtype: DType, _device: &Device) -> Result<Tensor> {
        let data =
            self.varmap.data().lock().map_err(|_| candle_core::Error::Msg("variable map lock poisoned".into()))?;
        match data.get(name) {
            Some(var) => var.as_tensor().to_dtype(dtype),
            None => candle_core::bail!("no variable named {name}"),
        }
    }

    fn contains_tensor(&self, name: &str) -> bool {
        self.varmap.data().lock().is_ok_and(|data| data.contains_key(name))
    }
}
