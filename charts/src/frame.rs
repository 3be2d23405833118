//! The frame of a chart: the layout of the plot area around its tick labels, axis titles and
//! legend; background, grid, ticks and titles; the border; clipping lines to the plot area.

use crate::axis::{label_width, ticks, Axis, Scaler, Tick};
use crate::legend::{self, Entry, LegendPos};
use crate::svg::{esc, rect_attrs, size, N};
use std::fmt::Write as _;

/// A rectangle in px.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Rect {
    pub(crate) x0: f64,
    pub(crate) y0: f64,
    pub(crate) x1: f64,
    pub(crate) y1: f64,
}
impl Rect {
    pub(crate) fn contains(&self, (x, y): (f64, f64)) -> bool {
        let e = 0.01;
        x >= self.x0 - e && x <= self.x1 + e && y >= self.y0 - e && y <= self.y1 + e
    }
}

/// An axis and its range in axis units.
pub(crate) type AxisRange<'a> = (&'a Axis, (f64, f64));

/// What a frame is drawn from.
pub(crate) struct Spec<'a> {
    /// The chart's nominal size (without an outside legend).
    pub(crate) size: (f64, f64),
    pub(crate) title: &'a str,
    pub(crate) x: AxisRange<'a>,
    pub(crate) y: AxisRange<'a>,
    pub(crate) y2: Option<AxisRange<'a>>,
    pub(crate) legend: LegendPos,
    pub(crate) entries: &'a [Entry<'a>],
    pub(crate) grid: bool,
}

/// The laid-out chart with its axis maps.
pub(crate) struct Frame {
    /// Whole size, an outside legend included.
    pub(crate) w: f64,
    pub(crate) h: f64,
    pub(crate) plot: Rect,
    pub(crate) x: Scaler,
    pub(crate) y: Scaler,
    pub(crate) y2: Option<Scaler>,
    /// Top left corner and columns of the legend, if one is drawn.
    legend: Option<((f64, f64), usize)>,
}

struct Layout {
    w: f64,
    h: f64,
    plot: Rect,
    tx: Vec<Tick>,
    ty: Vec<Tick>,
    ty2: Option<Vec<Tick>>,
    lw: f64,
    lw2: Option<f64>,
    legend: Option<((f64, f64), usize)>,
}

fn layout(s: &Spec, forced: Option<Rect>) -> Layout {
    let (w, h) = size(s.size.0, s.size.1);
    let ((xa, xr), (ya, yr)) = (s.x, s.y);
    let tx = ticks(xa, xr, w - 160.0, 80.0);
    let ty = ticks(ya, yr, h - 100.0, 55.0);
    let ty2 = s.y2.map(|(a, r)| ticks(a, r, h - 100.0, 55.0));
    let (lw, ly) = (label_width(&ty), if ya.label.is_empty() { 0.0 } else { 28.0 });
    let lw2 = ty2.as_ref().map(|t| label_width(t));
    let right = lw2.map_or(28.0, |l| {
        (l + 16.0 + if s.y2.is_some_and(|a| !a.0.label.is_empty()) { 24.0 } else { 0.0 }).round()
    });
    let top = if s.title.is_empty() { 14.0 } else { 40.0 };
    let plot = forced.unwrap_or(Rect {
        x0: (lw + ly + 16.0).round(),
        y0: top,
        x1: w - right,
        y1: h - 50.0,
    });
    let shown = !s.entries.is_empty() && s.legend != LegendPos::Hidden;
    let (mut tw, mut th, mut at) = (w, h, None);
    if shown {
        match s.legend {
            LegendPos::Right => {
                let (lwid, _) = legend::legend_size(s.entries, 1);
                at = Some(((w + 4.0, plot.y0), 1));
                tw = w + lwid + 12.0;
            }
            LegendPos::Below => {
                let cols = legend::columns(s.entries, Some(w - 16.0));
                let (lwid, lh) = legend::legend_size(s.entries, cols);
                at = Some((((w - lwid) / 2.0).max(8.0), h + 2.0)).map(|p| (p, cols));
                th = h + lh + 10.0;
                tw = tw.max(lwid + 16.0);
            }
            _ => {
                let (lwid, lh) = legend::legend_size(s.entries, 1);
                let p = &plot;
                let corner = match s.legend {
                    LegendPos::TopLeft => (p.x0 + 8.0, p.y0 + 8.0),
                    LegendPos::BottomLeft => (p.x0 + 8.0, p.y1 - 8.0 - lh),
                    LegendPos::BottomRight => (p.x1 - 8.0 - lwid, p.y1 - 8.0 - lh),
                    _ => (p.x1 - 8.0 - lwid, p.y0 + 8.0),
                };
                at = Some((corner, 1));
            }
        }
    }
    Layout { w: tw, h: th, plot, tx, ty, ty2, lw, lw2, legend: at }
}

impl Frame {
    /// The plot area `spec` would get.
    pub(crate) fn plot_area(spec: &Spec) -> Rect {
        layout(spec, None).plot
    }

    /// Lays out the chart (with this plot area, if given) and draws background, title, grid,
    /// ticks and axis labels.
    pub(crate) fn draw(s: &Spec, forced: Option<Rect>) -> (String, Frame) {
        let l = layout(s, forced);
        let (plot, grid, h) = (l.plot, s.grid, size(s.size.0, s.size.1).1);
        let ((xa, xr), (ya, yr)) = (s.x, s.y);
        let sc = |a: &Axis, (lo, hi): (f64, f64), p0, p1| Scaler { log: a.log(), lo, hi, p0, p1 };
        let f = Frame {
            w: l.w,
            h: l.h,
            plot,
            x: sc(xa, xr, plot.x0, plot.x1),
            y: sc(ya, yr, plot.y1, plot.y0),
            y2: s.y2.map(|(a, r)| sc(a, r, plot.y1, plot.y0)),
            legend: l.legend,
        };
        let (cx, cy) = (N((plot.x0 + plot.x1) / 2.0), (plot.y0 + plot.y1) / 2.0);
        // The title over the plot area, or over the whole chart when it is wider than the plot
        // (about 9 px a character in 15 px bold); never off the chart's left edge.
        let tw = 9.0 * crate::svg::text_chars(s.title);
        let tx = if tw > plot.x1 - plot.x0 {
            (l.w / 2.0).max(tw / 2.0 + 4.0)
        } else {
            (plot.x0 + plot.x1) / 2.0
        };
        let mut out =
            format!("<rect width=\"{}\" height=\"{}\" fill=\"white\"/>\n", N(l.w), N(l.h));
        if !s.title.is_empty() {
            let b = r#"text-anchor="middle" font-size="15" font-weight="bold""#;
            w!(out, "<text class=\"title\" x=\"{}\" y=\"24\" {b}>{}</text>\n", N(tx), esc(s.title));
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
        axis(&l.tx, &f.x, 0);
        axis(&l.ty, &f.y, 1);
        if let (Some(t), Some(sc)) = (&l.ty2, &f.y2) {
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
        // The y title's baseline 4 px left of the widest tick label (rotated text hangs to the
        // left of its baseline by its ascent, ~10 px at 13 px).
        w!(out, "<text class=\"label-y\" {} {t}>{yl}</text>\n", at(plot.x0 - l.lw - 18.0, -90));
        if let (Some((a, _)), Some(lw2)) = (s.y2, l.lw2) {
            let (tr, yl) = (at(plot.x1 + lw2 + 18.0, 90), esc(&a.label));
            w!(out, "<text class=\"label-y2\" {tr} {t}>{yl}</text>\n");
        }
        (out, f)
    }

    /// Draws the plot border (over the data) and the legend.
    pub(crate) fn finish(&self, out: &mut String, entries: &[Entry]) {
        let p = &self.plot;
        let r = rect_attrs(p.x0, p.y0, p.x1 - p.x0, p.y1 - p.y0);
        w!(out, "<rect class=\"plot-area\" {r} fill=\"none\" stroke=\"black\"/>\n");
        if let Some((at, cols)) = self.legend {
            legend::draw(out, at, entries, cols);
        }
    }
}

/// Path data for the drawable runs of `pts`, each segment clipped to `r`.
pub(crate) fn line_path(pts: &[Option<(f64, f64)>], r: &Rect) -> String {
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
pub(crate) fn clip(p: (f64, f64), q: (f64, f64), r: &Rect) -> Option<((f64, f64), (f64, f64))> {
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
