//! Suction lists on the command line: `1000,2000,5000`, or a log-spaced range `MIN:MAX:N`
//! (`500:200000:100`), in Pa unless a `kPa` (or `Pa`, `MPa`) suffix follows.

/// Most suctions a `MIN:MAX:N` range may ask for.
pub const MAX_SUCTIONS: usize = 10_000_000;

/// Parses a suction list into Pa.
///
/// # Errors
/// A message naming the bad part (non-numbers, suctions <= 0, N < 1, MIN > MAX).
///
/// ```
/// use clikit::suction::parse;
/// assert_eq!(parse("1,2,5kPa").unwrap(), vec![1000.0, 2000.0, 5000.0]);
/// assert_eq!(parse("500Pa,2kPa").unwrap(), vec![500.0, 2000.0]);
/// let r = parse("100:10000:3").unwrap();
/// assert!((r[1] - 1000.0).abs() < 1e-9);
/// assert!(parse("0,1").is_err());
/// assert!(parse("1:1000:1000000000000").unwrap_err().contains("more than 10000000"));
/// ```
pub fn parse(text: &str) -> Result<Vec<f64>, String> {
    // A unit at the very end applies to every number without a unit of its own.
    let (body, global) = split_unit(text.trim());
    let global = global.unwrap_or(1.0);
    let num = |s: &str| -> Result<f64, String> {
        let (n, own) = split_unit(s.trim());
        let v: f64 =
            n.trim().parse().map_err(|_| format!("suction {s:?} in {text:?} is not a number"))?;
        let v = v * own.unwrap_or(global);
        if !(v > 0.0 && v.is_finite()) {
            return Err(format!("suction {s:?} in {text:?} must be finite and > 0"));
        }
        Ok(v)
    };
    let parts: Vec<&str> = body.split(':').collect();
    let out = match parts.len() {
        1 => body.split(',').map(num).collect::<Result<Vec<_>, _>>()?,
        3 => {
            let (lo, hi) = (num(parts[0])?, num(parts[1])?);
            let n: usize =
                parts[2].trim().parse().map_err(|_| format!("{text:?}: N is not a count"))?;
            if n > MAX_SUCTIONS {
                return Err(format!(
                    "{text:?}: N = {n} suctions is more than {MAX_SUCTIONS} (the list alone \
                     would not fit in memory)"
                ));
            }
            if n == 0 || hi < lo || (n == 1 && hi != lo) {
                return Err(format!(
                    "{text:?}: need MIN <= MAX and N >= 1 (N = 1 only for MIN = MAX)"
                ));
            }
            if n == 1 {
                vec![lo]
            } else {
                (0..n)
                    .map(|i| (lo.ln() + (hi.ln() - lo.ln()) * i as f64 / (n - 1) as f64).exp())
                    .collect()
            }
        }
        _ => return Err(format!("suction list {text:?}: use A,B,C or MIN:MAX:N")),
    };
    if out.is_empty() {
        return Err("empty suction list".into());
    }
    Ok(out)
}

/// Splits a trailing Pa / kPa / MPa (any case) off `s`: (rest, factor to Pa if a unit was there).
fn split_unit(s: &str) -> (&str, Option<f64>) {
    let l = s.to_ascii_lowercase();
    for (suffix, f) in [("mpa", 1e6), ("kpa", 1e3), ("pa", 1.0)] {
        if l.ends_with(suffix) {
            return (&s[..s.len() - suffix.len()], Some(f));
        }
    }
    (s, None)
}
