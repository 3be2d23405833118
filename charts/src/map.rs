//! Category maps: rectangular cells coloured by category (e.g. solver stability maps).

use crate::axis::Axis;
use crate::frame::{Frame, Spec};
use crate::legend::{LegendPos, Swatch};
use crate::svg::{document, esc, rect_attrs};
use crate::PALETTE;
use std::fmt::Write as _;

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
    /// Size in px (at least 160 × 120), without an outside legend, which adds to it.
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
        let (body, size) = self.body();
        document(size, &body)
    }
    fn color(&self, i: usize) -> &str {
        self.colors.get(i).map_or(PALETTE[i % PALETTE.len()], String::as_str)
    }

    /// The drawing and its whole size.
    pub(crate) fn body(&self) -> (String, (f64, f64)) {
        let xr = self.x.resolve(self.cells.iter().flat_map(|c| [c.x0, c.x1]), false).range;
        let yr = self.y.resolve(self.cells.iter().flat_map(|c| [c.y0, c.y1]), false).range;
        let entries: Vec<_> = (self.categories.iter().enumerate())
            .map(|(i, l)| (Swatch::Box(self.color(i)), l.as_str()))
            .collect();
        let spec = Spec {
            size: (self.width, self.height),
            title: &self.title,
            x: (&self.x, xr),
            y: (&self.y, yr),
            y2: None,
            legend: self.legend,
            entries: &entries,
            grid: false,
        };
        let (mut out, f) = Frame::draw(&spec, None);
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
        f.finish(&mut out, &entries);
        (out, (f.w, f.h))
    }
}
