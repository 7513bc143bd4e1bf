//! The spread of a statistic across a group: mean, standard deviation, median and the 95 %
//! confidence interval of the mean (Student's t).

use serde::Serialize;

/// How a sample of values spreads.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Spread {
    /// How many values.
    pub n: usize,
    /// Their mean.
    pub mean: f64,
    /// Sample standard deviation (n − 1 in the denominator); 0 for a single value.
    pub sd: f64,
    /// The middle value (the mean of the two middle ones for an even count).
    pub median: f64,
    /// Lower end of the 95 % confidence interval of the mean (`mean` for a single value).
    pub ci95_low: f64,
    /// Upper end of the 95 % confidence interval of the mean (`mean` for a single value).
    pub ci95_high: f64,
}

impl Spread {
    /// The spread of `values`; `None` when there are none.
    pub fn of(values: &[f64]) -> Option<Spread> {
        let n = values.len();
        if n == 0 {
            return None;
        }
        let mean = values.iter().sum::<f64>() / n as f64;
        let sd = if n > 1 {
            (values.iter().map(|value| (value - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        } else {
            0.0
        };
        let median = crate::stats::median(values)?;
        let half_width = if n > 1 { t_975(n - 1) * sd / (n as f64).sqrt() } else { 0.0 };
        Some(Spread { n, mean, sd, median, ci95_low: mean - half_width, ci95_high: mean + half_width })
    }
}

/// Two-sided 95 % quantiles of Student's t for 1..=30 degrees of freedom.
const T_975: [f64; 30] = [
    12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120,
    2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042,
];

/// The 97.5 % quantile of Student's t with `df` degrees of freedom: the table up to 30, then the
/// Cornish-Fisher expansion around the normal quantile (off by less than 0.001 beyond 30).
fn t_975(df: usize) -> f64 {
    if let Some(quantile) = T_975.get(df.wrapping_sub(1)) {
        return *quantile;
    }
    let z: f64 = 1.959_964;
    let df = df as f64;
    z + (z.powi(3) + z) / (4.0 * df) + (5.0 * z.powi(5) + 16.0 * z.powi(3) + 3.0 * z) / (96.0 * df * df)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_spread_of_a_sample_matches_hand_computed_values() {
        let spread = Spread::of(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]).unwrap();
        assert_eq!(spread.n, 8);
        assert_eq!(spread.mean, 5.0);
        assert!((spread.sd - (32.0f64 / 7.0).sqrt()).abs() < 1e-12);
        assert_eq!(spread.median, 4.5);
        let half = 2.365 * spread.sd / 8f64.sqrt();
        assert!((spread.ci95_low - (5.0 - half)).abs() < 1e-12);
        assert!((spread.ci95_high - (5.0 + half)).abs() < 1e-12);
    }

    #[test]
    fn one_value_has_no_spread_and_none_has_no_statistics() {
        let spread = Spread::of(&[3.0]).unwrap();
        assert_eq!((spread.sd, spread.median, spread.ci95_low, spread.ci95_high), (0.0, 3.0, 3.0, 3.0));
        assert_eq!(Spread::of(&[]), None);
    }

    #[test]
    fn the_t_quantile_joins_the_table_and_tends_to_the_normal() {
        assert!((t_975(31) - 2.040).abs() < 1e-3);
        assert!((t_975(120) - 1.980).abs() < 1e-3);
        assert!(t_975(100_000) > 1.9599 && t_975(100_000) < 1.9601);
    }
}
