//! Publication-quality charts as SVG, for every binary of the workspace: XY charts (lines and
//! markers, linear or log10 axes, an optional secondary y axis on the right, text annotations),
//! category maps (rectangular cells coloured by category, e.g. solver stability maps) and figures
//! that lay several of them out as panels of one document.
//!
//! # Design
//!
//! The SVG is written by hand and the crate has **no dependencies** (std only). Text is left to the
//! viewer to render (generic `Helvetica, Arial, sans-serif` font), so no font files are bundled and
//! label widths are estimated, not measured. Raster output (PNG) is left to external converters,
//! e.g. `rsvg-convert figure.svg -o figure.png`.
//!
//! Coordinates are exact: every data point is mapped with the same affine map (in log10 space on
//! log axes), lines are clipped to the plot area by the crate (no huge coordinates reach the
//! viewer), and a point that cannot be placed (a non-finite coordinate, or a non-positive value on
//! a log axis) is skipped and breaks the line there; it is never drawn at a bogus position.
//! Nothing panics: unusable ranges fall back to automatic ones, tiny sizes are raised.
//!
//! # Example
//!
//! ```
//! use charts::{Axis, Marker, Series, Style, XyChart};
//!
//! let chart = XyChart::new("Retention curve", Axis::log10("suction H"), Axis::linear("saturation"))
//!     .with(Series::new("drainage", vec![(1.0, 0.9), (10.0, 0.5), (100.0, 0.1)])
//!         .style(Style::line_markers(Marker::Circle)));
//! let svg = chart.to_svg();
//! assert!(svg.starts_with("<svg") && svg.contains(">drainage</text>"));
//! // charts::save_svg("retention.svg", &svg)?;
//! ```

#![deny(missing_docs)]

use std::fmt::{self, Write as _};
use std::io;
use std::path::Path;

/// Default series and category colours, assigned in order: the Okabe–Ito colour-blind-safe set
/// (its yellow dropped, too pale on white) completed with three colours of Paul Tol's schemes.
pub const PALETTE: [&str; 10] = [
    "#0072B2", "#D55E00", "#009E73", "#E69F00", "#CC79A7", "#56B4E9", "#000000", "#882255",
    "#999933", "#332288",
];

/// `write!` into a `String`, which cannot fail.
macro_rules! w {
    ($($t:tt)*) => {{
        let _ = write!($($t)*);
    }};
}

const CHAR_W: f64 = 6.6; // estimated width of one 12 px character
const FONT: &str = r#"font-family="Helvetica, Arial, sans-serif" font-size="12""#;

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
    /// Axis title (plain text).
    pub label: String,
    /// Linear or log10.
    pub scale: Scale,
    /// Fixed range `(lo, hi)`; `None`, or an unusable range (not finite, `lo >= hi`, or `lo <= 0`
    /// on a log axis), takes it from the data: whole decades on log axes; on linear axes 5 %
    /// padding for [`XyChart`]s, the exact extent for [`CategoryMap`]s.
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
    fn log(&self) -> bool {
        self.scale == Scale::Log10
    }
    /// The range in axis units (log10 on log axes); `pad` pads automatic linear ranges by 5 %.
    fn resolve(&self, data: impl Iterator<Item = f64>, pad: bool) -> (f64, f64) {
        let t = |v| tr(self.log(), v);
        if let Some((Some(a), Some(b))) = self.range.map(|(a, b)| (t(a), t(b))) {
            if a < b {
                return (a, b);
            }
        }
        let (lo, hi) = data
            .filter_map(t)
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| (l.min(v), h.max(v)));
        if lo > hi {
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
            let pad = if pad { 0.05 * (hi - lo) } else { 0.0 };
            (lo - pad, hi + pad)
        }
    }
}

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
}

/// A data series of an [`XyChart`].
#[derive(Clone, Debug, PartialEq)]
pub struct Series {
    /// Legend label; an empty label leaves the series out of the legend.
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

/// Where the legend goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LegendPos {
    /// Inside the plot area, top left corner.
    TopLeft,
    /// Inside the plot area, top right corner.
    TopRight,
    /// Inside the plot area, bottom left corner.
    BottomLeft,
    /// Inside the plot area, bottom right corner.
    BottomRight,
    /// Outside, right of the plot area (and of the right axis).
    Right,
    /// No legend.
    Hidden,
}

/// A chart of series against x and y (and optionally a right y2) axes.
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
    /// Size in px (at least 160 × 120).
    pub width: f64,
    /// Size in px.
    pub height: f64,
    /// Legend position.
    pub legend: LegendPos,
    /// Light grid lines at the labelled ticks.
    pub grid: bool,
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
        }
    }
    /// With one more series.
    pub fn with(mut self, s: Series) -> Self {
        self.series.push(s);
        self
    }
    /// The chart as a standalone SVG document.
    pub fn to_svg(&self) -> String {
        document(size(self.width, self.height), &self.body())
    }

    fn body(&self) -> String {
        let right = |s: &Series| s.right && self.y2.is_some();
        let ys = |r: bool| {
            let on = self.series.iter().filter(move |s| right(s) == r);
            on.flat_map(|s| s.points.iter().map(|p| p.1))
        };
        let xr =
            self.x.resolve(self.series.iter().flat_map(|s| s.points.iter().map(|p| p.0)), true);
        let y2 = self.y2.as_ref().map(|a| (a, a.resolve(ys(true), true)));
        let colors: Vec<&str> = (self.series.iter().enumerate())
            .map(|(i, s)| s.style.color.as_deref().unwrap_or(PALETTE[i % PALETTE.len()]))
            .collect();
        let entries: Vec<_> = (self.series.iter().zip(&colors))
            .filter(|(s, _)| !s.label.is_empty())
            .map(|(s, c)| (Swatch::Line(&s.style, c), s.label.as_str()))
            .collect();
        let (x, y) = ((&self.x, xr), (&self.y, self.y.resolve(ys(false), true)));
        let size = (self.width, self.height);
        let (mut out, f) =
            Frame::draw(size, &self.title, x, y, y2, self.legend, &entries, self.grid);
        for (i, (s, color)) in self.series.iter().zip(&colors).enumerate() {
            let (st, c) = (&s.style, esc(color));
            let ys = if right(s) { f.y2.unwrap_or(f.y) } else { f.y };
            let pts: Vec<_> = s.points.iter().map(|&(x, y)| f.x.px(x).zip(ys.px(y))).collect();
            let d = if st.line { line_path(&pts, &f.plot) } else { String::new() };
            if !d.is_empty() {
                let (sw, on, off) = (N(st.width), N(4.0 * st.width), N(2.5 * st.width));
                let dash = if st.dashed {
                    format!(" stroke-dasharray=\"{on} {off}\"")
                } else {
                    String::new()
                };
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
        f.finish(&mut out, self.legend, &entries);
        out
    }
}

/// One cell of a [`CategoryMap`]: the rectangle `[x0, x1] × [y0, y1]` in data units.
#[derive(Clone, Copy, Debug, PartialEq)]
#[allow(missing_docs)]
pub struct Cell {
    pub x0: f64,
    pub x1: f64,
    pub y0: f64,
    pub y1: f64,
    /// Index into [`CategoryMap::categories`].
    pub category: usize,
}

/// A map of rectangular cells coloured by category (e.g. where a solver converges, and how well).
#[derive(Clone, Debug, PartialEq)]
pub struct CategoryMap {
    /// Title above the plot (may be empty).
    pub title: String,
    /// Horizontal axis.
    pub x: Axis,
    /// Vertical axis.
    pub y: Axis,
    /// Category labels, listed in the legend.
    pub categories: Vec<String>,
    /// Category colours; missing entries take `PALETTE[index % 10]`.
    pub colors: Vec<String>,
    /// The cells; cells with an edge that cannot be placed on the axes are skipped.
    pub cells: Vec<Cell>,
    /// Size in px (at least 160 × 120).
    pub width: f64,
    /// Size in px.
    pub height: f64,
    /// Legend position.
    pub legend: LegendPos,
}

impl CategoryMap {
    /// An empty 640 × 440 map with these categories and the legend on the right.
    pub fn new(title: impl Into<String>, x: Axis, y: Axis, categories: &[&str]) -> Self {
        CategoryMap {
            title: title.into(),
            x,
            y,
            categories: categories.iter().map(|s| s.to_string()).collect(),
            colors: Vec::new(),
            cells: Vec::new(),
            width: 640.0,
            height: 440.0,
            legend: LegendPos::Right,
        }
    }
    /// Adds the cell `[x0, x1] × [y0, y1]` of this category.
    pub fn cell(&mut self, (x0, x1): (f64, f64), (y0, y1): (f64, f64), category: usize) {
        self.cells.push(Cell { x0, x1, y0, y1, category });
    }
    /// The map as a standalone SVG document.
    pub fn to_svg(&self) -> String {
        document(size(self.width, self.height), &self.body())
    }
    fn color(&self, i: usize) -> &str {
        self.colors.get(i).map_or(PALETTE[i % PALETTE.len()], String::as_str)
    }

    fn body(&self) -> String {
        let xr = self.x.resolve(self.cells.iter().flat_map(|c| [c.x0, c.x1]), false);
        let yr = self.y.resolve(self.cells.iter().flat_map(|c| [c.y0, c.y1]), false);
        let entries: Vec<_> = (self.categories.iter().enumerate())
            .map(|(i, l)| (Swatch::Box(self.color(i)), l.as_str()))
            .collect();
        let (x, y, size) = ((&self.x, xr), (&self.y, yr), (self.width, self.height));
        let (mut out, f) = Frame::draw(size, &self.title, x, y, None, self.legend, &entries, false);
        out += "<g shape-rendering=\"crispEdges\">\n";
        let p = &f.plot;
        for c in &self.cells {
            let (a, b, u, v) = (f.x.px(c.x0), f.x.px(c.x1), f.y.px(c.y0), f.y.px(c.y1));
            let (Some(a), Some(b), Some(u), Some(v)) = (a, b, u, v) else { continue };
            let (l, r) = (a.min(b).max(p.x0), a.max(b).min(p.x1));
            let (t, btm) = (u.min(v).max(p.y0), u.max(v).min(p.y1));
            if l < r && t < btm {
                let (r, fill) = (rect_attrs(l, t, r - l, btm - t), esc(self.color(c.category)));
                w!(out, "<rect class=\"cell\" {r} fill=\"{fill}\"/>\n");
            }
        }
        out += "</g>\n";
        f.finish(&mut out, self.legend, &entries);
        out
    }
}

/// A panel of a [`Figure`].
#[derive(Clone, Debug, PartialEq)]
#[allow(missing_docs)]
pub enum Panel {
    Xy(XyChart),
    Map(CategoryMap),
}

impl From<XyChart> for Panel {
    fn from(c: XyChart) -> Self {
        Panel::Xy(c)
    }
}
impl From<CategoryMap> for Panel {
    fn from(m: CategoryMap) -> Self {
        Panel::Map(m)
    }
}

impl Panel {
    fn size(&self) -> (f64, f64) {
        match self {
            Panel::Xy(c) => size(c.width, c.height),
            Panel::Map(m) => size(m.width, m.height),
        }
    }
}

/// Several panels laid out row by row in a grid of `columns` columns, under an overall title.
/// Each column is as wide as its widest panel, each row as tall as its tallest.
#[derive(Clone, Debug, PartialEq)]
pub struct Figure {
    /// Overall title (may be empty).
    pub title: String,
    /// Number of columns (0 is taken as 1).
    pub columns: usize,
    /// The panels, in reading order.
    pub panels: Vec<Panel>,
}

impl Figure {
    /// An empty figure.
    pub fn new(title: impl Into<String>, columns: usize) -> Self {
        Figure { title: title.into(), columns, panels: Vec::new() }
    }
    /// With one more panel.
    pub fn with(mut self, p: impl Into<Panel>) -> Self {
        self.panels.push(p.into());
        self
    }
    /// The figure as one SVG document (each panel in a translated `<g>`).
    pub fn to_svg(&self) -> String {
        let cols = self.columns.max(1);
        let rows = self.panels.len().div_ceil(cols);
        let (mut cw, mut rh) = (vec![0.0f64; cols], vec![0.0f64; rows]);
        for (i, p) in self.panels.iter().enumerate() {
            let (w, h) = p.size();
            cw[i % cols] = cw[i % cols].max(w);
            rh[i / cols] = rh[i / cols].max(h);
        }
        let top = if self.title.is_empty() { 0.0 } else { 40.0 };
        let (w, h) = (cw.iter().sum::<f64>().max(200.0), top + rh.iter().sum::<f64>());
        let mut out = format!("<rect width=\"{}\" height=\"{}\" fill=\"white\"/>\n", N(w), N(h));
        if !self.title.is_empty() {
            let (x, b) = (N(w / 2.0), r#"text-anchor="middle" font-size="18" font-weight="bold""#);
            w!(out, "<text x=\"{x}\" y=\"27\" {b}>{}</text>\n", esc(&self.title));
        }
        for (i, p) in self.panels.iter().enumerate() {
            let x: f64 = cw[..i % cols].iter().sum();
            let y = top + rh[..i / cols].iter().sum::<f64>();
            let body = match p {
                Panel::Xy(c) => c.body(),
                Panel::Map(m) => m.body(),
            };
            w!(out, "<g transform=\"translate({},{})\">\n{body}</g>\n", N(x), N(y));
        }
        document((w, h), &out)
    }
}

/// Writes `svg` (or any text) to `path` by the workspace's output rule ([`outfile`]): `-` is
/// standard output, a character device or FIFO is written in place, a regular file is replaced
/// atomically (through a symlink, its target), so that it is either left untouched or holds the
/// whole document.
///
/// # Errors
///
/// Any I/O error (the temporary file is removed then), or `InvalidInput` for a directory.
pub fn save_svg(path: impl AsRef<Path>, svg: &str) -> io::Result<()> {
    outfile::write(path.as_ref(), svg.as_bytes())
}

// ---------------------------------------------------------------------------------------------
// Rendering internals.

/// A number with at most two decimals, shortest form.
struct N(f64);
impl fmt::Display for N {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        write!(f, "{}", (self.0 * 100.0).round() / 100.0 + 0.0)
    }
}

/// Escapes the XML special characters.
fn esc(s: &str) -> String {
    let r = s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;");
    r.replace('"', "&quot;").replace('\'', "&#39;")
}

fn size(w: f64, h: f64) -> (f64, f64) {
    let ok = |v: f64, d: f64, min: f64| if v.is_finite() { v.max(min) } else { d };
    (ok(w, 640.0, 160.0), ok(h, 440.0, 120.0))
}

fn document((w, h): (f64, f64), body: &str) -> String {
    let (w, h) = (N(w), N(h));
    format!("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" {FONT}>\n{body}</svg>\n")
}

/// The value in axis units (log10 on log axes), if it can be placed.
fn tr(log: bool, v: f64) -> Option<f64> {
    let t = if log { v.log10() } else { v }; // log10 is NaN below 0 and -inf at 0
    t.is_finite().then_some(t)
}

#[derive(Clone, Copy, Debug)]
struct Rect {
    x0: f64,
    y0: f64,
    x1: f64,
    y1: f64,
}
impl Rect {
    fn contains(&self, (x, y): (f64, f64)) -> bool {
        let e = 0.01;
        x >= self.x0 - e && x <= self.x1 + e && y >= self.y0 - e && y <= self.y1 + e
    }
}

/// Affine map from axis units `[lo, hi]` to pixels `[p0, p1]`.
#[derive(Clone, Copy, Debug)]
struct Scaler {
    log: bool,
    lo: f64,
    hi: f64,
    p0: f64,
    p1: f64,
}
impl Scaler {
    fn at(&self, t: f64) -> f64 {
        self.p0 + (t - self.lo) / (self.hi - self.lo) * (self.p1 - self.p0)
    }
    fn px(&self, v: f64) -> Option<f64> {
        tr(self.log, v).map(|t| self.at(t)).filter(|p| p.is_finite())
    }
}

/// A tick at `t` (axis units) with an optional label: SVG-ready text and its width in characters.
struct Tick {
    t: f64,
    label: Option<(String, f64)>,
}

fn ticks(axis: &Axis, (lo, hi): (f64, f64), len: f64, spacing: f64) -> Vec<Tick> {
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

fn plain(s: String) -> (String, f64) {
    let s = if s.trim_start_matches(['-', '0', '.']).is_empty() { s.replace('-', "") } else { s };
    let s = s.replace('-', "\u{2212}");
    let n = s.chars().count() as f64;
    (s, n)
}

/// `base` followed by 10 to the power `e`, the exponent as a superscript.
fn sup(base: &str, e: i32) -> (String, f64) {
    let es = e.to_string().replace('-', "\u{2212}");
    let n = base.chars().count() as f64 + 2.0 + 0.75 * es.chars().count() as f64;
    (format!(r#"{base}10<tspan dy="-0.45em" font-size="75%">{es}</tspan>"#), n)
}

/// `m×10ᵉ` with at most three significant digits.
fn sci(v: f64) -> (String, f64) {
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

fn label_width(ticks: &[Tick]) -> f64 {
    ticks.iter().filter_map(|t| t.label.as_ref()).map(|l| l.1).fold(0.0, f64::max) * CHAR_W
}

/// What a legend entry shows next to its label.
enum Swatch<'a> {
    Line(&'a Style, &'a str),
    Box(&'a str),
}

fn legend_size(entries: &[(Swatch, &str)]) -> (f64, f64) {
    let chars = entries.iter().map(|e| e.1.chars().count()).max().unwrap_or(0);
    (44.0 + chars as f64 * CHAR_W, 18.0 * entries.len() as f64 + 8.0)
}

/// The laid-out plot area with its axis maps.
struct Frame {
    w: f64,
    plot: Rect,
    x: Scaler,
    y: Scaler,
    y2: Option<Scaler>,
}

type AxisRange<'a> = (&'a Axis, (f64, f64));

impl Frame {
    /// Lays out the chart and draws background, title, grid, ticks and axis labels.
    #[allow(clippy::too_many_arguments)]
    fn draw(
        (w, h): (f64, f64),
        title: &str,
        (xa, xr): AxisRange,
        (ya, yr): AxisRange,
        y2: Option<AxisRange>,
        legend: LegendPos,
        entries: &[(Swatch, &str)],
        grid: bool,
    ) -> (String, Frame) {
        let (w, h) = size(w, h);
        let tx = ticks(xa, xr, w - 160.0, 80.0);
        let ty = ticks(ya, yr, h - 100.0, 55.0);
        let ty2 = y2.map(|(a, r)| ticks(a, r, h - 100.0, 55.0));
        let (lw, ly) = (label_width(&ty), if ya.label.is_empty() { 0.0 } else { 22.0 });
        let lw2 = ty2.as_ref().map(|t| label_width(t));
        let boxed = legend == LegendPos::Right && !entries.is_empty();
        let legend_w = if boxed { legend_size(entries).0 + 16.0 } else { 0.0 };
        let right = lw2.map_or(28.0, |l| (l + 38.0).round()) + legend_w;
        let top = if title.is_empty() { 14.0 } else { 40.0 };
        let plot = Rect { x0: (lw + ly + 16.0).round(), y0: top, x1: w - right, y1: h - 50.0 };
        let s = |a: &Axis, (lo, hi): (f64, f64), p0, p1| Scaler { log: a.log(), lo, hi, p0, p1 };
        let f = Frame {
            w,
            plot,
            x: s(xa, xr, plot.x0, plot.x1),
            y: s(ya, yr, plot.y1, plot.y0),
            y2: y2.map(|(a, r)| s(a, r, plot.y1, plot.y0)),
        };
        let (cx, cy) = (N((plot.x0 + plot.x1) / 2.0), (plot.y0 + plot.y1) / 2.0);
        let mut out = format!("<rect width=\"{}\" height=\"{}\" fill=\"white\"/>\n", N(w), N(h));
        if !title.is_empty() {
            let b = r#"text-anchor="middle" font-size="15" font-weight="bold""#;
            w!(out, "<text x=\"{cx}\" y=\"24\" {b}>{}</text>\n", esc(title));
        }
        let (mut gridp, mut tickp, mut labels) = (String::new(), String::new(), String::new());
        let mut axis = |ticks: &[Tick], sc: &Scaler, side: u8| {
            for t in ticks {
                let (p, len) = (sc.at(t.t), if t.label.is_some() { 5.0 } else { 3.0 });
                let (x, y, dx, dy, anchor, class) = match side {
                    0 => (p, plot.y1, 0.0, len, "middle", "tick-x"),
                    1 => (plot.x0, p, -len, 0.0, "end", "tick-y"),
                    _ => (plot.x1, p, len, 0.0, "start", "tick-y2"),
                };
                w!(tickp, "M{},{}l{},{}", N(x), N(y), N(dx), N(dy));
                let Some((text, _)) = &t.label else { continue };
                let (lx, ly) = match side {
                    0 => (N(x), N(y + 19.0)),
                    1 => (N(x - 8.0), N(y + 4.0)),
                    _ => (N(x + 8.0), N(y + 4.0)),
                };
                let a = format!("class=\"{class}\" x=\"{lx}\" y=\"{ly}\" text-anchor=\"{anchor}\"");
                w!(labels, "<text {a}>{text}</text>\n");
                match side {
                    0 if grid => w!(gridp, "M{},{}V{}", N(x), N(plot.y0), N(plot.y1)),
                    1 if grid => w!(gridp, "M{},{}H{}", N(plot.x0), N(y), N(plot.x1)),
                    _ => {}
                }
            }
        };
        axis(&tx, &f.x, 0);
        axis(&ty, &f.y, 1);
        if let (Some(t), Some(sc)) = (&ty2, &f.y2) {
            axis(t, sc, 2);
        }
        let stroke = r#"stroke-width="1" fill="none""#;
        if !gridp.is_empty() {
            w!(out, "<path d=\"{gridp}\" stroke=\"#e4e4e4\" {stroke}/>\n");
        }
        w!(out, "<path d=\"{tickp}\" stroke=\"black\" {stroke}/>\n{labels}");
        let t = r#"text-anchor="middle" font-size="13""#;
        let (xl, yl) = (esc(&xa.label), esc(&ya.label));
        w!(out, "<text class=\"label-x\" x=\"{cx}\" y=\"{}\" {t}>{xl}</text>\n", N(h - 12.0));
        let at = |x: f64, deg| format!("transform=\"translate({},{}) rotate({deg})\"", N(x), N(cy));
        w!(out, "<text class=\"label-y\" {} {t}>{yl}</text>\n", at(plot.x0 - lw - 18.0, -90));
        if let (Some((a, _)), Some(l)) = (y2, lw2) {
            let (tr, yl) = (at(plot.x1 + l + 18.0, 90), esc(&a.label));
            w!(out, "<text class=\"label-y2\" {tr} {t}>{yl}</text>\n");
        }
        (out, f)
    }

    /// Draws the plot border (over the data) and the legend.
    fn finish(&self, out: &mut String, pos: LegendPos, entries: &[(Swatch, &str)]) {
        let p = &self.plot;
        let r = rect_attrs(p.x0, p.y0, p.x1 - p.x0, p.y1 - p.y0);
        w!(out, "<rect class=\"plot-area\" {r} fill=\"none\" stroke=\"black\"/>\n");
        if entries.is_empty() || pos == LegendPos::Hidden {
            return;
        }
        let (lw, lh) = legend_size(entries);
        let (bx, by) = match pos {
            LegendPos::TopLeft => (p.x0 + 8.0, p.y0 + 8.0),
            LegendPos::BottomLeft => (p.x0 + 8.0, p.y1 - 8.0 - lh),
            LegendPos::BottomRight => (p.x1 - 8.0 - lw, p.y1 - 8.0 - lh),
            LegendPos::Right => (self.w - 8.0 - lw, p.y0),
            _ => (p.x1 - 8.0 - lw, p.y0 + 8.0),
        };
        let r = rect_attrs(bx, by, lw, lh);
        w!(out, "<rect {r} fill=\"white\" fill-opacity=\"0.85\" stroke=\"#b0b0b0\"/>\n");
        for (i, (swatch, label)) in entries.iter().enumerate() {
            let cy = by + 13.0 + 18.0 * i as f64;
            match swatch {
                Swatch::Line(st, color) => {
                    if st.line {
                        let (x, y, c, sw) = (N(bx + 8.0), N(cy), esc(color), N(st.width));
                        let dash = if st.dashed { r#" stroke-dasharray="5 3""# } else { "" };
                        w!(out, "<path d=\"M{x},{y}h24\" stroke=\"{c}\" stroke-width=\"{sw}\"{dash}/>\n");
                    }
                    if let Some(m) = st.marker {
                        w!(out, "<g {}>", marker_paint(st, color));
                        marker(out, m, bx + 20.0, cy, st.marker_size);
                        *out += "</g>\n";
                    }
                }
                Swatch::Box(c) => w!(
                    out,
                    "<rect {} fill=\"{}\"/>\n",
                    rect_attrs(bx + 13.0, cy - 6.0, 14.0, 12.0),
                    esc(c)
                ),
            }
            let (x, y) = (N(bx + 38.0), N(cy + 4.0));
            w!(out, "<text class=\"legend-entry\" x=\"{x}\" y=\"{y}\">{}</text>\n", esc(label));
        }
    }
}

fn rect_attrs(x: f64, y: f64, w: f64, h: f64) -> String {
    format!(r#"x="{}" y="{}" width="{}" height="{}""#, N(x), N(y), N(w), N(h))
}

/// Path data for the drawable runs of `pts`, each segment clipped to `r`.
fn line_path(pts: &[Option<(f64, f64)>], r: &Rect) -> String {
    let (mut d, mut pen) = (String::new(), None);
    for w in pts.windows(2) {
        match w[0].zip(w[1]).and_then(|(p, q)| clip(p, q, r)) {
            Some((a, b)) => {
                if pen != Some(a) {
                    w!(d, "M{},{}", N(a.0), N(a.1));
                }
                w!(d, "L{},{}", N(b.0), N(b.1));
                pen = Some(b);
            }
            None => pen = None,
        }
    }
    d
}

/// Liang–Barsky: the part of segment `p`–`q` inside `r` (unclipped ends are returned exactly).
fn clip(p: (f64, f64), q: (f64, f64), r: &Rect) -> Option<((f64, f64), (f64, f64))> {
    let (dx, dy) = (q.0 - p.0, q.1 - p.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (pp, qq) in [(-dx, p.0 - r.x0), (dx, r.x1 - p.0), (-dy, p.1 - r.y0), (dy, r.y1 - p.1)] {
        match pp {
            0.0 if qq < 0.0 => return None,
            0.0 => {}
            _ if pp < 0.0 => t0 = t0.max(qq / pp),
            _ => t1 = t1.min(qq / pp),
        }
    }
    let at = |t: f64| match t {
        0.0 => p,
        1.0 => q,
        _ => (p.0 + t * dx, p.1 + t * dy),
    };
    (t0 < t1).then(|| (at(t0), at(t1)))
}

fn marker_paint(st: &Style, color: &str) -> String {
    let c = esc(color);
    let fill = if st.filled && st.marker != Some(Marker::Cross) { c.as_str() } else { "white" };
    format!(r#"fill="{fill}" stroke="{c}" stroke-width="1.2""#)
}

/// One marker of size `s` centred on `(x, y)`.
fn marker(out: &mut String, m: Marker, x: f64, y: f64, s: f64) {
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The opening tags `<name ...>` of the document.
    fn tags<'a>(svg: &'a str, name: &str) -> Vec<&'a str> {
        let open = format!("<{name} ");
        svg.match_indices(&open).map(|(i, _)| &svg[i..i + svg[i..].find('>').unwrap()]).collect()
    }
    fn attr<'a>(tag: &'a str, name: &str) -> &'a str {
        let key = format!(" {name}=\"");
        let i = tag.find(&key).unwrap_or_else(|| panic!("no {name} in {tag}")) + key.len();
        &tag[i..i + tag[i..].find('"').unwrap()]
    }
    fn num(tag: &str, name: &str) -> f64 {
        attr(tag, name).parse().unwrap()
    }
    /// The text content (tags stripped) of the `<text>` elements of this class.
    fn texts(svg: &str, class: &str) -> Vec<String> {
        let key = format!("<text class=\"{class}\"");
        let strip =
            |s: &str| s.split('<').map(|p| &p[p.find('>').map_or(0, |i| i + 1)..]).collect();
        let inner = |s: &str| strip(&s[s.find('>').unwrap() + 1..s.find("</text>").unwrap()]);
        svg.match_indices(&key).map(|(i, _)| inner(&svg[i..])).collect()
    }
    fn plot_area(svg: &str) -> (f64, f64, f64, f64) {
        let r = tags(svg, "rect").into_iter().find(|t| t.contains("plot-area")).unwrap();
        (num(r, "x"), num(r, "y"), num(r, "width"), num(r, "height"))
    }
    fn series_d(svg: &str) -> &str {
        attr(tags(svg, "path").into_iter().find(|t| t.contains("series-0")).unwrap(), "d")
    }
    fn chart(x: Axis, y: Axis, pts: Vec<(f64, f64)>, style: Style) -> XyChart {
        XyChart::new("", x, y).with(Series::new("s", pts).style(style))
    }

    #[test]
    fn points_land_at_exact_positions() {
        let (x, y) =
            (Axis::log10("x").with_range(1.0, 100.0), Axis::linear("y").with_range(0.0, 1.0));
        let pts = vec![(10.0, 0.5), (1.0, 0.0), (100.0, 1.0)];
        let svg = chart(x, y, pts, Style::markers(Marker::Circle)).to_svg();
        let (x, y, w, h) = plot_area(&svg);
        let c: Vec<_> = tags(&svg, "circle").iter().map(|t| (num(t, "cx"), num(t, "cy"))).collect();
        assert_eq!(c.len(), 4, "three points and the legend sample");
        assert_eq!(&c[..3], &[(x + w / 2.0, y + h / 2.0), (x, y + h), (x + w, y)]);
    }

    #[test]
    fn right_axis_series_use_their_own_scale() {
        let (x, y) =
            (Axis::linear("x").with_range(0.0, 4.0), Axis::linear("S").with_range(0.0, 10.0));
        let mut c = chart(x, y, vec![(1.0, 0.25)], Style::markers(Marker::Circle));
        c.y2 = Some(Axis::linear("fraction").with_range(0.0, 1.0));
        c.series[0].right = true;
        let svg = c.to_svg();
        let (x, y, w, h) = plot_area(&svg);
        let c = tags(&svg, "circle")[0];
        assert_eq!((num(c, "cx"), num(c, "cy")), (x + w / 4.0, y + 0.75 * h));
        assert_eq!(texts(&svg, "tick-y2")[..2], ["0.0", "0.2"]);
        assert_eq!(texts(&svg, "label-y2"), ["fraction"]);
    }

    #[test]
    fn nan_splits_the_line_and_log_skips_nonpositive() {
        let pts = vec![(1.0, 1.0), (2.0, 2.0), (3.0, f64::NAN), (4.0, 4.0), (5.0, 5.0)];
        let svg = chart(Axis::linear("x"), Axis::linear("y"), pts, Style::line()).to_svg();
        let d = series_d(&svg);
        assert_eq!((d.matches('M').count(), d.matches('L').count()), (2, 2), "{d}");

        let mut pts = vec![(1.0, 1.0), (2.0, 2.0), (3.0, 0.0), (4.0, -1.0), (5.0, 5.0), (6.0, 6.0)];
        pts.push((f64::INFINITY, 7.0));
        let st = Style::line_markers(Marker::Circle);
        let svg = chart(Axis::linear("x"), Axis::log10("y"), pts, st).to_svg();
        let d = series_d(&svg);
        assert_eq!((d.matches('M').count(), d.matches('L').count()), (2, 2), "{d}");
        let g = &svg[svg.find("markers-0").unwrap()..];
        assert_eq!(g[..g.find("</g>").unwrap()].matches("<circle").count(), 4);
        // The automatic range ignores the skipped values: one whole decade, 1..10.
        assert_eq!(texts(&svg, "tick-y"), ["1", "2", "5", "10"]);
    }

    #[test]
    fn lines_are_clipped_to_the_plot_area() {
        let (x, y) =
            (Axis::linear("x").with_range(0.0, 1.0), Axis::linear("y").with_range(0.0, 1.0));
        let pts = vec![(-5.0, 0.5), (0.5, 0.5), (0.6, 1e200), (2.0, 0.2)];
        let svg = chart(x, y, pts, Style::line()).to_svg();
        let ((x, y, w, h), d) = (plot_area(&svg), series_d(&svg));
        for xy in d.split(['M', 'L']).filter(|s| !s.is_empty()) {
            let (px, py) = xy.split_once(',').unwrap();
            let (px, py): (f64, f64) = (px.parse().unwrap(), py.parse().unwrap());
            assert!(px >= x && px <= x + w && py >= y && py <= y + h, "{xy} outside");
        }
        assert!(d.starts_with(&format!("M{x},{}", y + h / 2.0)), "{d}");
    }

    #[test]
    fn ticks_log_decades_and_nice_linear() {
        let (x, y) =
            (Axis::linear("x").with_range(0.0, 1.0), Axis::log10("y").with_range(1e-3, 1e2));
        let svg = XyChart::new("", x, y).to_svg();
        assert_eq!(texts(&svg, "tick-y"), ["10−3", "10−2", "10−1", "100", "101", "102"]);
        assert_eq!(texts(&svg, "tick-x"), ["0.0", "0.2", "0.4", "0.6", "0.8", "1.0"]);
        let few = ticks(&Axis::log10(""), (0.0, 0.5), 400.0, 55.0);
        let labels: Vec<_> =
            few.iter().filter_map(|t| t.label.as_ref().map(|l| l.0.as_str())).collect();
        assert_eq!(labels, ["1", "2"]);
        assert_eq!(sci(2.5e6).0, r#"2.5×10<tspan dy="-0.45em" font-size="75%">6</tspan>"#);
        assert_eq!(plain("-0.0".into()).0, "0.0");
    }

    #[test]
    fn legend_lists_every_series_and_text_is_escaped() {
        let mut chart = XyChart::new("a<b & \"c\" 'd'", Axis::linear("x > 0"), Axis::linear("y"));
        for (i, l) in ["one", "two & three", "four"].iter().enumerate() {
            chart.series.push(Series::new(*l, vec![(i as f64, 1.0)]));
        }
        chart.annotations.push((1.0, 1.0, "<note>".into()));
        let svg = chart.to_svg();
        assert_eq!(texts(&svg, "legend-entry"), ["one", "two &amp; three", "four"]);
        assert!(
            svg.contains("a&lt;b &amp; &quot;c&quot; &#39;d&#39;") && svg.contains(">x &gt; 0<")
        );
        assert_eq!(texts(&svg, "annotation"), ["&lt;note&gt;"]);
        assert!(!svg.contains("a<b") && !svg.contains("<note>"));
    }

    #[test]
    fn category_map_cells_and_legend() {
        let (x, y) =
            (Axis::log10("x").with_range(1.0, 100.0), Axis::linear("y").with_range(0.0, 1.0));
        let mut map = CategoryMap::new("map", x, y, &["good", "bad"]);
        map.cell((1.0, 10.0), (0.0, 0.5), 0);
        map.cell((10.0, 1000.0), (0.5, 1.0), 1); // clipped to the plot area
        map.cell((0.0, 10.0), (0.0, 0.5), 1); // edge at 0 on a log axis: skipped
        let svg = map.to_svg();
        let (x, y, w, h) = plot_area(&svg);
        let cells: Vec<_> =
            tags(&svg, "rect").into_iter().filter(|t| t.contains("\"cell\"")).collect();
        let geo = |t: &str| (num(t, "x"), num(t, "y"), num(t, "width"), num(t, "height"));
        assert_eq!(cells.len(), 2);
        assert_eq!(geo(cells[0]), (x, y + h / 2.0, w / 2.0, h / 2.0));
        assert_eq!(geo(cells[1]), (x + w / 2.0, y, w / 2.0, h / 2.0));
        assert_eq!(attr(cells[1], "fill"), PALETTE[1]);
        assert_eq!(texts(&svg, "legend-entry"), ["good", "bad"]);
    }

    #[test]
    fn figure_lays_out_panels() {
        let c = XyChart::new("a", Axis::linear("x"), Axis::linear("y"));
        let mut m = CategoryMap::new("b", Axis::linear("x"), Axis::linear("y"), &["k"]);
        m.width = 500.0;
        let svg = Figure::new("both", 2).with(c).with(m).to_svg();
        let root = tags(&svg, "svg")[0];
        assert_eq!((num(root, "width"), num(root, "height")), (1140.0, 480.0));
        assert_eq!(tags(&svg, "g").iter().filter(|t| t.contains("translate")).count(), 2);
        assert!(svg.contains(r#"<g transform="translate(640,40)">"#));
        assert_eq!(svg.matches("<svg").count(), 1);
    }

    #[test]
    fn save_is_atomic_and_complete() {
        let dir = std::env::temp_dir().join(format!("charts-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("a.svg");
        save_svg(&path, "<svg/>").unwrap();
        save_svg(&path, "<svg>2</svg>").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "<svg>2</svg>");
        assert!(save_svg(dir.join("missing/b.svg"), "x").is_err());
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1, "no temporary file left");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
