//! Odd-order central differences ∇(n): the first derivative of a sampled signal from `n`
//! samples centred on the frame (paper, section 2).

/// The smallest and largest stencil sizes the paper uses.
pub const ORDERS: std::ops::RangeInclusive<usize> = 3..=19;

/// Whether `points` is a stencil size ∇(n) takes: odd and in [`ORDERS`]. The one place this
/// rule is written; configurations, the tuner and the viewer all ask here.
pub fn is_valid_order(points: usize) -> bool {
    ORDERS.contains(&points) && !points.is_multiple_of(2)
}

/// Every valid order, smallest first (3, 5, …, 19).
pub fn valid_orders() -> impl Iterator<Item = usize> {
    ORDERS.filter(|&n| is_valid_order(n))
}

/// An `n`-point central difference for the first derivative, `n` odd.
///
/// Near the ends of a signal the stencil shrinks to the widest centred one that fits, and the
/// first and last samples use one-sided first differences, so every frame gets a velocity.
///
/// ```
/// use mocapsim_sim::CentralDifference;
/// let d = CentralDifference::new(5).unwrap();
/// // Exact for polynomials up to degree n-1: x(t) = t^3 sampled at t = 0, 0.5, 1, ...
/// let x: Vec<f64> = (0..9).map(|i| (i as f64 * 0.5).powi(3)).collect();
/// let v = d.derivative(&x, 0.5, 4);
/// assert!((v - 3.0 * 2.0f64.powi(2)).abs() < 1e-9);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct CentralDifference {
    points: usize,
    /// `weights[m - 1]` holds the stencil of half-width `m`: coefficients for offsets `1..=m`
    /// (the offset `-k` takes the negated coefficient).
    weights: Vec<Vec<f64>>,
}

impl CentralDifference {
    /// The `points`-point stencil; `None` unless [`is_valid_order`] accepts `points`.
    pub fn new(points: usize) -> Option<Self> {
        if !is_valid_order(points) {
            return None;
        }
        let half = points / 2;
        let weights = (1..=half).map(stencil).collect();
        Some(CentralDifference { points, weights })
    }

    /// Number of points of the full stencil.
    pub fn points(&self) -> usize {
        self.points
    }

    /// Derivative of `samples` at index `i`, with sample spacing `dt`.
    pub fn derivative(&self, samples: &[f64], dt: f64, i: usize) -> f64 {
        self.derivative_with(samples.len(), dt, i, |k| samples[k])
    }

    /// Derivative at `i` of a signal of length `len` read through `at`, in any vector type.
    pub fn derivative_with<T, F>(&self, len: usize, dt: f64, i: usize, at: F) -> T
    where
        T: Copy + std::ops::Sub<Output = T> + std::ops::Add<Output = T> + std::ops::Mul<f64, Output = T> + Default,
        F: Fn(usize) -> T,
    {
        if len < 2 {
            return T::default();
        }
        let half = (self.points / 2).min(i).min(len - 1 - i);
        if half == 0 {
            // One-sided first difference at the very first or last sample.
            let (a, b) = if i == 0 { (0, 1) } else { (i - 1, i) };
            return (at(b) - at(a)) * (1.0 / dt);
        }
        let w = &self.weights[half - 1];
        let mut acc = T::default();
        for (k, &c) in w.iter().enumerate() {
            let k = k + 1;
            acc = acc + (at(i + k) - at(i - k)) * c;
        }
        acc * (1.0 / dt)
    }
}

/// Coefficients `c_k`, k = 1..=m, of the (2m+1)-point first-derivative stencil:
/// `c_k = (-1)^(k+1) (m!)^2 / (k (m-k)! (m+k)!)`.
fn stencil(m: usize) -> Vec<f64> {
    (1..=m)
        .map(|k| {
            // (m!)^2 / ((m-k)! (m+k)!) = prod_{i=1..k} (m-k+i)/(m+i), computed stably.
            let ratio: f64 = (1..=k).map(|i| (m - k + i) as f64 / (m + i) as f64).product();
            let sign = if k % 2 == 1 { 1.0 } else { -1.0 };
            sign * ratio / k as f64
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_stencils() {
        let d3 = CentralDifference::new(3).unwrap();
        assert_eq!(d3.weights[0], vec![0.5]);
        let d5 = CentralDifference::new(5).unwrap();
        let w = &d5.weights[1];
        assert!((w[0] - 2.0 / 3.0).abs() < 1e-15 && (w[1] + 1.0 / 12.0).abs() < 1e-15);
        assert!(CentralDifference::new(4).is_none());
        assert!(CentralDifference::new(1).is_none());
        assert!(CentralDifference::new(21).is_none());
    }

    #[test]
    fn valid_orders_are_the_odd_ones_from_3_to_19() {
        assert_eq!(valid_orders().collect::<Vec<_>>(), vec![3, 5, 7, 9, 11, 13, 15, 17, 19]);
        for n in [0, 1, 2, 4, 18, 20, 21] {
            assert!(!is_valid_order(n), "{n}");
        }
    }

    #[test]
    fn every_order_is_exact_on_polynomials_it_should_be() {
        for n in (3..=19).step_by(2) {
            let d = CentralDifference::new(n).unwrap();
            let dt = 0.01;
            // Degree n-1 polynomial.
            let p = |t: f64| (0..n).map(|k| (k as f64 + 1.0) * 0.1 * t.powi(k as i32)).sum::<f64>();
            let dp = |t: f64| (1..n).map(|k| (k as f64 + 1.0) * 0.1 * k as f64 * t.powi(k as i32 - 1)).sum::<f64>();
            let x: Vec<f64> = (0..60).map(|i| p(i as f64 * dt)).collect();
            let i = 30;
            let v = d.derivative(&x, dt, i);
            assert!((v - dp(i as f64 * dt)).abs() < 1e-6 * (1.0 + dp(i as f64 * dt).abs()), "n={n}: {v}");
        }
    }

    #[test]
    fn ends_shrink_the_stencil_and_use_one_sided_differences() {
        let d = CentralDifference::new(9).unwrap();
        let x = [0.0, 1.0, 4.0, 9.0, 16.0];
        assert_eq!(d.derivative(&x, 1.0, 0), 1.0);
        assert_eq!(d.derivative(&x, 1.0, 4), 7.0);
        // Index 1 can only take the 3-point stencil: (4 - 0) / 2.
        assert_eq!(d.derivative(&x, 1.0, 1), 2.0);
        assert_eq!(d.derivative(&[3.0], 1.0, 0), 0.0);
    }
}
