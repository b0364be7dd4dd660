//! Order statistics of a sample: the quantiles the design report and the analysis summarise with.

/// The `q`-quantile (0 ≤ q ≤ 1) with linear interpolation between order statistics (numpy's
/// default). NaN for no values.
pub fn quantile(values: &[f64], q: f64) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let pos = q * (v.len() - 1) as f64;
    let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
    v[lo] + (v[hi] - v[lo]) * (pos - lo as f64)
}

/// The median.
pub fn median(values: &[f64]) -> f64 {
    quantile(values, 0.5)
}

/// A Tukey box: the quartiles, the median, and whiskers out to the furthest values within 1.5
/// interquartile ranges of the box (the rest are outliers, drawn as points beyond them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TukeyBox {
    /// The smallest value at or above `q1 − 1.5 IQR`.
    pub low: f64,
    /// The first quartile.
    pub q1: f64,
    /// The median.
    pub median: f64,
    /// The third quartile.
    pub q3: f64,
    /// The largest value at or below `q3 + 1.5 IQR`.
    pub high: f64,
}

/// The Tukey box of `values` (quartiles as [`quantile`]), or `None` for no values. The whiskers
/// end at data, as R's `boxplot` and matplotlib draw them, never at the fences themselves.
pub fn tukey_box(values: &[f64]) -> Option<TukeyBox> {
    if values.is_empty() {
        return None;
    }
    let (q1, q3) = (quantile(values, 0.25), quantile(values, 0.75));
    let reach = 1.5 * (q3 - q1);
    let within = || {
        values
            .iter()
            .copied()
            .filter(|v| *v >= q1 - reach && *v <= q3 + reach)
    };
    Some(TukeyBox {
        low: within().fold(q1, f64::min),
        q1,
        median: median(values),
        q3,
        high: within().fold(q3, f64::max),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quantiles_interpolate_like_numpy() {
        let v = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(median(&v), 2.5);
        assert_eq!(quantile(&v, 0.25), 1.75);
        assert!(median(&[]).is_nan());
    }

    #[test]
    fn a_tukey_boxs_whiskers_end_at_the_furthest_values_within_the_fences() {
        // q1 = 2, q3 = 4, IQR 2: fences at −1 and 7, so 100 is an outlier and the upper
        // whisker ends at 4, the largest value within, not at the fence 7.
        let b = tukey_box(&[3.0, 1.0, 100.0, 2.0, 4.0]).unwrap();
        assert_eq!(
            (b.low, b.q1, b.median, b.q3, b.high),
            (1.0, 2.0, 3.0, 4.0, 4.0)
        );
        // plotters' own example: quartiles 20.25 and 39.75, fences −9 and 69 (its whiskers);
        // the data reach only 7 and 41.
        let b = tukey_box(&[7.0, 15.0, 36.0, 39.0, 40.0, 41.0]).unwrap();
        assert_eq!(
            (b.low, b.q1, b.median, b.q3, b.high),
            (7.0, 20.25, 37.5, 39.75, 41.0)
        );
        assert_eq!(tukey_box(&[]), None);
    }
}
