//! Summary statistics of a sample: count, mean, standard deviation, quantiles.

use serde::Serialize;

/// Statistics of a sample of values (in the unit the caller says). Every statistic is `None`
/// for an empty sample; quantiles use linear interpolation between order statistics
/// (Hyndman–Fan type 7, the default of NumPy and R).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Distribution {
    pub count: usize,
    pub mean: Option<f64>,
    /// Population standard deviation (divides by n).
    pub std: Option<f64>,
    pub min: Option<f64>,
    pub p10: Option<f64>,
    pub p50: Option<f64>,
    pub p90: Option<f64>,
    pub max: Option<f64>,
}

impl Distribution {
    /// The statistics of `values` (non-finite values are dropped).
    pub fn of(values: &[f64]) -> Self {
        let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        if v.is_empty() {
            return Self::default();
        }
        v.sort_by(f64::total_cmp);
        let n = v.len() as f64;
        // Two-pass mean and variance, sums in sorted order (deterministic).
        let mean = v.iter().sum::<f64>() / n;
        let var = v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n;
        Self {
            count: v.len(),
            mean: Some(mean),
            std: Some(var.sqrt()),
            min: Some(v[0]),
            p10: Some(quantile_sorted(&v, 0.1)),
            p50: Some(quantile_sorted(&v, 0.5)),
            p90: Some(quantile_sorted(&v, 0.9)),
            max: Some(v[v.len() - 1]),
        }
    }

    /// The same statistics with every value multiplied by `k` (> 0), e.g. a change of unit.
    pub fn scaled(&self, k: f64) -> Self {
        let s = |x: Option<f64>| x.map(|x| x * k);
        Self {
            count: self.count,
            mean: s(self.mean),
            std: s(self.std),
            min: s(self.min),
            p10: s(self.p10),
            p50: s(self.p50),
            p90: s(self.p90),
            max: s(self.max),
        }
    }
}

/// Quantile `q` ∈ [0, 1] of sorted, non-empty `v` (type 7).
pub fn quantile_sorted(v: &[f64], q: f64) -> f64 {
    let h = (v.len() - 1) as f64 * q.clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(v.len() - 1);
    v[lo] + (h - lo as f64) * (v[hi] - v[lo])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_of_one_to_eleven() {
        // 1..=11: p10 = 2, p50 = 6, p90 = 10 exactly (h = 1, 5, 9); mean 6, std sqrt(10).
        let v: Vec<f64> = (1..=11).map(f64::from).collect();
        let d = Distribution::of(&v);
        assert_eq!(d.count, 11);
        assert_eq!((d.p10, d.p50, d.p90), (Some(2.0), Some(6.0), Some(10.0)));
        assert_eq!(d.mean, Some(6.0));
        assert!((d.std.unwrap() - 10f64.sqrt()).abs() < 1e-12);
        assert_eq!((d.min, d.max), (Some(1.0), Some(11.0)));
    }

    #[test]
    fn interpolates_between_order_statistics() {
        // [0, 10]: p10 = 1, p90 = 9.
        let d = Distribution::of(&[10.0, 0.0]);
        assert!((d.p10.unwrap() - 1.0).abs() < 1e-12 && (d.p90.unwrap() - 9.0).abs() < 1e-12);
    }

    #[test]
    fn empty_and_non_finite() {
        let d = Distribution::of(&[f64::NAN]);
        assert_eq!(d, Distribution::default());
        assert_eq!(d.mean, None);
    }
}
