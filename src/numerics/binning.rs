//! Downsampling of long sampled series for figures: each of a number of equal runs of samples
//! keeps its extreme samples, so that bands and peaks drawn from a century of 3-hourly
//! samples keep their true width and height (`fig:swap`, `fig:distance`, `fig:tidlongi`,
//! `fig:forlongi`).

/// Downsamples (x, y) for plotting: the samples are cut into `bins` runs of equal length and
/// each run keeps its smallest and its largest sample, in time order. A band (the thickness
/// of a semi-major-axis plateau, drawn by the short-period terms) keeps its true width.
pub fn min_max_envelope(x: &[f64], y: &[f64], bins: usize) -> (Vec<f64>, Vec<f64>) {
    let n = x.len().min(y.len());
    if n == 0 || bins == 0 {
        return (vec![], vec![]);
    }
    let run = n.div_ceil(bins);
    let (mut xs, mut ys) = (Vec::with_capacity(2 * bins), Vec::with_capacity(2 * bins));
    for start in (0..n).step_by(run) {
        let end = (start + run).min(n);
        let (mut lo, mut hi) = (start, start);
        for i in start..end {
            if y[i] < y[lo] {
                lo = i;
            }
            if y[i] > y[hi] {
                hi = i;
            }
        }
        for i in if lo <= hi { [lo, hi] } else { [hi, lo] } {
            if xs.last() != Some(&x[i]) {
                xs.push(x[i]);
                ys.push(y[i]);
            }
        }
    }
    (xs, ys)
}

/// Downsamples (x, y) for plotting as a band: the samples are cut into `bins` runs of equal
/// length and each run gives its mean abscissa, its smallest and its largest sample. Drawn as a
/// filled band, every value the samples take between the extremes stays covered (the extremes
/// alone, drawn as points, leave the inside of a fast oscillation blank).
pub fn min_max_band(x: &[f64], y: &[f64], bins: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = x.len().min(y.len());
    if n == 0 || bins == 0 {
        return (vec![], vec![], vec![]);
    }
    let run = n.div_ceil(bins);
    let mut out = (
        Vec::with_capacity(bins),
        Vec::with_capacity(bins),
        Vec::with_capacity(bins),
    );
    for start in (0..n).step_by(run) {
        let end = (start + run).min(n);
        let samples = &y[start..end];
        let lo = samples.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = samples.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        out.0
            .push(x[start..end].iter().sum::<f64>() / (end - start) as f64);
        out.1.push(lo);
        out.2.push(hi);
    }
    out
}

/// Downsamples (x, y) for plotting by keeping the largest sample of each of `bins` runs of
/// equal length (so that the peaks of an error curve survive).
pub fn max_per_bin(x: &[f64], y: &[f64], bins: usize) -> (Vec<f64>, Vec<f64>) {
    let n = x.len().min(y.len());
    if n == 0 || bins == 0 {
        return (vec![], vec![]);
    }
    let run = n.div_ceil(bins);
    (0..n)
        .step_by(run)
        .map(|start| {
            let end = (start + run).min(n);
            let best = (start..end)
                .max_by(|&a, &b| y[a].total_cmp(&y[b]))
                .unwrap_or(start);
            (x[best], y[best])
        })
        .unzip()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_run_keeps_its_extremes_in_time_order() {
        let x: Vec<f64> = (0..8).map(f64::from).collect();
        let y = [0.0, 5.0, -1.0, 2.0, 3.0, -4.0, 1.0, 0.5];
        let (xs, ys) = min_max_envelope(&x, &y, 2);
        assert_eq!(xs, [1.0, 2.0, 4.0, 5.0]);
        assert_eq!(ys, [5.0, -1.0, 3.0, -4.0]);
        let (xs, ys) = max_per_bin(&x, &y, 2);
        assert_eq!((xs, ys), (vec![1.0, 4.0], vec![5.0, 3.0]));
    }

    #[test]
    fn each_band_bin_spans_its_samples_at_their_mean_abscissa() {
        let x: Vec<f64> = (0..8).map(f64::from).collect();
        let y = [0.0, 5.0, -1.0, 2.0, 3.0, -4.0, 1.0, 0.5];
        let (xs, lo, hi) = min_max_band(&x, &y, 2);
        assert_eq!(xs, [1.5, 5.5]);
        assert_eq!(lo, [-1.0, -4.0]);
        assert_eq!(hi, [5.0, 3.0]);
        // A fast oscillation through zero: every bin's band contains zero.
        let t: Vec<f64> = (0..10_000).map(|k| k as f64 * 0.01).collect();
        let s: Vec<f64> = t.iter().map(|v| (7.0 * v).sin()).collect();
        let (_, lo, hi) = min_max_band(&t, &s, 100);
        assert!(lo.iter().zip(&hi).all(|(l, h)| *l < 0.0 && *h > 0.0));
        assert_eq!(min_max_band(&[], &[], 3), (vec![], vec![], vec![]));
    }

    #[test]
    fn empty_input_or_no_bins_gives_nothing() {
        assert_eq!(min_max_envelope(&[], &[], 3), (vec![], vec![]));
        assert_eq!(max_per_bin(&[1.0], &[1.0], 0), (vec![], vec![]));
    }
}
