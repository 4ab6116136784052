//! Straight-line least-squares fit y = slope·t + intercept, with the formal 1σ of both from
//! the scatter about the line (used for the drifts of e and I in section 2, the mean motions
//! of `tab:meanmotion` and the slope removed from λ and from ε), and its centred form (the
//! mean spin removed from the long-axis longitude, `rotation::outputs`).

/// A fitted straight line and the formal 1σ of its coefficients.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineFit {
    /// dy/dt.
    pub slope: f64,
    pub slope_sigma: f64,
    /// y at t = 0.
    pub intercept: f64,
    pub intercept_sigma: f64,
}

/// The centred form of a least-squares line: y = mean_y + slope (t − mean_t).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CentredLine {
    /// Mean of the abscissae t̄.
    pub mean_t: f64,
    /// Mean of the ordinates ȳ.
    pub mean_y: f64,
    /// S_tt = Σ (t − t̄)²; zero (slope undefined) when all t are equal.
    pub sum_squared_deviations_t: f64,
    /// S_ty / S_tt.
    pub slope: f64,
}

/// The centred least-squares line through (t, y) (equal weights; t and y of the same length).
pub fn centred_line(t: &[f64], y: &[f64]) -> CentredLine {
    let n = t.len() as f64;
    let (st, sy) = (t.iter().sum::<f64>(), y.iter().sum::<f64>());
    let (mt, my) = (st / n, sy / n);
    let stt: f64 = t.iter().map(|x| (x - mt) * (x - mt)).sum();
    let sty: f64 = t.iter().zip(y).map(|(x, v)| (x - mt) * (v - my)).sum();
    CentredLine {
        mean_t: mt,
        mean_y: my,
        sum_squared_deviations_t: stt,
        slope: sty / stt,
    }
}

/// Least-squares line through (t, y) (equal weights; at least three points for the σ).
pub fn fit_line(t: &[f64], y: &[f64]) -> LineFit {
    let n = t.len() as f64;
    let CentredLine {
        mean_t: mt,
        mean_y: my,
        sum_squared_deviations_t: stt,
        slope,
    } = centred_line(t, y);
    let intercept = my - slope * mt;
    let rss: f64 = t
        .iter()
        .zip(y)
        .map(|(x, v)| (v - intercept - slope * x).powi(2))
        .sum();
    let s2 = rss / (n - 2.0);
    LineFit {
        slope,
        slope_sigma: (s2 / stt).sqrt(),
        intercept,
        intercept_sigma: (s2 * (1.0 / n + mt * mt / stt)).sqrt(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_exact_line_is_recovered_with_no_scatter() {
        let t: Vec<f64> = (0..20).map(|i| i as f64 * 0.5).collect();
        let y: Vec<f64> = t.iter().map(|x| 3.0 - 0.25 * x).collect();
        let fit = fit_line(&t, &y);
        assert!((fit.slope + 0.25).abs() < 1e-14 && (fit.intercept - 3.0).abs() < 1e-13);
        assert!(fit.slope_sigma < 1e-14 && fit.intercept_sigma < 1e-13);
    }

    #[test]
    fn alternating_scatter_gives_the_textbook_sigma() {
        // y = ±1 about the line y = 0 at t = 0..3 (mean 1.5): s² = 4/2, Stt = 5.
        let fit = fit_line(&[0.0, 1.0, 2.0, 3.0], &[1.0, -1.0, 1.0, -1.0]);
        assert!((fit.slope + 0.4).abs() < 1e-15);
        let rss: f64 = [0.0f64, 1.0, 2.0, 3.0]
            .iter()
            .zip([1.0, -1.0, 1.0, -1.0])
            .map(|(t, y)| (y - fit.intercept - fit.slope * t).powi(2))
            .sum();
        assert!((fit.slope_sigma - (rss / 2.0 / 5.0).sqrt()).abs() < 1e-15);
    }
}
