//! Publication-quality charts for every binary of the workspace: XY charts (lines and markers,
//! linear or log10 axes, an optional secondary y axis on the right whose zero is aligned with the
//! left one, filled shapes at equal aspect, text annotations), category maps (rectangular cells
//! coloured by category, e.g. solver stability maps) and figures that lay several of them out as
//! panels of one document; written as SVG, PNG or PDF.
//!
//! # Design
//!
//! **The SVG is written by hand; it is the one drawing.** Every chart is laid out and drawn once,
//! as an SVG document, with exact coordinates; PNG and PDF are made from that document in
//! process (resvg/tiny-skia renders the PNG, svg2pdf converts to PDF, both reading the document
//! through usvg, with the machine's fonts from fontdb), so the three formats cannot drift apart
//! and no external program is needed. Label widths are estimated (a conservative width per
//! character, wide enough for DejaVu Sans, the usual substitute for Helvetica), not measured, so
//! layout needs no font at all; only PNG and PDF need one installed.
//!
//! Coordinates are exact: every data point is mapped with the same affine map (in log10 space on
//! log axes), lines are clipped to the plot area by the crate (no huge coordinates reach the
//! viewer), and a point that cannot be placed (a non-finite coordinate, or a non-positive value on
//! a log axis) is skipped and breaks the line there; it is never drawn at a bogus position.
//! Nothing panics: unusable ranges fall back to automatic ones, tiny sizes are raised.
//!
//! The private modules follow the concepts: `axis` (scales, automatic ranges, twin-axis zero
//! alignment, ticks and their labels), `style` (line, dash, marker, fill), `legend` (placement,
//! size, entries), `frame` (layout of the plot area, grid, ticks, titles, clipping), `xy`
//! ([`XyChart`]), `map` ([`CategoryMap`]), `figure` ([`Figure`]), `svg` (the writer's small
//! pieces) and `output` ([`save`], [`to_png`], [`to_pdf`]); everything public is re-exported here.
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
//! // charts::save("retention.pdf", &svg)?; // .svg, .png or .pdf by the extension
//! ```

#![deny(missing_docs)]

/// `write!` into a `String`, which cannot fail (needs `std::fmt::Write` in scope).
macro_rules! w {
    ($($t:tt)*) => {{
        let _ = write!($($t)*);
    }};
}

mod axis;
mod figure;
mod frame;
mod legend;
mod map;
mod output;
mod style;
mod svg;
mod xy;

pub use axis::{Axis, Scale};
pub use figure::{Figure, Panel};
pub use legend::LegendPos;
pub use map::{CategoryMap, Cell};
pub use output::{save, save_svg, to_pdf, to_png, Format, PNG_SCALE};
pub use style::{Marker, Style};
pub use xy::{Series, XyChart};

/// Default series and category colours, assigned in order: the Okabe–Ito colour-blind-safe set
/// (its yellow dropped, too pale on white) completed with three colours of Paul Tol's schemes.
pub const PALETTE: [&str; 10] = [
    "#0072B2", "#D55E00", "#009E73", "#E69F00", "#CC79A7", "#56B4E9", "#000000", "#882255",
    "#999933", "#332288",
];

#[cfg(test)]
mod tests;
