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
use crate::study::Store;
use crate::study::protocol::Protocol;

mod allocations;
mod rows;
mod schema;

use allocations::allocation_rows;
use rows::{int, opt_num, record_rows, text};

pub use schema::{Field, ForeignKey, Kind, TABLES, Table, datapackage};

/// The characters that make a spreadsheet read a cell as a formula (OWASP's list: `=`, `+`,
/// `-`, `@`, tab and carriage return), wherever the cell came from.
const FORMULA_STARTS: [char; 6] = ['=', '+', '-', '@', '\t', '\r'];

/// A text cell as a spreadsheet can open it without running it: one that begins with a formula
/// character gets a leading `'`, as OWASP advises (Excel and LibreOffice evaluate a formula even
/// in an RFC 4180 quoted cell). The records keep what was typed; the codebook says so.
fn spreadsheet_safe(cell: String) -> String {
    if cell.starts_with(FORMULA_STARTS) {
        format!("'{cell}")
    } else {
        cell
    }
}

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
        // What an export killed before it finished left behind goes first.
        let names: Vec<String> = TABLES
            .iter()
            .map(|t| format!("{}.csv", t.name))
            .chain(["datapackage.json".to_string()])
            .collect();
        folder.remove_stale_temporaries(&names);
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
        let cells = w
            .table
            .fields
            .iter()
            .zip(cells)
            .map(|(f, cell)| match f.kind {
                schema::Kind::Text => spreadsheet_safe(cell),
                _ => cell,
            });
        w.csv
            .write_record(cells)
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
        let store = Store::from_folder(f);
        let files = store.record_files();
        // Read and checked a few at a time on every core (learning each phase again is most
        // of an export's work), written in the folder's order.
        for batch in files.chunks(4 * crate::parallel::workers()) {
            let read = crate::parallel::map(batch, |_, file| {
                let r = file.read().map_err(|e| e.to_string())?;
                // A stored result is written as the session computed it only when the
                // record's answers still give it: an edited one is refused, not handed on.
                crate::study::verify_results(&r).map_err(|why| {
                    format!("{why}; the record was changed after the session saved it")
                })?;
                Ok::<_, String>(r)
            });
            for (file, r) in batch.iter().zip(read) {
                match r {
                    Ok(r) => {
                        let counted = analysed.contains(r.participant.as_str());
                        record_rows(&mut tables, &r, &site.name, counted).map_err(w)?;
                    }
                    Err(why) => refused.push((file.path.clone(), why)),
                }
            }
        }
        let folded = crate::study::folded_ids(&files);
        let has_record = |id: &str| folded.contains(&id.to_ascii_lowercase());
        match store.allocation_log() {
            Ok(Some(log)) => {
                allocation_rows(&mut tables, &log, &site.name, has_record).map_err(w)?;
            }
            Ok(None) => {}
            Err(e) => refused.push((
                store.dir().join(crate::study::ALLOCATION_LOG),
                e.to_string(),
            )),
        }
    }
    for p in &cohort.participants {
        for (phase, data) in &p.phases {
            let s = &data.scores;
            let learner = if data.demos.is_empty() {
                cohort.learner.name()
            } else {
                "ridge"
            };
            for (metric, value) in [
                ("ade", s.ade),
                ("armse", s.armse),
                ("atr", s.atr),
                ("regret", s.regret),
            ] {
                tables
                    .row(
                        "measures",
                        vec![
                            text(&p.id),
                            text(&p.site),
                            text(p.group.name()),
                            phase.to_string(),
                            text(&data.skill),
                            text(metric),
                            rows::num(value),
                            text(learner),
                            rows::boolean(data.converged),
                        ],
                    )
                    .map_err(w)?;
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
    let rows = tables.commit().map_err(w)?;
    let sources: Vec<String> = sites
        .iter()
        .map(|s| format!("{} ({})", s.name, s.dir.display()))
        .collect();
    let analysis = format!(
        "protocol `{}` with the {} learner{}",
        crate::text::printable(&protocol.file.name),
        cohort.learner.name(),
        if cohort.include_pilots {
            ", pilots included"
        } else {
            ""
        }
    );
    let package = datapackage(&crate::study::utc(created_ms), &sources, &analysis);
    let text = serde_json::to_vec_pretty(&package).expect("the package serialises");
    super::write_error::write_file(&folder, "datapackage.json", &text).map_err(w)?;
    Ok(Exported { rows, refused })
}
