//! Why a JSON truth file did not read: which box, which field.
//!
//! The reader ([`crate::truth::parse_json`]) deserializes the whole file in
//! one go; when that fails, serde's message names neither the box nor (for an
//! untagged list-or-wrapper) the field. This reads the file again as plain
//! JSON values and looks for the first box that does not deserialize, then
//! for its first missing or mistyped field, in the order of the CSV columns.

use std::path::Path;

use serde::de::DeserializeOwned;
use serde_json::Value;

use crate::truth::{TruthBox, COLUMNS};
use crate::EvalError;

/// The error for `text` that failed to read as boxes with serde error `e`.
pub(crate) fn diagnose(text: &str, path: &Path, e: serde_json::Error) -> EvalError {
    let whole = |message: String, line: usize| EvalError::Parse {
        path: path.to_path_buf(),
        line,
        message,
    };
    let value: Value = match serde_json::from_str(text) {
        Ok(v) => v,
        // not JSON at all: serde's message has the line and column
        Err(syntax) => return whole(syntax.to_string(), syntax.line()),
    };
    let items = match value {
        Value::Array(items) => items,
        Value::Object(mut map) => match map.remove("boxes") {
            Some(Value::Array(items)) => items,
            Some(_) => return whole("`boxes` is not a list of boxes".into(), 0),
            None => {
                return whole(
                    "neither a list of boxes nor an object with a `boxes` list".into(),
                    0,
                )
            }
        },
        _ => {
            return whole(
                "neither a list of boxes nor an object with a `boxes` list".into(),
                0,
            )
        }
    };
    for (index, item) in items.into_iter().enumerate() {
        if let Err(err) = serde_json::from_value::<TruthBox>(item.clone()) {
            let field = |name: &str| item.get(name).and_then(Value::as_u64);
            return EvalError::BadBox {
                path: path.to_path_buf(),
                index,
                frame: field("frame"),
                id: field("id"),
                problem: problem(&item).unwrap_or_else(|| err.to_string()),
            };
        }
    }
    // every box reads alone: report serde's own message
    whole(e.to_string(), e.line())
}

/// The first missing or mistyped field of a box object, in words.
fn problem(item: &Value) -> Option<String> {
    let map = match item {
        Value::Object(map) => map,
        other => return Some(format!("not a JSON object but {}", kind(other))),
    };
    COLUMNS.iter().find_map(|&name| {
        let Some(v) = map.get(name) else {
            return Some(format!("missing field `{name}`"));
        };
        let typed = match name {
            "frame" | "id" => check::<u64>(v),
            "class" => check::<String>(v),
            "moving" => check::<bool>(v),
            _ => check::<f64>(v),
        };
        typed.map(|e| format!("field `{name}`: {e}"))
    })
}

/// Serde's complaint about `v` as a `T`, if any.
fn check<T: DeserializeOwned>(v: &Value) -> Option<serde_json::Error> {
    T::deserialize(v).err()
}

/// A JSON value's kind, in words.
fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "a list",
        Value::Object(_) => "an object",
    }
}
