//! Standard error of the mean of a correlated time series by block
//! averaging (Flyvbjerg & Petersen, J. Chem. Phys. 91, 461 (1989)), with the
//! automatic choice of block length of Lee, Needs & Towler, Phys. Rev. B 84,
//! 245117 (2011).

use serde::Serialize;

/// Mean of a series with a standard error that accounts for correlation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct BlockEstimate {
    /// Mean of all samples.
    pub mean: f64,
    /// Standard error of the mean at the chosen block length.
    pub std_error: f64,
    /// Standard error as if the samples were independent.
    pub naive_error: f64,
    /// Chosen block length (samples per block).
    pub block_len: usize,
    /// Number of blocks at that length.
    pub blocks: usize,
    /// Whether the block-length criterion was met; if not, `std_error` is
    /// the largest estimate over lengths with at least 8 blocks, and the
    /// series is too short for its correlation time.
    pub converged: bool,
}

/// Block-averaging estimate for `x`, or `None` with fewer than 2 samples.
///
/// At blocking level k (blocks of `B = 2^k` samples) the standard error is
/// `SE_k = sqrt(var_k / n_k)`; it grows with k until the blocks are longer
/// than the correlation time, then stays flat. The chosen level is the
/// smallest k with `B³ > 2 N (SE_k / SE_0)⁴`, the criterion of Lee et al.
pub fn block_average(x: &[f64]) -> Option<BlockEstimate> {
    let n0 = x.len();
    if n0 < 2 {
        return None;
    }
    let mean = x.iter().sum::<f64>() / n0 as f64;
    let mut level: Vec<f64> = x.to_vec();
    let mut errors: Vec<(usize, usize, f64)> = Vec::new(); // (block_len, blocks, se)
    let mut block_len = 1usize;
    while level.len() >= 2 {
        let n = level.len();
        let m = level.iter().sum::<f64>() / n as f64;
        let var = level.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (n - 1) as f64;
        errors.push((block_len, n, (var / n as f64).sqrt()));
        level = level.chunks_exact(2).map(|p| 0.5 * (p[0] + p[1])).collect();
        block_len *= 2;
    }
    let se0 = errors[0].2;
    let naive_error = se0;
    let chosen = errors.iter().find(|&&(b, blocks, se)| {
        let ratio = if se0 > 0.0 { se / se0 } else { 1.0 };
        blocks >= 4 && (b as f64).powi(3) > 2.0 * n0 as f64 * ratio.powi(4)
    });
    let (block_len, blocks, std_error, converged) = match chosen {
        Some(&(b, nb, se)) => (b, nb, se, true),
        None => {
            let &(b, nb, se) = errors
                .iter()
                .filter(|e| e.1 >= 8)
                .max_by(|a, b| a.2.total_cmp(&b.2))
                .unwrap_or(&errors[0]);
            (b, nb, se, false)
        }
    };
    Some(BlockEstimate {
        mean,
        std_error,
        naive_error,
        block_len,
        blocks,
        converged,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Distribution, StandardNormal};

    #[test]
    fn ar1_error_matches_its_exact_value() {
        // x_t = phi x_{t-1} + sqrt(1 - phi^2) e_t has unit variance and
        // var(mean) -> (1/N) (1 + phi)/(1 - phi).
        let phi: f64 = 0.9;
        let n = 1 << 17;
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(11);
        let mut errs = Vec::new();
        for _ in 0..8 {
            let mut x = Vec::with_capacity(n);
            let mut v: f64 = StandardNormal.sample(&mut rng);
            for _ in 0..n {
                let e: f64 = StandardNormal.sample(&mut rng);
                v = phi * v + (1.0 - phi * phi).sqrt() * e;
                x.push(v);
            }
            let est = block_average(&x).unwrap();
            assert!(est.converged);
            errs.push(est.std_error);
        }
        let exact = ((1.0 + phi) / (1.0 - phi) / n as f64).sqrt();
        let mean_err = errs.iter().sum::<f64>() / errs.len() as f64;
        assert!(
            (mean_err / exact - 1.0).abs() < 0.1,
            "{mean_err} vs {exact}"
        );
    }

    #[test]
    fn independent_samples_keep_the_naive_error() {
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(5);
        let x: Vec<f64> = (0..4096).map(|_| StandardNormal.sample(&mut rng)).collect();
        let est = block_average(&x).unwrap();
        assert!((est.std_error / est.naive_error - 1.0).abs() < 0.25);
        assert!((est.naive_error - 1.0 / 64.0).abs() < 0.002);
    }

    #[test]
    fn too_short_is_none() {
        assert!(block_average(&[1.0]).is_none());
        let e = block_average(&[1.0, 1.0, 1.0]).unwrap();
        assert_eq!(e.std_error, 0.0);
    }
}
