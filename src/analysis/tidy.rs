//! `rewardlab export`: every record as tidy tables (one observation per row, one variable per
//! column; CSV with a header, UTF-8, RFC 4180 quoting, `.` decimals, empty for missing) and their
//! codebook, a Frictionless Tabular Data Package (`datapackage.json`) made from the same table
//! definitions (`tidy/schema.rs`). Records are read one at a time and written as they are read,
//! so memory does not grow with the cohort.

use std::io::{BufWriter, Write as _};
use std::path::Path;

use super::WriteError;
use super::cohort::{Cohort, Site};
use crate::folder::{Existing, Folder, Pending, temporary_name};
use crate::study::protocol::{Protocol, StepKind};
use crate::study::record::{Assignment, PairRecord, Record};
use crate::study::{AnswerValue, Store};

mod schema;

pub use schema::{Field, ForeignKey, Kind, TABLES, Table, datapackage};

/// One table being written.
struct Writer {
    table: &'static Table,
    csv: csv::Writer<BufWriter<std::fs::File>>,
    pending: Pending,
    rows: u64,
}

/// The tables being written into one folder.
struct Tables {
    writers: Vec<Writer>,
    folder: Folder,
}

impl Tables {
    fn begin(folder: Folder) -> Result<Tables, WriteError> {
        let mut writers = Vec::new();
        for table in TABLES {
            let name = format!("{}.csv", table.name);
            let mut pending = folder
                .begin(&name, &temporary_name(&name), Existing::Replace)
                .map_err(WriteError::at(&folder.join(&name)))?;
            let file = pending
                .file()
                .try_clone()
                .map_err(WriteError::at(&folder.join(&name)))?;
            let mut csv = csv::Writer::from_writer(BufWriter::new(file));
            csv.write_record(table.fields.iter().map(|f| f.name))
                .map_err(WriteError::at::<csv::Error>(&folder.join(&name)))?;
            writers.push(Writer {
                table,
                csv,
                pending,
                rows: 0,
            });
        }
        Ok(Tables { writers, folder })
    }

    /// Writes a row of table `name`; its cells must be the table's fields, in order.
    fn row(&mut self, name: &str, cells: Vec<String>) -> Result<(), WriteError> {
        let folder = &self.folder;
        let w = self
            .writers
            .iter_mut()
            .find(|w| w.table.name == name)
            .expect("a table of the export");
        assert_eq!(cells.len(), w.table.fields.len(), "a row of {name}");
        w.rows += 1;
        w.csv
            .write_record(&cells)
            .map_err(WriteError::at::<csv::Error>(
                &folder.join(&format!("{name}.csv")),
            ))
    }

    /// Every table flushed, synced and put in place; the rows written per table.
    fn commit(self) -> Result<Vec<(&'static str, u64)>, WriteError> {
        let mut counts = Vec::new();
        for w in self.writers {
            let path = self.folder.join(&format!("{}.csv", w.table.name));
            let mut inner = w
                .csv
                .into_inner()
                .map_err(|e| WriteError::at::<std::io::Error>(&path)(e.into_error()))?;
            inner.flush().map_err(WriteError::at(&path))?;
            drop(inner);
            w.pending.commit().map_err(WriteError::at(&path))?;
            counts.push((w.table.name, w.rows));
        }
        Ok(counts)
    }
}

fn num(x: f64) -> String {
    if x.is_finite() {
        x.to_string()
    } else {
        String::new()
    }
}
fn opt_num(x: Option<f64>) -> String {
    x.map_or(String::new(), num)
}
fn int(x: impl std::fmt::Display) -> String {
    x.to_string()
}
fn opt_int<T: std::fmt::Display>(x: Option<T>) -> String {
    x.map_or(String::new(), |v| v.to_string())
}
fn boolean(b: bool) -> String {
    if b { "true" } else { "false" }.into()
}
fn text(s: &str) -> String {
    s.to_string()
}

/// What an export wrote.
#[derive(Debug, Clone, PartialEq)]
pub struct Exported {
    /// Rows per table.
    pub rows: Vec<(&'static str, u64)>,
    /// Records left out (unreadable or refused), with why.
    pub refused: Vec<(std::path::PathBuf, String)>,
}

/// Exports every record of `sites` into `out`: the tables, then `datapackage.json`. `cohort`
/// is the analysis of the same records (its participants are the `analysed` ones, its table
/// the tests table).
pub fn export(
    sites: &[Site],
    cohort: &Cohort,
    protocol: &Protocol,
    out: &Path,
    created_ms: u64,
) -> Result<Exported, super::cohort::LoadError> {
    let w = super::cohort::LoadError::Write;
    let folder = super::write_error::out_folder(out).map_err(w)?;
    let mut tables = Tables::begin(folder.clone()).map_err(w)?;
    let analysed: std::collections::HashSet<&str> =
        cohort.participants.iter().map(|p| p.id.as_str()).collect();
    let mut refused = Vec::new();
    for site in sites {
        let f = Folder::open(&site.dir).map_err(|cause| super::cohort::NotAFolder {
            path: site.dir.clone(),
            cause,
        })?;
        for file in Store::from_folder(f).record_files() {
            match file.read() {
                Ok(r) => {
                    let counted = analysed.contains(r.participant.as_str());
                    record_rows(&mut tables, &r, &site.name, counted).map_err(w)?;
                }
                Err(e) => refused.push((file.path.clone(), e.to_string())),
            }
        }
    }
    for (k, line) in super::table::table(cohort).iter().enumerate() {
        tables
            .row(
                "tests",
                vec![
                    int(k + 1),
                    text(&line.group),
                    text(&line.comparison),
                    text(&line.metric),
                    text(line.test.name()),
                    int(line.n),
                    opt_num(line.median_before),
                    opt_num(line.median_after),
                    opt_num(line.reduction_pct.map(|r| -r)),
                    opt_num(line.statistic),
                    opt_num(line.p),
                    line.method.map_or(String::new(), |m| m.name().to_string()),
                ],
            )
            .map_err(w)?;
    }
    let _ = protocol;
    let rows = tables.commit().map_err(w)?;
    let sources: Vec<String> = sites
        .iter()
        .map(|s| format!("{} ({})", s.name, s.dir.display()))
        .collect();
    let package = datapackage(&crate::study::audit::utc(created_ms), &sources);
    let text = serde_json::to_vec_pretty(&package).expect("the package serialises");
    super::write_error::write_file(&folder, "datapackage.json", &text).map_err(w)?;
    Ok(Exported { rows, refused })
}

/// Every row of one record, in every table.
fn record_rows(t: &mut Tables, r: &Record, site: &str, analysed: bool) -> Result<(), WriteError> {
    let id = || r.participant.clone();
    let site = || site.to_string();
    let (assignment, position, replaces) = match &r.assignment {
        Assignment::Given => ("given", None, None),
        Assignment::Balanced { position, .. } => ("balanced", Some(*position), None),
        Assignment::Replacement {
            position, replaces, ..
        } => ("replacement", Some(*position), Some(replaces.clone())),
        Assignment::Pending => ("pending", None, None),
        Assignment::Random => ("random", None, None),
    };
    let allocated = !matches!(r.assignment, Assignment::Pending)
        && r.status != crate::study::record::Status::Declined;
    let status = serde_json::to_value(r.status)
        .ok()
        .and_then(|v| v.as_str().map(String::from))
        .unwrap_or_default();
    let (answered, pairs) = r.answers();
    t.row(
        "participants",
        vec![
            id(),
            site(),
            text(&r.protocol.name),
            if allocated {
                text(r.group.name())
            } else {
                String::new()
            },
            text(assignment),
            opt_int(position),
            replaces.unwrap_or_default(),
            status,
            boolean(r.pilot),
            boolean(r.simulated()),
            boolean(r.scripted()),
            boolean(r.withdrawn().is_some()),
            r.withdrawn().map(|m| m.reason.clone()).unwrap_or_default(),
            boolean(r.excluded().is_some()),
            r.excluded().map(|m| m.reason.clone()).unwrap_or_default(),
            boolean(analysed),
            int(r.sittings.len()),
            int(r.created_ms),
            int(r.updated_ms),
            opt_int(r.declined_ms),
            int(answered),
            int(pairs),
            r.completion_code.clone().unwrap_or_default(),
        ],
    )?;
    for (k, s) in r.sittings.iter().enumerate() {
        t.row(
            "sittings",
            vec![
                id(),
                site(),
                int(k + 1),
                int(s.started_ms),
                text(&s.program),
                text(&s.robot),
                s.account.clone().unwrap_or_default(),
                s.host.clone().unwrap_or_default(),
                boolean(s.simulated),
                boolean(s.scripted),
            ],
        )?;
    }
    // The record passed its check, so its protocol builds.
    let protocol = Protocol::build(r.protocol.clone()).ok();
    for (i, ph) in r.phases.iter().enumerate() {
        for (k, p) in ph.pairs.iter().enumerate() {
            rating_rows(t, r, i, k, p, &site())?;
        }
        let Some(res) = &ph.result else { continue };
        let gain = |a: usize, b: usize| opt_num(res.gain.map(|g| g[a][b]));
        let termination = res
            .termination
            .and_then(|x| serde_json::to_value(x).ok())
            .and_then(|v| v.as_str().map(String::from))
            .unwrap_or_default();
        t.row(
            "phase_results",
            vec![
                id(),
                site(),
                ph.id.to_string(),
                text(&ph.skill),
                String::from(res.learner),
                res.learnt_from
                    .iter()
                    .map(|p| p.to_string())
                    .collect::<Vec<_>>()
                    .join(" "),
                int(res.iterations),
                boolean(res.converged),
                termination,
                int(res.rank),
                boolean(res.concave),
                gain(0, 0),
                gain(0, 1),
                gain(1, 0),
                gain(1, 1),
                num(res.scores.ade),
                num(res.scores.armse),
                num(res.scores.atr),
                num(res.scores.atr_ideal),
                num(res.scores.regret),
            ],
        )?;
        let Some(run) = &res.robot else { continue };
        let end = run
            .reached
            .checked_sub(1)
            .and_then(|k| run.planned.get(k))
            .copied();
        let skill = protocol.as_ref().map(|p| &p.phases[i].skill);
        let distance = end.zip(skill).map(|(e, s)| {
            let x = crate::math::State::new(e[0], e[1]);
            (x - s.nearest_target(x)).norm()
        });
        t.row(
            "robot_runs",
            vec![
                id(),
                site(),
                ph.id.to_string(),
                text(&run.robot),
                run.outcome.to_string(),
                int(run.planned.len()),
                int(run.reached),
                num(res.robot_start[0]),
                num(res.robot_start[1]),
                opt_num(end.map(|e| e[0])),
                opt_num(end.map(|e| e[1])),
                opt_num(distance),
            ],
        )?;
        for (k, x) in run.planned.iter().enumerate() {
            let ideal = run.ideal.get(k);
            t.row(
                "robot_paths",
                vec![
                    id(),
                    site(),
                    ph.id.to_string(),
                    int(k + 1),
                    num(x[0]),
                    num(x[1]),
                    opt_num(ideal.map(|i| i[0])),
                    opt_num(ideal.map(|i| i[1])),
                    boolean(k < run.reached),
                ],
            )?;
        }
    }
    for (j, step) in r.steps.iter().enumerate() {
        let Some(spec) = r.protocol.steps.get(j) else {
            continue;
        };
        match spec.kind {
            StepKind::Consent => t.row(
                "consent",
                vec![
                    id(),
                    site(),
                    text(&step.id),
                    opt_int(step.consent.as_ref().map(|c| c.agreed_ms)),
                    step.consent
                        .as_ref()
                        .map(|c| c.text_sha256.clone())
                        .unwrap_or_default(),
                    opt_int(r.declined_ms),
                ],
            )?,
            StepKind::Questionnaire => {
                for (a, item) in step.answers.iter().zip(&spec.items) {
                    let kind = serde_json::to_value(&item.answer)
                        .ok()
                        .and_then(|v| v.get("type").and_then(|t| t.as_str()).map(String::from))
                        .unwrap_or_default();
                    t.row(
                        "answers",
                        vec![
                            id(),
                            site(),
                            text(&step.id),
                            text(&a.item),
                            kind,
                            a.value.as_ref().map(value).unwrap_or_default(),
                            opt_int(a.shown_ms),
                            opt_int(a.confirmed_ms),
                            int(a.revisions.len() as u64 + a.revisions_dropped),
                        ],
                    )?;
                }
            }
            StepKind::Message | StepKind::Debrief => {}
        }
    }
    Ok(())
}

/// A questionnaire answer as one cell.
fn value(v: &AnswerValue) -> String {
    match v {
        AnswerValue::Likert(k) | AnswerValue::Choice(k) => k.to_string(),
        AnswerValue::Multi(ks) => ks
            .iter()
            .map(|k| k.to_string())
            .collect::<Vec<_>>()
            .join(" "),
        AnswerValue::Number(x) => num(*x),
        AnswerValue::Text(s) => s.clone(),
    }
}

/// A pair's row, its answer events and its revisions.
fn rating_rows(
    t: &mut Tables,
    r: &Record,
    phase: usize,
    k: usize,
    p: &PairRecord,
    site: &str,
) -> Result<(), WriteError> {
    let ph = &r.phases[phase];
    let key = || {
        vec![
            r.participant.clone(),
            site.to_string(),
            ph.id.to_string(),
            int(k + 1),
        ]
    };
    let teach = serde_json::to_value(ph.teach)
        .ok()
        .and_then(|v| v.as_str().map(String::from))
        .unwrap_or_default();
    let response = p
        .confirmed_ms
        .zip(p.shown_ms)
        .map(|(c, s)| c.saturating_sub(s));
    let mut row = vec![
        r.participant.clone(),
        site.to_string(),
        ph.id.to_string(),
        int(phase + 1),
        text(&ph.skill),
        teach,
        boolean(ph.guided),
        int(k + 1),
        num(p.state[0]),
        num(p.state[1]),
        num(p.action[0]),
        num(p.action[1]),
        num(p.ideal_reward),
    ];
    row.extend([
        opt_num(p.reward),
        opt_num(p.reward.map(|x| (x - p.ideal_reward).abs())),
        num(p.slider_start),
        opt_num(p.demo.map(|d| d[0])),
        opt_num(p.demo.map(|d| d[1])),
        opt_num(p.ideal_action.map(|d| d[0])),
        opt_num(p.ideal_action.map(|d| d[1])),
        opt_int(p.first_shown_ms),
        opt_int(p.shown_ms),
        opt_int(p.confirmed_ms),
        opt_int(response),
        opt_int(p.confirmed_ms.map(|c| {
            // The last sitting begun by then (a clock stepped back counts in the first).
            r.sittings
                .iter()
                .filter(|s| s.started_ms <= c)
                .count()
                .max(1)
        })),
        int(p.revisions.len() as u64 + p.revisions_dropped),
        int(p.slider.len() as u64 + p.slider_dropped + p.arrow.len() as u64 + p.arrow_dropped),
    ]);
    t.row("ratings", row)?;
    let mut event = 0;
    for s in &p.slider {
        event += 1;
        let mut row = key();
        row.extend([
            int(event),
            int(s.t_ms),
            text("slider"),
            num(s.value),
            String::new(),
            String::new(),
        ]);
        t.row("answer_events", row)?;
    }
    for a in &p.arrow {
        event += 1;
        let mut row = key();
        row.extend([
            int(event),
            int(a.t_ms),
            text("arrow"),
            String::new(),
            num(a.action[0]),
            num(a.action[1]),
        ]);
        t.row("answer_events", row)?;
    }
    for (n, v) in p.revisions.iter().enumerate() {
        let mut row = key();
        row.extend([
            int(n + 1),
            opt_num(v.reward),
            opt_num(v.demo.map(|d| d[0])),
            opt_num(v.demo.map(|d| d[1])),
            opt_int(v.shown_ms),
            int(v.confirmed_ms),
        ]);
        t.row("revisions", row)?;
    }
    Ok(())
}
