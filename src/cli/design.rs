//! `rewardlab design`: the pair set that amplifies teachers' reward errors least, compared with
//! random sets, checked by Monte Carlo, and written as a protocol if asked.

use super::Status;
use std::path::PathBuf;

use anyhow::{Context as _, bail};
use clap::Args;
use rewardlab::math::{self, Skill, SkillParams};
use rewardlab::math::{DesignReport, Objective, Request, StateBox, design_report};
use rewardlab::study::Protocol;
use rewardlab::study::{PairSource, PairSpec, PhaseKind};
use rewardlab::{Existing, write_output};

#[derive(Debug, Args)]
pub(crate) struct DesignArgs {
    /// The skill: S1, S2, a JSON skill file, or the JSON itself (`{"kind": "point", "beta": 1}`).
    #[arg(long, default_value = "S1", value_parser = skill_arg)]
    pub(crate) skill: SkillArg,
    /// Pairs per set.
    #[arg(long, default_value_t = 8, value_parser = clap::value_parser!(u32).range(8..=64))]
    pub(crate) pairs: u32,
    /// What to minimise.
    #[arg(long, value_enum, default_value = "omega")]
    pub(crate) objective: Objective,
    /// Seed of the search.
    #[arg(long, default_value_t = 0)]
    pub(crate) seed: u64,
    /// The box the states are searched in: X_MIN,X_MAX,Y_MIN,Y_MAX (default the workspace).
    #[arg(long, value_name = "BOX", allow_hyphen_values = true, value_parser = state_box)]
    pub(crate) states: Option<StateBox>,
    /// Write the result as JSON.
    #[arg(long, value_name = "FILE")]
    pub(crate) json: Option<PathBuf>,
    /// Write the default protocol with this skill's test pairs replaced by the designed ones.
    #[arg(long, value_name = "FILE")]
    pub(crate) protocol_out: Option<PathBuf>,
}

/// A skill as given on the command line, and what it names.
#[derive(Debug, Clone)]
pub(crate) struct SkillArg {
    /// As given: `S1`, a file, or the JSON itself.
    pub(crate) given: String,
    /// The skill.
    pub(crate) skill: Skill,
}

impl std::fmt::Display for SkillArg {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(&self.given)
    }
}

/// `--skill`: a preset, the JSON itself, or a JSON file, valid.
fn skill_arg(s: &str) -> Result<SkillArg, String> {
    let params = skill_params(s).map_err(|e| format!("{e:#}"))?;
    let skill = params.validate().map_err(|e| e.to_string())?;
    Ok(SkillArg {
        given: s.to_string(),
        skill,
    })
}

fn skill_params(s: &str) -> anyhow::Result<SkillParams> {
    if let Ok(p) = SkillParams::preset(s) {
        return Ok(p);
    }
    if s.trim_start().starts_with('{') {
        return serde_json::from_str(s).context("not a skill's JSON");
    }
    let path = std::path::Path::new(s);
    let text = rewardlab::read_text(path, rewardlab::MAX_INPUT_BYTES)
        .context("not S1 or S2, and no such file")?;
    serde_json::from_str(&text).context("not a skill file")
}

/// `--states X_MIN,X_MAX,Y_MIN,Y_MAX`, inside the workspace, each min below its max.
fn state_box(s: &str) -> Result<StateBox, String> {
    let h = math::WORKSPACE_HALF;
    match super::numbers(s).as_deref() {
        Some(&[x0, x1, y0, y1])
            if [x0, x1, y0, y1].iter().all(|v| v.abs() <= h) && x0 < x1 && y0 < y1 =>
        {
            Ok([x0, x1, y0, y1])
        }
        _ => Err(format!(
            "give X_MIN,X_MAX,Y_MIN,Y_MAX inside ±{h} mm with min < max"
        )),
    }
}

/// The report as written with `--json`: the skill as it was given, then the report.
#[derive(serde::Serialize)]
struct Written<'a> {
    skill: &'a str,
    #[serde(flatten)]
    report: &'a DesignReport,
}

pub(crate) fn design(args: &DesignArgs) -> anyhow::Result<Status> {
    let skill = &args.skill.skill;
    let h = math::WORKSPACE_HALF;
    let states = args.states.unwrap_or([-h, h, -h, h]);
    let objective = args.objective;
    let report = design_report(Request {
        skill,
        pairs: args.pairs as usize,
        objective,
        states: &states,
        min_reward: Protocol::default_protocol().file.slider.min,
        seed: args.seed,
    })?;
    print(args, &report)?;
    if let Some(path) = &args.json {
        let written = Written {
            skill: &args.skill.given,
            report: &report,
        };
        let text = serde_json::to_string_pretty(&written)? + "\n";
        write_output(path, Existing::Replace, text.as_bytes())
            .with_context(|| format!("cannot write {}", super::printable_path(path)))?;
    }
    if let Some(path) = &args.protocol_out {
        let mut file = Protocol::default_protocol().file;
        let Some(name) = file
            .skills
            .iter()
            .find(|(_, p)| **p == args.skill.skill.params())
            .map(|(n, _)| n.clone())
        else {
            bail!("--protocol-out: the skill is not one of the default protocol's (S1, S2)");
        };
        let Some(first_test) = file
            .phases
            .iter_mut()
            .find(|p| p.kind == PhaseKind::Test && p.skill == name)
        else {
            bail!("--protocol-out: the default protocol has no test of {name}");
        };
        first_test.pairs = PairSource::Fixed {
            pairs: report
                .pairs
                .iter()
                .map(|p| PairSpec {
                    state: p.state,
                    action: p.action,
                })
                .collect(),
        };
        file.name = format!("rewards-designed-{name}");
        file.description = format!(
            "The default protocol with the {name} test pairs chosen by `rewardlab design` (objective {:?}, seed {}).",
            args.objective, args.seed
        );
        Protocol::build(file.clone())
            .map_err(|e| anyhow::anyhow!("the designed protocol does not validate: {e}"))?;
        let text = serde_json::to_string_pretty(&file)? + "\n";
        write_output(path, Existing::Replace, text.as_bytes())
            .with_context(|| format!("cannot write {}", super::printable_path(path)))?;
        note!(
            "rewardlab design: protocol `{}` written to {}",
            file.name,
            path.display()
        );
    }
    Ok(Status::Done)
}

/// The report in plain words.
fn print(args: &DesignArgs, r: &DesignReport) -> anyhow::Result<()> {
    outln!(
        "designed {} pairs for {} (objective {:?}):",
        r.pairs.len(),
        args.skill,
        args.objective
    );
    for p in &r.pairs {
        let ([x, y], [ux, uy]) = (p.state, p.action);
        outln!("  state ({x:7.2}, {y:7.2})  action ({ux:7.2}, {uy:7.2})");
    }
    outln!(
        "S = {:.4e}, S_K = {:.4e}; 1,000 random P1-style sets: S median {:.4e}, 5th percentile {:.4e}; S_K median {:.4e}",
        r.s,
        r.s_k,
        r.random.S_median,
        r.random.S_p05,
        r.random.S_K_median
    );
    for row in &r.noise {
        outln!(
            "reward noise σ = {:>4.1}: mean ARMSE {:8.3} mm designed, {:8.3} mm random",
            row.sigma,
            row.armse_designed,
            row.armse_random
        );
    }
    Ok(())
}
