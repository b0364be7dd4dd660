//! `rewardlab design`: the pair set that amplifies teachers' reward errors least, compared with
//! random sets, checked by Monte Carlo, and written as a protocol if asked.

use super::Status;
use std::path::PathBuf;

use anyhow::{Context as _, bail};
use clap::{Args, ValueEnum};
use rewardlab::folder::{Existing, write_output};
use rewardlab::math::design::{self, DesignReport, Objective, Request, StateBox};
use rewardlab::math::{self, SkillParams};
use rewardlab::study::Protocol;
use rewardlab::study::protocol::{PairSource, PairSpec, PhaseKind};

#[derive(Debug, Clone, Copy, ValueEnum)]
pub(crate) enum ObjectiveArg {
    /// S: amplification into the Q-function's parameters.
    Omega,
    /// S_K: amplification into the learnt gain.
    Gain,
}

#[derive(Debug, Args)]
pub(crate) struct DesignArgs {
    /// The skill: S1, S2, a JSON skill file, or the JSON itself (`{"kind": "point", "beta": 1}`).
    #[arg(long, default_value = "S1")]
    pub(crate) skill: String,
    /// Pairs per set.
    #[arg(long, default_value_t = 8, value_parser = clap::value_parser!(u32).range(8..=64))]
    pub(crate) pairs: u32,
    /// What to minimise.
    #[arg(long, value_enum, default_value = "omega")]
    pub(crate) objective: ObjectiveArg,
    /// Seed of the search.
    #[arg(long, default_value_t = 0)]
    pub(crate) seed: u64,
    /// The box the states are searched in: X_MIN,X_MAX,Y_MIN,Y_MAX (default the workspace).
    #[arg(long, value_name = "BOX", allow_hyphen_values = true)]
    pub(crate) states: Option<String>,
    /// Write the result as JSON.
    #[arg(long, value_name = "FILE")]
    pub(crate) json: Option<PathBuf>,
    /// Write the default protocol with this skill's test pairs replaced by the designed ones.
    #[arg(long, value_name = "FILE")]
    pub(crate) protocol_out: Option<PathBuf>,
}

fn skill_params(s: &str) -> anyhow::Result<SkillParams> {
    if let Ok(p) = SkillParams::preset(s) {
        return Ok(p);
    }
    if s.trim_start().starts_with('{') {
        return serde_json::from_str(s).with_context(|| format!("--skill {s}"));
    }
    let path = std::path::Path::new(s);
    let text = rewardlab::safe_file::read_text(path, rewardlab::safe_file::MAX_INPUT_BYTES)
        .with_context(|| format!("--skill {s}: not S1 or S2, and no such file"))?;
    serde_json::from_str(&text).with_context(|| format!("skill file {s}"))
}

fn state_box(s: &Option<String>) -> anyhow::Result<StateBox> {
    let h = math::WORKSPACE_HALF;
    let Some(s) = s else {
        return Ok([-h, h, -h, h]);
    };
    let v: Vec<f64> = s
        .split(',')
        .map(|p| p.trim().parse())
        .collect::<Result<_, _>>()
        .ok()
        .unwrap_or_default();
    if v.len() != 4
        || v.iter().any(|x| !x.is_finite() || x.abs() > h)
        || v[0] >= v[1]
        || v[2] >= v[3]
    {
        bail!("--states {s:?}: give X_MIN,X_MAX,Y_MIN,Y_MAX inside ±{h} mm with min < max");
    }
    Ok([v[0], v[1], v[2], v[3]])
}

/// The report as written with `--json`: the skill as it was given, then the report.
#[derive(serde::Serialize)]
struct Written<'a> {
    skill: &'a str,
    #[serde(flatten)]
    report: &'a DesignReport,
}

pub(crate) fn design(args: &DesignArgs) -> anyhow::Result<Status> {
    let params = skill_params(&args.skill)?;
    let skill = params
        .validate()
        .map_err(|e| anyhow::anyhow!("--skill {}: {e}", args.skill))?;
    let states = state_box(&args.states)?;
    let objective = match args.objective {
        ObjectiveArg::Omega => Objective::Omega,
        ObjectiveArg::Gain => Objective::Gain,
    };
    let report = design::report(Request {
        skill: &skill,
        pairs: args.pairs as usize,
        objective,
        states: &states,
        min_reward: Protocol::default_protocol().file.slider.min,
        seed: args.seed,
    })?;
    print(args, &report)?;
    if let Some(path) = &args.json {
        let written = Written {
            skill: &args.skill,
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
            .find(|(_, p)| **p == params)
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
