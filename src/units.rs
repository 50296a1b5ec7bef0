//! Numbers in messages: bounded precision, so a hostile value (`1e-300`, `1e308`) prints as a
//! short number instead of hundreds of digits.

/// `v` with at most 6 decimals (trailing zeros dropped) between 1e-4 and 1e9 in magnitude,
/// otherwise in scientific notation with at most 7 significant digits: `0.1`, `284.764502`,
/// `1e-300`, `1.5e308`, `-2`. Zero (also −0) is `0`; non-finite values are `NaN`, `inf`, `-inf`.
pub fn fmt_num(v: f64) -> String {
    if v.is_nan() {
        return "NaN".into();
    }
    if v.is_infinite() {
        return if v > 0.0 { "inf".into() } else { "-inf".into() };
    }
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if (1e-4..1e9).contains(&a) {
        let s = trim_zeros(&format!("{v:.6}"));
        // A value that rounds to zero at 6 decimals cannot occur here (|v| ≥ 1e-4).
        return s;
    }
    let s = format!("{v:.6e}");
    match s.split_once('e') {
        Some((mantissa, exp)) => format!("{}e{exp}", trim_zeros(mantissa)),
        None => s,
    }
}

/// A list of numbers, `[a, b, c]`, each with [`fmt_num`].
pub fn fmt_nums(vs: &[f64]) -> String {
    let parts: Vec<String> = vs.iter().map(|&v| fmt_num(v)).collect();
    format!("[{}]", parts.join(", "))
}

fn trim_zeros(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short_and_exact_enough() {
        assert_eq!(fmt_num(0.1), "0.1");
        assert_eq!(fmt_num(-2.0), "-2");
        assert_eq!(fmt_num(-0.0), "0");
        assert_eq!(fmt_num(284.764502), "284.764502");
        assert_eq!(fmt_num(1.0 / 3.0), "0.333333");
        assert_eq!(fmt_num(1e-300), "1e-300");
        assert_eq!(fmt_num(1e308), "1e308");
        assert_eq!(fmt_num(-1.25e-7), "-1.25e-7");
        assert_eq!(fmt_num(123456789012.0), "1.234568e11");
        assert_eq!(fmt_num(f64::NAN), "NaN");
        assert_eq!(fmt_num(f64::NEG_INFINITY), "-inf");
        assert_eq!(fmt_nums(&[1e308, 0.5, 0.0]), "[1e308, 0.5, 0]");
        // The shortest positive subnormal and the largest finite value stay short.
        assert!(fmt_num(f64::from_bits(1)).len() < 16);
        assert!(fmt_num(f64::MAX).len() < 16);
    }
}
