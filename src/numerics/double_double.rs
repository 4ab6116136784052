//! Double-double arithmetic: a number carried as an unevaluated sum hi + lo of two `f64`
//! (≈ 32 significant digits), built from the error-free transformations two-sum (Knuth),
//! quick-two-sum (Dekker, for |a| ≥ |b|) and two-product (by a fused multiply–add). Used for the
//! coefficients of the Gauss–Radau integrator of the ephemeris (`crate::ephemeris::nbody`),
//! whose nodes and weights must be correct to the last bit of `f64`.

use std::ops::{Add, Div, Mul, Neg, Sub};

/// hi + lo with |lo| ≤ ulp(hi)/2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dd {
    /// The leading word, the `f64` nearest the value.
    pub hi: f64,
    /// The trailing word, the rounding error of `hi`.
    pub lo: f64,
}

/// Error-free sum: (s, e) with s = fl(a + b) and s + e = a + b exactly (Knuth's two-sum).
pub fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// Error-free sum for |a| ≥ |b| (Dekker's quick-two-sum), as a normalised [`Dd`].
pub fn quick_two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    Dd {
        hi: s,
        lo: b - (s - a),
    }
}

/// Error-free product: (p, e) with p = fl(a b) and p + e = a b exactly (by a fused multiply–add).
pub fn two_prod(a: f64, b: f64) -> (f64, f64) {
    let p = a * b;
    (p, a.mul_add(b, -p))
}

impl Dd {
    /// The double-double of an `f64` (trailing word zero).
    pub fn new(x: f64) -> Self {
        Dd { hi: x, lo: 0.0 }
    }

    /// The `f64` nearest the value.
    pub fn to_f64(self) -> f64 {
        self.hi + self.lo
    }
}

impl Add for Dd {
    type Output = Dd;
    fn add(self, b: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, b.hi);
        let (t, f) = two_sum(self.lo, b.lo);
        let r = quick_two_sum(s, e + t);
        quick_two_sum(r.hi, r.lo + f)
    }
}

impl Neg for Dd {
    type Output = Dd;
    fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}

impl Sub for Dd {
    type Output = Dd;
    fn sub(self, b: Dd) -> Dd {
        self + (-b)
    }
}

impl Mul for Dd {
    type Output = Dd;
    fn mul(self, b: Dd) -> Dd {
        let (p, e) = two_prod(self.hi, b.hi);
        quick_two_sum(p, e + (self.hi * b.lo + self.lo * b.hi))
    }
}

impl Div for Dd {
    type Output = Dd;
    fn div(self, b: Dd) -> Dd {
        let q1 = self.hi / b.hi;
        let r = self - b * Dd::new(q1);
        let q2 = r.hi / b.hi;
        let r = r - b * Dd::new(q2);
        let q3 = r.hi / b.hi;
        quick_two_sum(q1, q2) + Dd::new(q3)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_sum_and_two_prod_are_exact() {
        let (s, e) = two_sum(1.0, 1e-20);
        assert_eq!((s, e), (1.0, 1e-20));
        // (1 + 2⁻³⁰)² = 1 + 2⁻²⁹ + 2⁻⁶⁰: the last term is below ulp(1) and lands in the error word.
        let x = 1.0 + 2f64.powi(-30);
        let (p, e) = two_prod(x, x);
        assert_eq!((p, e), (1.0 + 2f64.powi(-29), 2f64.powi(-60)));
    }

    #[test]
    fn one_third_times_three_is_one_to_double_double_precision() {
        let third = Dd::new(1.0) / Dd::new(3.0);
        // hi is the f64 nearest 1/3; lo carries the next ~53 bits.
        assert_eq!(third.hi, 1.0 / 3.0);
        assert!(third.lo != 0.0);
        let one = third * Dd::new(3.0) - Dd::new(1.0);
        assert!(one.to_f64().abs() < 1e-31, "{one:?}");
        // In plain f64, 3 fl(1/3) − 1 is not zero at the 1e-17 level: the trailing word is what removes it.
        assert!((Dd::new(1.0 / 3.0) * Dd::new(3.0) - Dd::new(1.0)).to_f64().abs() > 1e-17);
    }
}
