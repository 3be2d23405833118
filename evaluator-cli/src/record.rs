//! The one serialiser of a retention point: the CSV header and the JSON keys come from the same
//! column list, so they cannot drift apart, and every output carries the inputs that made it.

use evaluator::retention::Point;
use serde_json::{json, Map, Value};
use std::fmt::Write as _;

/// How the capillary stress is signed, said in every output that carries it.
pub const STRESS_CONVENTION: &str = "tension positive (Love-Weber sum of attractive bridge \
    forces); soil mechanics' compression-positive suction stress is its negative";

/// One value of a record.
enum Cell {
    Int(usize),
    Float(f64),
    Missing,
}

/// One column: its key (CSV header and JSON key alike) and how to read it from a point.
struct Column {
    key: &'static str,
    get: fn(&Point) -> Cell,
}

fn opt(v: Option<f64>) -> Cell {
    v.map_or(Cell::Missing, Cell::Float)
}

fn stress(p: &Point, i: usize, j: usize) -> Cell {
    opt(p.stress.map(|s| s[i][j]))
}

/// The columns of a retention point, in output order. Units are in the keys.
const COLUMNS: &[Column] = &[
    Column { key: "suction_pa", get: |p| Cell::Float(p.suction_pa) },
    Column { key: "saturation", get: |p| Cell::Float(p.saturation) },
    Column { key: "water_content_volumetric", get: |p| Cell::Float(p.water_content_volumetric) },
    Column { key: "water_content_gravimetric", get: |p| Cell::Float(p.water_content_gravimetric) },
    Column { key: "water_volume_m3", get: |p| Cell::Float(p.water_volume) },
    Column { key: "bridges", get: |p| Cell::Int(p.bridges) },
    Column { key: "coordination_number", get: |p| Cell::Float(p.coordination_number) },
    Column { key: "merged_fraction", get: |p| opt(p.merged_fraction) },
    Column { key: "capillary_stress_mean_pa", get: |p| opt(p.capillary_stress_mean) },
    Column { key: "capillary_stress_deviator_pa", get: |p| opt(p.capillary_stress_deviator) },
    Column { key: "capillary_stress_xx_pa", get: |p| stress(p, 0, 0) },
    Column { key: "capillary_stress_yy_pa", get: |p| stress(p, 1, 1) },
    Column { key: "capillary_stress_zz_pa", get: |p| stress(p, 2, 2) },
    Column { key: "capillary_stress_xy_pa", get: |p| stress(p, 0, 1) },
    Column { key: "capillary_stress_xz_pa", get: |p| stress(p, 0, 2) },
    Column { key: "capillary_stress_yz_pa", get: |p| stress(p, 1, 2) },
    Column { key: "exact_fallback_pairs", get: |p| Cell::Int(p.exact_fallback_pairs) },
];

/// The keys of a point, in order (the CSV header after `packing`).
pub fn keys() -> impl Iterator<Item = &'static str> {
    COLUMNS.iter().map(|c| c.key)
}

/// A point as a JSON object with the CSV's keys (missing values are `null`).
pub fn point_json(p: &Point) -> Value {
    let mut m = Map::new();
    for c in COLUMNS {
        let v = match (c.get)(p) {
            Cell::Int(n) => json!(n),
            Cell::Float(x) => json!(x),
            Cell::Missing => Value::Null,
        };
        m.insert(c.key.into(), v);
    }
    Value::Object(m)
}

/// The inputs and provenance of a set of curves, as ordered (key, value) pairs: the comment
/// header of a CSV, the top-level keys of a JSON object.
pub type Meta = Vec<(&'static str, Value)>;

fn meta_text(v: &Value) -> String {
    match v {
        Value::String(s) => s.clone(),
        other => other.to_string(),
    }
}

/// A point and the columns a model adds after the common ones (the full model's pendular
/// saturation and saturated pore fraction), with the same keys in CSV and JSON.
pub struct Row<'a> {
    /// The retention point.
    pub point: &'a Point,
    /// Extra (key, value) columns, the same keys on every row of a curve.
    pub extra: Vec<(&'static str, f64)>,
}

/// One CSV of any number of curves: `# key: value` comment lines for `common` (the inputs), one
/// `# packing NAME: ...` line per curve with its own facts (those that are not null), then a
/// header and one row per point with the packing's name first (several packings make one valid
/// CSV; readers skip `#` lines, e.g. pandas' `comment="#"`).
pub fn csv(common: &Meta, curves: &[(String, Meta, &[Point])]) -> String {
    let rows: Vec<(String, Meta, Vec<Row>)> = curves
        .iter()
        .map(|(n, f, pts)| {
            (n.clone(), f.clone(), pts.iter().map(|p| Row { point: p, extra: vec![] }).collect())
        })
        .collect();
    rows_csv(common, &rows)
}

/// As [`csv`], for rows with extra columns (their keys from the first row).
pub fn rows_csv(common: &Meta, curves: &[(String, Meta, Vec<Row>)]) -> String {
    let mut s = String::new();
    for (k, v) in common {
        let _ = writeln!(s, "# {k}: {}", meta_text(v));
    }
    for (name, facts, _) in curves {
        let f: Vec<String> = facts
            .iter()
            .filter(|(_, v)| !v.is_null())
            .map(|(k, v)| format!("{k}={}", meta_text(v)))
            .collect();
        if !f.is_empty() {
            let _ = writeln!(s, "# packing {name}: {}", f.join(", "));
        }
    }
    let extra: Vec<&str> = curves
        .iter()
        .find_map(|(_, _, rows)| rows.first())
        .map_or(vec![], |r| r.extra.iter().map(|(k, _)| *k).collect());
    s += "packing";
    for k in keys().chain(extra.iter().copied()) {
        s.push(',');
        s += k;
    }
    s.push('\n');
    for (name, _, rows) in curves {
        for r in rows {
            s += &csv_field(name);
            for c in COLUMNS {
                s.push(',');
                match (c.get)(r.point) {
                    Cell::Int(n) => {
                        let _ = write!(s, "{n}");
                    }
                    Cell::Float(x) => {
                        let _ = write!(s, "{x:.9e}");
                    }
                    Cell::Missing => {}
                }
            }
            for (_, x) in &r.extra {
                let _ = write!(s, ",{x:.9e}");
            }
            s.push('\n');
        }
    }
    s
}

/// A row as a JSON object: [`point_json`]'s keys, then the extra ones.
pub fn row_json(r: &Row) -> Value {
    let mut v = point_json(r.point);
    if let Value::Object(m) = &mut v {
        for (k, x) in &r.extra {
            m.insert((*k).into(), json!(x));
        }
    }
    v
}

/// A CSV field: quoted when it holds a comma, a quote or a line break.
fn csv_field(text: &str) -> String {
    if text.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", text.replace('"', "\"\""))
    } else {
        text.to_string()
    }
}

/// One curve as a JSON object: `common`, then the curve's own facts, then its points.
pub fn curve_json(common: &Meta, name: &str, facts: &Meta, pts: &[Point]) -> Value {
    let mut m = Map::new();
    m.insert("packing".into(), json!(name));
    for (k, v) in common.iter().chain(facts) {
        m.insert((*k).into(), v.clone());
    }
    m.insert("points".into(), Value::Array(pts.iter().map(point_json).collect()));
    Value::Object(m)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn point(stress: bool) -> Point {
        Point {
            suction_pa: 1e4,
            bridges: 3,
            coordination_number: 1.5,
            water_volume: 2e-12,
            saturation: 0.1,
            water_content_volumetric: 0.04,
            water_content_gravimetric: 0.015,
            merged_fraction: stress.then_some(0.25),
            stress: stress.then_some([[1.0, 2.0, 3.0], [2.0, 4.0, 5.0], [3.0, 5.0, 6.0]]),
            capillary_stress_mean: stress.then_some(11.0 / 3.0),
            capillary_stress_deviator: stress.then_some(7.0),
            exact_fallback_pairs: 0,
        }
    }

    #[test]
    fn csv_header_and_json_keys_are_the_same_and_values_round_trip() {
        let pts = [point(true), point(false)];
        let common: Meta = vec![("theta_deg", json!(30.0)), ("table", json!("t.h5"))];
        let text = csv(&common, &[("a,b".into(), vec![("grains", json!(2))], &pts)]);
        let mut lines = text.lines().filter(|l| !l.starts_with('#'));
        let header: Vec<&str> = lines.next().unwrap().split(',').collect();
        let j = point_json(&pts[0]);
        let jkeys: Vec<&str> = j.as_object().unwrap().keys().map(|k| k.as_str()).collect();
        let mut sorted_header = header[1..].to_vec();
        sorted_header.sort();
        let mut sorted_json = jkeys.clone();
        sorted_json.sort();
        assert_eq!(sorted_header, sorted_json);
        assert!(text.contains("# theta_deg: 30.0\n# table: t.h5\n"), "{text}");
        assert!(text.contains("# packing a,b: grains=2\n"), "{text}");
        // Rows: the quoted name, then each value parses back to the JSON value; missing is empty.
        for (row, p) in lines.zip(&pts) {
            let (name, rest) = row.split_at(row.find("\",").unwrap() + 2);
            assert_eq!(name, "\"a,b\",");
            let cells: Vec<&str> = rest.split(',').collect();
            assert_eq!(cells.len(), header.len() - 1);
            let j = point_json(p);
            for (k, c) in header[1..].iter().zip(cells) {
                match &j[*k] {
                    Value::Null => assert_eq!(c, "", "{k}"),
                    v => {
                        let x: f64 = c.parse().unwrap();
                        let y = v.as_f64().unwrap();
                        assert!((x - y).abs() <= 1e-9 * y.abs(), "{k}: {x} vs {y}");
                    }
                }
            }
        }
        assert_eq!(point_json(&pts[0])["capillary_stress_xz_pa"], 3.0);
        assert_eq!(point_json(&pts[1])["capillary_stress_xz_pa"], Value::Null);
    }
}
