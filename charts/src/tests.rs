use super::*;
use crate::axis::{plain, sci, ticks};
use std::path::Path;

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
    let strip = |s: &str| s.split('<').map(|p| &p[p.find('>').map_or(0, |i| i + 1)..]).collect();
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
    let (x, y) = (Axis::log10("x").with_range(1.0, 100.0), Axis::linear("y").with_range(0.0, 1.0));
    let pts = vec![(10.0, 0.5), (1.0, 0.0), (100.0, 1.0)];
    let svg = chart(x, y, pts, Style::markers(Marker::Circle)).to_svg();
    let (x, y, w, h) = plot_area(&svg);
    let c: Vec<_> = tags(&svg, "circle").iter().map(|t| (num(t, "cx"), num(t, "cy"))).collect();
    assert_eq!(c.len(), 4, "three points and the legend sample");
    assert_eq!(&c[..3], &[(x + w / 2.0, y + h / 2.0), (x, y + h), (x + w, y)]);
}

#[test]
fn right_axis_series_use_their_own_scale() {
    let (x, y) = (Axis::linear("x").with_range(0.0, 4.0), Axis::linear("S").with_range(0.0, 10.0));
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
    let (x, y) = (Axis::linear("x").with_range(0.0, 1.0), Axis::linear("y").with_range(0.0, 1.0));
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
    let (x, y) = (Axis::linear("x").with_range(0.0, 1.0), Axis::log10("y").with_range(1e-3, 1e2));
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
    assert!(svg.contains("a&lt;b &amp; &quot;c&quot; &#39;d&#39;") && svg.contains(">x &gt; 0<"));
    assert_eq!(texts(&svg, "annotation"), ["&lt;note&gt;"]);
    assert!(!svg.contains("a<b") && !svg.contains("<note>"));
}

#[test]
fn category_map_cells_and_legend() {
    let (x, y) = (Axis::log10("x").with_range(1.0, 100.0), Axis::linear("y").with_range(0.0, 1.0));
    let mut map = CategoryMap::new("map", x, y, &["good", "bad"]);
    map.cell((1.0, 10.0), (0.0, 0.5), 0);
    map.cell((10.0, 1000.0), (0.5, 1.0), 1); // clipped to the plot area
    map.cell((0.0, 10.0), (0.0, 0.5), 1); // edge at 0 on a log axis: skipped
    let svg = map.to_svg();
    let (x, y, w, h) = plot_area(&svg);
    let cells: Vec<_> = tags(&svg, "rect").into_iter().filter(|t| t.contains("\"cell\"")).collect();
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
    m.legend = LegendPos::Hidden;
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

/// The labelled ticks of this class: (value, y or x position) parsed from the SVG.
fn tick_values(svg: &str, class: &str, pos: &str) -> Vec<(f64, f64)> {
    let key = format!("class=\"{class}\"");
    let values = texts(svg, class);
    let tags: Vec<_> = tags(svg, "text").into_iter().filter(|t| t.contains(&key)).collect();
    assert_eq!(values.len(), tags.len());
    values
        .iter()
        .zip(tags)
        .map(|(v, t)| (v.replace('\u{2212}', "-").parse().unwrap(), num(t, pos)))
        .collect()
}

fn zero_y(svg: &str, class: &str) -> f64 {
    let t = tick_values(svg, class, "y");
    t.iter().find(|v| v.0 == 0.0).unwrap_or_else(|| panic!("no zero tick in {t:?}")).1
}

#[test]
fn twin_axes_have_their_zeros_at_the_same_height() {
    // Left: automatic, data 0..0.3 (padded below zero on its own); right: fixed 0..1.
    let mut c = XyChart::new("", Axis::log10("s"), Axis::linear("Sr"));
    c.y2 = Some(Axis::linear("fraction").with_range(0.0, 1.0));
    c.series.push(Series::new("Sr", vec![(1.0, 0.3), (10.0, 0.1), (100.0, 0.0)]));
    c.series.push(Series::new("f", vec![(1.0, 1.0), (10.0, 0.0), (100.0, 0.0)]).right_axis());
    let svg = c.to_svg();
    let (_, y, _, h) = plot_area(&svg);
    assert_eq!(zero_y(&svg, "tick-y"), zero_y(&svg, "tick-y2"));
    assert_eq!(zero_y(&svg, "tick-y2") - 4.0, y + h, "the fixed range is kept: 0 at the bottom");
    // The left axis still holds its data: its top tick is at least 0.3.
    assert!(tick_values(&svg, "tick-y", "y").iter().any(|t| t.0 >= 0.3));

    // Two automatic ranges with zero at different heights: the lower zero is raised.
    let mut c = XyChart::new("", Axis::linear("x"), Axis::linear("a"));
    c.y2 = Some(Axis::linear("b"));
    let st = Style::markers(Marker::Circle);
    c.series.push(Series::new("a", vec![(0.0, -1.0), (1.0, 3.0)]).style(st.clone()));
    c.series.push(Series::new("b", vec![(0.0, -50.0), (1.0, 10.0)]).style(st).right_axis());
    let svg = c.to_svg();
    assert_eq!(zero_y(&svg, "tick-y"), zero_y(&svg, "tick-y2"));
    // Every point is still inside the plot area (markers outside it are not drawn).
    let (_, y, _, h) = plot_area(&svg);
    let cy: Vec<f64> = tags(&svg, "circle").iter().map(|t| num(t, "cy")).collect();
    assert_eq!(cy.len(), 4 + 2, "four points and two legend samples");
    assert!(cy.iter().all(|&v| v >= y && v <= y + h), "{cy:?}");

    // Switched off, the same chart has them apart (the test above can fail).
    c.align_zeros = false;
    let svg = c.to_svg();
    assert_ne!(zero_y(&svg, "tick-y"), zero_y(&svg, "tick-y2"));
}

#[test]
fn legend_samples_match_their_series() {
    let mut c = XyChart::new("", Axis::linear("x"), Axis::linear("y"));
    c.series.push(Series::new("solid", vec![(0.0, 0.0), (1.0, 1.0)]));
    let dashed = Style::line().dashed().width(2.0).color("#123456");
    c.series.push(Series::new("dashed", vec![(0.0, 1.0), (1.0, 0.0)]).style(dashed));
    c.series
        .push(Series::new("marks", vec![(0.5, 0.5)]).style(Style::markers(Marker::Square).open()));
    let svg = c.to_svg();
    assert_eq!(texts(&svg, "legend-entry"), ["solid", "dashed", "marks"]);
    let lines = tags(&svg, "path");
    let sample = |k: usize| *lines.iter().filter(|t| t.contains("legend-line")).nth(k).unwrap();
    for k in 0..2 {
        let s = *lines.iter().find(|t| t.contains(&format!("series-{k}\""))).unwrap();
        assert_eq!(attr(sample(k), "stroke"), attr(s, "stroke"));
        assert_eq!(attr(sample(k), "stroke-width"), attr(s, "stroke-width"));
    }
    let dash =
        |t: &str| t.contains("stroke-dasharray").then(|| attr(t, "stroke-dasharray").to_string());
    let s1 = *lines.iter().find(|t| t.contains("series-1\"")).unwrap();
    assert_eq!(dash(sample(1)), dash(s1));
    assert_eq!(dash(sample(1)).as_deref(), Some("8 5"));
    assert_eq!(dash(sample(0)), None);
    let g = tags(&svg, "g");
    let mg = g.iter().find(|t| t.contains("legend-marker")).unwrap();
    let sg = g.iter().find(|t| t.contains("markers-2")).unwrap();
    assert_eq!((attr(mg, "fill"), attr(mg, "stroke")), (attr(sg, "fill"), attr(sg, "stroke")));
}

#[test]
fn outside_legends_add_to_the_chart_instead_of_squeezing_it() {
    let mut c = XyChart::new("t", Axis::linear("x"), Axis::linear("y"));
    for i in 0..6 {
        c.series.push(Series::new(format!("a rather long series name {i}"), vec![(0.0, i as f64)]));
    }
    c.legend = LegendPos::Hidden;
    let (hidden, hsvg) = (plot_area(&c.to_svg()), c.to_svg());
    for pos in [LegendPos::Right, LegendPos::Below] {
        c.legend = pos;
        let svg = c.to_svg();
        assert_eq!(plot_area(&svg), hidden, "{pos:?}");
        let (root, h0) = (tags(&svg, "svg")[0], tags(&hsvg, "svg")[0]);
        let legend = tags(&svg, "rect").into_iter().find(|t| t.contains("\"legend\"")).unwrap();
        let (p, l) = (hidden, (num(legend, "x"), num(legend, "y")));
        match pos {
            LegendPos::Right => {
                assert!(num(root, "width") > num(h0, "width"));
                assert!(l.0 > p.0 + p.2, "legend right of the plot");
                assert!(l.0 + num(legend, "width") <= num(root, "width"));
            }
            _ => {
                assert!(num(root, "height") > num(h0, "height"));
                assert!(l.1 > p.1 + p.3 + 30.0, "legend under the x label");
                assert!(l.1 + num(legend, "height") <= num(root, "height"));
            }
        }
    }
    // A figure makes room for it too.
    let fig = Figure::new("", 2).with(c.clone()).with(c.clone()).to_svg();
    let root = tags(&fig, "svg")[0];
    assert_eq!(num(root, "width"), 2.0 * num(tags(&c.to_svg(), "svg")[0], "width"));
}

#[test]
fn y_title_clears_the_tick_labels() {
    // Long tick labels (six characters) and a title: the title's baseline sits left of the
    // estimated width of the labels, the labels' right ends 8 px left of the axis.
    let c = XyChart::new("", Axis::linear("x"), Axis::linear("y").with_range(1000.5, 1000.9));
    let svg = c.to_svg();
    let (x0, ..) = plot_area(&svg);
    let widest = texts(&svg, "tick-y").iter().map(|t| t.chars().count()).max().unwrap();
    let label = tags(&svg, "text").into_iter().find(|t| t.contains("label-y")).unwrap();
    let tr = attr(label, "transform");
    let bx: f64 = tr["translate(".len()..tr.find(',').unwrap()].parse().unwrap();
    // Descenders of the rotated title reach ~3 px right of its baseline.
    assert!(bx + 3.0 < x0 - 8.0 - widest as f64 * 7.0, "{bx} vs {x0}, {widest} chars");
    assert!(bx - 12.0 > 0.0, "inside the chart");
}

#[test]
fn equal_aspect_keeps_circles_round() {
    let circle: Vec<_> = (0..=64)
        .map(|k| (k as f64 * std::f64::consts::TAU / 64.0).sin_cos())
        .map(|(s, c)| (3.0 + c, s))
        .collect();
    let mut c = XyChart::new("", Axis::linear("x"), Axis::linear("y"));
    c.series.push(Series::new("", circle).style(Style::line().filled_with("#ccc")));
    c.equal_aspect = true;
    let svg = c.to_svg();
    let d = series_d(&svg);
    let pts: Vec<(f64, f64)> = d
        .split(['M', 'L'])
        .filter(|s| !s.is_empty())
        .map(|p| p.split_once(',').unwrap())
        .map(|(a, b)| (a.parse().unwrap(), b.parse().unwrap()))
        .collect();
    let span = |f: fn(&(f64, f64)) -> f64| {
        let v: Vec<f64> = pts.iter().map(f).collect();
        v.iter().cloned().fold(f64::MIN, f64::max) - v.iter().cloned().fold(f64::MAX, f64::min)
    };
    let (w, h) = (span(|p| p.0), span(|p| p.1));
    assert!((w - h).abs() < 0.05 * w, "{w} x {h} px");
    assert!(svg.contains("class=\"fill-0\""));
    c.equal_aspect = false;
    assert!(!c.to_svg().contains(&format!("d=\"{d}\"")), "the default stretches it");
}

/// The decoded pixels of a PNG (RGBA, premultiplied).
fn pixels(png: &[u8]) -> resvg::tiny_skia::Pixmap {
    resvg::tiny_skia::Pixmap::decode_png(png).unwrap()
}

fn sample_chart() -> XyChart {
    let (x, y) = (Axis::linear("x").with_range(0.0, 1.0), Axis::linear("y").with_range(0.0, 1.0));
    let st = Style::line().width(4.0).color("#0072B2");
    XyChart::new("title", x, y).with(Series::new("a", vec![(0.0, 0.0), (1.0, 1.0)]).style(st))
}

#[test]
fn png_is_a_rendering_of_the_chart() {
    let c = sample_chart();
    let dir = std::env::temp_dir().join(format!("charts-png-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("c.png");
    save(&path, &c.to_svg()).unwrap();
    let png = std::fs::read(&path).unwrap();
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    assert!(png.len() > 2000, "{} bytes", png.len());
    let p = pixels(&png);
    assert_eq!((p.width() as f32, p.height() as f32), (640.0 * PNG_SCALE, 440.0 * PNG_SCALE));
    let px: Vec<_> = p.pixels().iter().map(|c| (c.red(), c.green(), c.blue(), c.alpha())).collect();
    let white = px.iter().filter(|c| **c == (255, 255, 255, 255)).count();
    assert!(white > px.len() / 2 && white < px.len() - 1000, "background and ink");
    // The series' colour is there: the diagonal through the middle of the plot area.
    let (x, y, w, h) = plot_area(&c.to_svg());
    let at = |u: f64, v: f64| {
        let (i, j) = ((u * PNG_SCALE as f64) as u32, (v * PNG_SCALE as f64) as u32);
        let c = p.pixel(i, j).unwrap();
        (c.red(), c.green(), c.blue())
    };
    assert_eq!(at(x + w / 2.0, y + h / 2.0), (0x00, 0x72, 0xB2));
    assert_eq!(at(x + w / 4.0, y + h / 4.0), (255, 255, 255), "off the line");
    // The title is drawn in a font: its band differs from the same chart without a title.
    let mut untitled = c.clone();
    untitled.title = "      ".into(); // the same layout, no glyphs
    let q = pixels(&to_png(&untitled.to_svg(), PNG_SCALE).unwrap());
    let band = |m: &resvg::tiny_skia::Pixmap| {
        let (y0, y1) = ((10.0 * PNG_SCALE) as u32, (30.0 * PNG_SCALE) as u32);
        (y0..y1)
            .flat_map(|j| (0..m.width()).map(move |i| (i, j)))
            .filter(|&(i, j)| m.pixel(i, j).unwrap().red() < 128)
            .count()
    };
    assert!(band(&p) > 50 && band(&q) == 0, "title ink {} vs {}", band(&p), band(&q));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn pdf_is_one_page_of_the_charts_size_with_its_font() {
    let c = sample_chart();
    let dir = std::env::temp_dir().join(format!("charts-pdf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("c.PDF");
    save(&path, &c.to_svg()).unwrap();
    let pdf = std::fs::read(&path).unwrap();
    let text = String::from_utf8_lossy(&pdf);
    assert!(pdf.starts_with(b"%PDF-1.") && text.trim_end().ends_with("%%EOF"));
    assert!(pdf.len() > 2000, "{} bytes", pdf.len());
    assert_eq!(
        text.matches("/Type /Page\n").count()
            + text.matches("/Type /Page\r").count()
            + text.matches("/Type /Page ").count()
            + text.matches("/Type /Page/").count(),
        1,
        "one page"
    );
    // 640 x 440 px at 96 px per inch = 480 x 330 pt.
    assert!(text.contains("/MediaBox [0 0 480 330]"), "{}", &text[..text.len().min(2000)]);
    assert!(text.contains("/FontFile2") || text.contains("/FontFile3"), "the font is embedded");
    // Without text, no font.
    let mut bare = c.clone();
    (bare.title, bare.x.label, bare.y.label, bare.series[0].label) = Default::default();
    let svg = bare.to_svg().replace("<text", "<!--").replace("</text>", "-->");
    let pdf = String::from_utf8_lossy(&to_pdf(&svg).unwrap()).into_owned();
    assert!(!pdf.contains("/FontFile"));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn save_picks_the_format_by_extension_and_refuses_others() {
    let dir = std::env::temp_dir().join(format!("charts-fmt-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = sample_chart().to_svg();
    save(dir.join("a.svg"), &svg).unwrap();
    assert_eq!(std::fs::read_to_string(dir.join("a.svg")).unwrap(), svg);
    let e = save(dir.join("a.jpg"), &svg).unwrap_err();
    assert_eq!(e.kind(), std::io::ErrorKind::InvalidInput);
    assert!(!dir.join("a.jpg").exists());
    assert!(to_png("<svg", 1.0).is_err() && to_pdf("not svg").is_err());
    assert_eq!(Format::from_path(Path::new("x.Png")), Some(Format::Png));
    assert_eq!(Format::from_path(Path::new("-")), None, "no extension: callers decide");
    assert_eq!(Format::from_path(Path::new("x")), None);
    std::fs::remove_dir_all(&dir).unwrap();
}
