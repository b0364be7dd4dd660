//! The export's tables as data: every field's name, type, unit, meaning and constraints, each
//! table's keys. The CSV writers take their headers from here and the codebook
//! (`datapackage.json`, a Frictionless Tabular Data Package) is generated from here, so the two
//! cannot drift.

use serde_json::{Value, json};

mod tables;

pub use tables::TABLES;

/// A field's type, as Frictionless Table Schema names it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// Text.
    Text,
    /// A whole number.
    Integer,
    /// A real number (`.` decimals).
    Number,
    /// `true` or `false`.
    Boolean,
}

/// One column.
#[derive(Debug, Clone, Copy)]
pub struct Field {
    /// Its name (the CSV header).
    pub name: &'static str,
    /// Its type.
    pub kind: Kind,
    /// Its unit, where it has one.
    pub unit: Option<&'static str>,
    /// What it means.
    pub description: &'static str,
    /// Never empty.
    pub required: bool,
    /// The values it may take, where they are few.
    pub values: &'static [&'static str],
    /// Bounds, where it has them.
    pub range: Option<(f64, f64)>,
}

const fn f(name: &'static str, kind: Kind, description: &'static str) -> Field {
    Field {
        name,
        kind,
        unit: None,
        description,
        required: false,
        values: &[],
        range: None,
    }
}

impl Field {
    const fn unit(self, unit: &'static str) -> Field {
        Field {
            unit: Some(unit),
            ..self
        }
    }
    const fn required(self) -> Field {
        Field {
            required: true,
            ..self
        }
    }
    const fn values(self, values: &'static [&'static str]) -> Field {
        Field { values, ..self }
    }
    const fn range(self, lo: f64, hi: f64) -> Field {
        Field {
            range: Some((lo, hi)),
            ..self
        }
    }
}

/// A link from some of a table's fields to the key of another.
#[derive(Debug, Clone, Copy)]
pub struct ForeignKey {
    /// This table's fields.
    pub fields: &'static [&'static str],
    /// The other table.
    pub table: &'static str,
    /// Its fields.
    pub to: &'static [&'static str],
}

/// One table of the export.
#[derive(Debug, Clone, Copy)]
pub struct Table {
    /// Its name; the file is `<name>.csv`.
    pub name: &'static str,
    /// What one row is.
    pub description: &'static str,
    /// Its columns, in order.
    pub fields: &'static [Field],
    /// The fields that name a row.
    pub primary_key: &'static [&'static str],
    /// Its links to other tables.
    pub foreign_keys: &'static [ForeignKey],
}

/// The codebook: a Frictionless Tabular Data Package describing every table, `analysis` saying
/// which protocol and learner the tests table analysed.
pub fn datapackage(created: &str, sources: &[String], analysis: &str) -> Value {
    let resources: Vec<Value> = TABLES
        .iter()
        .map(|t| {
            let fields: Vec<Value> = t.fields.iter().map(field).collect();
            let foreign: Vec<Value> = t
                .foreign_keys
                .iter()
                .map(|k| json!({"fields": k.fields, "reference": {"resource": k.table, "fields": k.to}}))
                .collect();
            let mut schema = json!({
                "fields": fields,
                "primaryKey": t.primary_key,
                "missingValues": [""],
            });
            if !foreign.is_empty() {
                schema["foreignKeys"] = Value::Array(foreign);
            }
            json!({
                "name": t.name,
                "path": format!("{}.csv", t.name),
                "profile": "tabular-data-resource",
                "description": t.description,
                "format": "csv",
                "mediatype": "text/csv",
                "encoding": "utf-8",
                "schema": schema,
            })
        })
        .collect();
    json!({
        "profile": "tabular-data-package",
        "name": "rewardlab-export",
        "title": "Training People to Reward Robots: session records, tidy",
        "description": format!(
            "Exported by {} from {}. Each table is one observation per row; empty cells are missing values; times are ms since the Unix epoch (UTC). A text cell that would begin with =, +, -, @, a tab or a carriage return begins with ' instead, so that no spreadsheet runs it as a formula (the records keep the text as typed). The tests table is the analysis of {analysis}.",
            crate::study::record::program(),
            sources.join(", ")
        ),
        "created": created,
        "resources": resources,
    })
}

fn field(f: &Field) -> Value {
    let kind = match f.kind {
        Kind::Text => "string",
        Kind::Integer => "integer",
        Kind::Number => "number",
        Kind::Boolean => "boolean",
    };
    let mut v = json!({"name": f.name, "type": kind, "description": f.description});
    if let Some(unit) = f.unit {
        v["unit"] = json!(unit);
    }
    let mut c = serde_json::Map::new();
    if f.required {
        c.insert("required".into(), json!(true));
    }
    if !f.values.is_empty() {
        c.insert("enum".into(), json!(f.values));
    }
    if let Some((lo, hi)) = f.range {
        let number = |x: f64| {
            if f.kind == Kind::Integer {
                json!(x as i64)
            } else {
                json!(x)
            }
        };
        c.insert("minimum".into(), number(lo));
        c.insert("maximum".into(), number(hi));
    }
    if !c.is_empty() {
        v["constraints"] = Value::Object(c);
    }
    if f.kind == Kind::Boolean {
        v["trueValues"] = json!(["true"]);
        v["falseValues"] = json!(["false"]);
    }
    v
}
