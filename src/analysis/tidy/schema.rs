//! The export's tables as data: every field's name, type, unit, meaning and constraints, each
//! table's keys. The CSV writers take their headers from here and the codebook
//! (`datapackage.json`, a Frictionless Tabular Data Package) is generated from here, so the two
//! cannot drift.

use serde_json::{Value, json};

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

use Kind::{Boolean, Integer, Number, Text};

const MS: &str = "ms since the Unix epoch";
const MM: &str = "mm";
const GROUPS: &[&str] = &["target", "control"];

const PARTICIPANT: Field = f("participant", Text, "the participant's ID").required();
const SITE: Field = f(
    "site",
    Text,
    "the site: the sessions folder the record came from",
)
.required();
const PHASE: Field = f(
    "phase",
    Text,
    "the phase's id in the protocol (P1 … P9 in the paper's)",
)
.required();
const PAIR: Field = f("pair", Integer, "the pair's place in its phase, from 1")
    .required()
    .range(1.0, 1e6);
const TO_PARTICIPANT: ForeignKey = ForeignKey {
    fields: &["participant"],
    table: "participants",
    to: &["participant"],
};
const TO_RATING: ForeignKey = ForeignKey {
    fields: &["participant", "phase", "pair"],
    table: "ratings",
    to: &["participant", "phase", "pair"],
};

/// Every table of the export.
pub const TABLES: &[Table] = &[
    Table {
        name: "participants",
        description: "one row per record: who, where, how allocated, and how far they got",
        fields: &[
            PARTICIPANT,
            SITE,
            f("protocol", Text, "the protocol's name").required(),
            f("group", Text, "the group, once allocated (empty before consent, or after declining)").values(GROUPS),
            f("assignment", Text, "how the group was chosen").required().values(&["given", "balanced", "replacement", "pending", "random"]),
            f("position", Integer, "the allocation position (balanced and replacement)").range(0.0, 1e9),
            f("replaces", Text, "the dropout a replacement took the position of"),
            f("status", Text, "where the session is").required().values(&["in_progress", "complete", "declined"]),
            f("pilot", Boolean, "a pilot's record (run --pilot)").required(),
            f("simulated", Boolean, "every sitting a simulated teacher's (rewardlab simulate)").required(),
            f("scripted", Boolean, "some sitting played by a key script (run --keys)").required(),
            f("withdrawn", Boolean, "the participant withdrew (rewardlab withdraw)").required(),
            f("withdrawn_reason", Text, "why, as the experimenter recorded it"),
            f("excluded", Boolean, "the record is excluded from the analysis (rewardlab exclude)").required(),
            f("excluded_reason", Text, "why, as the experimenter recorded it"),
            f("analysed", Boolean, "counted in the tests table (complete, not withdrawn, excluded or a pilot left out)").required(),
            f("sittings", Integer, "sittings so far").required().range(0.0, 1e9),
            f("created_ms", Integer, "when the record was created").unit(MS).required(),
            f("updated_ms", Integer, "when it was last saved").unit(MS).required(),
            f("declined_ms", Integer, "when consent was declined").unit(MS),
            f("pairs_answered", Integer, "pairs answered").required().range(0.0, 1e9),
            f("pairs", Integer, "pairs in the protocol").required().range(0.0, 1e9),
            f("completion_code", Text, "the code shown at the end, when the protocol gives one"),
        ],
        primary_key: &["participant"],
        foreign_keys: &[],
    },
    Table {
        name: "sittings",
        description: "one row per sitting: the first, and each resumption after a quit, crash or dropped connection",
        fields: &[
            PARTICIPANT,
            SITE,
            f("sitting", Integer, "the sitting, from 1").required().range(1.0, 1e9),
            f("started_ms", Integer, "when it started").unit(MS).required(),
            f("program", Text, "the program and its version").required(),
            f("robot", Text, "`sim`, or the arm's port").required(),
            f("account", Text, "the account that started it (USER)"),
            f("host", Text, "the machine it ran on"),
            f("simulated", Boolean, "a simulated teacher sat it").required(),
            f("scripted", Boolean, "a key script played it").required(),
        ],
        primary_key: &["participant", "sitting"],
        foreign_keys: &[TO_PARTICIPANT],
    },
    Table {
        name: "ratings",
        description: "one row per pair of every phase: what was shown, the answer, the ideal answer and the times",
        fields: &[
            PARTICIPANT,
            SITE,
            PHASE,
            f("phase_index", Integer, "the phase's place in the protocol, from 1").required().range(1.0, 1e6),
            f("skill", Text, "the skill the phase teaches or tests").required(),
            f("teach", Text, "rewards (a slider) or actions (a demonstrated move)").required().values(&["rewards", "actions"]),
            f("guided", Boolean, "the participant was shown the ideal answer (the target group's training phases)").required(),
            PAIR,
            f("state_r1", Number, "the state's first coordinate").unit(MM).required(),
            f("state_r2", Number, "the state's second coordinate").unit(MM).required(),
            f("action_r1", Number, "the shown action's first coordinate (0 in action phases: nothing shown)").unit(MM).required(),
            f("action_r2", Number, "the shown action's second coordinate").unit(MM).required(),
            f("ideal_reward", Number, "the reward machine teaching knows is right for the pair").unit("reward").required(),
            f("reward", Number, "the reward given (empty until confirmed, and in action phases)").unit("reward"),
            f("abs_error", Number, "|reward − ideal_reward|").unit("reward"),
            f("slider_start", Number, "where the slider started").unit("reward").required(),
            f("demo_r1", Number, "the demonstrated action's first coordinate (action phases)").unit(MM),
            f("demo_r2", Number, "the demonstrated action's second coordinate").unit(MM),
            f("ideal_action_r1", Number, "the ideal action's first coordinate (action phases)").unit(MM),
            f("ideal_action_r2", Number, "the ideal action's second coordinate").unit(MM),
            f("first_shown_ms", Integer, "when the pair was first shown, in any sitting").unit(MS),
            f("shown_ms", Integer, "when the showing in which the answer was confirmed began").unit(MS),
            f("confirmed_ms", Integer, "when the answer was confirmed").unit(MS),
            f("response_ms", Integer, "confirmed_ms − shown_ms: the response time, never counting a restart's downtime").unit("ms"),
            f("sitting", Integer, "the sitting the answer was confirmed in, from 1 (see sittings)").range(1.0, 1e9),
            f("revisions", Integer, "earlier answers replaced (see revisions)").required().range(0.0, 1e9),
            f("slider_moves", Integer, "slider or arrow positions recorded (see answer_events), dropped ones included").required().range(0.0, 1e12),
        ],
        primary_key: &["participant", "phase", "pair"],
        foreign_keys: &[TO_PARTICIPANT],
    },
    Table {
        name: "answer_events",
        description: "one row per slider (or arrow) position, in the order the participant moved it",
        fields: &[
            PARTICIPANT,
            SITE,
            PHASE,
            PAIR,
            f("event", Integer, "the event's place in the pair's history, from 1").required().range(1.0, 1e12),
            f("t_ms", Integer, "when").unit(MS).required(),
            f("kind", Text, "slider (a reward) or arrow (a demonstrated action)").required().values(&["slider", "arrow"]),
            f("value", Number, "the slider's value").unit("reward"),
            f("arrow_r1", Number, "the arrowhead's first coordinate").unit(MM),
            f("arrow_r2", Number, "the arrowhead's second coordinate").unit(MM),
        ],
        primary_key: &["participant", "phase", "pair", "event"],
        foreign_keys: &[TO_RATING],
    },
    Table {
        name: "revisions",
        description: "one row per answer replaced (after Backspace, with a different one)",
        fields: &[
            PARTICIPANT,
            SITE,
            PHASE,
            PAIR,
            f("revision", Integer, "the revision's place, from 1").required().range(1.0, 1e9),
            f("reward", Number, "the reward replaced").unit("reward"),
            f("demo_r1", Number, "the demonstrated action replaced, first coordinate").unit(MM),
            f("demo_r2", Number, "second coordinate").unit(MM),
            f("shown_ms", Integer, "when its showing began").unit(MS),
            f("confirmed_ms", Integer, "when it was confirmed").unit(MS).required(),
        ],
        primary_key: &["participant", "phase", "pair", "revision"],
        foreign_keys: &[TO_RATING],
    },
    Table {
        name: "phase_results",
        description: "one row per phase the learner ran on, as the session computed it (analyze recomputes the test phases)",
        fields: &[
            PARTICIPANT,
            SITE,
            PHASE,
            f("skill", Text, "the phase's skill").required(),
            f("learner", Text, "the reward learner (or ridge, for demonstrations)").required().values(&["lspi", "lspi-early", "ridge"]),
            f("learnt_from", Text, "the phases whose answers it learnt from, space-separated").required(),
            f("iterations", Integer, "LSPI's iterations").required().range(0.0, 1e9),
            f("converged", Boolean, "LSPI settled before its cap").required(),
            f("termination", Text, "why LSPI stopped").values(&["converged", "iteration-cap", "early-iterate"]),
            f("rank", Integer, "the rank of the learner's system").required().range(0.0, 64.0),
            f("concave", Boolean, "the learnt Q is concave in the action").required(),
            f("gain_11", Number, "the learnt policy's gain K, row 1 column 1 (u = K x)"),
            f("gain_12", Number, "K, row 1 column 2"),
            f("gain_21", Number, "K, row 2 column 1"),
            f("gain_22", Number, "K, row 2 column 2"),
            f("ade", Number, "average demonstration error of this phase's answers").unit("reward"),
            f("armse", Number, "average root-mean-square error of the learnt policy's trajectories").unit(MM),
            f("atr", Number, "average total reward of the learnt policy").unit("reward"),
            f("atr_ideal", Number, "the ideal policy's average total reward").unit("reward"),
            f("regret", Number, "atr_ideal − atr").unit("reward"),
        ],
        primary_key: &["participant", "phase"],
        foreign_keys: &[TO_PARTICIPANT],
    },
    Table {
        name: "robot_runs",
        description: "one row per run of the robot after a phase",
        fields: &[
            PARTICIPANT,
            SITE,
            PHASE,
            f("robot", Text, "`sim`, or the arm's port").required(),
            f("outcome", Text, "completed, stopped, or fault: … with what failed").required(),
            f("steps", Integer, "waypoints planned").required().range(0.0, 1e9),
            f("reached", Integer, "waypoints reached").required().range(0.0, 1e9),
            f("start_r1", Number, "the run's start, first coordinate").unit(MM).required(),
            f("start_r2", Number, "second coordinate").unit(MM).required(),
            f("end_r1", Number, "the last waypoint reached, first coordinate").unit(MM),
            f("end_r2", Number, "second coordinate").unit(MM),
            f("end_distance", Number, "from the last waypoint reached to the skill's target").unit(MM),
        ],
        primary_key: &["participant", "phase"],
        foreign_keys: &[ForeignKey {
            fields: &["participant", "phase"],
            table: "phase_results",
            to: &["participant", "phase"],
        }],
    },
    Table {
        name: "robot_paths",
        description: "one row per waypoint of a robot run: the learnt policy's path and the ideal one",
        fields: &[
            PARTICIPANT,
            SITE,
            PHASE,
            f("step", Integer, "the waypoint, from 1").required().range(1.0, 1e9),
            f("planned_r1", Number, "the learnt policy's state, first coordinate").unit(MM).required(),
            f("planned_r2", Number, "second coordinate").unit(MM).required(),
            f("ideal_r1", Number, "the ideal policy's state from the same start, first coordinate").unit(MM),
            f("ideal_r2", Number, "second coordinate").unit(MM),
            f("reached", Boolean, "the robot reached this waypoint").required(),
        ],
        primary_key: &["participant", "phase", "step"],
        foreign_keys: &[ForeignKey {
            fields: &["participant", "phase"],
            table: "robot_runs",
            to: &["participant", "phase"],
        }],
    },
    Table {
        name: "answers",
        description: "one row per questionnaire item: the answer and its times",
        fields: &[
            PARTICIPANT,
            SITE,
            f("step", Text, "the questionnaire's id").required(),
            f("item", Text, "the item's id").required(),
            f("type", Text, "the item's type").required().values(&["likert", "choice", "multi", "number", "text"]),
            f("value", Text, "the answer: a Likert point, a choice's index from 0, indices separated by spaces, a number, or the text; empty when not given"),
            f("shown_ms", Integer, "when it was shown").unit(MS),
            f("confirmed_ms", Integer, "when it was confirmed").unit(MS),
            f("revisions", Integer, "earlier answers replaced").required().range(0.0, 1e9),
        ],
        primary_key: &["participant", "step", "item"],
        foreign_keys: &[TO_PARTICIPANT],
    },
    Table {
        name: "consent",
        description: "one row per consent step: agreed to (when, and the SHA-256 of the words shown) or not",
        fields: &[
            PARTICIPANT,
            SITE,
            f("step", Text, "the consent step's id").required(),
            f("agreed_ms", Integer, "when consent was given").unit(MS),
            f("text_sha256", Text, "the SHA-256 of the exact words shown, hex"),
            f("declined_ms", Integer, "when consent was declined").unit(MS),
        ],
        primary_key: &["participant", "step"],
        foreign_keys: &[TO_PARTICIPANT],
    },
    Table {
        name: "tests",
        description: "one row per line of the analysis's table (analyze): a group's comparison of a metric, its medians and its rank test",
        fields: &[
            f("line", Integer, "the line's place in the table, from 1").required().range(1.0, 1e6),
            f("group", Text, "target, control, or target vs control (Mann–Whitney on the changes)").required(),
            f("comparison", Text, "before → after phases and skill").required(),
            f("metric", Text, "the metric").required(),
            f("test", Text, "the rank test").required().values(&["wilcoxon", "wilcoxon_pooled_demos", "mannwhitneyu"]),
            f("n", Integer, "values per side").required().range(0.0, 1e9),
            f("median_before", Number, "median before (Mann–Whitney: the target's median change)"),
            f("median_after", Number, "median after (Mann–Whitney: the control's median change)"),
            f("change_pct", Number, "(median after − median before) / |median before| · 100").unit("%"),
            f("statistic", Number, "the test's statistic, as scipy gives it"),
            f("p", Number, "the two-sided p-value").range(0.0, 1.0),
            f("method", Text, "how p was computed (exact, permutation, normal)"),
        ],
        primary_key: &["line"],
        foreign_keys: &[],
    },
];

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
            "Exported by {} from {}. Each table is one observation per row; empty cells are missing values; times are ms since the Unix epoch (UTC). The tests table is the analysis of {analysis}.",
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
