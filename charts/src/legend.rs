//! Legends: where they go, how big they are, and their entries (a line sample with the series'
//! own dash and marker, or a colour box for a category).

use crate::style::{marker, marker_paint, Style};
use crate::svg::{esc, rect_attrs, text_chars, CHAR_W, N};
use std::fmt::Write as _;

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
    /// Outside, right of the plot area (and of the right axis). The chart grows by the legend's
    /// width: the plot area keeps the size it would have without a legend.
    Right,
    /// Outside, under the x axis label, in as many columns as fit. The chart grows by the
    /// legend's height.
    Below,
    /// No legend.
    Hidden,
}

/// What a legend entry shows next to its label.
pub(crate) enum Swatch<'a> {
    Line(&'a Style, &'a str),
    Box(&'a str),
}

pub(crate) type Entry<'a> = (Swatch<'a>, &'a str);

const ROW: f64 = 18.0;

/// Width of one entry column: swatch, gap, the longest label (legend text is mostly letters,
/// narrower than the digits of tick labels that [`CHAR_W`] is sized for).
fn column_width(entries: &[Entry]) -> f64 {
    let chars = entries.iter().map(|e| text_chars(e.1)).fold(0.0, f64::max);
    44.0 + chars * 0.9 * CHAR_W
}

/// The legend's columns when it may be `avail` px wide (at least one).
pub(crate) fn columns(entries: &[Entry], avail: Option<f64>) -> usize {
    let cw = column_width(entries);
    avail.map_or(1, |a| ((a - 8.0) / cw).floor().max(1.0) as usize).min(entries.len().max(1))
}

/// The legend box's size in `cols` columns.
pub(crate) fn legend_size(entries: &[Entry], cols: usize) -> (f64, f64) {
    let rows = entries.len().div_ceil(cols.max(1));
    (
        column_width(entries) * cols as f64 + 8.0 * (cols as f64 - 1.0).max(0.0),
        ROW * rows as f64 + 8.0,
    )
}

/// Draws the legend box with its top left corner at `(bx, by)`, in `cols` columns.
pub(crate) fn draw(out: &mut String, (bx, by): (f64, f64), entries: &[Entry], cols: usize) {
    let (lw, lh) = legend_size(entries, cols);
    let r = rect_attrs(bx, by, lw, lh);
    w!(
        out,
        "<rect class=\"legend\" {r} fill=\"white\" fill-opacity=\"0.85\" stroke=\"#b0b0b0\"/>\n"
    );
    let (cw, rows) = (column_width(entries) + 8.0, entries.len().div_ceil(cols.max(1)));
    for (i, (swatch, label)) in entries.iter().enumerate() {
        let (x0, cy) = (bx + cw * (i / rows) as f64, by + 13.0 + ROW * (i % rows) as f64);
        match swatch {
            Swatch::Line(st, color) => {
                if st.line {
                    let (x, y, c, sw) = (N(x0 + 8.0), N(cy), esc(color), N(st.width));
                    let dash = st.dash_attr();
                    w!(out, "<path class=\"legend-line\" d=\"M{x},{y}h24\" stroke=\"{c}\" stroke-width=\"{sw}\"{dash}/>\n");
                }
                if let Some(m) = st.marker {
                    w!(out, "<g class=\"legend-marker\" {}>", marker_paint(st, color));
                    marker(out, m, x0 + 20.0, cy, st.marker_size);
                    *out += "</g>\n";
                }
            }
            Swatch::Box(c) => w!(
                out,
                "<rect class=\"legend-box\" {} fill=\"{}\"/>\n",
                rect_attrs(x0 + 13.0, cy - 6.0, 14.0, 12.0),
                esc(c)
            ),
        }
        let (x, y) = (N(x0 + 38.0), N(cy + 4.0));
        w!(out, "<text class=\"legend-entry\" x=\"{x}\" y=\"{y}\">{}</text>\n", esc(label));
    }
}
