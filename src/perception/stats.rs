//! The statistics of the paper's accuracy evaluation: mean and SD, D'Agostino–Pearson
//! normality test (K², p), one-way ANOVA (F, p) and Spearman's rank correlation (ρ, p).
//! Definitions follow `scipy.stats` (`normaltest`, `f_oneway`, `spearmanr`, two-sided); the
//! distribution functions come from `statrs`.

use statrs::distribution::{ChiSquared, ContinuousCDF, FisherSnedecor, StudentsT};
use thiserror::Error;

/// Why a statistic cannot be computed.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum StatsError {
    /// Too few values for the statistic.
    #[error("{statistic} needs at least {needed} values, got {got}")]
    TooFew {
        /// Which statistic.
        statistic: &'static str,
        /// Values needed.
        needed: usize,
        /// Values given.
        got: usize,
    },
    /// A value is NaN or infinite.
    #[error("{statistic}: value {index} is not finite")]
    NotFinite {
        /// Which statistic.
        statistic: &'static str,
        /// Index of the value.
        index: usize,
    },
    /// The data have no variation where the statistic needs some.
    #[error("{statistic} is undefined: {reason}")]
    Undefined {
        /// Which statistic.
        statistic: &'static str,
        /// Why.
        reason: &'static str,
    },
    /// Two series of different lengths.
    #[error("{statistic}: the two series have {left} and {right} values")]
    LengthMismatch {
        /// Which statistic.
        statistic: &'static str,
        /// Length of the first.
        left: usize,
        /// Length of the second.
        right: usize,
    },
}

/// Mean and sample standard deviation (n − 1 in the denominator).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Summary {
    /// Number of values.
    pub n: usize,
    /// Arithmetic mean.
    pub mean: f64,
    /// Sample standard deviation (ddof = 1).
    pub sd: f64,
}

/// The D'Agostino–Pearson omnibus test of normality.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NormalTest {
    /// K² = Z(skewness)² + Z(kurtosis)².
    pub k2: f64,
    /// p-value from χ² with 2 degrees of freedom.
    pub p: f64,
}

/// One-way analysis of variance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Anova {
    /// F statistic.
    pub f: f64,
    /// p-value.
    pub p: f64,
    /// Degrees of freedom between groups (k − 1).
    pub df_between: usize,
    /// Degrees of freedom within groups (N − k).
    pub df_within: usize,
}

/// Spearman's rank correlation, two-sided p-value from Student's t.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Spearman {
    /// ρ.
    pub rho: f64,
    /// p-value.
    pub p: f64,
}

fn check(statistic: &'static str, values: &[f64], needed: usize) -> Result<(), StatsError> {
    if values.len() < needed {
        return Err(StatsError::TooFew {
            statistic,
            needed,
            got: values.len(),
        });
    }
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(StatsError::NotFinite { statistic, index }),
        None => Ok(()),
    }
}

fn mean(values: &[f64]) -> f64 {
    values.iter().sum::<f64>() / values.len() as f64
}

/// Mean and sample standard deviation of at least two values.
pub fn summary(values: &[f64]) -> Result<Summary, StatsError> {
    check("a standard deviation", values, 2)?;
    let m = mean(values);
    let ss: f64 = values.iter().map(|v| (v - m).powi(2)).sum();
    let sd = (ss / (values.len() - 1) as f64).sqrt();
    if !(m.is_finite() && sd.is_finite()) {
        return Err(StatsError::Undefined {
            statistic: "a standard deviation",
            reason: "the values are too large to compute with",
        });
    }
    Ok(Summary {
        n: values.len(),
        mean: m,
        sd,
    })
}

/// D'Agostino's skewness test and Anscombe–Glynn's kurtosis test combined (as
/// `scipy.stats.normaltest`); needs at least 8 values. One deliberate difference: for a
/// skewness of exactly 0 the skewness Z is 0 here, while scipy substitutes y = 1.
pub fn normal_test(values: &[f64]) -> Result<NormalTest, StatsError> {
    let statistic = "the normality test";
    check(statistic, values, 8)?;
    let n = values.len() as f64;
    let m = mean(values);
    let moment = |k| values.iter().map(|v| (v - m).powi(k)).sum::<f64>() / n;
    let (m2, m3, m4) = (moment(2), moment(3), moment(4));
    if m2 <= 0.0 {
        return Err(StatsError::Undefined {
            statistic,
            reason: "all values are equal",
        });
    }
    // Skewness (D'Agostino 1970).
    let b1 = m3 / m2.powf(1.5);
    let y = b1 * ((n + 1.0) * (n + 3.0) / (6.0 * (n - 2.0))).sqrt();
    let beta2 = 3.0 * (n * n + 27.0 * n - 70.0) * (n + 1.0) * (n + 3.0)
        / ((n - 2.0) * (n + 5.0) * (n + 7.0) * (n + 9.0));
    let w2 = -1.0 + (2.0 * (beta2 - 1.0)).sqrt();
    let delta = 1.0 / (0.5 * w2.ln()).sqrt();
    let alpha = (2.0 / (w2 - 1.0)).sqrt();
    let z_skew = delta * (y / alpha).asinh();
    // Kurtosis (Anscombe and Glynn 1983).
    let b2 = m4 / (m2 * m2);
    let e = 3.0 * (n - 1.0) / (n + 1.0);
    let var_b2 = 24.0 * n * (n - 2.0) * (n - 3.0) / ((n + 1.0) * (n + 1.0) * (n + 3.0) * (n + 5.0));
    let x = (b2 - e) / var_b2.sqrt();
    let sqrt_beta1 = 6.0 * (n * n - 5.0 * n + 2.0) / ((n + 7.0) * (n + 9.0))
        * (6.0 * (n + 3.0) * (n + 5.0) / (n * (n - 2.0) * (n - 3.0))).sqrt();
    let a = 6.0
        + 8.0 / sqrt_beta1 * (2.0 / sqrt_beta1 + (1.0 + 4.0 / (sqrt_beta1 * sqrt_beta1)).sqrt());
    let term1 = 1.0 - 2.0 / (9.0 * a);
    let denom = 1.0 + x * (2.0 / (a - 4.0)).sqrt();
    if denom == 0.0 {
        return Err(StatsError::Undefined {
            statistic,
            reason: "the kurtosis transform is singular for these values",
        });
    }
    let term2 = denom.signum() * ((1.0 - 2.0 / a) / denom.abs()).cbrt();
    let z_kurt = (term1 - term2) / (2.0 / (9.0 * a)).sqrt();
    let k2 = z_skew * z_skew + z_kurt * z_kurt;
    let chi2 = ChiSquared::new(2.0).map_err(|_| StatsError::Undefined {
        statistic,
        reason: "no chi-squared distribution",
    })?;
    let p = chi2.sf(k2);
    if !(k2.is_finite() && p.is_finite()) {
        return Err(StatsError::Undefined {
            statistic,
            reason: "the values are too large to compute with",
        });
    }
    Ok(NormalTest { k2, p })
}

/// One-way ANOVA across groups (as `scipy.stats.f_oneway`): at least two groups, each
/// non-empty, more values than groups, and some variation within the groups.
pub fn one_way_anova(groups: &[Vec<f64>]) -> Result<Anova, StatsError> {
    let statistic = "one-way ANOVA";
    if groups.len() < 2 {
        return Err(StatsError::TooFew {
            statistic,
            needed: 2,
            got: groups.len(),
        });
    }
    for g in groups {
        check(statistic, g, 1)?;
    }
    let total: usize = groups.iter().map(Vec::len).sum();
    let k = groups.len();
    if total <= k {
        return Err(StatsError::TooFew {
            statistic,
            needed: k + 1,
            got: total,
        });
    }
    let grand = groups.iter().flatten().sum::<f64>() / total as f64;
    let mut between = 0.0;
    let mut within = 0.0;
    for g in groups {
        let m = mean(g);
        between += g.len() as f64 * (m - grand).powi(2);
        within += g.iter().map(|v| (v - m).powi(2)).sum::<f64>();
    }
    if within <= 0.0 {
        return Err(StatsError::Undefined {
            statistic,
            reason: "every group is constant (no variation within groups)",
        });
    }
    let (df_between, df_within) = (k - 1, total - k);
    let f = (between / df_between as f64) / (within / df_within as f64);
    if !f.is_finite() {
        return Err(StatsError::Undefined {
            statistic,
            reason: "the values are too large to compute with",
        });
    }
    let dist = FisherSnedecor::new(df_between as f64, df_within as f64).map_err(|_| {
        StatsError::Undefined {
            statistic,
            reason: "no F distribution for these degrees of freedom",
        }
    })?;
    Ok(Anova {
        f,
        p: dist.sf(f),
        df_between,
        df_within,
    })
}

/// Ranks from 1, ties sharing their average rank (as `scipy.stats.rankdata`).
fn ranks(values: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..values.len()).collect();
    order.sort_by(|&a, &b| values[a].total_cmp(&values[b]));
    let mut ranks = vec![0.0; values.len()];
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        while j + 1 < order.len() && values[order[j + 1]] == values[order[i]] {
            j += 1;
        }
        let average = (i + j) as f64 / 2.0 + 1.0;
        for &index in &order[i..=j] {
            ranks[index] = average;
        }
        i = j + 1;
    }
    ranks
}

/// Spearman's ρ between two series of equal length (at least 3), with the two-sided
/// p-value from Student's t with n − 2 degrees of freedom (as `scipy.stats.spearmanr`).
pub fn spearman(x: &[f64], y: &[f64]) -> Result<Spearman, StatsError> {
    let statistic = "Spearman's correlation";
    if x.len() != y.len() {
        return Err(StatsError::LengthMismatch {
            statistic,
            left: x.len(),
            right: y.len(),
        });
    }
    check(statistic, x, 3)?;
    check(statistic, y, 3)?;
    let (rx, ry) = (ranks(x), ranks(y));
    let (mx, my) = (mean(&rx), mean(&ry));
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in rx.iter().zip(&ry) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx).powi(2);
        syy += (b - my).powi(2);
    }
    if sxx == 0.0 || syy == 0.0 {
        return Err(StatsError::Undefined {
            statistic,
            reason: "one series is constant",
        });
    }
    let rho = (sxy / (sxx * syy).sqrt()).clamp(-1.0, 1.0);
    let dof = (x.len() - 2) as f64;
    let t = rho * (dof / ((rho + 1.0) * (1.0 - rho))).sqrt();
    let p = if t.is_infinite() {
        0.0
    } else {
        let dist = StudentsT::new(0.0, 1.0, dof).map_err(|_| StatsError::Undefined {
            statistic,
            reason: "no t distribution for these degrees of freedom",
        })?;
        2.0 * dist.sf(t.abs())
    };
    Ok(Spearman { rho, p })
}
