//! How a series looks: line, dashes, markers, fill, colour; and the marker shapes.

use crate::svg::{esc, N};
use std::fmt::Write as _;

/// Marker shapes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[allow(missing_docs)]
pub enum Marker {
    Circle,
    Square,
    Triangle,
    Diamond,
    Cross,
}

/// How a series is drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct Style {
    /// Join the points with a line.
    pub line: bool,
    /// Dashed line.
    pub dashed: bool,
    /// Line width in px.
    pub width: f64,
    /// Marker at each point, if any.
    pub marker: Option<Marker>,
    /// Marker size (radius) in px.
    pub marker_size: f64,
    /// Filled markers (otherwise open, white inside).
    pub filled: bool,
    /// Any SVG colour; `None` takes `PALETTE[series index % 10]`.
    pub color: Option<String>,
    /// Fill the polygon the points make (closed back to the first point) with this SVG colour,
    /// under the line; for shapes such as grains or a liquid region (see
    /// [`crate::XyChart::equal_aspect`] to keep circles round). A filled series is shown in the legend
    /// as a box of its fill colour.
    pub fill: Option<String>,
}

impl Default for Style {
    /// A solid 1.6 px line without markers, palette colour.
    fn default() -> Self {
        Style {
            line: true,
            dashed: false,
            width: 1.6,
            marker: None,
            marker_size: 3.5,
            filled: true,
            color: None,
            fill: None,
        }
    }
}

impl Style {
    /// A solid line.
    pub fn line() -> Self {
        Style::default()
    }
    /// Markers only.
    pub fn markers(m: Marker) -> Self {
        Style { line: false, marker: Some(m), ..Style::default() }
    }
    /// A line with markers.
    pub fn line_markers(m: Marker) -> Self {
        Style { marker: Some(m), ..Style::default() }
    }
    /// Dashed.
    pub fn dashed(mut self) -> Self {
        self.dashed = true;
        self
    }
    /// With this line width (px).
    pub fn width(mut self, w: f64) -> Self {
        self.width = w;
        self
    }
    /// With open (unfilled) markers.
    pub fn open(mut self) -> Self {
        self.filled = false;
        self
    }
    /// With this colour (any SVG colour: `"#0072B2"`, `"black"`).
    pub fn color(mut self, c: impl Into<String>) -> Self {
        self.color = Some(c.into());
        self
    }
    /// The polygon of the points filled with this colour.
    pub fn filled_with(mut self, c: impl Into<String>) -> Self {
        self.fill = Some(c.into());
        self
    }
    /// The dash pattern attribute (empty for solid lines), scaled with the line width.
    pub(crate) fn dash_attr(&self) -> String {
        if self.dashed {
            let (on, off) = (N(4.0 * self.width), N(2.5 * self.width));
            format!(" stroke-dasharray=\"{on} {off}\"")
        } else {
            String::new()
        }
    }
}

/// The fill and stroke of a marker group.
pub(crate) fn marker_paint(st: &Style, color: &str) -> String {
    let c = esc(color);
    let fill = if st.filled && st.marker != Some(Marker::Cross) { c.as_str() } else { "white" };
    format!(r#"fill="{fill}" stroke="{c}" stroke-width="1.2""#)
}

/// One marker of size `s` centred on `(x, y)`.
pub(crate) fn marker(out: &mut String, m: Marker, x: f64, y: f64, s: f64) {
    let shape: &[(f64, f64)] = match m {
        Marker::Circle => return w!(out, r#"<circle cx="{}" cy="{}" r="{}"/>"#, N(x), N(y), N(s)),
        Marker::Square => &[(-0.9, -0.9), (0.9, -0.9), (0.9, 0.9), (-0.9, 0.9)],
        Marker::Triangle => &[(0.0, -1.25), (1.1, 0.65), (-1.1, 0.65)],
        Marker::Diamond => &[(0.0, -1.3), (1.0, 0.0), (0.0, 1.3), (-1.0, 0.0)],
        Marker::Cross => &[(-1.0, -1.0), (1.0, 1.0), (-1.0, 1.0), (1.0, -1.0)],
    };
    *out += "<path d=\"";
    for (i, (u, v)) in shape.iter().enumerate() {
        let cmd = if i == 0 || (m == Marker::Cross && i == 2) { 'M' } else { 'L' };
        w!(out, "{cmd}{},{}", N(x + u * s), N(y + v * s));
    }
    *out += if m == Marker::Cross { "\"/>" } else { "Z\"/>" };
}
