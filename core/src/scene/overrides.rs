//! Scene documents before they are typed: parsing the TOML text, `--set key=value`
//! overrides (dotted keys, TOML values), and one-line parser messages.

use crate::error::SceneError;

/// Sets `key` (dotted path) to `raw` (a TOML value; bare words are taken as strings) in a
/// parsed scene document.
pub fn apply_override(document: &mut toml::Value, assignment: &str) -> Result<(), SceneError> {
    let (key, raw) = assignment.split_once('=').ok_or_else(|| {
        SceneError::invalid(
            "--set",
            assignment,
            "expected key=value, e.g. resolution.spacing=0.005",
        )
    })?;
    let key = key.trim();
    let raw = raw.trim();
    if key.is_empty() {
        return Err(SceneError::invalid("--set", assignment, "empty key"));
    }
    let value: toml::Value = match toml::from_str::<toml::Table>(&format!("v = {raw}")) {
        Ok(mut table) => table.remove("v").expect("parsed key"),
        Err(_) => toml::Value::String(raw.to_string()),
    };
    let mut node = document;
    let parts: Vec<&str> = key.split('.').collect();
    for (k, part) in parts.iter().enumerate() {
        let last = k + 1 == parts.len();
        node = match node {
            toml::Value::Table(table) => {
                if last {
                    table.insert(part.to_string(), value);
                    return Ok(());
                }
                table
                    .entry(part.to_string())
                    .or_insert_with(|| toml::Value::Table(toml::Table::new()))
            }
            toml::Value::Array(items) => {
                let index: usize = part.parse().map_err(|_| {
                    SceneError::invalid(format!("--set {key}"), part, "expected an array index")
                })?;
                let len = items.len();
                let item = items.get_mut(index).ok_or_else(|| {
                    SceneError::invalid(
                        format!("--set {key}"),
                        index,
                        format!("array has {len} entries"),
                    )
                })?;
                if last {
                    *item = value;
                    return Ok(());
                }
                item
            }
            _ => {
                return Err(SceneError::invalid(
                    format!("--set {key}"),
                    part,
                    "this key is not a table",
                ))
            }
        };
    }
    Ok(())
}

/// Parses a scene document (TOML text) with overrides, without validating it.
pub fn parse_document(text: &str, overrides: &[String]) -> Result<toml::Value, SceneError> {
    let mut document: toml::Value = toml::from_str::<toml::Table>(text)
        .map(toml::Value::Table)
        .map_err(|e| SceneError::Parse(one_line(&e.to_string())))?;
    for assignment in overrides {
        apply_override(&mut document, assignment)?;
    }
    Ok(document)
}

/// Collapses a multi-line parser message into one line.
pub fn one_line(message: &str) -> String {
    message
        .lines()
        .map(str::trim)
        .filter(|l| {
            !l.is_empty() && !l.starts_with('|') && !l.chars().all(|c| c == '^' || c == ' ')
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// A value of a scene document as a short text for a message (at most about 60 characters).
pub fn short_value(value: &toml::Value) -> String {
    let text = value.to_string();
    if text.chars().count() > 60 {
        let cut: String = text.chars().take(57).collect();
        format!("{cut}…")
    } else {
        text
    }
}
