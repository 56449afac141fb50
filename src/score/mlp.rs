//! The Q network: features → hidden layers (ReLU) → one value.
//!
//! burn defines, trains ([`super::dqn`]) and stores the model (a burnpack file written by
//! `Module::save_file`). The live loop does not run burn's forward pass: for a few thousand
//! rows burn's per-call tensor set-up dominates (≈2.4 ms for 6144 rows measured with the ndarray
//! backend), so [`FastMlp`] holds the same weights as plain `f32` arrays and runs the batch
//! through loops the compiler vectorizes (AVX2 when the CPU has it, detected at run time). A test holds it equal to burn's forward pass within 1e-5.

use super::{FeatureVec, N, Scorer};
use burn::module::{Module, Param, ParamId};
use burn::nn::Linear;
use burn::tensor::{Device, Tensor, TensorData, activation::relu};
use rand::Rng;
use std::path::{Path, PathBuf};

/// The burn model: `layers[i]` maps layer i's width to layer i+1's; the last one outputs 1.
#[derive(Module, Debug)]
pub struct QNet {
    pub layers: Vec<Linear>,
}

impl QNet {
    /// A fresh network with `hidden` widths, initialized from `rng` (uniform ±1/√fan_in, as
    /// burn's default) so that training is reproducible from a seed.
    pub fn init(hidden: &[usize], rng: &mut impl Rng, device: &Device) -> Self {
        let widths = widths(hidden);
        let layers = widths
            .windows(2)
            .enumerate()
            .map(|(i, w)| {
                let (d_in, d_out) = (w[0], w[1]);
                let k = (1.0 / d_in as f32).sqrt();
                let weight: Vec<f32> = (0..d_in * d_out).map(|_| rng.random_range(-k..k)).collect();
                let bias: Vec<f32> = (0..d_out).map(|_| rng.random_range(-k..k)).collect();
                linear_from(i, &weight, &bias, d_in, d_out, device)
            })
            .collect();
        Self { layers }
    }

    /// A network holding exactly these weights (the inverse of [`QNet::export`]).
    pub fn from_fast(fast: &FastMlp, device: &Device) -> Self {
        let layers = fast
            .layers
            .iter()
            .enumerate()
            .map(|(i, l)| linear_from(i, &l.weight, &l.bias, l.d_in, l.d_out, device))
            .collect();
        Self { layers }
    }

    /// `[rows, N]` → `[rows, 1]`.
    pub fn forward(&self, x: Tensor<2>) -> Tensor<2> {
        let last = self.layers.len().saturating_sub(1);
        self.layers.iter().enumerate().fold(x, |x, (i, l)| {
            let y = l.forward(x);
            if i < last { relu(y) } else { y }
        })
    }

    /// Values of a batch, through burn (the reference for [`FastMlp`]).
    pub fn values(&self, rows: &[FeatureVec], device: &Device) -> Vec<f32> {
        if rows.is_empty() {
            return Vec::new();
        }
        let flat: Vec<f32> = rows.iter().flatten().copied().collect();
        let x = Tensor::<2>::from_data(TensorData::new(flat, [rows.len(), N]), device);
        self.forward(x)
            .into_data()
            .try_into_vec::<f32>()
            .expect("the network's output is f32")
    }

    /// The weights as plain arrays for the fast forward pass.
    pub fn export(&self) -> FastMlp {
        let layers = self
            .layers
            .iter()
            .map(|l| {
                let w = l.weight.val();
                let [d_in, d_out] = w.dims();
                let weight = w.into_data().try_into_vec::<f32>().expect("f32 weights");
                let bias = match &l.bias {
                    Some(b) => b.val().into_data().try_into_vec::<f32>().expect("f32 bias"),
                    None => vec![0.0; d_out],
                };
                DenseLayer {
                    weight,
                    bias,
                    d_in,
                    d_out,
                }
            })
            .collect();
        FastMlp { layers }
    }
}

/// Input width, the hidden widths, and the single output.
pub fn widths(hidden: &[usize]) -> Vec<usize> {
    let mut w = vec![N];
    w.extend_from_slice(hidden);
    w.push(1);
    w
}

/// Layer `index` with these weights. Parameter ids are fixed by position (not random), so a
/// model file's bytes depend only on the weights: the same seed gives the same file.
fn linear_from(
    index: usize,
    weight: &[f32],
    bias: &[f32],
    d_in: usize,
    d_out: usize,
    device: &Device,
) -> Linear {
    let mut w = Param::from_data(TensorData::new(weight.to_vec(), [d_in, d_out]), device);
    w.id = ParamId::from(2 * index as u64 + 1);
    let mut b = Param::from_data(TensorData::new(bias.to_vec(), [d_out]), device);
    b.id = ParamId::from(2 * index as u64 + 2);
    Linear {
        weight: w,
        bias: Some(b),
    }
}

/// One dense layer, `weight` row-major `[d_in, d_out]` as burn stores it.
#[derive(Clone, Debug, PartialEq)]
pub struct DenseLayer {
    pub weight: Vec<f32>,
    pub bias: Vec<f32>,
    pub d_in: usize,
    pub d_out: usize,
}

/// Rows per block of the fast forward pass (a multiple of its 32 lanes).
const BLOCK: usize = 64;

/// The network's weights as plain arrays and a batched forward pass over them.
#[derive(Clone, Debug, PartialEq)]
pub struct FastMlp {
    pub layers: Vec<DenseLayer>,
}

impl FastMlp {
    /// The widest layer (scratch size).
    fn max_width(&self) -> usize {
        self.layers
            .iter()
            .map(|l| l.d_out.max(l.d_in))
            .max()
            .unwrap_or(N)
    }

    /// Q values of a batch; the same numbers as [`QNet::values`] to float rounding.
    pub fn forward(&self, rows: &[FeatureVec]) -> Vec<f32> {
        let mut out = vec![0.0; rows.len()];
        self.forward_into(rows, &mut out);
        out
    }

    /// Writes one value per row into `out` (`out.len() == rows.len()`).
    pub fn forward_into(&self, rows: &[FeatureVec], out: &mut [f32]) {
        assert_eq!(rows.len(), out.len(), "one output per row");
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
            {
                // SAFETY: the CPU has AVX2 and FMA (checked just above).
                unsafe { self.forward_avx2(rows, out) };
                return;
            }
        }
        self.forward_generic(rows, out);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma")]
    fn forward_avx2(&self, rows: &[FeatureVec], out: &mut [f32]) {
        self.forward_generic(rows, out);
    }

    /// Blocks of [`BLOCK`] rows with the activations stored unit-major (`[unit][row]`), so each
    /// output unit is `LANES` independent accumulators over contiguous rows, updated with one
    /// broadcast weight per input unit: the accumulators stay in vector registers and the
    /// loop is bound by the multiply-adds, not by loads (≈4× faster than row by row).
    #[inline(always)]
    fn forward_generic(&self, rows: &[FeatureVec], out: &mut [f32]) {
        const LANES: usize = 32;
        let width = self.max_width();
        let mut a = vec![0.0f32; width * BLOCK];
        let mut b = vec![0.0f32; width * BLOCK];
        let last = self.layers.len().saturating_sub(1);
        for (chunk, out_chunk) in rows.chunks(BLOCK).zip(out.chunks_mut(BLOCK)) {
            for (r, row) in chunk.iter().enumerate() {
                for (i, &x) in row.iter().enumerate() {
                    a[i * BLOCK + r] = x;
                }
            }
            for (li, l) in self.layers.iter().enumerate() {
                for o in 0..l.d_out {
                    let bias = l.bias[o];
                    for r0 in (0..BLOCK).step_by(LANES) {
                        let mut acc = [bias; LANES];
                        for i in 0..l.d_in {
                            let w = l.weight[i * l.d_out + o];
                            let x = &a[i * BLOCK + r0..i * BLOCK + r0 + LANES];
                            for (h, &xv) in acc.iter_mut().zip(x) {
                                *h += xv * w;
                            }
                        }
                        if li < last {
                            for h in acc.iter_mut() {
                                *h = h.max(0.0);
                            }
                        }
                        b[o * BLOCK + r0..o * BLOCK + r0 + LANES].copy_from_slice(&acc);
                    }
                }
                std::mem::swap(&mut a, &mut b);
            }
            out_chunk.copy_from_slice(&a[..out_chunk.len()]);
        }
    }

    /// The hidden widths (for messages).
    pub fn hidden(&self) -> Vec<usize> {
        self.layers.iter().skip(1).map(|l| l.d_in).collect()
    }
}

/// Why a model file could not be used.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    #[error(
        "MLP model file {path} not found; train one with `tikitaka train offline|selfplay --out {path}` or set score.kind = \"linear\""
    )]
    Missing { path: PathBuf },
    #[error(
        "MLP model file {path} does not match score.hidden = {hidden:?} with {n} features: {message}"
    )]
    Mismatch {
        path: PathBuf,
        hidden: Vec<usize>,
        n: usize,
        message: String,
    },
    #[error("cannot read MLP model file {path}: {message}")]
    Read { path: PathBuf, message: String },
    #[error("cannot write MLP model file {path}: {message}")]
    Write { path: PathBuf, message: String },
}

/// The CPU device burn runs on here.
pub fn cpu() -> Device {
    Device::flex()
}

/// Writes the network to `path` (burnpack), creating the parent folder.
pub fn save(net: &QNet, path: &Path) -> Result<(), ModelError> {
    let err = |message: String| ModelError::Write {
        path: path.to_path_buf(),
        message,
    };
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| err(e.to_string()))?;
    }
    // Save a plain (non-autodiff) copy: the file holds parameters only.
    let plain = QNet::from_fast(&net.export(), &cpu());
    plain.save_file(path).map_err(|e| err(e.to_string()))
}

/// Reads a network with `hidden` widths from `path`.
pub fn load(path: &Path, hidden: &[usize]) -> Result<QNet, ModelError> {
    if !path.is_file() {
        return Err(ModelError::Missing {
            path: path.to_path_buf(),
        });
    }
    let device = cpu();
    let blank = QNet::init(
        hidden,
        &mut rand_chacha::ChaCha8Rng::from_seed_u64(0),
        &device,
    );
    let record = burn::store::ModuleRecord::load(path).map_err(|e| ModelError::Read {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let mismatch = |message: String| ModelError::Mismatch {
        path: path.to_path_buf(),
        hidden: hidden.to_vec(),
        n: N,
        message,
    };
    let net = blank
        .try_load_record(record)
        .map_err(|e| mismatch(e.to_string()))?;
    Ok(net)
}

/// Seeding helper (rand 0.9's `SeedableRng::seed_from_u64` under a name that reads well here).
trait FromSeed {
    fn from_seed_u64(seed: u64) -> Self;
}

impl FromSeed for rand_chacha::ChaCha8Rng {
    fn from_seed_u64(seed: u64) -> Self {
        <Self as rand::SeedableRng>::seed_from_u64(seed)
    }
}

/// The scorer the live loop uses: a model file's weights through [`FastMlp`].
#[derive(Clone, Debug)]
pub struct MlpScorer {
    pub net: FastMlp,
}

impl MlpScorer {
    pub fn new(net: FastMlp) -> Self {
        Self { net }
    }

    /// Loads `path` (see [`load`]) and exports its weights.
    pub fn load(path: &Path, hidden: &[usize]) -> Result<Self, ModelError> {
        Ok(Self::new(load(path, hidden)?.export()))
    }
}

impl Scorer for MlpScorer {
    fn score_batch(&mut self, features: &[FeatureVec]) -> Vec<f32> {
        self.net.forward(features)
    }

    fn name(&self) -> &'static str {
        "mlp"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn random_rows(n: usize, seed: u64) -> Vec<FeatureVec> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..n)
            .map(|_| std::array::from_fn(|_| rng.random_range(0.0..1.0)))
            .collect()
    }

    #[test]
    fn fast_forward_equals_burn_forward() {
        let device = cpu();
        for (seed, hidden) in [(1, vec![32, 16]), (2, vec![64, 64]), (3, vec![7])] {
            let net = QNet::init(&hidden, &mut ChaCha8Rng::seed_from_u64(seed), &device);
            let rows = random_rows(777, seed);
            let want = net.values(&rows, &device);
            let got = net.export().forward(&rows);
            assert_eq!(want.len(), got.len());
            for (w, g) in want.iter().zip(&got) {
                assert!(
                    (w - g).abs() <= 1e-5 * w.abs().max(1.0),
                    "{w} vs {g} ({hidden:?})"
                );
            }
            // Generic path too (the one non-AVX machines run).
            let mut generic = vec![0.0; rows.len()];
            net.export().forward_generic(&rows, &mut generic);
            for (w, g) in want.iter().zip(&generic) {
                assert!((w - g).abs() <= 1e-5 * w.abs().max(1.0));
            }
        }
        assert!(
            QNet::init(&[4], &mut ChaCha8Rng::seed_from_u64(0), &device)
                .export()
                .forward(&[])
                .is_empty()
        );
    }

    #[test]
    fn save_and_load_round_trip_exactly() {
        let dir = std::env::temp_dir().join(format!("tikitaka-score-{}", std::process::id()));
        let path = dir.join("m.bpk");
        let net = QNet::init(&[16, 8], &mut ChaCha8Rng::seed_from_u64(9), &cpu());
        save(&net, &path).unwrap();
        // Same weights, same bytes (parameter ids are positional, not random).
        let twin = dir.join("twin.bpk");
        save(
            &QNet::init(&[16, 8], &mut ChaCha8Rng::seed_from_u64(9), &cpu()),
            &twin,
        )
        .unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), std::fs::read(&twin).unwrap());
        let loaded = load(&path, &[16, 8]).unwrap();
        assert_eq!(loaded.export(), net.export());
        let mut s = MlpScorer::load(&path, &[16, 8]).unwrap();
        let rows = random_rows(5, 4);
        assert_eq!(s.score_batch(&rows), net.export().forward(&rows));
        // Another architecture: a clear error naming the file and the widths.
        let e = load(&path, &[32, 8]).unwrap_err().to_string();
        assert!(
            e.contains("does not match score.hidden = [32, 8]") && e.contains("m.bpk"),
            "{e}"
        );
        // Not a model file.
        let junk = dir.join("junk.bpk");
        std::fs::write(&junk, b"not a burnpack").unwrap();
        let e = load(&junk, &[16, 8]).unwrap_err().to_string();
        assert!(e.contains("junk.bpk"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn missing_model_file_says_how_to_get_one() {
        let e = MlpScorer::load(Path::new("/nonexistent/q.bpk"), &[8])
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("/nonexistent/q.bpk not found") && e.contains("score.kind"),
            "{e}"
        );
    }
}
