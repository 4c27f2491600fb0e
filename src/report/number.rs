//! The text of every number the reports print: the terminal, the CSV files and the HTML page
//! call these and nothing else (a figure's tick labels too), so that one kind of number reads the
//! same everywhere.
//!
//! - [`fixed`]: `d` digits after the point, [`push_fixed`] the same appended fast (the CSV of a
//!   long trajectory or a map is mostly such numbers);
//! - [`sci`]: exponent form, `1.2346e-5`;
//! - [`fixed_or_sci`]: fixed inside a range of magnitudes, exponent form outside it;
//! - [`magnitude`], [`condition`]: a singular value and a condition number;
//! - [`significant`]: a number of significant digits;
//! - [`fixed_no_minus_zero`], [`trimmed`]: without `-0.000` and without trailing zeros;
//! - [`percent`]: a fraction in percent;
//!
//! The map's CSV is not display text but the map's data: it is written in Rust's shortest
//! round-trip form by [`crate::batch::map`], so that shards merge to the same bytes.
//!
//! [`push_fixed`] appends `v` with `d` digits after the point, byte for byte what
//! `format!("{v:.d$}")` writes, in a fraction of its time. The value `v = m 2^e` (`m` the 53-bit
//! significand) is scaled exactly in integers, `m 10^d 2^e`, and rounded to the nearest integer,
//! ties to even, as the standard library's exact formatting rounds the exact binary value. Values
//! it cannot scale within 64 bits (`|v| 10^d >= 2^64`), more than 18 digits, infinities and NaN go
//! to the standard library.

/// `v` with `d` digits after the point: `fixed(0.25, 3) == "0.250"`.
pub(crate) fn fixed(v: f64, d: usize) -> String {
    format!("{v:.d$}")
}

/// `v` in exponent form with `d` digits after the point of the significand:
/// `sci(1.23456e-5, 4) == "1.2346e-5"`.
pub(crate) fn sci(v: f64, d: usize) -> String {
    format!("{v:.d$e}")
}

/// [`fixed`] with `d` digits when `lo <= |v| < hi` or `v` is zero, else [`sci`] with `e` digits.
pub(crate) fn fixed_or_sci(v: f64, d: usize, e: usize, lo: f64, hi: f64) -> String {
    if v == 0.0 || (lo..hi).contains(&v.abs()) {
        fixed(v, d)
    } else {
        sci(v, e)
    }
}

/// A singular value: `0`, 6 decimals from 1e-3 up to 1e4, else 4 significant digits in exponent
/// form.
pub(crate) fn magnitude(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else {
        fixed_or_sci(v, 6, 3, 1e-3, 1e4)
    }
}

/// A condition number: 2 decimals below 1e4, exponent form from 1e4 on (and for NaN).
pub(crate) fn condition(k: f64) -> String {
    if k < 1e4 { fixed(k, 2) } else { sci(k, 3) }
}

/// `v` with `digits` significant digits: fixed from `1e-4` up to `1e6` (`0` for zero), else
/// exponent form.
pub(crate) fn significant(v: f64, digits: usize) -> String {
    let a = v.abs();
    if v == 0.0 {
        "0".into()
    } else if (1e-4..1e6).contains(&a) {
        let decimals = (digits as i32 - 1 - a.log10().floor() as i32).max(0) as usize;
        fixed(v, decimals)
    } else {
        sci(v, digits.saturating_sub(1))
    }
}

/// [`fixed`] without a minus sign on a value that prints as zero: `0.000000`, not `-0.000000`.
pub(crate) fn fixed_no_minus_zero(v: f64, d: usize) -> String {
    let s = fixed(v, d);
    match s.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_string(),
        _ => s,
    }
}

/// A number's text without trailing zeros after the point (nor the point itself): `2`, `0.25`;
/// `-0` becomes `0`.
pub(crate) fn trimmed(s: &str) -> String {
    if !s.contains('.') {
        return s.to_string();
    }
    let t = s.trim_end_matches('0').trim_end_matches('.');
    if t == "-0" { "0".into() } else { t.into() }
}

/// The fraction `x` in percent with `d` decimals (without the `%`): `percent(0.4291, 1) == "42.9"`.
pub(crate) fn percent(x: f64, d: usize) -> String {
    fixed(100.0 * x, d)
}

/// `10^d` for `d` in `0..=18`.
const POW10: [u64; 19] = {
    let mut p = [1u64; 19];
    let mut i = 1;
    while i < 19 {
        p[i] = p[i - 1] * 10;
        i += 1;
    }
    p
};

/// Appends `v` to `out` with `decimals` digits after the decimal point, exactly as
/// `write!(out, "{:.*}", decimals, v)` does (a `-` for negative values, `-0.0` included).
pub(crate) fn push_fixed(out: &mut Vec<u8>, v: f64, decimals: usize) {
    match scaled(v, decimals) {
        Some(q) => push_scaled(out, v.is_sign_negative(), q, decimals),
        None => {
            use std::io::Write as _;
            // Writing to a Vec cannot fail.
            let _ = write!(out, "{v:.decimals$}");
        }
    }
}

/// `round(|v| 10^decimals)` (ties to even) when it fits in 64 bits and `v` is finite.
fn scaled(v: f64, decimals: usize) -> Option<u64> {
    if !v.is_finite() || decimals >= POW10.len() {
        return None;
    }
    let bits = v.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1u64 << 52) - 1);
    let (m, e) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1u64 << 52), biased - 1075)
    };
    // m 10^d < 2^53 10^18 < 2^113: exact in 128 bits.
    let num = u128::from(m) * u128::from(POW10[decimals]);
    let q = if e >= 0 {
        // |v| >= 2^52: an integer; only small shifts fit.
        if e > 10 {
            return None;
        }
        num << e
    } else {
        let k = e.unsigned_abs();
        if k >= 114 {
            // num < 2^113 <= 2^(k-1): below one half, rounds to zero.
            0
        } else {
            let q = num >> k;
            let rem = num - (q << k);
            let half = 1u128 << (k - 1);
            if rem > half || (rem == half && q & 1 == 1) {
                q + 1
            } else {
                q
            }
        }
    };
    u64::try_from(q).ok()
}

/// The two-digit numbers `00` to `99`, as text.
const PAIRS: [u8; 200] = {
    let mut t = [0u8; 200];
    let mut i = 0;
    while i < 100 {
        t[2 * i] = b'0' + (i / 10) as u8;
        t[2 * i + 1] = b'0' + (i % 10) as u8;
        i += 1;
    }
    t
};

/// Appends `-`(if `negative`) `q / 10^d` `.` `q % 10^d` (zero-padded to `d` digits).
fn push_scaled(out: &mut Vec<u8>, negative: bool, q: u64, decimals: usize) {
    // A sign, 20 digits of a u64 (at least decimals + 1 of them) and the point.
    const END: usize = 23;
    let mut buf = [b'0'; END + 1];
    let mut at = END;
    let mut rest = q;
    // Two digits at a time (divisions by a constant), right to left.
    while rest >= 100 {
        let pair = (rest % 100) as usize;
        rest /= 100;
        at -= 2;
        buf[at..at + 2].copy_from_slice(&PAIRS[2 * pair..2 * pair + 2]);
    }
    if rest >= 10 {
        at -= 2;
        buf[at..at + 2].copy_from_slice(&PAIRS[2 * rest as usize..2 * rest as usize + 2]);
    } else {
        at -= 1;
        buf[at] = b'0' + rest as u8;
    }
    // Zero-padded (buf holds '0's) to one digit before the point.
    at = at.min(END - decimals - 1);
    if decimals > 0 {
        // The fraction one place right, the point before it.
        buf.copy_within(END - decimals..END, END - decimals + 1);
        buf[END - decimals] = b'.';
    }
    if negative {
        at -= 1;
        buf[at] = b'-';
    }
    let end = if decimals > 0 { END + 1 } else { END };
    out.extend_from_slice(&buf[at..end]);
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn fixed(v: f64, d: usize) -> String {
        let mut s = Vec::new();
        push_fixed(&mut s, v, d);
        String::from_utf8(s).unwrap()
    }

    fn check(v: f64, d: usize) {
        assert_eq!(
            fixed(v, d),
            format!("{v:.d$}"),
            "v = {v:e} ({:#x}), d = {d}",
            v.to_bits()
        );
    }

    #[test]
    fn equals_the_standard_library_on_edge_cases() {
        let values = [
            0.0,
            -0.0,
            0.5,
            1.5,
            2.5,
            -2.5,
            0.125,
            0.375,
            1e-7,
            -1e-7,
            0.0005,
            0.00049999999999999,
            9.9999995,
            0.9999999,
            -0.9999996,
            123456.5,
            1e15,
            4503599627370496.0,
            9007199254740993.0,
            1.8e19,
            1e300,
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            std::f64::consts::PI,
            -std::f64::consts::E,
        ];
        for v in values {
            for d in 0..=20 {
                check(v, d);
            }
        }
    }

    #[test]
    fn equals_the_standard_library_on_exact_ties() {
        // k / 2^j with few bits: exact decimal ties at some number of digits.
        for j in 1..12 {
            for k in 0..300_i32 {
                let v = f64::from(2 * k + 1) / f64::from(1 << j);
                for d in 0..8 {
                    check(v, d);
                    check(-v, d);
                }
            }
        }
        // Decimal-looking values, near the rounding boundary in binary.
        for i in 0..100_000_i32 {
            let v = f64::from(i) * 0.0005;
            for d in [3, 4, 6] {
                check(v, d);
            }
        }
    }

    #[test]
    fn the_named_forms() {
        assert_eq!(fixed(0.25, 3), "0.250");
        assert_eq!(sci(1.23456e-5, 4), "1.2346e-5");
        assert_eq!(fixed_or_sci(0.0, 4, 4, 1e-3, 1e5), "0.0000");
        assert_eq!(fixed_or_sci(2.5e-4, 4, 4, 1e-3, 1e5), "2.5000e-4");
        assert_eq!(fixed_or_sci(76.73541, 4, 4, 1e-3, 1e5), "76.7354");
        assert_eq!(magnitude(0.0), "0");
        assert_eq!(magnitude(1.7258581), "1.725858");
        assert_eq!(magnitude(2e-9), "2.000e-9");
        assert_eq!(condition(5.8612), "5.86");
        assert_eq!(condition(12346.0), "1.235e4");
        assert_eq!(condition(f64::NAN), "NaN");
        assert_eq!(significant(0.123456789, 6), "0.123457");
        assert_eq!(significant(1234.56789, 6), "1234.57");
        assert_eq!(significant(-2.5e-7, 6), "-2.50000e-7");
        assert_eq!(significant(0.0, 6), "0");
        assert_eq!(fixed_no_minus_zero(-1e-9, 6), "0.000000");
        assert_eq!(fixed_no_minus_zero(-0.5, 1), "-0.5");
        assert_eq!(trimmed("2.000000"), "2");
        assert_eq!(trimmed("0.250000"), "0.25");
        assert_eq!(trimmed("-0.000"), "0");
        assert_eq!(trimmed("120"), "120");
        assert_eq!(percent(0.4291, 1), "42.9");
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(20_000))]
        #[test]
        fn equals_the_standard_library_on_random_bits(bits in any::<u64>(), d in 0usize..12) {
            let v = f64::from_bits(bits);
            prop_assert_eq!(fixed(v, d), format!("{v:.d$}"));
        }

        #[test]
        fn equals_the_standard_library_on_random_values(v in -1e7f64..1e7, d in 0usize..10) {
            prop_assert_eq!(fixed(v, d), format!("{v:.d$}"));
        }
    }
}
