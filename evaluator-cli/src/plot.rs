//! The retention-curve chart, one definition for `evaluator curve --plot` and the study.

use charts::{save_svg, Axis, LegendPos, Marker, Series, Style, XyChart};
use evaluator::measured::Measured;
use evaluator::retention::Point;
use std::path::Path;

/// Log suction (kPa) against Sr for each curve, with the fraction of grains whose menisci merge
/// (the pendular model breaking down) dashed on the right axis, and an optional measured curve.
pub fn retention_chart(
    title: &str,
    curves: &[(String, &[Point])],
    measured: Option<(&str, &Measured)>,
) -> XyChart {
    let mut c =
        XyChart::new(title, Axis::log10("suction (kPa)"), Axis::linear("degree of saturation Sr"));
    c.y2 = Some(Axis::linear("grains with merged menisci (fraction, dashed)").with_range(0.0, 1.0));
    c.legend = LegendPos::TopRight;
    c.width = 760.0;
    for (k, (name, pts)) in curves.iter().enumerate() {
        let color = charts::PALETTE[k % charts::PALETTE.len()];
        let sr = pts.iter().map(|p| (p.suction_pa / 1e3, p.saturation)).collect();
        c.series.push(
            Series::new(name.clone(), sr).style(Style::line_markers(Marker::Circle).color(color)),
        );
        if pts.iter().all(|p| p.merged_fraction.is_some()) {
            let mf = pts
                .iter()
                .map(|p| (p.suction_pa / 1e3, p.merged_fraction.unwrap_or(f64::NAN)))
                .collect();
            c.series
                .push(Series::new("", mf).style(Style::line().dashed().color(color)).right_axis());
        }
    }
    if let Some((label, m)) = measured {
        let pts = m.iter().filter(|p| p.0 > 0.0).map(|p| (p.0 / 1e3, p.1)).collect();
        c.series.push(
            Series::new(label, pts).style(Style::markers(Marker::Square).open().color("#000000")),
        );
    }
    c
}

/// Writes a chart as .svg, or as .png through librsvg's `rsvg-convert` (Debian librsvg2-bin,
/// installed by scripts/setup); atomically either way.
///
/// # Errors
/// Another extension, a write failure, or no rsvg-convert for PNG.
pub fn save(path: &Path, chart: &XyChart) -> Result<(), String> {
    let svg = chart.to_svg();
    match path.extension().and_then(|e| e.to_str()) {
        Some("svg") => save_svg(path, &svg).map_err(|e| format!("{}: {e}", path.display())),
        Some("png") => outfile::write_with(path, |part| {
            let tmp = part.with_extension("svg");
            std::fs::write(&tmp, &svg)?;
            let st =
                std::process::Command::new("rsvg-convert").arg(&tmp).arg("-o").arg(part).status();
            let _ = std::fs::remove_file(&tmp);
            match st {
                Ok(s) if s.success() => Ok(()),
                _ => Err(std::io::Error::other(
                    "PNG needs rsvg-convert (Debian package librsvg2-bin); write .svg instead",
                )),
            }
        })
        .map_err(|e| format!("{}: {e}", path.display())),
        _ => Err(format!("{}: the plot must end in .svg or .png", path.display())),
    }
}
