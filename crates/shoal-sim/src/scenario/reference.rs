//! The scenario format's reference, rendered from the schema of [`RawScenario`] (its doc
//! comments, types and defaults), so that `docs/scenario-format.md` cannot drift from the code:
//! a test compares the two.

use super::raw::RawScenario;
use serde_json::{Map, Value};
use std::fmt::Write as _;

/// The reference part of `docs/scenario-format.md`: one section per type of the format, the
/// whole file first, each a table of its fields (name, type, default, meaning) or a list of its
/// variants.
pub fn format_reference() -> String {
    let schema = schemars::schema_for!(RawScenario);
    let root = schema.as_value();
    let defs = root
        .get("$defs")
        .and_then(Value::as_object)
        .cloned()
        .unwrap_or_default();
    let mut out = String::new();
    section(&mut out, "RawScenario", root);
    for (name, def) in &defs {
        section(&mut out, name, def);
    }
    out
}

/// A type's name as the reference titles it: without the `Raw` of the code.
fn title(name: &str) -> &str {
    name.strip_prefix("Raw").unwrap_or(name)
}

/// The anchor a Markdown renderer gives the section of `name`.
fn anchor(name: &str) -> String {
    title(name).to_lowercase()
}

fn description(node: &Value) -> String {
    node.get("description")
        .and_then(Value::as_str)
        .unwrap_or("")
        .split('\n')
        .map(str::trim)
        .collect::<Vec<_>>()
        .join(" ")
}

fn section(out: &mut String, name: &str, node: &Value) {
    let _ = writeln!(out, "### {}\n", title(name));
    let text = description(node);
    if !text.is_empty() {
        let _ = writeln!(out, "{text}\n");
    }
    if let Some(variants) = node.get("oneOf").and_then(Value::as_array) {
        let _ = writeln!(out, "One of:\n");
        for variant in variants {
            write_variant(out, variant);
        }
        out.push('\n');
    } else if node.get("properties").is_some() {
        write_fields(out, node);
    }
}

fn write_variant(out: &mut String, variant: &Value) {
    let text = description(variant);
    if let Some(unit) = variant.get("const").and_then(Value::as_str) {
        let _ = writeln!(out, "- `{unit}`: {text}");
        return;
    }
    let Some((name, body)) = variant
        .get("properties")
        .and_then(Value::as_object)
        .and_then(|p| p.iter().next())
    else {
        return;
    };
    if body.get("properties").is_some() {
        let _ = writeln!(out, "- `{name}(..)`: {text}\n");
        let mut table = String::new();
        write_fields(&mut table, body);
        for line in table.lines() {
            if line.is_empty() {
                out.push('\n');
            } else {
                let _ = writeln!(out, "  {line}");
            }
        }
    } else {
        let _ = writeln!(out, "- `{name}({})`: {text}", type_name(body));
    }
}

fn write_fields(out: &mut String, node: &Value) {
    let empty = Map::new();
    let properties = node
        .get("properties")
        .and_then(Value::as_object)
        .unwrap_or(&empty);
    let required: Vec<&str> = node
        .get("required")
        .and_then(Value::as_array)
        .map(|r| r.iter().filter_map(Value::as_str).collect())
        .unwrap_or_default();
    let _ = writeln!(out, "| field | type | default | meaning |");
    let _ = writeln!(out, "|---|---|---|---|");
    for (field, schema) in properties {
        let default = if required.contains(&field.as_str()) {
            "required".to_string()
        } else {
            match schema.get("default") {
                Some(Value::Object(o)) if is_struct_ref(schema) && !is_variant(o) => {
                    "see its section".to_string()
                }
                Some(Value::String(text)) if type_name(schema) == "text" => format!("`{text:?}`"),
                Some(value) => format!("`{}`", ron_text(value)),
                // A list left out of the canonical text while empty has no default in the
                // schema; its default is the empty list.
                None if schema.get("type").and_then(Value::as_str) == Some("array") => {
                    "`[]`".to_string()
                }
                // A section left out of the canonical text at its default: the defaults of
                // its own fields.
                None if is_struct_ref(schema) => "see its section".to_string(),
                None => "`None`".to_string(),
            }
        };
        let _ = writeln!(
            out,
            "| `{field}` | {} | {default} | {} |",
            type_name(schema),
            description(schema).replace('|', "\\|")
        );
    }
    out.push('\n');
}

/// Whether `value` is an enum's struct variant as serde writes it: `{"Triangle": {..}}`.
fn is_variant(value: &Map<String, Value>) -> bool {
    value.len() == 1
        && value
            .keys()
            .next()
            .is_some_and(|k| k.starts_with(|c: char| c.is_ascii_uppercase()))
}

/// Whether `schema` refers to a struct section (whose fields have their own defaults).
fn is_struct_ref(schema: &Value) -> bool {
    schema.get("$ref").is_some()
}

/// A field's type as a user writes it.
fn type_name(schema: &Value) -> String {
    if let Some(target) = schema.get("$ref").and_then(Value::as_str) {
        let name = target.rsplit('/').next().unwrap_or(target);
        return format!("[{}](#{})", title(name), anchor(name));
    }
    if let Some(options) = schema.get("anyOf").and_then(Value::as_array) {
        let inner: Vec<String> = options
            .iter()
            .filter(|o| o.get("type").and_then(Value::as_str) != Some("null"))
            .map(type_name)
            .collect();
        return format!("`None` or `Some(` {} `)`", inner.join(" or "));
    }
    let kinds: Vec<&str> = match schema.get("type") {
        Some(Value::String(kind)) => vec![kind.as_str()],
        Some(Value::Array(kinds)) => kinds.iter().filter_map(Value::as_str).collect(),
        _ => return "any value".to_string(),
    };
    let nullable = kinds.contains(&"null");
    let base = match kinds.iter().find(|k| **k != "null").copied() {
        Some("number") => "number".to_string(),
        Some("integer") => "whole number".to_string(),
        Some("boolean") => "`true` or `false`".to_string(),
        Some("string") => "text".to_string(),
        Some("array") => match schema.get("prefixItems").and_then(Value::as_array) {
            Some(items) => {
                let parts: Vec<String> = items.iter().map(type_name).collect();
                format!("({})", parts.join(", "))
            }
            None => format!(
                "list `[..]` of {}",
                schema
                    .get("items")
                    .map_or("any value".to_string(), type_name)
            ),
        },
        Some("object") => "map `{name: value}`".to_string(),
        _ => "any value".to_string(),
    };
    if nullable {
        format!("`None` or `Some(` {base} `)`")
    } else {
        base
    }
}

/// A default value as it would be written in the scenario file (RON).
fn ron_text(value: &Value) -> String {
    match value {
        Value::Null => "None".to_string(),
        Value::Bool(b) => b.to_string(),
        Value::Number(n) => n.to_string(),
        Value::String(s) => s.clone(),
        Value::Array(items) if items.is_empty() => "[]".to_string(),
        Value::Array(items) => {
            let parts: Vec<String> = items.iter().map(ron_text).collect();
            format!("({})", parts.join(", "))
        }
        Value::Object(map) if map.is_empty() => "{}".to_string(),
        Value::Object(map) => {
            // An enum's struct variant, `{"Triangle": {..}}`, is written `Triangle(..)`.
            if let (true, Some((variant, Value::Object(fields)))) =
                (is_variant(map), map.iter().next())
            {
                let parts: Vec<String> = fields
                    .iter()
                    .map(|(k, v)| format!("{k}: {}", ron_text(v)))
                    .collect();
                return format!("{variant}({})", parts.join(", "));
            }
            let parts: Vec<String> = map
                .iter()
                .map(|(k, v)| format!("{k}: {}", ron_text(v)))
                .collect();
            format!("({})", parts.join(", "))
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_read_as_ron() {
        // The schema's maps are ordered by key, so a variant's fields come alphabetically; RON
        // reads struct fields in any order, and the text reads back as the value it shows.
        let v: Value = serde_json::json!({"Triangle": {"distance": 20.0, "angle_deg": 150.0}});
        let text = ron_text(&v);
        assert_eq!(text, "Triangle(angle_deg: 150.0, distance: 20.0)");
        let read: super::super::raw::RawFormation = ron::from_str(&text).expect("reads as RON");
        assert_eq!(
            read,
            ron::from_str("Triangle(distance: 20.0, angle_deg: 150.0)").expect("RON")
        );
        assert_eq!(ron_text(&Value::Null), "None");
        assert_eq!(ron_text(&serde_json::json!([1.0, 2.0])), "(1.0, 2.0)");
    }

    #[test]
    fn every_section_of_the_format_is_in_the_reference() {
        let text = format_reference();
        for name in [
            "Scenario",
            "Rates",
            "World",
            "Behavior",
            "Generator",
            "Current",
        ] {
            assert!(text.contains(&format!("### {name}\n")), "{name} missing");
        }
        assert!(text.contains("| `duration_s` | number | required |"));
    }
}
