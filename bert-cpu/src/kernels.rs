//! The numeric kernels of the forward pass: the product with a row-major weight matrix,
//! layer normalisation, the activations and the softmax.

use rayon::prelude::*;

/// Input rows per tile of a matrix product: a tile's rows stay in the core's caches while every
/// weight panel passes over them once.
const TILE_ROWS: usize = 48;

/// Input rows the micro-kernel multiplies at once.
const BLOCK_ROWS: usize = 6;

/// Output columns per weight panel: the micro-kernel's width, two 8-lane vectors.
const PANEL_WIDTH: usize = 16;

/// One micro-kernel result: a block of rows times one panel's columns.
type Block = [[f32; PANEL_WIDTH]; BLOCK_ROWS];

/// The instruction set the matrix products run on, chosen once per forward pass.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kernel {
    /// 256-bit vectors with fused multiply-add (x86-64 with AVX2 and FMA).
    #[cfg(target_arch = "x86_64")]
    Avx2Fma,
    /// Plain Rust that the compiler vectorises as the target allows.
    Portable,
}

impl Kernel {
    /// The fastest kernel this processor runs.
    pub(crate) fn detect() -> Self {
        #[cfg(target_arch = "x86_64")]
        if is_x86_feature_detected!("avx2") && is_x86_feature_detected!("fma") {
            return Self::Avx2Fma;
        }
        Self::Portable
    }

    fn block(self, rows: [&[f32]; BLOCK_ROWS], panel: &[f32]) -> Block {
        match self {
            // SAFETY: `detect` chose this kernel only where the processor has AVX2 and FMA.
            #[cfg(target_arch = "x86_64")]
            Self::Avx2Fma => unsafe { avx::block(rows, panel) },
            Self::Portable => portable_block(rows, panel),
        }
    }
}

/// A weight matrix (outputs × inputs) re-laid for the micro-kernel: panels of
/// [`PANEL_WIDTH`] outputs, each input-major (`panel[input][column]`), the last one padded with
/// zeros. Packed once, a panel streams through the caches in order.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Panels {
    values: Vec<f32>,
    inputs: usize,
    outputs: usize,
}

impl Panels {
    /// Packs row-major `weight` (outputs × inputs).
    pub(crate) fn pack(weight: &[f32], inputs: usize, outputs: usize) -> Self {
        assert_eq!(weight.len(), inputs * outputs, "weight length");
        let count = outputs.div_ceil(PANEL_WIDTH);
        let mut values = vec![0.0; count * inputs * PANEL_WIDTH];
        for (output, row) in weight.chunks_exact(inputs.max(1)).enumerate() {
            let panel = &mut values[output / PANEL_WIDTH * inputs * PANEL_WIDTH..];
            for (input, &value) in row.iter().enumerate() {
                panel[input * PANEL_WIDTH + output % PANEL_WIDTH] = value;
            }
        }
        Self { values, inputs, outputs }
    }

    /// Packs the transpose of row-major `matrix` (inputs × outputs), i.e. weights whose columns
    /// are `matrix`'s rows.
    pub(crate) fn pack_transposed(matrix: &[f32], inputs: usize, outputs: usize) -> Self {
        assert_eq!(matrix.len(), inputs * outputs, "matrix length");
        let count = outputs.div_ceil(PANEL_WIDTH);
        let mut values = vec![0.0; count * inputs * PANEL_WIDTH];
        for (input, row) in matrix.chunks_exact(outputs.max(1)).enumerate() {
            for (output, &value) in row.iter().enumerate() {
                values[(output / PANEL_WIDTH * inputs + input) * PANEL_WIDTH + output % PANEL_WIDTH] = value;
            }
        }
        Self { values, inputs, outputs }
    }

    /// Values per input row.
    pub(crate) fn inputs(&self) -> usize {
        self.inputs
    }

    /// Values per output row.
    pub(crate) fn outputs(&self) -> usize {
        self.outputs
    }
}

/// Writes `y = x · wᵀ (+ bias)` for row-major `x` (n × inputs) and the packed `w`; `y` is
/// n × outputs. Large products are split by tiles of rows over the current rayon pool.
///
/// # Panics
/// When the lengths do not fit the panels (a bug in the caller, not bad input).
pub(crate) fn matmul(kernel: Kernel, x: &[f32], w: &Panels, bias: Option<&[f32]>, y: &mut [f32]) {
    let (inputs, outputs) = (w.inputs, w.outputs);
    assert!(inputs > 0 && outputs > 0, "a matrix product needs inputs and outputs");
    let rows = x.len() / inputs;
    assert_eq!(x.len(), rows * inputs, "input length");
    assert_eq!(y.len(), rows * outputs, "output length");
    assert!(bias.is_none_or(|bias| bias.len() == outputs), "bias length");
    let tiles = y.chunks_mut(TILE_ROWS * outputs).zip(x.chunks(TILE_ROWS * inputs));
    if rows >= 2 * TILE_ROWS && rayon::current_num_threads() > 1 {
        let tiles: Vec<_> = tiles.collect();
        tiles.into_par_iter().for_each(|(y, x)| tile(kernel, x, w, bias, y));
    } else {
        tiles.for_each(|(y, x)| tile(kernel, x, w, bias, y));
    }
}

/// One tile of [`matmul`]: every panel against every row block of `x`.
fn tile(kernel: Kernel, x: &[f32], w: &Panels, bias: Option<&[f32]>, y: &mut [f32]) {
    let (inputs, outputs) = (w.inputs, w.outputs);
    let rows = x.len() / inputs;
    for (index, panel) in w.values.chunks_exact(inputs * PANEL_WIDTH).enumerate() {
        let first_column = index * PANEL_WIDTH;
        let columns = PANEL_WIDTH.min(outputs - first_column);
        for row in (0..rows).step_by(BLOCK_ROWS) {
            // A block past the last row repeats it; its results are not written.
            let block_rows: [&[f32]; BLOCK_ROWS] = std::array::from_fn(|offset| {
                let index = (row + offset).min(rows - 1);
                &x[index * inputs..(index + 1) * inputs]
            });
            let block = kernel.block(block_rows, panel);
            for (offset, products) in block.iter().enumerate().take(rows - row) {
                let out = &mut y[(row + offset) * outputs + first_column..][..columns];
                out.copy_from_slice(&products[..columns]);
                if let Some(bias) = bias {
                    out.iter_mut().zip(&bias[first_column..]).for_each(|(value, bias)| *value += bias);
                }
            }
        }
    }
}

fn portable_block(rows: [&[f32]; BLOCK_ROWS], panel: &[f32]) -> Block {
    let mut block = [[0.0; PANEL_WIDTH]; BLOCK_ROWS];
    for (input, weights) in panel.chunks_exact(PANEL_WIDTH).enumerate() {
        for (sums, row) in block.iter_mut().zip(&rows) {
            let value = row[input];
            sums.iter_mut().zip(weights).for_each(|(sum, weight)| *sum += value * weight);
        }
    }
    block
}

#[cfg(target_arch = "x86_64")]
mod avx {
    use std::arch::x86_64::{
        _MM_HINT_T0, _mm_prefetch, _mm256_broadcast_ss, _mm256_fmadd_ps, _mm256_loadu_ps, _mm256_setzero_ps,
        _mm256_storeu_ps,
    };

    use super::{BLOCK_ROWS, Block, PANEL_WIDTH};

    /// [`super::portable_block`] on 256-bit vectors with fused multiply-add: per input, two
    /// vectors of the panel times each row's value broadcast, twelve sums held in registers
    /// (written out one by one: arrays of vectors made the compiler spill them).
    ///
    /// # Safety
    /// The processor must have AVX2 and FMA; every row must be as long as the panel has inputs.
    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn block(rows: [&[f32]; BLOCK_ROWS], panel: &[f32]) -> Block {
        let inputs = panel.len() / PANEL_WIDTH;
        let [x0, x1, x2, x3, x4, x5] = rows.map(<[f32]>::as_ptr);
        let zero = _mm256_setzero_ps();
        let (mut s0a, mut s0b, mut s1a, mut s1b, mut s2a, mut s2b) = (zero, zero, zero, zero, zero, zero);
        let (mut s3a, mut s3b, mut s4a, mut s4b, mut s5a, mut s5b) = (zero, zero, zero, zero, zero, zero);
        let mut weights = panel.as_ptr();
        let next_panel = inputs * PANEL_WIDTH;
        for input in 0..inputs {
            // The next panel's line at this input, a hint that never faults: a product is
            // bound by streaming its weights once, and this keeps the stream ahead.
            _mm_prefetch::<_MM_HINT_T0>(weights.wrapping_add(next_panel).cast());
            // SAFETY: `input < inputs`, each row's length, and the panel holds `inputs` rows of
            // PANEL_WIDTH values, of which `weights` points at row `input`.
            unsafe {
                let (wa, wb) = (_mm256_loadu_ps(weights), _mm256_loadu_ps(weights.add(8)));
                let v = _mm256_broadcast_ss(&*x0.add(input));
                (s0a, s0b) = (_mm256_fmadd_ps(v, wa, s0a), _mm256_fmadd_ps(v, wb, s0b));
                let v = _mm256_broadcast_ss(&*x1.add(input));
                (s1a, s1b) = (_mm256_fmadd_ps(v, wa, s1a), _mm256_fmadd_ps(v, wb, s1b));
                let v = _mm256_broadcast_ss(&*x2.add(input));
                (s2a, s2b) = (_mm256_fmadd_ps(v, wa, s2a), _mm256_fmadd_ps(v, wb, s2b));
                let v = _mm256_broadcast_ss(&*x3.add(input));
                (s3a, s3b) = (_mm256_fmadd_ps(v, wa, s3a), _mm256_fmadd_ps(v, wb, s3b));
                let v = _mm256_broadcast_ss(&*x4.add(input));
                (s4a, s4b) = (_mm256_fmadd_ps(v, wa, s4a), _mm256_fmadd_ps(v, wb, s4b));
                let v = _mm256_broadcast_ss(&*x5.add(input));
                (s5a, s5b) = (_mm256_fmadd_ps(v, wa, s5a), _mm256_fmadd_ps(v, wb, s5b));
                weights = weights.add(PANEL_WIDTH);
            }
        }
        let mut block = [[0.0; PANEL_WIDTH]; BLOCK_ROWS];
        let sums = [[s0a, s0b], [s1a, s1b], [s2a, s2b], [s3a, s3b], [s4a, s4b], [s5a, s5b]];
        for (out, [a, b]) in block.iter_mut().zip(sums) {
            // SAFETY: each output row holds PANEL_WIDTH = 16 values.
            unsafe {
                _mm256_storeu_ps(out.as_mut_ptr(), a);
                _mm256_storeu_ps(out.as_mut_ptr().add(8), b);
            }
        }
        block
    }
}

/// Normalises each `weight.len()`-wide row of `x` to zero mean and unit variance, then scales
/// and shifts it by `weight` and `bias`.
pub(crate) fn layer_norm(x: &mut [f32], weight: &[f32], bias: &[f32], eps: f32) {
    let width = weight.len();
    for row in x.chunks_exact_mut(width) {
        let mean = row.iter().sum::<f32>() / width as f32;
        let variance = row.iter().map(|v| (v - mean) * (v - mean)).sum::<f32>() / width as f32;
        let scale = 1.0 / (variance + eps).sqrt();
        for ((value, w), b) in row.iter_mut().zip(weight).zip(bias) {
            *value = (*value - mean) * scale * w + b;
        }
    }
}

/// The error function in single precision without branches, so that a loop over it is
/// vectorised: the rational approximation on [-4, 4] that Eigen and XLA use (within 5e-7 of
/// C's `erff`; erf is ±1 in f32 beyond it).
pub(crate) fn erf(x: f32) -> f32 {
    const NUMERATOR: [f32; 7] = [
        -2.726_142_3e-10,
        2.770_681_4e-8,
        -2.101_024e-6,
        -5.692_506_4e-5,
        -7.349_906_3e-4,
        -2.954_600_1e-3,
        -1.609_603_3e-2,
    ];
    const DENOMINATOR: [f32; 5] = [-1.456_607_2e-5, -2.133_740_6e-4, -1.682_827e-3, -7.373_329_3e-3, -1.426_474e-2];
    let x = x.clamp(-4.0, 4.0);
    let square = x * x;
    let numerator = NUMERATOR.iter().fold(0.0, |sum, &c| sum * square + c) * x;
    let denominator = DENOMINATOR.iter().fold(0.0, |sum, &c| sum * square + c);
    numerator / denominator
}

/// Replaces each row of `x` (rows of `width`) by its softmax.
pub(crate) fn softmax_rows(x: &mut [f32], width: usize) {
    for row in x.chunks_exact_mut(width) {
        let max = row.iter().copied().fold(f32::NEG_INFINITY, f32::max);
        let mut sum = 0.0;
        for value in row.iter_mut() {
            *value = (*value - max).exp();
            sum += *value;
        }
        row.iter_mut().for_each(|value| *value /= sum);
    }
}

/// Adds `other` to `x` element by element.
pub(crate) fn add_assign(x: &mut [f32], other: &[f32]) {
    x.iter_mut().zip(other).for_each(|(x, o)| *x += o);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn naive(x: &[f32], w: &[f32], bias: Option<&[f32]>, inputs: usize, outputs: usize) -> Vec<f32> {
        let rows = x.len() / inputs;
        let mut y = vec![0.0; rows * outputs];
        for row in 0..rows {
            for column in 0..outputs {
                let dot: f64 = (0..inputs).map(|k| x[row * inputs + k] as f64 * w[column * inputs + k] as f64).sum();
                y[row * outputs + column] = dot as f32 + bias.map_or(0.0, |b| b[column]);
            }
        }
        y
    }

    fn values(len: usize, seed: u32) -> Vec<f32> {
        (0..len)
            .map(|i| ((i as u32).wrapping_mul(2_654_435_761).wrapping_add(seed) % 2001) as f32 / 1000.0 - 1.0)
            .collect()
    }

    fn kernels() -> Vec<Kernel> {
        let mut kernels = vec![Kernel::Portable];
        if Kernel::detect() != Kernel::Portable {
            kernels.push(Kernel::detect());
        }
        kernels
    }

    #[test]
    fn products_match_a_naive_product_for_every_shape_and_kernel() {
        for kernel in kernels() {
            for (rows, inputs, outputs) in [(1, 1, 1), (1, 8, 4), (3, 7, 5), (11, 384, 1152), (70, 32, 9), (5, 17, 70)]
            {
                let (x, w, bias) = (values(rows * inputs, 1), values(outputs * inputs, 2), values(outputs, 3));
                for bias in [None, Some(bias.as_slice())] {
                    let mut y = vec![f32::NAN; rows * outputs];
                    matmul(kernel, &x, &Panels::pack(&w, inputs, outputs), bias, &mut y);
                    let expected = naive(&x, &w, bias, inputs, outputs);
                    for (got, want) in y.iter().zip(&expected) {
                        assert!(
                            (got - want).abs() <= 1e-4 * (1.0 + want.abs()),
                            "{kernel:?} {rows}x{inputs}x{outputs}: {got} vs {want}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn packing_a_transpose_equals_packing_the_transposed_matrix() {
        let (inputs, outputs) = (5, 19);
        let matrix = values(inputs * outputs, 7);
        let transposed: Vec<f32> =
            (0..outputs).flat_map(|o| (0..inputs).map(move |i| (o, i))).map(|(o, i)| matrix[i * outputs + o]).collect();
        assert_eq!(Panels::pack_transposed(&matrix, inputs, outputs), Panels::pack(&transposed, inputs, outputs));
    }

    #[test]
    fn a_large_product_split_over_threads_matches_one_thread() {
        let (rows, inputs, outputs) = (200, 40, 13);
        let (x, w) = (values(rows * inputs, 4), values(outputs * inputs, 5));
        let mut one = vec![0.0; rows * outputs];
        let mut two = vec![0.0; rows * outputs];
        let w = Panels::pack(&w, inputs, outputs);
        rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(|| matmul(Kernel::detect(), &x, &w, None, &mut one));
        rayon::ThreadPoolBuilder::new()
            .num_threads(2)
            .build()
            .unwrap()
            .install(|| matmul(Kernel::detect(), &x, &w, None, &mut two));
        assert_eq!(one, two);
    }

    #[test]
    fn layer_norm_gives_zero_mean_and_unit_variance_before_the_affine_part() {
        let mut x = values(3 * 16, 6);
        layer_norm(&mut x, &[1.0; 16], &[0.0; 16], 1e-12);
        for row in x.chunks(16) {
            let mean = row.iter().sum::<f32>() / 16.0;
            let variance = row.iter().map(|v| (v - mean).powi(2)).sum::<f32>() / 16.0;
            assert!(mean.abs() < 1e-5 && (variance - 1.0).abs() < 1e-4, "{mean} {variance}");
        }
    }

    #[test]
    fn erf_matches_the_standard_library_of_c_within_5e_7() {
        let mut largest = 0.0f32;
        for step in -60_000..=60_000 {
            let x = step as f32 * 1e-4;
            let (got, want) = (erf(x), libm::erff(x));
            largest = largest.max((got - want).abs());
        }
        assert!(largest <= 5e-7, "largest difference {largest}");
    }

    #[test]
    fn softmax_rows_sum_to_one_and_keep_the_order() {
        let mut x = vec![1.0, 2.0, 3.0, -1e30, 0.0, 1e-3];
        softmax_rows(&mut x, 3);
        for row in x.chunks(3) {
            assert!((row.iter().sum::<f32>() - 1.0).abs() < 1e-6);
            assert!(row[0] <= row[1] && row[1] <= row[2]);
        }
    }
}
