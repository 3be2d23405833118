//! XY charts: series of points against x and y (and optionally a right y2) axes.

use crate::axis::{align_zeros, Axis};
use crate::frame::{line_path, Frame, Rect, Spec};
use crate::legend::{LegendPos, Swatch};
use crate::style::{marker, marker_paint, Style};
use crate::svg::{document, esc, N};
use crate::PALETTE;
use std::fmt::Write as _;

/// A data series of an [`XyChart`].
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend label; an empty label leaves the series out of the legend (use it only for a series
    /// that another entry already explains, e.g. the second half of one curve).
    pub label: String,
    /// Points `(x, y)` in data units; unplaceable points are skipped and break the line.
    pub points: Vec<(f64, f64)>,
    /// Drawing style.
    pub style: Style,
    /// Plot against the secondary (right) y axis; ignored when the chart has none.
    pub right: bool,
}

impl Series {
    /// A series drawn as a line in the next palette colour.
    pub fn new(label: impl Into<String>, points: Vec<(f64, f64)>) -> Self {
        Series { label: label.into(), points, style: Style::default(), right: false }
    }
    /// With this style.
    pub fn style(mut self, style: Style) -> Self {
        self.style = style;
        self
    }
    /// Against the right y axis.
    pub fn right_axis(mut self) -> Self {
        self.right = true;
        self
    }
}

/// A chart of series against x and y (and optionally a right y2) axes.
///
/// With a right axis, the zeros of the two linear y axes are aligned (see
/// [`XyChart::align_zeros`]).
#[derive(Clone, Debug, PartialEq)]
pub struct XyChart {
    /// Title above the plot (may be empty).
    pub title: String,
    /// Horizontal axis.
    pub x: Axis,
    /// Left vertical axis.
    pub y: Axis,
    /// Optional right vertical axis, for the series flagged [`Series::right`].
    pub y2: Option<Axis>,
    /// The series, drawn in order.
    pub series: Vec<Series>,
    /// Text labels `(x, y, text)` in data units of the x and left y axes.
    pub annotations: Vec<(f64, f64, String)>,
    /// Size in px (at least 160 × 120), without an outside legend ([`LegendPos::Right`],
    /// [`LegendPos::Below`]), which adds to it.
    pub width: f64,
    /// Size in px.
    pub height: f64,
    /// Legend position.
    pub legend: LegendPos,
    /// Light grid lines at the labelled ticks.
    pub grid: bool,
    /// Put the zeros of the left and right y axes at the same height (on by default): an
    /// automatic range is widened, or its padding below zero dropped, to match the other axis;
    /// a fixed range is never changed. Applies when both axes are linear and show zero.
    pub align_zeros: bool,
    /// One px per data unit on both axes (linear axes only): the automatic or fixed ranges are
    /// widened around their centre until the scales agree, so that circles stay round.
    pub equal_aspect: bool,
}

impl XyChart {
    /// An empty 640 × 440 chart with a grid and the legend at the top right.
    pub fn new(title: impl Into<String>, x: Axis, y: Axis) -> Self {
        XyChart {
            title: title.into(),
            x,
            y,
            y2: None,
            series: Vec::new(),
            annotations: Vec::new(),
            width: 640.0,
            height: 440.0,
            legend: LegendPos::TopRight,
            grid: true,
            align_zeros: true,
            equal_aspect: false,
        }
    }
    /// With one more series.
    pub fn with(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }
    /// The chart as a standalone SVG document.
    pub fn to_svg(&self) -> String {
        let (body, size) = self.body();
        document(size, &body)
    }

    /// The colour each series is drawn in.
    fn colors(&self) -> Vec<&str> {
        (self.series.iter().enumerate())
            .map(|(i, s)| s.style.color.as_deref().unwrap_or(PALETTE[i % PALETTE.len()]))
            .collect()
    }

    /// The drawing and its whole size.
    pub(crate) fn body(&self) -> (String, (f64, f64)) {
        let right = |s: &Series| s.right && self.y2.is_some();
        let ys = |r: bool| {
            let on = self.series.iter().filter(move |s| right(s) == r);
            on.flat_map(|s| s.points.iter().map(|p| p.1))
        };
        let xs = self.series.iter().flat_map(|s| s.points.iter().map(|p| p.0));
        let mut xr = self.x.resolve(xs, true).range;
        let yres = self.y.resolve(ys(false), true);
        let y2res = self.y2.as_ref().map(|a| a.resolve(ys(true), true));
        let (mut yr, y2r) = match (&self.y2, y2res) {
            (Some(a), Some(r2)) if self.align_zeros && !a.log() && !self.y.log() => {
                let (a, b) = align_zeros(yres, r2);
                (a, Some(b))
            }
            _ => (yres.range, y2res.map(|r| r.range)),
        };
        let colors = self.colors();
        let entries: Vec<_> = (self.series.iter().zip(&colors))
            .filter(|(s, _)| !s.label.is_empty())
            .map(|(s, c)| match &s.style.fill {
                Some(fill) => (Swatch::Box(fill.as_str()), s.label.as_str()),
                None => (Swatch::Line(&s.style, c), s.label.as_str()),
            })
            .collect();
        let spec = |xr, yr| Spec {
            size: (self.width, self.height),
            title: &self.title,
            x: (&self.x, xr),
            y: (&self.y, yr),
            y2: self.y2.as_ref().zip(y2r),
            legend: self.legend,
            entries: &entries,
            grid: self.grid,
        };
        let mut forced = None;
        if self.equal_aspect && !self.x.log() && !self.y.log() {
            // Twice: the ranges change the tick labels, which move the plot area a little.
            for _ in 0..2 {
                let p = Frame::plot_area(&spec(xr, yr));
                (xr, yr) = equal_scales(xr, yr, &p);
                forced = Some(p);
            }
            (xr, yr) = equal_scales(xr, yr, &forced.unwrap());
        }
        let (mut out, f) = Frame::draw(&spec(xr, yr), forced);
        for (i, (s, color)) in self.series.iter().zip(&colors).enumerate() {
            let (st, c) = (&s.style, esc(color));
            let ys = if right(s) { f.y2.unwrap_or(f.y) } else { f.y };
            let pts: Vec<_> = s.points.iter().map(|&(x, y)| f.x.px(x).zip(ys.px(y))).collect();
            if let Some(fill) = &st.fill {
                // The polygon (unplaceable points dropped), clipped by the plot area.
                let mut d = String::new();
                for (k, (x, y)) in pts.iter().flatten().enumerate() {
                    w!(d, "{}{},{}", if k == 0 { 'M' } else { 'L' }, N(*x), N(*y));
                }
                if !d.is_empty() {
                    let p = f.plot;
                    // An id from the drawing itself: the same chart gives the same document, and
                    // two panels of a figure do not share one.
                    let mut h = std::hash::DefaultHasher::new();
                    std::hash::Hash::hash(&(&d, self.title.as_str(), i), &mut h);
                    let clip = format!("clip-{:016x}", std::hash::Hasher::finish(&h));
                    w!(
                        out,
                        "<clipPath id=\"{clip}\"><rect {}/></clipPath>\n",
                        crate::svg::rect_attrs(p.x0, p.y0, p.x1 - p.x0, p.y1 - p.y0)
                    );
                    w!(out, "<path class=\"fill-{i}\" d=\"{d}Z\" fill=\"{}\" stroke=\"none\" clip-path=\"url(#{clip})\"/>\n", esc(fill));
                }
            }
            let d = if st.line { line_path(&pts, &f.plot) } else { String::new() };
            if !d.is_empty() {
                let (sw, dash) = (N(st.width), st.dash_attr());
                let a = format!("fill=\"none\" stroke=\"{c}\" stroke-width=\"{sw}\"{dash}");
                w!(out, "<path class=\"series-{i}\" d=\"{d}\" {a} stroke-linejoin=\"round\"/>\n");
            }
            if let Some(m) = st.marker {
                w!(out, "<g class=\"markers-{i}\" {}>", marker_paint(st, color));
                for (x, y) in pts.into_iter().flatten().filter(|&p| f.plot.contains(p)) {
                    marker(&mut out, m, x, y, st.marker_size);
                }
                out += "</g>\n";
            }
        }
        for (x, y, text) in &self.annotations {
            if let Some((x, y)) = f.x.px(*x).zip(f.y.px(*y)).filter(|&p| f.plot.contains(p)) {
                let (x, y, t) = (N(x + 4.0), N(y - 4.0), esc(text));
                w!(out, "<text class=\"annotation\" x=\"{x}\" y=\"{y}\">{t}</text>\n");
            }
        }
        f.finish(&mut out, &entries);
        (out, (f.w, f.h))
    }
}

/// The ranges widened around their centres so that both axes have the same px per unit on `p`.
fn equal_scales(xr: (f64, f64), yr: (f64, f64), p: &Rect) -> ((f64, f64), (f64, f64)) {
    let (pw, ph) = (p.x1 - p.x0, p.y1 - p.y0);
    let (sx, sy) = (pw / (xr.1 - xr.0), ph / (yr.1 - yr.0));
    let widen = |(lo, hi): (f64, f64), span: f64| {
        let c = 0.5 * (lo + hi);
        (c - 0.5 * span, c + 0.5 * span)
    };
    if sx > sy {
        (widen(xr, pw / sy), yr)
    } else {
        (xr, widen(yr, ph / sx))
    }
}
