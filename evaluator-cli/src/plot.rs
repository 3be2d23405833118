//! The retention-curve chart, one definition for `evaluator curve --plot` and the study.

use charts::{Axis, LegendPos, Marker, Series, Style, XyChart};
use evaluator::measured::Measured;
use evaluator::retention::Point;
use std::path::Path;

/// How the retention chart is drawn.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ChartOptions {
    /// Sr on a log10 axis (the pendular range spans decades of Sr that a linear axis leaves
    /// flat on zero); points with Sr = 0 are then left out.
    pub log_sr: bool,
}

/// The measured curve cut into its monotone paths (a turn of the suction starts a new one, from
/// the last point of the previous so that the paths stay connected), with a label for each:
/// the first is the main drying (or wetting) path, the others scanning paths.
pub fn measured_paths(m: &Measured) -> Vec<(String, Vec<(f64, f64)>)> {
    let pts: Vec<(f64, f64)> = m.iter().filter(|p| p.0 > 0.0).copied().collect();
    let mut runs: Vec<(i8, Vec<(f64, f64)>)> = Vec::new();
    for (k, &p) in pts.iter().enumerate() {
        let dir = match pts.get(k.wrapping_sub(1)) {
            Some(q) if p.0 > q.0 => 1,
            Some(q) if p.0 < q.0 => -1,
            _ => 0,
        };
        match runs.last_mut() {
            Some((d, run)) if dir == 0 || *d == 0 || *d == dir => {
                if *d == 0 {
                    *d = dir;
                }
                run.push(p);
            }
            Some((_, run)) => {
                let last = *run.last().unwrap_or(&p);
                runs.push((dir, vec![last, p]));
            }
            None => runs.push((0, vec![p])),
        }
    }
    let word = |d: i8| if d < 0 { "wetting" } else { "drying" };
    (runs.into_iter().enumerate())
        .map(|(i, (d, run))| {
            let name =
                if i == 0 { format!("main {}", word(d)) } else { format!("{} scan {i}", word(d)) };
            (name, run)
        })
        .collect()
}

/// Log suction (kPa) against Sr for each curve, with the fraction of grains whose menisci merge
/// (the pendular model breaking down) dashed on the right axis, its zero level with Sr = 0, and
/// an optional measured curve, one connected series per drying or scanning path. Every drawn
/// series has a legend entry; the legend sits right of the chart, off the data.
pub fn retention_chart(
    title: &str,
    curves: &[(String, &[Point])],
    measured: Option<(&str, &Measured)>,
    o: ChartOptions,
) -> XyChart {
    let sr_label = "degree of saturation Sr";
    let sr_axis = if o.log_sr { Axis::log10(sr_label) } else { Axis::linear(sr_label) };
    let mut c = XyChart::new(title, Axis::log10("suction (kPa)"), sr_axis);
    c.y2 = Some(Axis::linear("grains with merged menisci (fraction, dashed)").with_range(0.0, 1.0));
    c.legend = LegendPos::Right;
    c.width = 720.0;
    for (k, (name, pts)) in curves.iter().enumerate() {
        let color = charts::PALETTE[k % charts::PALETTE.len()];
        let sr = pts.iter().map(|p| (p.suction_pa / 1e3, p.saturation)).collect();
        c.series.push(
            Series::new(format!("{name}: Sr"), sr)
                .style(Style::line_markers(Marker::Circle).color(color)),
        );
        if pts.iter().all(|p| p.merged_fraction.is_some()) {
            let mf = pts
                .iter()
                .map(|p| (p.suction_pa / 1e3, p.merged_fraction.unwrap_or(f64::NAN)))
                .collect();
            let label = format!("{name}: merged fraction");
            c.series.push(
                Series::new(label, mf).style(Style::line().dashed().color(color)).right_axis(),
            );
        }
    }
    if let Some((label, m)) = measured {
        let markers = [Marker::Square, Marker::Triangle, Marker::Diamond, Marker::Cross];
        for (i, (path, pts)) in measured_paths(m).into_iter().enumerate() {
            let color = if i == 0 { "#000000" } else { "#555555" };
            let st = Style::line_markers(markers[i % markers.len()]).open().width(0.9).color(color);
            let kpa = pts.iter().map(|p| (p.0 / 1e3, p.1)).collect();
            c.series.push(Series::new(format!("{label}: {path}"), kpa).style(st));
        }
    }
    c
}

/// Writes a chart as .svg, .png or .pdf (by the extension; in process, atomically).
///
/// # Errors
/// Another extension, a rendering or write failure.
pub fn save(path: &Path, chart: &XyChart) -> Result<(), String> {
    charts::save(path, &chart.to_svg()).map_err(|e| format!("{}: {e}", path.display()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(s_kpa: f64, sr: f64, mf: f64) -> Point {
        Point {
            suction_pa: s_kpa * 1e3,
            bridges: 0,
            coordination_number: 0.0,
            water_volume: 0.0,
            saturation: sr,
            water_content_volumetric: 0.0,
            water_content_gravimetric: 0.0,
            merged_fraction: Some(mf),
            stress: None,
            capillary_stress_mean: None,
            capillary_stress_deviator: None,
            exact_fallback_pairs: 0,
        }
    }

    /// The opening tags `<name ...>` of the document.
    fn tags<'a>(svg: &'a str, name: &str) -> Vec<&'a str> {
        let open = format!("<{name} ");
        svg.match_indices(&open).map(|(i, _)| &svg[i..i + svg[i..].find('>').unwrap()]).collect()
    }
    fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
        let key = format!(" {name}=\"");
        let i = tag.find(&key)? + key.len();
        Some(&tag[i..i + tag[i..].find('"').unwrap()])
    }
    /// (text, y) of the `<text>` elements of this class.
    fn texts(svg: &str, class: &str) -> Vec<(String, f64)> {
        let key = format!("<text class=\"{class}\"");
        (svg.match_indices(&key))
            .map(|(i, _)| {
                let t = &svg[i..];
                let (open, end) = (t.find('>').unwrap(), t.find("</text>").unwrap());
                let inner = &t[open + 1..end];
                let text = inner.split('<').next().unwrap().to_string();
                (text, attr(&t[..open], "y").unwrap().parse().unwrap())
            })
            .collect()
    }
    fn zero_y(svg: &str, class: &str) -> f64 {
        let t = texts(svg, class);
        t.iter().find(|(v, _)| v.parse::<f64>() == Ok(0.0)).unwrap_or_else(|| panic!("{t:?}")).1
    }

    fn curves() -> Vec<(String, Vec<Point>)> {
        let a = [(1.0, 0.2, 1.0), (2.0, 0.09, 0.9), (4.0, 0.03, 0.0), (100.0, 0.001, 0.0)];
        let b = [(1.0, 0.25, 1.0), (3.0, 0.1, 0.5), (10.0, 0.01, 0.0), (100.0, 0.002, 0.0)];
        let pts = |v: &[(f64, f64, f64)]| v.iter().map(|&(s, r, m)| point(s, r, m)).collect();
        vec![("a".into(), pts(&a)), ("b".into(), pts(&b))]
    }
    /// Drying to 2.6 kPa, wetting to 1 kPa, drying again, wetting: four paths.
    fn hostun_like() -> Measured {
        let s = [0.0, 0.5, 1.0, 1.8, 2.6, 2.0, 1.4, 1.0, 1.2, 2.0, 1.6, 1.1];
        s.iter().enumerate().map(|(i, &s)| (s * 1e3, 1.0 - 0.05 * i as f64)).collect()
    }
    fn chart(o: ChartOptions) -> String {
        let c = curves();
        let cs: Vec<(String, &[Point])> =
            c.iter().map(|(n, p)| (n.clone(), p.as_slice())).collect();
        let m = hostun_like();
        retention_chart("t", &cs, Some(("measured", &m)), o).to_svg()
    }

    #[test]
    fn sr_and_merged_fraction_share_their_zero() {
        let svg = chart(ChartOptions::default());
        assert_eq!(zero_y(&svg, "tick-y"), zero_y(&svg, "tick-y2"));
    }

    #[test]
    fn every_drawn_series_has_a_legend_entry_drawn_like_it() {
        let svg = chart(ChartOptions::default());
        let paths = tags(&svg, "path");
        let groups = tags(&svg, "g");
        // Series indices drawn as a line or as markers.
        let mut drawn: Vec<usize> = (paths.iter().chain(&groups))
            .filter_map(|t| attr(t, "class"))
            .filter_map(|c| c.strip_prefix("series-").or_else(|| c.strip_prefix("markers-")))
            .map(|n| n.parse().unwrap())
            .collect();
        drawn.sort();
        drawn.dedup();
        let entries = texts(&svg, "legend-entry");
        assert_eq!(drawn.len(), 2 + 2 + 4, "two Sr curves, two fractions, four measured paths");
        assert_eq!(entries.len(), drawn.len(), "{entries:?}");
        // Each line drawn (colour, dash) has a legend sample drawn the same way.
        fn look<'a>(t: &&'a str) -> (&'a str, Option<&'a str>) {
            (attr(t, "stroke").unwrap(), attr(t, "stroke-dasharray"))
        }
        let mut lines: Vec<_> = paths.iter().filter(|t| t.contains("series-")).map(look).collect();
        let mut samples: Vec<_> =
            paths.iter().filter(|t| t.contains("legend-line")).map(look).collect();
        lines.sort();
        samples.sort();
        assert_eq!(lines, samples);
        assert!(entries.iter().any(|e| e.0 == "a: merged fraction"));
    }

    #[test]
    fn log_sr_puts_decades_of_sr_on_the_left_axis() {
        let svg = chart(ChartOptions { log_sr: true });
        let ticks = texts(&svg, "tick-y");
        assert!(ticks.len() >= 3 && ticks.iter().all(|t| t.0 == "10"), "{ticks:?}");
        let lin = chart(ChartOptions::default());
        assert!(texts(&lin, "tick-y").iter().all(|t| t.0 != "10"));
    }

    #[test]
    fn measured_paths_are_connected_monotone_runs() {
        let p = measured_paths(&hostun_like());
        let names: Vec<&str> = p.iter().map(|x| x.0.as_str()).collect();
        assert_eq!(names, ["main drying", "wetting scan 1", "drying scan 2", "wetting scan 3"]);
        assert_eq!(p[0].1.len(), 4, "the zero suction is left out");
        for w in p.windows(2) {
            assert_eq!(w[0].1.last(), w[1].1.first(), "connected");
        }
        for (i, (_, run)) in p.iter().enumerate() {
            let up = run.windows(2).all(|w| w[1].0 > w[0].0);
            let down = run.windows(2).all(|w| w[1].0 < w[0].0);
            assert!(up != down && up == (i % 2 == 0), "{i}: {run:?}");
        }
        // Distinct markers in the chart: one marker group per path, each its own shape.
        let svg = chart(ChartOptions::default());
        let shapes: Vec<String> = (4..8)
            .map(|k| {
                let g = &svg[svg.find(&format!("class=\"markers-{k}\"")).unwrap()..];
                let first = &g[g.find('>').unwrap() + 1..];
                let Some(d) = attr(&first[..first.find('>').unwrap()], "d") else {
                    return "circle".to_string();
                };
                // The shape: each vertex relative to the first.
                let v: Vec<(f64, f64)> = (d.trim_end_matches('Z').split(['M', 'L']))
                    .filter(|p| !p.is_empty())
                    .map(|p| p.split_once(',').unwrap())
                    .map(|(x, y)| (x.parse().unwrap(), y.parse().unwrap()))
                    .collect();
                let rel: Vec<String> =
                    v.iter().map(|p| format!("{:.1},{:.1}", p.0 - v[0].0, p.1 - v[0].1)).collect();
                rel.join(" ")
            })
            .collect();
        let mut u = shapes.clone();
        u.sort();
        u.dedup();
        assert_eq!(u.len(), 4, "{shapes:?}");
    }
}
