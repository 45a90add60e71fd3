//! Exact rational numbers for polynomial coefficients.

use std::fmt;
use std::ops::{Add, Mul, Neg, Sub};

/// An exact rational number `num / den`, always normalised (`den > 0`, coprime).
///
/// Stored in 64 bits (converting to `f64` is one instruction on the evaluation hot path);
/// arithmetic runs in 128 bits. The design equations' coefficients are small integers, so
/// leaving 64 bits would mean a defect, which is reported loudly rather than rounded.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Rational {
    num: i64,
    den: i64,
}

fn narrow(v: i128) -> i64 {
    i64::try_from(v).expect("rational coefficient beyond 64 bits")
}

fn gcd(mut a: i128, mut b: i128) -> i128 {
    a = a.abs();
    b = b.abs();
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

impl Rational {
    pub const ZERO: Rational = Rational { num: 0, den: 1 };
    pub const ONE: Rational = Rational { num: 1, den: 1 };

    /// `num / den`. Returns `None` for a zero denominator.
    pub fn new(num: i128, den: i128) -> Option<Rational> {
        if den == 0 {
            return None;
        }
        let g = gcd(num, den).max(1);
        let s = if den < 0 { -1 } else { 1 };
        Some(Rational { num: narrow(s * num / g), den: narrow(s * den / g) })
    }

    pub fn integer(n: i128) -> Rational {
        Rational { num: narrow(n), den: 1 }
    }

    pub fn numer(&self) -> i128 {
        self.num as i128
    }

    pub fn denom(&self) -> i128 {
        self.den as i128
    }

    pub fn is_zero(&self) -> bool {
        self.num == 0
    }

    pub fn is_integer(&self) -> bool {
        self.den == 1
    }

    pub fn to_f64(&self) -> f64 {
        if self.den == 1 { self.num as f64 } else { self.num as f64 / self.den as f64 }
    }

    pub fn abs(&self) -> Rational {
        Rational { num: self.num.abs(), den: self.den }
    }
}

impl Add for Rational {
    type Output = Rational;
    fn add(self, o: Rational) -> Rational {
        let (an, ad, bn, bd) = (self.num as i128, self.den as i128, o.num as i128, o.den as i128);
        if ad == 1 && bd == 1 {
            return Rational::integer(an + bn);
        }
        let g = gcd(ad, bd);
        let num = an * (bd / g) + bn * (ad / g);
        let den = ad / g * bd;
        Rational::new(num, den).unwrap_or(Rational::ZERO)
    }
}

impl Neg for Rational {
    type Output = Rational;
    fn neg(self) -> Rational {
        Rational { num: -self.num, den: self.den }
    }
}

impl Sub for Rational {
    type Output = Rational;
    fn sub(self, o: Rational) -> Rational {
        self + (-o)
    }
}

impl Mul for Rational {
    type Output = Rational;
    fn mul(self, o: Rational) -> Rational {
        let (an, ad, bn, bd) = (self.num as i128, self.den as i128, o.num as i128, o.den as i128);
        if ad == 1 && bd == 1 {
            return Rational::integer(an * bn);
        }
        let g1 = gcd(an, bd).max(1);
        let g2 = gcd(bn, ad).max(1);
        Rational { num: narrow((an / g1) * (bn / g2)), den: narrow((ad / g2) * (bd / g1)) }
    }
}

impl From<i64> for Rational {
    fn from(n: i64) -> Rational {
        Rational::integer(n as i128)
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.den == 1 { write!(f, "{}", self.num) } else { write!(f, "{}/{}", self.num, self.den) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arithmetic_is_exact_and_normalised() {
        let a = Rational::new(1, 3).unwrap();
        let b = Rational::new(1, 6).unwrap();
        assert_eq!(a + b, Rational::new(1, 2).unwrap());
        assert_eq!(a - b, b);
        assert_eq!(a * b, Rational::new(1, 18).unwrap());
        assert_eq!(Rational::new(2, -4).unwrap(), Rational::new(-1, 2).unwrap());
        assert_eq!(Rational::new(1, 0), None);
        assert_eq!((a - a), Rational::ZERO);
        assert_eq!(format!("{}", Rational::new(-3, 6).unwrap()), "-1/2");
    }
}
