//! The table and its data for other programs: JSON Lines (every number of the table with the
//! values behind it) and tidy CSV tables that load directly in pandas or R.

use std::io::{self, Write};
use std::path::Path;

use super::WriteError;
use super::cohort::Cohort;
use super::table::{Line, Metric};
use crate::folder::{Existing, temporary_name};

/// A line of the table as written, naming the reward learner where the line depends on it.
#[derive(serde::Serialize)]
struct LearntLine<'a> {
    #[serde(flatten)]
    line: &'a Line,
    #[serde(skip_serializing_if = "Option::is_none")]
    learner: Option<&'a str>,
}

/// One JSON object per line of the table; the lines about the learnt policies (ARMSE, ATR,
/// regret) name the reward `learner` that made them.
pub fn json_lines(lines: &[Line], learner: &str, out: &mut impl Write) -> io::Result<()> {
    for line in lines {
        let learner = line.unconverged.is_some().then_some(learner);
        serde_json::to_writer(&mut *out, &LearntLine { line, learner })?;
        out.write_all(b"\n")?;
    }
    Ok(())
}

/// `participants.csv` (one row per participant × phase × metric) and `demos.csv` (one row per
/// rated pair) in `dir`.
pub fn csv(cohort: &Cohort, dir: &Path) -> Result<(), WriteError> {
    let folder = super::write_error::out_folder(dir)?;
    let (p_name, d_name) = ("participants.csv", "demos.csv");
    let (p_path, d_path) = (folder.join(p_name), folder.join(d_name));
    let (p_fail, d_fail) = (
        WriteError::at::<csv::Error>(&p_path),
        WriteError::at::<csv::Error>(&d_path),
    );
    // Each table is written whole into a temporary file and renamed into place: a link at its
    // name is replaced, never written through.
    let begin = |name: &str, path: &Path| {
        folder
            .begin(name, &temporary_name(name), Existing::Replace)
            .map_err(WriteError::at(path))
    };
    let (mut p_file, mut d_file) = (begin(p_name, &p_path)?, begin(d_name, &d_path)?);
    let mut p = csv::Writer::from_writer(io::BufWriter::new(p_file.file()));
    p.write_record([
        "participant",
        "site",
        "group",
        "phase",
        "skill",
        "metric",
        "value",
        "converged",
    ])
    .map_err(&p_fail)?;
    let mut d = csv::Writer::from_writer(io::BufWriter::new(d_file.file()));
    d.write_record([
        "participant",
        "site",
        "group",
        "phase",
        "skill",
        "demo",
        "state_r1",
        "state_r2",
        "action_r1",
        "action_r2",
        "ideal_reward",
        "reward",
        "abs_error",
    ])
    .map_err(&d_fail)?;
    for who in &cohort.participants {
        for (phase, data) in &who.phases {
            // Whether the learner settled is a column, not a metric: false where ARMSE, ATR and
            // regret are wherever LSPI stopped at its cap.
            let converged = if data.converged { "true" } else { "false" };
            for m in Metric::ALL {
                let v = m.of(data);
                p.write_record([
                    &who.id,
                    &who.site,
                    who.group.name(),
                    phase,
                    &data.skill,
                    m.name(),
                    &v.to_string(),
                    converged,
                ])
                .map_err(&p_fail)?;
            }
            for (k, pair) in data.pairs.iter().enumerate() {
                let (x, u) = (pair.state, pair.action);
                let (ideal, given) = (pair.ideal_reward, pair.reward);
                let row = [
                    who.id.clone(),
                    who.site.clone(),
                    who.group.name().into(),
                    phase.to_string(),
                    data.skill.clone(),
                    (k + 1).to_string(),
                    x[0].to_string(),
                    x[1].to_string(),
                    u[0].to_string(),
                    u[1].to_string(),
                    ideal.to_string(),
                    given.to_string(),
                    (given - ideal).abs().to_string(),
                ];
                d.write_record(&row).map_err(&d_fail)?;
            }
        }
    }
    p.flush().map_err(WriteError::at(&p_path))?;
    d.flush().map_err(WriteError::at(&d_path))?;
    drop((p, d));
    p_file.commit().map_err(WriteError::at(&p_path))?;
    d_file.commit().map_err(WriteError::at(&d_path))
}
