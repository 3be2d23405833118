//! Axes: scales, automatic ranges, the alignment of twin axes, ticks and their labels.

use crate::svg::CHAR_W;

/// How an axis maps values to positions.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Scale {
    /// Linear, with "nice" ticks (steps of 1, 2 or 5 times a power of ten).
    #[default]
    Linear,
    /// Base-10 logarithmic, with a tick per decade labelled 10ⁿ and minor ticks at 2..9.
    Log10,
}

/// One axis of a chart.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// Axis title (plain text; Unicode such as `θ`, `R₂³` is welcome).
    pub label: String,
    /// Linear or log10.
    pub scale: Scale,
    /// Fixed range `(lo, hi)`; `None`, or an unusable range (not finite, `lo >= hi`, or `lo <= 0`
    /// on a log axis), takes it from the data: whole decades on log axes; on linear axes 5 %
    /// padding for [`crate::XyChart`]s, the exact extent for [`crate::CategoryMap`]s.
    pub range: Option<(f64, f64)>,
}

impl Axis {
    /// A linear axis with an automatic range.
    pub fn linear(label: impl Into<String>) -> Self {
        Axis { label: label.into(), scale: Scale::Linear, range: None }
    }
    /// A log10 axis with an automatic range.
    pub fn log10(label: impl Into<String>) -> Self {
        Axis { label: label.into(), scale: Scale::Log10, range: None }
    }
    /// The same axis with a fixed range.
    pub fn with_range(mut self, lo: f64, hi: f64) -> Self {
        self.range = Some((lo, hi));
        self
    }
    pub(crate) fn log(&self) -> bool {
        self.scale == Scale::Log10
    }

    /// The range in axis units (log10 on log axes); `pad` pads automatic linear ranges by 5 %.
    pub(crate) fn resolve(&self, data: impl Iterator<Item = f64>, pad: bool) -> Resolved {
        let t = |v| tr(self.log(), v);
        let (lo, hi) = data
            .filter_map(t)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
        let extent = (lo <= hi).then_some((lo, hi));
        let pad = if pad && !self.log() { 0.05 } else { 0.0 };
        if let Some((Some(a), Some(b))) = self.range.map(|(a, b)| (t(a), t(b))) {
            if a < b {
                return Resolved { range: (a, b), fixed: true, extent, pad };
            }
        }
        let range = if lo > hi {
            (0.0, 1.0)
        } else if self.log() {
            let (lo, hi) = ((lo + 1e-9).floor(), (hi - 1e-9).ceil());
            if lo < hi {
                (lo, hi)
            } else {
                (lo - 1.0, hi + 1.0)
            }
        } else if lo == hi {
            let d = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
            (lo - d, hi + d)
        } else {
            (lo - pad * (hi - lo), hi + pad * (hi - lo))
        };
        Resolved { range, fixed: false, extent, pad }
    }
}

/// A resolved axis range (axis units) with what it was made from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Resolved {
    pub(crate) range: (f64, f64),
    /// The user fixed it.
    pub(crate) fixed: bool,
    /// The data's extent in axis units, if any data can be placed.
    pub(crate) extent: Option<(f64, f64)>,
    /// Relative padding of automatic ranges.
    pub(crate) pad: f64,
}

impl Resolved {
    /// Where zero sits, as a fraction of the range from its low end; `None` outside the range.
    fn zero_at(&self) -> Option<f64> {
        let (lo, hi) = self.range;
        (lo <= 0.0 && hi >= 0.0).then(|| -lo / (hi - lo))
    }

    /// The smallest automatic range that holds the data (with its padding) and has zero at the
    /// fraction `f` of its height; `None` when there is none (e.g. negative data and `f = 0`).
    fn with_zero_at(&self, f: f64) -> Option<(f64, f64)> {
        let (dl, dh) = self.extent?;
        let p = self.pad * (dh - dl);
        // What the range must hold: the padded data and zero (data >= 0 needs no pad below 0).
        let need_lo = if dl < 0.0 { dl - p } else { 0.0 };
        let need_hi = if dh > 0.0 { dh + p } else { 0.0 };
        if f <= 0.0 {
            (need_lo == 0.0 && need_hi > 0.0).then_some((0.0, need_hi))
        } else if f >= 1.0 {
            (need_hi == 0.0 && need_lo < 0.0).then_some((need_lo, 0.0))
        } else {
            let k = f / (1.0 - f); // -lo / hi
            let hi = need_hi.max(-need_lo / k);
            (hi > 0.0).then_some((-k * hi, hi))
        }
    }
}

/// Twin vertical axes (both linear, both showing zero) aligned so that their zeros sit at the
/// same height: an automatic range is widened (or its padding below zero dropped) to put its
/// zero where the other axis has it; a fixed range is never changed. With two automatic ranges
/// the one whose zero sits lower is moved. Log axes, axes without zero in view, and two fixed
/// ranges are returned as they are.
pub(crate) fn align_zeros(a: Resolved, b: Resolved) -> ((f64, f64), (f64, f64)) {
    let unchanged = (a.range, b.range);
    let (Some(fa), Some(fb)) = (a.zero_at(), b.zero_at()) else { return unchanged };
    if (fa - fb).abs() < 1e-12 {
        return unchanged;
    }
    let move_a = match (a.fixed, b.fixed) {
        (true, true) => return unchanged,
        (false, true) => true,
        (true, false) => false,
        (false, false) => fa < fb,
    };
    if move_a {
        a.with_zero_at(fb).map_or(unchanged, |r| (r, b.range))
    } else {
        b.with_zero_at(fa).map_or(unchanged, |r| (a.range, r))
    }
}

/// The value in axis units (log10 on log axes), if it can be placed.
pub(crate) fn tr(log: bool, v: f64) -> Option<f64> {
    let t = if log { v.log10() } else { v }; // log10 is NaN below 0 and -inf at 0
    t.is_finite().then_some(t)
}

/// Affine map from axis units `[lo, hi]` to pixels `[p0, p1]`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Scaler {
    pub(crate) log: bool,
    pub(crate) lo: f64,
    pub(crate) hi: f64,
    pub(crate) p0: f64,
    pub(crate) p1: f64,
}
impl Scaler {
    pub(crate) fn at(&self, t: f64) -> f64 {
        self.p0 + (t - self.lo) / (self.hi - self.lo) * (self.p1 - self.p0)
    }
    pub(crate) fn px(&self, v: f64) -> Option<f64> {
        tr(self.log, v).map(|t| self.at(t)).filter(|p| p.is_finite())
    }
}

/// A tick at `t` (axis units) with an optional label: SVG-ready text and its width in characters.
pub(crate) struct Tick {
    pub(crate) t: f64,
    pub(crate) label: Option<(String, f64)>,
}

/// The ticks of an axis of `len` px, labelled ones about `spacing` px apart.
pub(crate) fn ticks(axis: &Axis, (lo, hi): (f64, f64), len: f64, spacing: f64) -> Vec<Tick> {
    let mut out = Vec::new();
    let inside = |t: f64| t >= lo - 1e-9 * (hi - lo) && t <= hi + 1e-9 * (hi - lo);
    if !axis.log() {
        let raw = (hi - lo) / (len / spacing).clamp(2.0, 10.0);
        let mag = 10f64.powf(raw.log10().floor());
        let step = mag
            * [1.0, 2.0, 5.0, 10.0][[1.5, 3.5, 7.5].iter().filter(|&&c| raw / mag >= c).count()];
        let big = lo.abs().max(hi.abs());
        let dec = (-(step.log10() + 1e-9).floor()).clamp(0.0, 12.0) as usize;
        for k in ((lo / step - 1e-9).ceil() as i64)..=((hi / step + 1e-9).floor() as i64) {
            let v = k as f64 * step;
            let label =
                if !(1e-3..1e5).contains(&big) { sci(v) } else { plain(format!("{v:.dec$}")) };
            out.push(Tick { t: v, label: Some(label) });
        }
        return out;
    }
    // Every decade labelled (every n-th when crowded: decade labels are short, allow them closer
    // than linear ones) with minor ticks at 2..9 up to 12 decades; or, with about one decade in
    // view, the 1, 2, 5 multiples labelled.
    let decades = hi - lo > 1.5 && (hi + 1e-9).floor() > (lo - 1e-9).ceil();
    let every = ((1.0 + hi - lo) / (len / spacing / 0.5).max(2.0)).ceil().max(1.0) as i32;
    for k in lo.floor() as i32..=hi.floor() as i32 {
        for m in 1..=9 {
            let t = f64::from(k) + f64::from(m).log10();
            if !inside(t) || (decades && m > 1 && hi - lo > 12.0) {
                continue;
            }
            let v = f64::from(m) * 10f64.powi(k);
            let label = if decades {
                (m == 1 && k.rem_euclid(every) == 0).then(|| sup("", k))
            } else if !(1e-3..1e5).contains(&v) {
                [1, 2, 5].contains(&m).then(|| sci(v))
            } else {
                [1, 2, 5].contains(&m).then(|| plain(format!("{v:.*}", (-k).max(0) as usize)))
            };
            out.push(Tick { t, label });
        }
    }
    out
}

/// A plain number label: no negative zero, a true minus sign.
pub(crate) fn plain(s: String) -> (String, f64) {
    let s = if s.trim_start_matches(['-', '0', '.']).is_empty() { s.replace('-', "") } else { s };
    let s = s.replace('-', "\u{2212}");
    let n = s.chars().count() as f64;
    (s, n)
}

/// `base` followed by 10 to the power `e`, the exponent as a superscript.
pub(crate) fn sup(base: &str, e: i32) -> (String, f64) {
    let es = e.to_string().replace('-', "\u{2212}");
    let n = base.chars().count() as f64 + 2.0 + 0.75 * es.chars().count() as f64;
    (format!(r#"{base}10<tspan dy="-0.45em" font-size="75%">{es}</tspan>"#), n)
}

/// `m×10ᵉ` with at most three significant digits.
pub(crate) fn sci(v: f64) -> (String, f64) {
    if v == 0.0 {
        return plain("0".into());
    }
    let mut e = v.abs().log10().floor() as i32;
    let mut m = format!("{:.2}", v / 10f64.powi(e));
    if m.trim_start_matches('-').starts_with("10") {
        e += 1;
        m = format!("{:.2}", v / 10f64.powi(e));
    }
    match m.trim_end_matches('0').trim_end_matches('.') {
        "1" => sup("", e),
        "-1" => sup("\u{2212}", e),
        m => sup(&format!("{}×", m.replace('-', "\u{2212}")), e),
    }
}

/// The estimated width (px) of the widest label.
pub(crate) fn label_width(ticks: &[Tick]) -> f64 {
    ticks.iter().filter_map(|t| t.label.as_ref()).map(|l| l.1).fold(0.0, f64::max) * CHAR_W
}
