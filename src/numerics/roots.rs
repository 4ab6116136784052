//! Bracketed root finding by bisection: the one search used wherever a sign change of a
//! continuous function has been bracketed (the Cassini states of `equ:csavant`, the harmonic
//! balance beyond `equ:libfor`, the circular-orbit radius, the swap epochs of the orbital
//! representation, the Gauss–Radau nodes of the ephemeris integrator).
//!
//! One halving loop ([`bisect_by`]) stops after the given number of halvings or when the
//! bracket is two adjacent floating-point numbers (further halvings would not move it); the
//! caller says on which side of each midpoint the root lies. [`bisect`] places it by the sign
//! of the function and stops at an exact zero; the caller chooses what to return from the
//! final bracket ([`Bisected::midpoint`] or [`Bisected::end_with_smaller_residual`]). Where a
//! search must keep its own rule at an exact zero (a zero counted on one side), it calls
//! [`bisect_by`] with that rule, so no result depends on which loop it runs in.

/// An interval `lo < hi` with the function's values at its ends, of opposite signs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bracket {
    pub lo: f64,
    pub hi: f64,
    pub f_lo: f64,
    pub f_hi: f64,
}

/// What a bisection ends with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bisected {
    /// A point where the function is exactly zero.
    Root(f64),
    /// The last bracket.
    Bracket(Bracket),
}

impl Bisected {
    /// The exact root, or the midpoint of the last bracket.
    pub fn midpoint(&self) -> f64 {
        match *self {
            Bisected::Root(x) => x,
            Bisected::Bracket(b) => 0.5 * (b.lo + b.hi),
        }
    }

    /// The exact root, or the end of the last bracket with the smaller |f|.
    pub fn end_with_smaller_residual(&self) -> f64 {
        match *self {
            Bisected::Root(x) => x,
            Bisected::Bracket(b) => {
                if b.f_lo.abs() <= b.f_hi.abs() {
                    b.lo
                } else {
                    b.hi
                }
            }
        }
    }
}

/// Halvings enough to shrink any finite bracket to adjacent floating-point numbers.
pub const FULL_PRECISION_HALVINGS: u32 = 200;

/// Which end of the bracket a midpoint replaces, or that it is the root.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Halving {
    /// The root is above the midpoint: it becomes `lo`.
    Lower,
    /// The root is below the midpoint: it becomes `hi`.
    Upper,
    /// The midpoint is the root.
    Root,
}

/// The halving loop: at most `max_halvings` halvings of `lo < hi`, each midpoint placed by
/// `place` (which may fail; its error is passed on), stopping early at adjacent
/// floating-point ends. Returns the root found or the last `(lo, hi)`.
pub fn bisect_by<E>(
    mut lo: f64,
    mut hi: f64,
    max_halvings: u32,
    mut place: impl FnMut(f64) -> Result<Halving, E>,
) -> Result<Result<f64, (f64, f64)>, E> {
    for _ in 0..max_halvings {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        match place(mid)? {
            Halving::Lower => lo = mid,
            Halving::Upper => hi = mid,
            Halving::Root => return Ok(Ok(mid)),
        }
    }
    Ok(Err((lo, hi)))
}

/// Bisects `bracket` by the sign of `f` at most `max_halvings` times: a midpoint whose value
/// has the sign of `f_lo` replaces `lo`, any other replaces `hi`, and an exact zero ends the
/// search. `f` may fail (its error is passed on).
pub fn bisect<E>(
    bracket: Bracket,
    max_halvings: u32,
    mut f: impl FnMut(f64) -> Result<f64, E>,
) -> Result<Bisected, E> {
    let Bracket {
        lo,
        hi,
        mut f_lo,
        mut f_hi,
    } = bracket;
    let end = bisect_by(lo, hi, max_halvings, |mid| {
        let f_mid = f(mid)?;
        Ok(if f_mid == 0.0 {
            Halving::Root
        } else if f_mid.signum() == f_lo.signum() {
            f_lo = f_mid;
            Halving::Lower
        } else {
            f_hi = f_mid;
            Halving::Upper
        })
    })?;
    Ok(match end {
        Ok(root) => Bisected::Root(root),
        Err((lo, hi)) => Bisected::Bracket(Bracket { lo, hi, f_lo, f_hi }),
    })
}

/// The midpoint of the last bracket of a bisection that places each midpoint by comparing the
/// sign of `f` there with the sign of `f_lo` (equal: it replaces `lo`), an exact zero
/// included (it is placed by the sign of ±0 and the search goes on). `f` may fail.
pub fn midpoint_by_sign<E>(
    lo: f64,
    hi: f64,
    f_lo: f64,
    max_halvings: u32,
    mut f: impl FnMut(f64) -> Result<f64, E>,
) -> Result<f64, E> {
    let end = bisect_by(lo, hi, max_halvings, |mid| {
        Ok(if f(mid)?.signum() == f_lo.signum() {
            Halving::Lower
        } else {
            Halving::Upper
        })
    })?;
    let (lo, hi) = match end {
        Ok(root) => (root, root),
        Err(bracket) => bracket,
    };
    Ok(0.5 * (lo + hi))
}

/// [`midpoint_by_sign`] for a function that cannot fail.
pub fn sign_change_midpoint(lo: f64, hi: f64, f_lo: f64, max_halvings: u32, f: impl Fn(f64) -> f64) -> f64 {
    match midpoint_by_sign::<std::convert::Infallible>(lo, hi, f_lo, max_halvings, |x| Ok(f(x))) {
        Ok(x) => x,
        Err(never) => match never {},
    }
}

/// [`bisect`] for a function that cannot fail.
pub fn bisect_infallible(bracket: Bracket, max_halvings: u32, f: impl Fn(f64) -> f64) -> Bisected {
    match bisect::<std::convert::Infallible>(bracket, max_halvings, |x| Ok(f(x))) {
        Ok(b) => b,
        Err(never) => match never {},
    }
}

/// The bracket `[lo, hi]` of `f` (evaluating both ends).
pub fn bracket_of(lo: f64, hi: f64, f: impl Fn(f64) -> f64) -> Bracket {
    Bracket {
        lo,
        hi,
        f_lo: f(lo),
        f_hi: f(hi),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_square_root_of_two_to_adjacent_floats() {
        let f = |x: f64| x * x - 2.0;
        let b = bisect_infallible(bracket_of(1.0, 2.0, f), FULL_PRECISION_HALVINGS, f);
        let Bisected::Bracket(last) = b else {
            panic!("√2 is not a float: {b:?}")
        };
        assert_eq!(last.hi, last.lo.next_up(), "bracket not exhausted: {last:?}");
        assert!((b.end_with_smaller_residual() - std::f64::consts::SQRT_2).abs() <= f64::EPSILON);
    }

    #[test]
    fn an_exact_root_on_a_midpoint_is_returned() {
        let f = |x: f64| x - 0.75;
        assert_eq!(
            bisect_infallible(bracket_of(0.0, 1.0, f), 10, f),
            Bisected::Root(0.75)
        );
    }

    #[test]
    fn the_halving_budget_bounds_the_width() {
        let f = |x: f64| x.cos();
        let b = bisect_infallible(bracket_of(1.0, 2.0, f), 10, f);
        let Bisected::Bracket(last) = b else { panic!() };
        assert_eq!(last.hi - last.lo, 1.0 / 1024.0);
        assert!(last.f_lo > 0.0 && last.f_hi < 0.0);
        assert!((b.midpoint() - std::f64::consts::FRAC_PI_2).abs() < 1e-3);
    }

    #[test]
    fn a_placing_rule_that_counts_zero_as_lower_walks_past_it() {
        // f(x) = x − 0.75 is exactly 0 at the second midpoint; counted as `Lower`, the search
        // goes on above it and ends on the adjacent float.
        let end = bisect_by::<()>(0.0, 1.0, FULL_PRECISION_HALVINGS, |x| {
            Ok(if x - 0.75 > 0.0 {
                Halving::Upper
            } else {
                Halving::Lower
            })
        });
        let (lo, hi) = end.unwrap().unwrap_err();
        assert_eq!((lo, hi), (0.75, 0.75_f64.next_up()));
    }

    #[test]
    fn an_error_of_the_function_is_passed_on() {
        let r = bisect(bracket_of(0.0, 1.0, |x| x - 0.3), 50, |x| {
            if x < 0.5 {
                Err(x)
            } else {
                Ok(x - 0.3)
            }
        });
        assert_eq!(r, Err(0.25));
    }
}
