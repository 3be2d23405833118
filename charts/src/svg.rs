//! The SVG writer's small pieces: number formatting, escaping, the document wrapper.

use std::fmt;

/// Estimated advance of one character of the 12 px chart font. Wide enough for DejaVu Sans
/// (digits 0.64 em), the font most Linux renderers substitute for Helvetica/Arial, so that labels
/// laid out with it do not collide in any of the renderers the charts are viewed with.
pub(crate) const CHAR_W: f64 = 7.7;

/// The font of every chart. The family list ends in the generic `sans-serif`; [`crate::save`]
/// maps that to a font installed on the machine for PNG and PDF.
pub(crate) const FONT: &str =
    r#"font-family="Helvetica, Arial, 'DejaVu Sans', sans-serif" font-size="12""#;

/// A number with at most two decimals, shortest form.
pub(crate) struct N(pub(crate) f64);
impl fmt::Display for N {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "{}", (self.0 * 100.0).round() / 100.0 + 0.0)
    }
}

/// Escapes the XML special characters.
pub(crate) fn esc(s: &str) -> String {
    let r = s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;");
    r.replace('"', "&quot;").replace('\'', "&#39;")
}

/// A usable chart size: non-finite sizes take the default, tiny ones are raised.
pub(crate) fn size(w: f64, h: f64) -> (f64, f64) {
    let ok = |v: f64, d: f64, min: f64| if v.is_finite() { v.max(min) } else { d };
    (ok(w, 640.0, 160.0), ok(h, 440.0, 120.0))
}

/// A standalone SVG document of this size around `body`.
pub(crate) fn document((w, h): (f64, f64), body: &str) -> String {
    let (w, h) = (N(w), N(h));
    format!("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" {FONT}>\n{body}</svg>\n")
}

/// `x="…" y="…" width="…" height="…"`.
pub(crate) fn rect_attrs(x: f64, y: f64, w: f64, h: f64) -> String {
    format!(r#"x="{}" y="{}" width="{}" height="{}""#, N(x), N(y), N(w), N(h))
}

/// The number of characters a label takes, counting sub- and superscript digits as 0.75.
pub(crate) fn text_chars(s: &str) -> f64 {
    s.chars()
        .map(|c| {
            if "₀₁₂₃₄₅₆₇₈₉⁰¹²³⁴⁵⁶⁷⁸⁹".contains(c) {
                0.75
            } else {
                1.0
            }
        })
        .sum()
}
