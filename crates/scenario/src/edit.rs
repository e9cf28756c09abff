//! Editing scenario text: `--set PATH=VALUE` overrides and writing calibrated values back.
//!
//! Edits go through `serde_json::Value` with `preserve_order`, so key order (and with it the
//! file's reading order) survives; the output is written by [`to_canonical_text`], the format the
//! committed assets are kept in (so writing back an unchanged value reproduces the file).

use crate::error::ScenarioError;
use serde_json::Value;

/// Applies `(path, value)` overrides in order and returns the edited text (not yet validated:
/// load it with [`crate::Scenario::from_json_str`]).
///
/// `path` is dotted (`contact.k_normal`, `astronaut.joints.wrist.initial_right.2`); a path that
/// names a `{value, unit, source}` quantity sets its `value`, and a numeric segment indexes an
/// array. `value` is parsed as JSON (`2000`, `[0, 0, -50]`, `"rk4"`), and if that fails, taken as
/// a bare string (`rk4`). The new value must have the JSON type of the old one.
pub fn apply_overrides<P: AsRef<str>, V: AsRef<str>>(
    text: &str,
    overrides: &[(P, V)],
) -> Result<String, ScenarioError> {
    let mut root = parse(text)?;
    for (path, value) in overrides {
        let raw = value.as_ref().trim();
        let parsed =
            serde_json::from_str::<Value>(raw).unwrap_or_else(|_| Value::String(raw.to_string()));
        set_in(&mut root, path.as_ref(), parsed)?;
    }
    Ok(to_canonical_text(&root))
}

/// Sets one value (e.g. the calibrated `initial.gap`) and returns the edited text; same path rules
/// as [`apply_overrides`].
pub fn set_value(text: &str, path: &str, value: Value) -> Result<String, ScenarioError> {
    let mut root = parse(text)?;
    set_in(&mut root, path, value)?;
    Ok(to_canonical_text(&root))
}

/// Reads the value at `path` (same path rules as [`apply_overrides`]).
pub fn get_value(text: &str, path: &str) -> Result<Value, ScenarioError> {
    let root = parse(text)?;
    let steps = resolve(&root, path, true)?;
    Ok(walk(&root, &steps).clone())
}

fn parse(text: &str) -> Result<Value, ScenarioError> {
    // Checked before the edit: the rewritten text would keep only the last copy.
    if let Some((path, key)) = crate::dupkeys::first_duplicate_key(text) {
        return Err(ScenarioError::Override {
            path: if path.is_empty() { ".".into() } else { path },
            problem: format!(
                "duplicate key `{key}` in the scenario text (each key may appear once)"
            ),
        });
    }
    serde_json::from_str(text).map_err(|e| ScenarioError::Override {
        path: ".".to_string(),
        problem: format!("the scenario text is not JSON: {e}"),
    })
}

fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "an array",
        Value::Object(_) => "an object",
    }
}

/// One step of a resolved path.
enum Step {
    Key(String),
    Index(usize),
}

/// Resolves `path` to concrete steps, descending into `value` of quantities (also at the end when
/// `into_final_value`).
fn resolve(root: &Value, path: &str, into_final_value: bool) -> Result<Vec<Step>, ScenarioError> {
    let err = |problem: String| ScenarioError::Override {
        path: path.to_string(),
        problem,
    };
    if path.is_empty() {
        return Err(err("empty path".to_string()));
    }
    let mut steps = Vec::new();
    let mut node = root;
    let mut walked = String::new();
    for seg in path.split('.') {
        // A quantity stands for its value: `a.initial_right.2` indexes `a.initial_right.value`.
        if let Value::Object(map) = node {
            if let (false, Some(inner)) = (map.contains_key(seg), map.get("value")) {
                steps.push(Step::Key("value".to_string()));
                node = inner;
            }
        }
        let here = if walked.is_empty() {
            "the root".to_string()
        } else {
            format!("`{walked}`")
        };
        node = match node {
            Value::Object(map) => match map.get(seg) {
                Some(next) => {
                    steps.push(Step::Key(seg.to_string()));
                    next
                }
                None => {
                    let keys: Vec<&str> = map.keys().map(String::as_str).collect();
                    return Err(err(format!(
                        "no field `{seg}` in {here} (fields: {})",
                        keys.join(", ")
                    )));
                }
            },
            Value::Array(items) => {
                let idx: usize = seg
                    .parse()
                    .map_err(|_| err(format!("{here} is an array: `{seg}` is not an index")))?;
                let next = items.get(idx).ok_or_else(|| {
                    err(format!(
                        "index {idx} out of range: {here} has {} elements",
                        items.len()
                    ))
                })?;
                steps.push(Step::Index(idx));
                next
            }
            other => {
                return Err(err(format!(
                    "{here} is {}, it has no field `{seg}`",
                    kind(other)
                )))
            }
        };
        if !walked.is_empty() {
            walked.push('.');
        }
        walked.push_str(seg);
    }
    if into_final_value {
        if let Value::Object(map) = node {
            if map.contains_key("value") {
                steps.push(Step::Key("value".to_string()));
            }
        }
    }
    Ok(steps)
}

fn walk_mut<'a>(root: &'a mut Value, steps: &[Step]) -> &'a mut Value {
    let mut node = root;
    for step in steps {
        node = match step {
            Step::Key(k) => &mut node[k.as_str()],
            Step::Index(i) => &mut node[*i],
        };
    }
    node
}

fn walk<'a>(root: &'a Value, steps: &[Step]) -> &'a Value {
    let mut node = root;
    for step in steps {
        node = match step {
            Step::Key(k) => &node[k.as_str()],
            Step::Index(i) => &node[*i],
        };
    }
    node
}

fn set_in(root: &mut Value, path: &str, value: Value) -> Result<(), ScenarioError> {
    let steps = resolve(root, path, true)?;
    let old = walk(root, &steps);
    if std::mem::discriminant(old) != std::mem::discriminant(&value) {
        return Err(ScenarioError::Override {
            path: path.to_string(),
            problem: format!(
                "expected {} (like {}), got {}",
                kind(old),
                compact(old),
                compact(&value)
            ),
        });
    }
    *walk_mut(root, &steps) = value;
    Ok(())
}

fn compact(v: &Value) -> String {
    let mut out = String::new();
    write_value(&mut out, v, 0, true);
    out
}

/// Writes JSON in the assets' canonical layout: objects one key per line (two-space indent),
/// arrays of scalars on one line (`[0.0, 0.22, 0.0]`), other arrays one element per line, and a
/// final newline. Deterministic: the same value always gives the same bytes.
pub fn to_canonical_text(value: &Value) -> String {
    let mut out = String::new();
    write_value(&mut out, value, 0, false);
    out.push('\n');
    out
}

fn is_scalar(v: &Value) -> bool {
    !matches!(v, Value::Array(_) | Value::Object(_))
}

fn write_value(out: &mut String, v: &Value, indent: usize, inline: bool) {
    match v {
        Value::Object(map) if !map.is_empty() && !inline => {
            out.push_str("{\n");
            let n = map.len();
            for (k, (key, item)) in map.iter().enumerate() {
                push_indent(out, indent + 1);
                out.push_str(&Value::String(key.clone()).to_string());
                out.push_str(": ");
                write_value(out, item, indent + 1, false);
                if k + 1 < n {
                    out.push(',');
                }
                out.push('\n');
            }
            push_indent(out, indent);
            out.push('}');
        }
        Value::Object(map) => {
            let parts: Vec<String> = map
                .iter()
                .map(|(key, item)| format!("{}: {}", Value::String(key.clone()), compact(item)))
                .collect();
            out.push('{');
            out.push_str(&parts.join(", "));
            out.push('}');
        }
        Value::Array(items) if inline || items.iter().all(is_scalar) => {
            let parts: Vec<String> = items.iter().map(compact).collect();
            out.push('[');
            out.push_str(&parts.join(", "));
            out.push(']');
        }
        Value::Array(items) => {
            out.push_str("[\n");
            let n = items.len();
            for (k, item) in items.iter().enumerate() {
                push_indent(out, indent + 1);
                write_value(out, item, indent + 1, false);
                if k + 1 < n {
                    out.push(',');
                }
                out.push('\n');
            }
            push_indent(out, indent);
            out.push(']');
        }
        scalar => out.push_str(&scalar.to_string()),
    }
}

fn push_indent(out: &mut String, indent: usize) {
    for _ in 0..indent {
        out.push_str("  ");
    }
}

/// One `{value, unit, source}` quantity or `{value, source}` option of a scenario text.
#[derive(Debug, Clone, PartialEq)]
pub struct QuantityRow {
    /// Dotted path (`contact.k_normal`).
    pub path: String,
    /// The value as written (compact JSON).
    pub value: String,
    /// The unit, if the entry has one.
    pub unit: Option<String>,
    /// Where it comes from.
    pub source: String,
}

/// Every quantity and option of a scenario text with its source, in file order (for reports
/// and for the "every number has a source" check).
pub fn quantities(text: &str) -> Result<Vec<QuantityRow>, ScenarioError> {
    fn walk(v: &Value, path: &str, out: &mut Vec<QuantityRow>) {
        match v {
            Value::Object(map) if map.contains_key("value") && map.contains_key("source") => {
                out.push(QuantityRow {
                    path: path.to_string(),
                    value: compact(&map["value"]),
                    unit: map.get("unit").and_then(Value::as_str).map(str::to_string),
                    source: map["source"].as_str().unwrap_or_default().to_string(),
                });
            }
            Value::Object(map) => {
                for (k, item) in map {
                    let p = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    walk(item, &p, out);
                }
            }
            Value::Array(items) => {
                for (i, item) in items.iter().enumerate() {
                    walk(item, &format!("{path}.{i}"), out);
                }
            }
            _ => {}
        }
    }
    let root = parse(text)?;
    let mut out = Vec::new();
    walk(&root, "", &mut out);
    Ok(out)
}

/// Paths of numbers that are not inside a `{value, ...}` quantity (there should be none: every
/// number carries its unit and source).
pub fn bare_numbers(text: &str) -> Result<Vec<String>, ScenarioError> {
    fn walk(v: &Value, path: &str, out: &mut Vec<String>) {
        match v {
            Value::Object(map) if map.contains_key("value") => {}
            Value::Object(map) => {
                for (k, item) in map {
                    let p = if path.is_empty() {
                        k.clone()
                    } else {
                        format!("{path}.{k}")
                    };
                    walk(item, &p, out);
                }
            }
            Value::Array(items) => {
                for (i, item) in items.iter().enumerate() {
                    walk(item, &format!("{path}.{i}"), out);
                }
            }
            Value::Number(_) => out.push(path.to_string()),
            _ => {}
        }
    }
    let root = parse(text)?;
    let mut out = Vec::new();
    walk(&root, "", &mut out);
    Ok(out)
}
