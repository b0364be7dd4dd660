//! `rewardlab design`: the pair set that amplifies teachers' reward errors least, compared with
//! random sets, checked by Monte Carlo, and written as a protocol if asked.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context as _, bail};
use clap::{Args, ValueEnum};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use rewardlab::analysis::stats::{median, quantile};
use rewardlab::study::Protocol;
use rewardlab::study::protocol::{PairSource, PairSpec, PhaseKind};
use rewardlab::teach::design::{self, Objective, StateBox};
use rewardlab::teach::{self, Action, Pair, SkillParams, State, rollout::random_starts};
use serde_json::json;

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
    let h = teach::WORKSPACE_HALF;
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

/// Mean ARMSE of the policy learnt from ideal rewards plus Gaussian noise σ.
fn noisy_armse(
    skill: &teach::Skill,
    sets: &mut dyn FnMut(&mut ChaCha8Rng) -> Vec<(State, Action)>,
    sigma: f64,
    trials: usize,
    rng: &mut ChaCha8Rng,
    starts: &[State],
) -> f64 {
    let noise = Normal::new(0.0, sigma).expect("σ > 0");
    let mut total = 0.0;
    for _ in 0..trials {
        let pairs: Vec<Pair> = sets(rng)
            .into_iter()
            .map(|(state, action)| Pair {
                state,
                action,
                reward: skill.reward(state, action) + noise.sample(rng),
            })
            .collect();
        let learnt = teach::learn(skill, &pairs);
        total += teach::evaluate(skill, &[], &learnt.policy, starts).armse;
    }
    total / trials as f64
}

pub(crate) fn design(args: &DesignArgs) -> anyhow::Result<ExitCode> {
    let params = skill_params(&args.skill)?;
    let skill = params
        .validate()
        .map_err(|e| anyhow::anyhow!("--skill {}: {e}", args.skill))?;
    let states = state_box(&args.states)?;
    let objective = match args.objective {
        ObjectiveArg::Omega => Objective::Omega,
        ObjectiveArg::Gain => Objective::Gain,
    };
    let n = args.pairs as usize;
    let mut rng = ChaCha8Rng::seed_from_u64(args.seed);
    let min_reward = Protocol::default_protocol().file.slider.min;
    let best = design::search(
        &skill,
        n,
        objective,
        &states,
        min_reward,
        &mut rng,
        design::Effort::default(),
    )?;

    // Random sets drawn as the paper draws P1.
    let p1_like = |rng: &mut ChaCha8Rng| -> Vec<(State, Action)> {
        (0..n)
            .map(|_| {
                let mut c = || rng.random_range(-35.0..=35.0);
                (State::new(c(), c()), Action::new(c(), c()))
            })
            .collect()
    };
    let (mut s_random, mut s_k_random) = (Vec::new(), Vec::new());
    for _ in 0..1000 {
        let (s, s_k) = design::amplification(&skill, &p1_like(&mut rng));
        s_random.push(s);
        s_k_random.push(s_k);
    }
    let starts = random_starts(&mut ChaCha8Rng::seed_from_u64(args.seed ^ 0xa11), 100);
    let mut noise = Vec::new();
    for sigma in [2.0, 5.0, 10.0] {
        let designed = best.pairs.clone();
        let d = noisy_armse(
            &skill,
            &mut |_| designed.clone(),
            sigma,
            200,
            &mut rng,
            &starts,
        );
        let r = noisy_armse(
            &skill,
            &mut |rng| p1_like(rng),
            sigma,
            200,
            &mut rng,
            &starts,
        );
        noise.push(json!({"sigma": sigma, "armse_designed": d, "armse_random": r}));
    }
    let finite = |v: f64| if v.is_finite() { json!(v) } else { json!(null) };
    let report = json!({
        "skill": args.skill,
        "objective": match objective { Objective::Omega => "omega", Objective::Gain => "gain" },
        "pairs": best.pairs.iter().map(|(x, u)| json!({"state": [x.x, x.y], "action": [u.x, u.y]})).collect::<Vec<_>>(),
        "S": finite(best.s),
        "S_K": finite(best.s_k),
        "random": {"S_median": finite(median(&s_random)), "S_p05": finite(quantile(&s_random, 0.05)), "S_K_median": finite(median(&s_k_random))},
        "noise": noise,
    });
    outln!(
        "designed {n} pairs for {} (objective {:?}):",
        args.skill,
        args.objective
    );
    for (x, u) in &best.pairs {
        outln!(
            "  state ({:7.2}, {:7.2})  action ({:7.2}, {:7.2})",
            x.x,
            x.y,
            u.x,
            u.y
        );
    }
    outln!(
        "S = {:.4e}, S_K = {:.4e}; 1,000 random P1-style sets: S median {:.4e}, 5th percentile {:.4e}; S_K median {:.4e}",
        best.s,
        best.s_k,
        median(&s_random),
        quantile(&s_random, 0.05),
        median(&s_k_random)
    );
    for row in report["noise"].as_array().into_iter().flatten() {
        outln!(
            "reward noise σ = {:>4}: mean ARMSE {:8.3} mm designed, {:8.3} mm random",
            row["sigma"],
            row["armse_designed"].as_f64().unwrap_or(f64::NAN),
            row["armse_random"].as_f64().unwrap_or(f64::NAN)
        );
    }
    if let Some(path) = &args.json {
        std::fs::write(path, serde_json::to_string_pretty(&report)? + "\n")
            .with_context(|| format!("cannot write {}", path.display()))?;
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
            pairs: best
                .pairs
                .iter()
                .map(|(x, u)| PairSpec {
                    state: [x.x, x.y],
                    action: [u.x, u.y],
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
        std::fs::write(path, serde_json::to_string_pretty(&file)? + "\n")
            .with_context(|| format!("cannot write {}", path.display()))?;
        note!(
            "rewardlab design: protocol `{}` written to {}",
            file.name,
            path.display()
        );
    }
    Ok(ExitCode::SUCCESS)
}
