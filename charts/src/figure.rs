//! Figures: several charts laid out as panels of one document.

use crate::map::CategoryMap;
use crate::svg::{document, esc, N};
use crate::xy::XyChart;
use std::fmt::Write as _;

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
    fn body(&self) -> (String, (f64, f64)) {
        match self {
            Panel::Xy(c) => c.body(),
            Panel::Map(m) => m.body(),
        }
    }
}

/// Several panels laid out row by row in a grid of `columns` columns, under an overall title.
/// Each column is as wide as its widest panel (an outside legend included), each row as tall as
/// its tallest.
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
        let bodies: Vec<_> = self.panels.iter().map(Panel::body).collect();
        let (mut cw, mut rh) = (vec![0.0f64; cols], vec![0.0f64; rows]);
        for (i, (_, (w, h))) in bodies.iter().enumerate() {
            cw[i % cols] = cw[i % cols].max(*w);
            rh[i / cols] = rh[i / cols].max(*h);
        }
        let top = if self.title.is_empty() { 0.0 } else { 40.0 };
        let (w, h) = (cw.iter().sum::<f64>().max(200.0), top + rh.iter().sum::<f64>());
        let mut out = format!("<rect width=\"{}\" height=\"{}\" fill=\"white\"/>\n", N(w), N(h));
        if !self.title.is_empty() {
            let (x, b) = (N(w / 2.0), r#"text-anchor="middle" font-size="18" font-weight="bold""#);
            w!(out, "<text x=\"{x}\" y=\"27\" {b}>{}</text>\n", esc(&self.title));
        }
        for (i, (body, _)) in bodies.iter().enumerate() {
            let x: f64 = cw[..i % cols].iter().sum();
            let y = top + rh[..i / cols].iter().sum::<f64>();
            w!(out, "<g transform=\"translate({},{})\">\n{body}</g>\n", N(x), N(y));
        }
        document((w, h), &out)
    }
}
