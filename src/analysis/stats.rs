//! Rank tests as `scipy.stats.wilcoxon` and `scipy.stats.mannwhitneyu` compute them with their
//! default arguments (scipy 1.17; two-sided), and the order statistics of the results table.
//!
//! Wilcoxon signed-rank, `d = x − y`, zeros dropped (`zero_method="wilcox"`), no continuity
//! correction: with more than 50 differences, the normal approximation; otherwise the exact
//! null distribution when there are neither ties nor zeros; otherwise, with at most 13
//! differences, the permutation distribution over every sign assignment (what scipy's
//! `PermutationMethod` enumerates); otherwise the normal approximation with the tie correction.
//! Mann–Whitney U with continuity correction: the exact distribution when either sample has at
//! most 8 values and there are no ties; otherwise the normal approximation with the tie
//! correction. The normal distribution function comes from statrs.

pub use crate::math::quantile::{median, quantile};

/// How a p-value was computed, written `exact`, `permutation` or `normal`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// The exact null distribution.
    Exact,
    /// Every sign assignment enumerated (ties or zeros, small n).
    Permutation,
    /// The normal approximation.
    Normal,
}

impl Method {
    /// As written in tables and files.
    pub fn name(self) -> &'static str {
        match self {
            Method::Exact => "exact",
            Method::Permutation => "permutation",
            Method::Normal => "normal",
        }
    }
}

/// A test's result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TestResult {
    /// scipy's statistic: the smaller signed-rank sum, or U of the first sample.
    pub statistic: f64,
    /// Two-sided p (NaN where scipy gives NaN).
    pub p: f64,
    /// How p was computed.
    pub method: Method,
}

/// Average ranks (1-based) of `v`, and the sizes of its groups of ties.
pub fn rank_average(v: &[f64]) -> (Vec<f64>, Vec<usize>) {
    let mut order: Vec<usize> = (0..v.len()).collect();
    order.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut ranks = vec![0.0; v.len()];
    let mut ties = Vec::new();
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        while j + 1 < order.len() && v[order[j + 1]] == v[order[i]] {
            j += 1;
        }
        let average = (i + j) as f64 / 2.0 + 1.0;
        for &k in &order[i..=j] {
            ranks[k] = average;
        }
        ties.push(j - i + 1);
        i = j + 1;
    }
    (ranks, ties)
}

/// The standard normal's upper tail, P(Z > z) = erfc(z/√2)/2: never 1 − cdf, which loses every
/// digit below 1e-16 (a p of 1e-26 would read 0). `erfc` is libm's (musl's, within an ulp or
/// so down to its underflow near z = 38.5): statrs's erred by 1e-10 relative even at z = 1.
fn normal_sf(z: f64) -> f64 {
    0.5 * libm::erfc(z / std::f64::consts::SQRT_2)
}

fn tie_term(ties: &[usize]) -> f64 {
    ties.iter().map(|&t| (t as f64).powi(3) - t as f64).sum()
}

/// The Wilcoxon signed-rank test of paired samples; `None` when they differ in length or are
/// empty.
pub fn wilcoxon(x: &[f64], y: &[f64]) -> Option<TestResult> {
    if x.len() != y.len() || x.is_empty() {
        return None;
    }
    let d: Vec<f64> = x.iter().zip(y).map(|(a, b)| a - b).collect();
    let n = d.len();
    let zeros = d.iter().filter(|&&v| v == 0.0).count();
    let nonzero: Vec<f64> = d.iter().copied().filter(|&v| v != 0.0).collect();
    let (ranks, ties) = rank_average(&nonzero.iter().map(|v| v.abs()).collect::<Vec<_>>());
    let r_plus: f64 = nonzero
        .iter()
        .zip(&ranks)
        .filter(|(v, _)| **v > 0.0)
        .map(|(_, r)| r)
        .sum();
    let r_minus: f64 = nonzero
        .iter()
        .zip(&ranks)
        .filter(|(v, _)| **v < 0.0)
        .map(|(_, r)| r)
        .sum();
    let has_ties = ties.iter().any(|&t| t > 1);
    let method = if n > 50 {
        Method::Normal
    } else if !has_ties && zeros == 0 {
        Method::Exact
    } else if n <= 13 {
        Method::Permutation
    } else {
        Method::Normal
    };
    let m = nonzero.len();
    let p = match method {
        Method::Exact => {
            let counts = signed_rank_counts(m);
            let total = 2f64.powi(m as i32);
            let cdf = |k: f64| {
                counts
                    .iter()
                    .take((k.max(-1.0) + 1.0) as usize)
                    .sum::<f64>()
                    / total
            };
            let sf = |k: f64| counts.iter().skip(k.max(0.0) as usize).sum::<f64>() / total;
            (2.0 * sf(r_plus.floor()).min(cdf(r_plus.ceil()))).min(1.0)
        }
        Method::Permutation => {
            let gamma = (f64::EPSILON * 100.0 * r_plus).abs();
            let (mut less, mut greater) = (0u64, 0u64);
            for signs in 0u64..(1 << m) {
                let t: f64 = (0..m)
                    .filter(|&i| signs >> i & 1 == 1)
                    .map(|i| ranks[i])
                    .sum();
                less += u64::from(t <= r_plus + gamma);
                greater += u64::from(t >= r_plus - gamma);
            }
            let total = (1u64 << m) as f64;
            (2.0 * (less.min(greater) as f64 / total)).min(1.0)
        }
        Method::Normal => {
            let c = m as f64;
            let mean = c * (c + 1.0) / 4.0;
            let se = ((c * (c + 1.0) * (2.0 * c + 1.0) - tie_term(&ties) / 2.0) / 24.0).sqrt();
            let z = (r_plus - mean) / se;
            (2.0 * normal_sf(z.abs())).min(1.0)
        }
    };
    Some(TestResult {
        statistic: r_plus.min(r_minus),
        p,
        method,
    })
}

/// How many subsets of {1..m} sum to each w (the null distribution of W+, times 2^m).
fn signed_rank_counts(m: usize) -> Vec<f64> {
    let max = m * (m + 1) / 2;
    let mut c = vec![0.0; max + 1];
    c[0] = 1.0;
    for k in 1..=m {
        for w in (k..=max).rev() {
            c[w] += c[w - k];
        }
    }
    c
}

/// The Mann–Whitney U test of two independent samples; `None` when either is empty.
pub fn mann_whitney_u(x: &[f64], y: &[f64]) -> Option<TestResult> {
    if x.is_empty() || y.is_empty() {
        return None;
    }
    let (n1, n2) = (x.len(), y.len());
    let all: Vec<f64> = x.iter().chain(y).copied().collect();
    let (ranks, ties) = rank_average(&all);
    let r1: f64 = ranks[..n1].iter().sum();
    let u1 = r1 - (n1 * (n1 + 1)) as f64 / 2.0;
    let u2 = (n1 * n2) as f64 - u1;
    let u = u1.max(u2);
    let has_ties = ties.iter().any(|&t| t > 1);
    let method = if (n1 > 8 && n2 > 8) || has_ties {
        Method::Normal
    } else {
        Method::Exact
    };
    let p = match method {
        Method::Exact => {
            let counts = u_counts(n1.min(n2), n1.max(n2));
            let total: f64 = counts.iter().map(|&c| c as f64).sum();
            let at_least: f64 = counts.iter().skip(u as usize).map(|&c| c as f64).sum();
            (2.0 * at_least / total).min(1.0)
        }
        _ => {
            let (a, b, n) = (n1 as f64, n2 as f64, (n1 + n2) as f64);
            let s = (a * b / 12.0 * ((n + 1.0) - tie_term(&ties) / (n * (n - 1.0)))).sqrt();
            let z = (u - a * b / 2.0 - 0.5) / s;
            (2.0 * normal_sf(z)).min(1.0)
        }
    };
    Some(TestResult {
        statistic: u1,
        p,
        method,
    })
}

/// How many orderings of `m` and `n` values give U = u: the coefficients of the Gaussian
/// binomial `[m+n choose m]_q = ∏_{i=1..m} (1 − q^{n+i}) / (1 − q^i)`, in exact integers.
fn u_counts(m: usize, n: usize) -> Vec<i128> {
    let size = m * n + 1;
    let mut c = vec![0i128; size];
    c[0] = 1;
    for i in 1..=m {
        let up = n + i;
        for k in (up..size).rev() {
            c[k] -= c[k - up];
        }
        for k in i..size {
            c[k] += c[k - i];
        }
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranks_average_ties() {
        let (r, t) = rank_average(&[3.0, 1.0, 3.0, 2.0]);
        assert_eq!(r, [3.5, 1.0, 3.5, 2.0]);
        assert_eq!(t, [1, 1, 2]);
    }

    #[test]
    fn exact_signed_rank_counts_are_the_subset_sums() {
        // {1,2,3}: sums 0,1,2,3,3,4,5,6 → counts 1,1,1,2,1,1,1.
        assert_eq!(signed_rank_counts(3), [1.0, 1.0, 1.0, 2.0, 1.0, 1.0, 1.0]);
    }

    #[test]
    fn u_counts_sum_to_the_binomial_and_are_symmetric() {
        let c = u_counts(3, 4);
        assert_eq!(c.iter().sum::<i128>(), 35);
        assert_eq!(c, c.iter().rev().copied().collect::<Vec<_>>());
        assert_eq!(c[0], 1);
    }
}

#[cfg(test)]
mod tail_tests {
    #[test]
    fn the_normal_tail_matches_scipy_to_1e_12_down_to_1e_300() {
        let data: serde_json::Value =
            serde_json::from_str(include_str!("../../tests/data/rank_tails.json")).unwrap();
        for case in data["normal_sf"].as_array().unwrap() {
            let (z, want) = (case["z"].as_f64().unwrap(), case["sf"].as_f64().unwrap());
            let got = super::normal_sf(z);
            assert!(
                (got - want).abs() <= 1e-12 * want,
                "sf({z}) = {got:e}, scipy {want:e} ({:e} relative)",
                (got - want).abs() / want
            );
        }
    }
}
