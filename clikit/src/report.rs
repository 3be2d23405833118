//! The JSON form of a solve, shared by every command that answers with a bridge (`tablegen solve`,
//! `tablegen rupture`, `evaluator query`), so scripts can compare them key by key.

use serde_json::{json, Map, Value};
use tablegen::methods::{MethodError, MethodOutcome};
use tablegen::table::{TableError, TableOutcome};
use tablegen::volume::{VolumeBridge, VolumeFamily, VolumeOutcome};
use tablegen::{Bridge, Outcome, SolveError};

/// The dimensionless fields of a bridge.
pub fn bridge_fields(b: &Bridge) -> Map<String, Value> {
    let d = &b.diagnostics;
    let v = json!({
        "gap": b.gap,
        "volume": b.volume,
        "force": b.force,
        "delta1": b.delta1,
        "delta2": b.delta2,
        "neck_radius": b.neck_radius,
        "min_radius": b.min_radius,
        "area": b.area,
        "rupture_gap": b.rupture_gap,
        "branch": b.branch.as_str(),
        "diagnostics": {
            "evaluations": d.evaluations,
            "iterations": d.iterations,
            "quadrature_nodes": d.quadrature_nodes,
            "quadrature_error_bound": d.quadrature_error_bound,
            "delta1_uncertainty_deg": d.delta1_uncertainty.to_degrees(),
            "gap_residual": d.gap_residual,
            "volume_error_estimate": d.volume_error_estimate,
        }
    });
    match v {
        Value::Object(m) => m,
        _ => unreachable!("json! of an object literal"),
    }
}

/// The keys every single-bridge answer carries (`tablegen solve`, `rupture`, the methods,
/// `evaluator query`), `null` where the answer has no such value: a script compares them key by
/// key.
pub const BRIDGE_KEYS: [&str; 11] = [
    "gap",
    "volume",
    "force",
    "delta1",
    "delta2",
    "neck_radius",
    "min_radius",
    "area",
    "rupture_gap",
    "branch",
    "diagnostics",
];

/// Fills in the keys of [`BRIDGE_KEYS`] an answer does not give, as `null`.
fn complete(mut m: Map<String, Value>) -> Map<String, Value> {
    for k in BRIDGE_KEYS {
        m.entry(k).or_insert(Value::Null);
    }
    m
}

/// The inputs and the method's name: the head of every answer.
fn head(inputs: &[(&str, f64)], method: &str) -> Map<String, Value> {
    let mut m = Map::new();
    for (k, v) in inputs {
        m.insert((*k).to_string(), json!(v));
    }
    m.insert("method".into(), json!(method));
    m
}

/// A "no_bridge" answer: the bridge fields null, the rupture gap when known, a message.
fn no_bridge(m: &mut Map<String, Value>, rupture_gap: Option<f64>, message: String) {
    m.insert("status".into(), json!("no_bridge"));
    for k in ["volume", "force", "delta1", "delta2", "neck_radius"] {
        m.insert(k.into(), Value::Null);
    }
    m.insert("rupture_gap".into(), json!(rupture_gap));
    m.insert("message".into(), json!(message));
}

/// A "failed" answer: every result field null, the reason.
fn failed(m: &mut Map<String, Value>, message: String) {
    m.insert("status".into(), json!("failed"));
    for k in ["volume", "force", "delta1", "delta2", "rupture_gap"] {
        m.insert(k.into(), Value::Null);
    }
    m.insert("message".into(), json!(message));
}

fn beyond(d: f64) -> String {
    format!("gap exceeds the rupture gap D*_rupt = {d:.10e} at this suction")
}

/// The whole answer: `status` ("ok", "no_bridge", "failed"), the inputs, the bridge fields
/// (`null` where there is no bridge), `message` when status is not ok, and the method's name.
pub fn outcome_json(
    inputs: &[(&str, f64)],
    method: &str,
    result: &Result<Outcome, SolveError>,
) -> Value {
    let mut m = head(inputs, method);
    match result {
        Ok(Outcome::Bridge(b)) => {
            m.insert("status".into(), json!("ok"));
            m.extend(bridge_fields(b));
        }
        Ok(Outcome::NoBridge(fold)) => {
            no_bridge(&mut m, Some(fold.rupture_gap), beyond(fold.rupture_gap));
            m.insert("fold".into(), Value::Object(bridge_fields(fold)));
        }
        Err(e) => failed(&mut m, e.to_string()),
    }
    Value::Object(complete(m))
}

/// The answer of an approximate method, with the same keys as [`outcome_json`] (fields a method
/// does not provide are `null`).
pub fn method_json(
    inputs: &[(&str, f64)],
    method: &str,
    result: &Result<MethodOutcome, MethodError>,
) -> Value {
    let mut m = head(inputs, method);
    match result {
        Ok(MethodOutcome::Bridge(b)) => {
            m.insert("status".into(), json!("ok"));
            m.insert("volume".into(), json!(b.volume));
            m.insert("force".into(), json!(b.force));
            m.insert("delta1".into(), json!(b.delta1));
            m.insert("delta2".into(), json!(b.delta2));
            m.insert("neck_radius".into(), json!(b.neck_radius));
            m.insert("rupture_gap".into(), json!(b.rupture_gap));
            m.insert("diagnostics".into(), json!({ "iterations": b.iterations }));
        }
        Ok(MethodOutcome::NoBridge { rupture_gap }) => {
            no_bridge(&mut m, *rupture_gap, format!("{method}: no bridge at this gap and suction"))
        }
        Err(e) => failed(&mut m, e.to_string()),
    }
    Value::Object(complete(m))
}

/// The answer of a table query, with the same keys as [`outcome_json`] plus
/// `"interpolated": true`. A table holds V*, F*, the filling angles and the rupture gap of the
/// stable bridge; the profile's `neck_radius`, `min_radius` and `area` are `null` (the exact
/// solver, `tablegen solve`, gives them).
pub fn table_json(inputs: &[(&str, f64)], result: &Result<TableOutcome, TableError>) -> Value {
    let mut m = head(inputs, "table");
    m.insert("interpolated".into(), json!(true));
    match result {
        Ok(TableOutcome::Bridge(b)) => {
            m.insert("status".into(), json!("ok"));
            m.insert("volume".into(), json!(b.volume));
            m.insert("force".into(), json!(b.force));
            m.insert("delta1".into(), json!(b.delta1));
            m.insert("delta2".into(), json!(b.delta2));
            m.insert("rupture_gap".into(), json!(b.rupture_gap));
            m.insert("branch".into(), json!("stable"));
        }
        Ok(TableOutcome::NoBridge { rupture_gap }) => {
            no_bridge(&mut m, Some(*rupture_gap), beyond(*rupture_gap));
            m.remove("neck_radius");
        }
        Err(e) => failed(&mut m, e.to_string()),
    }
    Value::Object(complete(m))
}

/// The fields of a constant-volume bridge: the keys of [`bridge_fields`] plus `suction` (H, any
/// sign), `turning` (the tangent angle turns along the profile) and `rupture` (how the family
/// ends). At a wall `delta2` is null and `wall_contact_radius` is given.
fn volume_fields(fam: &VolumeFamily, b: &VolumeBridge) -> Map<String, Value> {
    let m = &b.member;
    let min_radius = m.span.y_range.0;
    let v = json!({
        "gap": m.gap.max(0.0),
        "volume": m.volume,
        "force": m.force,
        "h": m.h,
        "delta1": m.delta1.to_degrees(),
        "delta2": m.delta2.map(f64::to_degrees),
        "wall_contact_radius": m.delta2.is_none().then_some(m.contact_radius.1),
        "neck_radius": m.span.neck,
        "min_radius": min_radius,
        "max_radius": m.span.y_range.1,
        "turning": m.span.turning,
        "area": m.area(),
        "rupture_gap": fam.rupture_gap(),
        "rupture": fam.rupture_kind().as_str(),
        "branch": b.branch.as_str(),
        "diagnostics": {
            "evaluations": fam.evaluations() + b.evaluations,
            "quadrature_nodes": m.span.report.nodes,
            "quadrature_error_bound": m.span.report.error_bound,
            "gap_residual": b.gap_residual,
            "volume_residual": b.volume_residual,
            "volume_error_estimate": m.volume_error_estimate(),
        }
    });
    match v {
        Value::Object(m) => m,
        _ => unreachable!("json! of an object literal"),
    }
}

/// The answer of a constant-volume solve, with the keys of [`outcome_json`] plus those of
/// `volume_fields`; `no_bridge` beyond the constant-volume rupture (the rupture bridge under
/// `fold`).
pub fn volume_json(
    inputs: &[(&str, f64)],
    fam: &Result<VolumeFamily, SolveError>,
    result: Option<&Result<VolumeOutcome, SolveError>>,
) -> Value {
    let mut m = head(inputs, "exact-volume");
    match (fam, result) {
        (Err(e), _) | (Ok(_), Some(Err(e))) => failed(&mut m, e.to_string()),
        (Ok(f), None) => {
            m.insert("status".into(), json!("ok"));
            m.extend(volume_fields(f, &f.rupture()));
        }
        (Ok(f), Some(Ok(VolumeOutcome::Bridge(b)))) => {
            m.insert("status".into(), json!("ok"));
            m.extend(volume_fields(f, b));
        }
        (Ok(f), Some(Ok(VolumeOutcome::NoBridge(b)))) => {
            let d = f.rupture_gap();
            no_bridge(
                &mut m,
                Some(d),
                format!("gap exceeds the constant-volume rupture gap {d:.10e}"),
            );
            m.insert("fold".into(), Value::Object(volume_fields(f, b)));
        }
    }
    Value::Object(m)
}
