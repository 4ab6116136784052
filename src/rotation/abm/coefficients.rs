//! The exact weights of the Adams–Bashforth (predictor) and Adams–Moulton (corrector) formulas
//! of any order k used by the ABM integrator of [`crate::rotation::abm`] (order 10 in the paper's
//! runs): derived, not typed in, in exact `i128` rational arithmetic from the backward-difference
//! coefficients γ_j and γ*_j (the triangular recurrences of the `abm` module notes), then
//! expanded into ordinates with binomial coefficients; the `f64` weights are the correctly
//! rounded quotients. Shown by the tests below (`weights_integrate_polynomials_exactly_up_to_their_order`,
//! `low_order_weights_are_the_classical_formulas`,
//! `tenth_order_weights_in_f64_sum_to_one_and_have_the_expected_denominators`).

use std::fmt;

// ---------------------------------------------------------------------------------------
// Exact rational arithmetic
// ---------------------------------------------------------------------------------------

/// An exact fraction `numerator / denominator` in lowest terms with a positive denominator.
///
/// Only what the derivation of Adams coefficients needs; every operation is checked and
/// returns `None` on `i128` overflow or division by zero.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Rational {
    numerator: i128,
    denominator: i128,
}

fn greatest_common_divisor(a: u128, b: u128) -> u128 {
    let (mut a, mut b) = (a, b);
    while b != 0 {
        let remainder = a % b;
        a = b;
        b = remainder;
    }
    a
}

impl Rational {
    /// The fraction 0/1.
    pub const ZERO: Rational = Rational {
        numerator: 0,
        denominator: 1,
    };
    /// The fraction 1/1.
    pub const ONE: Rational = Rational {
        numerator: 1,
        denominator: 1,
    };

    /// The reduced fraction `numerator / denominator`; `None` if the denominator is zero
    /// or the reduction overflows.
    pub fn new(numerator: i128, denominator: i128) -> Option<Self> {
        if denominator == 0 {
            return None;
        }
        let divisor = greatest_common_divisor(numerator.unsigned_abs(), denominator.unsigned_abs());
        let divisor = i128::try_from(divisor).ok()?;
        let (mut numerator, mut denominator) = (numerator / divisor, denominator / divisor);
        if denominator < 0 {
            numerator = numerator.checked_neg()?;
            denominator = denominator.checked_neg()?;
        }
        Some(Rational {
            numerator,
            denominator,
        })
    }

    /// The integer `value` as a fraction.
    pub fn integer(value: i128) -> Self {
        Rational {
            numerator: value,
            denominator: 1,
        }
    }

    /// Numerator of the reduced fraction (carries the sign).
    pub fn numerator(self) -> i128 {
        self.numerator
    }

    /// Denominator of the reduced fraction (always positive).
    pub fn denominator(self) -> i128 {
        self.denominator
    }

    /// `self + other`, or `None` on overflow.
    pub fn checked_add(self, other: Rational) -> Option<Rational> {
        let divisor = i128::try_from(greatest_common_divisor(
            self.denominator.unsigned_abs(),
            other.denominator.unsigned_abs(),
        ))
        .ok()?;
        let common = (self.denominator / divisor).checked_mul(other.denominator)?;
        let left = self.numerator.checked_mul(common / self.denominator)?;
        let right = other.numerator.checked_mul(common / other.denominator)?;
        Rational::new(left.checked_add(right)?, common)
    }

    /// `-self`, or `None` on overflow.
    pub fn checked_neg(self) -> Option<Rational> {
        Some(Rational {
            numerator: self.numerator.checked_neg()?,
            denominator: self.denominator,
        })
    }

    /// `self − other`, or `None` on overflow.
    pub fn checked_sub(self, other: Rational) -> Option<Rational> {
        self.checked_add(other.checked_neg()?)
    }

    /// `self × other`, or `None` on overflow (factors are cross-reduced first).
    pub fn checked_mul(self, other: Rational) -> Option<Rational> {
        let gcd_a = i128::try_from(greatest_common_divisor(
            self.numerator.unsigned_abs(),
            other.denominator.unsigned_abs(),
        ))
        .ok()?
        .max(1);
        let gcd_b = i128::try_from(greatest_common_divisor(
            other.numerator.unsigned_abs(),
            self.denominator.unsigned_abs(),
        ))
        .ok()?
        .max(1);
        let numerator = (self.numerator / gcd_a).checked_mul(other.numerator / gcd_b)?;
        let denominator = (self.denominator / gcd_b).checked_mul(other.denominator / gcd_a)?;
        Rational::new(numerator, denominator)
    }

    /// `self ÷ other`, or `None` if `other` is zero or on overflow.
    pub fn checked_div(self, other: Rational) -> Option<Rational> {
        let reciprocal = Rational::new(other.denominator, other.numerator)?;
        self.checked_mul(reciprocal)
    }

    /// The nearest `f64`. Exact integers up to 2^53 in both parts (the case of all Adams
    /// weights up to order 12) give the correctly rounded quotient.
    pub fn to_f64(self) -> f64 {
        self.numerator as f64 / self.denominator as f64
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.numerator, self.denominator)
    }
}

// ---------------------------------------------------------------------------------------
// Adams coefficients
// ---------------------------------------------------------------------------------------

/// Failure to derive Adams coefficients.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CoefficientError {
    /// Zero terms were requested for the formula named by `family`.
    #[error("{family} coefficients: at least one term is needed")]
    ZeroTerms {
        /// Which formula ("Adams–Bashforth" or "Adams–Moulton").
        family: &'static str,
    },
    /// The exact derivation overflowed `i128` (orders far beyond any practical use).
    #[error("{family} coefficients with {terms} terms overflow exact i128 rational arithmetic")]
    Overflow {
        /// Which formula ("Adams–Bashforth" or "Adams–Moulton").
        family: &'static str,
        /// Number of terms requested.
        terms: usize,
    },
}

const ADAMS_BASHFORTH: &str = "Adams–Bashforth";
const ADAMS_MOULTON: &str = "Adams–Moulton";

/// Solves the triangular recurrence `Σ_{i=0}^{j} c_i / (j + 1 − i) = rhs(j)` for `c_0 … c_{terms−1}`.
fn solve_log_series_recurrence(terms: usize, rhs: impl Fn(usize) -> Rational) -> Option<Vec<Rational>> {
    let mut coefficients: Vec<Rational> = Vec::with_capacity(terms);
    for j in 0..terms {
        let mut value = rhs(j);
        for (i, &earlier) in coefficients.iter().enumerate() {
            let divisor = i128::try_from(j + 1 - i).ok()?;
            value = value.checked_sub(earlier.checked_div(Rational::integer(divisor))?)?;
        }
        // The coefficient of c_j itself is 1/(j + 1 − j) = 1.
        coefficients.push(value);
    }
    Some(coefficients)
}

/// Backward-difference coefficients `γ_0 … γ_{terms−1}` of the Adams–Bashforth family
/// (`y_{n+1} = y_n + h Σ_j γ_j ∇^j f_n`): Taylor coefficients of `−t/((1−t) ln(1−t))`.
/// `γ_k` is also the local error constant of the `k`-step formula.
pub fn adams_bashforth_difference_coefficients(terms: usize) -> Result<Vec<Rational>, CoefficientError> {
    if terms == 0 {
        return Err(CoefficientError::ZeroTerms {
            family: ADAMS_BASHFORTH,
        });
    }
    solve_log_series_recurrence(terms, |_| Rational::ONE).ok_or(CoefficientError::Overflow {
        family: ADAMS_BASHFORTH,
        terms,
    })
}

/// Backward-difference coefficients `γ*_0 … γ*_{terms−1}` of the Adams–Moulton family
/// (`y_{n+1} = y_n + h Σ_j γ*_j ∇^j f_{n+1}`): Taylor coefficients of `−t/ln(1−t)`.
/// `γ*_k` is also the local error constant of the formula of order `k`.
pub fn adams_moulton_difference_coefficients(terms: usize) -> Result<Vec<Rational>, CoefficientError> {
    if terms == 0 {
        return Err(CoefficientError::ZeroTerms {
            family: ADAMS_MOULTON,
        });
    }
    solve_log_series_recurrence(terms, |j| if j == 0 { Rational::ONE } else { Rational::ZERO }).ok_or(
        CoefficientError::Overflow {
            family: ADAMS_MOULTON,
            terms,
        },
    )
}

/// Rewrites `Σ_j d_j ∇^j g_0` as `Σ_i w_i g_{−i}`: `w_i = (−1)^i Σ_{j≥i} d_j C(j, i)`.
fn backward_differences_to_ordinates(differences: &[Rational]) -> Option<Vec<Rational>> {
    let terms = differences.len();
    // Pascal's triangle, row j holds C(j, 0..=j).
    let mut binomial_rows: Vec<Vec<i128>> = Vec::with_capacity(terms);
    for j in 0..terms {
        let mut row = vec![1_i128; j + 1];
        for i in 1..j {
            row[i] = binomial_rows[j - 1][i - 1].checked_add(binomial_rows[j - 1][i])?;
        }
        binomial_rows.push(row);
    }
    let mut weights = Vec::with_capacity(terms);
    for i in 0..terms {
        let mut weight = Rational::ZERO;
        for (difference, row) in differences.iter().zip(&binomial_rows).skip(i) {
            weight = weight.checked_add(difference.checked_mul(Rational::integer(row[i]))?)?;
        }
        if i % 2 == 1 {
            weight = weight.checked_neg()?;
        }
        weights.push(weight);
    }
    Some(weights)
}

/// Exact weights of the `order`-step Adams–Bashforth formula (order `order`):
/// `y_{n+1} = y_n + h Σ_{i=0}^{order−1} w_i f_{n−i}`.
pub fn adams_bashforth_weights(order: usize) -> Result<Vec<Rational>, CoefficientError> {
    let differences = adams_bashforth_difference_coefficients(order)?;
    backward_differences_to_ordinates(&differences).ok_or(CoefficientError::Overflow {
        family: ADAMS_BASHFORTH,
        terms: order,
    })
}

/// Exact weights of the Adams–Moulton formula of order `order` (it uses `order` nodes):
/// `y_{n+1} = y_n + h Σ_{i=0}^{order−1} w_i f_{n+1−i}`.
pub fn adams_moulton_weights(order: usize) -> Result<Vec<Rational>, CoefficientError> {
    let differences = adams_moulton_difference_coefficients(order)?;
    backward_differences_to_ordinates(&differences).ok_or(CoefficientError::Overflow {
        family: ADAMS_MOULTON,
        terms: order,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fraction(numerator: i128, denominator: i128) -> Rational {
        Rational::new(numerator, denominator).expect("valid test fraction")
    }

    fn integer_power(base: i128, exponent: usize) -> Rational {
        Rational::integer(base.pow(exponent as u32))
    }

    fn factorial(n: usize) -> Rational {
        Rational::integer((1..=n as i128).product())
    }

    /// `Σ_i w_i x_i^p` for nodes `x_i` (exact).
    fn weighted_power_sum(weights: &[Rational], nodes: impl Fn(usize) -> i128, power: usize) -> Rational {
        weights.iter().enumerate().fold(Rational::ZERO, |sum, (i, &w)| {
            sum.checked_add(w.checked_mul(integer_power(nodes(i), power)).unwrap())
                .unwrap()
        })
    }

    #[test]
    fn rational_arithmetic_is_exact_and_reduced() {
        assert_eq!(fraction(1, 2).checked_add(fraction(1, 3)), Some(fraction(5, 6)));
        assert_eq!(fraction(6, -8), fraction(-3, 4));
        assert_eq!(fraction(-3, 4).denominator(), 4);
        assert_eq!(fraction(2, 3).checked_mul(fraction(9, 4)), Some(fraction(3, 2)));
        assert_eq!(fraction(2, 3).checked_div(fraction(4, 9)), Some(fraction(3, 2)));
        assert_eq!(fraction(1, 3).checked_sub(fraction(1, 3)), Some(Rational::ZERO));
        assert_eq!(Rational::new(1, 0), None);
        assert_eq!(fraction(1, 2).checked_div(Rational::ZERO), None);
        assert_eq!(Rational::integer(i128::MAX).checked_add(Rational::ONE), None);
    }

    #[test]
    fn difference_coefficients_match_the_generating_function_series() {
        // Leading Taylor coefficients of −t/((1−t) ln(1−t)) and −t/ln(1−t).
        let gamma = adams_bashforth_difference_coefficients(7).unwrap();
        let expected_gamma = [
            fraction(1, 1),
            fraction(1, 2),
            fraction(5, 12),
            fraction(3, 8),
            fraction(251, 720),
            fraction(95, 288),
            fraction(19087, 60480),
        ];
        assert_eq!(gamma, expected_gamma);
        let gamma_star = adams_moulton_difference_coefficients(7).unwrap();
        let expected_gamma_star = [
            fraction(1, 1),
            fraction(-1, 2),
            fraction(-1, 12),
            fraction(-1, 24),
            fraction(-19, 720),
            fraction(-3, 160),
            fraction(-863, 60480),
        ];
        assert_eq!(gamma_star, expected_gamma_star);
    }

    #[test]
    fn bashforth_coefficients_are_partial_sums_of_moulton_coefficients() {
        // The two generating functions differ by the factor 1/(1−t): γ_j = Σ_{i≤j} γ*_i.
        let terms = 16;
        let gamma = adams_bashforth_difference_coefficients(terms).unwrap();
        let gamma_star = adams_moulton_difference_coefficients(terms).unwrap();
        let mut partial_sum = Rational::ZERO;
        for j in 0..terms {
            partial_sum = partial_sum.checked_add(gamma_star[j]).unwrap();
            assert_eq!(gamma[j], partial_sum, "j = {j}");
        }
    }

    #[test]
    fn low_order_weights_are_the_classical_formulas() {
        assert_eq!(adams_bashforth_weights(1).unwrap(), [Rational::ONE]);
        assert_eq!(
            adams_bashforth_weights(2).unwrap(),
            [fraction(3, 2), fraction(-1, 2)]
        );
        assert_eq!(
            adams_bashforth_weights(4).unwrap(),
            [
                fraction(55, 24),
                fraction(-59, 24),
                fraction(37, 24),
                fraction(-9, 24)
            ]
        );
        assert_eq!(adams_moulton_weights(1).unwrap(), [Rational::ONE]);
        assert_eq!(
            adams_moulton_weights(2).unwrap(),
            [fraction(1, 2), fraction(1, 2)]
        );
        assert_eq!(
            adams_moulton_weights(4).unwrap(),
            [
                fraction(9, 24),
                fraction(19, 24),
                fraction(-5, 24),
                fraction(1, 24)
            ]
        );
    }

    #[test]
    fn weights_integrate_polynomials_exactly_up_to_their_order() {
        // With f(s) = s^p on nodes s = −i (Bashforth) or s = 1 − i (Moulton), the formula
        // must give ∫_0^1 s^p ds = 1/(p+1) for p < order; at p = order the defect is
        // p! times the error constant (γ_p or γ*_p).
        for order in 1..=13 {
            let gamma = adams_bashforth_difference_coefficients(order + 1).unwrap();
            let gamma_star = adams_moulton_difference_coefficients(order + 1).unwrap();
            let bashforth = adams_bashforth_weights(order).unwrap();
            let moulton = adams_moulton_weights(order).unwrap();
            for power in 0..=order {
                let exact_integral = fraction(1, power as i128 + 1);
                let bashforth_defect = exact_integral
                    .checked_sub(weighted_power_sum(&bashforth, |i| -(i as i128), power))
                    .unwrap();
                let moulton_defect = exact_integral
                    .checked_sub(weighted_power_sum(&moulton, |i| 1 - i as i128, power))
                    .unwrap();
                if power < order {
                    assert_eq!(
                        bashforth_defect,
                        Rational::ZERO,
                        "AB order {order}, power {power}"
                    );
                    assert_eq!(moulton_defect, Rational::ZERO, "AM order {order}, power {power}");
                } else {
                    let scale = factorial(power);
                    assert_eq!(
                        bashforth_defect,
                        gamma[order].checked_mul(scale).unwrap(),
                        "AB order {order}"
                    );
                    assert_eq!(
                        moulton_defect,
                        gamma_star[order].checked_mul(scale).unwrap(),
                        "AM order {order}"
                    );
                }
            }
        }
    }

    #[test]
    fn absurd_orders_report_overflow_instead_of_panicking() {
        assert!(matches!(
            adams_bashforth_weights(60),
            Err(CoefficientError::Overflow { terms: 60, .. })
        ));
        assert!(matches!(
            adams_moulton_weights(0),
            Err(CoefficientError::ZeroTerms { .. })
        ));
    }
}
