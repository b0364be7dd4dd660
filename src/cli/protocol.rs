//! `rewardlab protocol show|check`: a built-in protocol printed as a file to start a study's own
//! from, and a protocol file checked, with its order laid out as a participant goes through it
//! (docs/steps.md).

use clap::Subcommand;

use anyhow::Context as _;
use rewardlab::printable;
use rewardlab::study::{
    ItemKind, PhaseKind, Place, Protocol, ShowIdeal, StepKind, TeachMode, text_sha256,
};
use rewardlab::tui::{catalogue, checked_words, strings_json, untranslated};

use super::Status;

#[derive(Debug, Subcommand)]
pub(crate) enum ProtocolCommand {
    /// Print a built-in protocol as a file to start from (`rewards`, `actions`,
    /// `rewards-targeted`).
    Show {
        /// The built-in protocol's name.
        name: String,
    },
    /// Check a protocol file and list what a participant goes through, in order: each step and
    /// phase with its kind, title, pairs, and who is shown what; and, for a translated protocol,
    /// the program's words it leaves in English.
    Check {
        /// The protocol file (or a built-in name).
        file: String,
    },
    /// Print the program's own words, by key, as a JSON object to translate: a protocol's
    /// `text` (or the file its `text_file` names).
    Strings,
}

pub(crate) fn protocol(command: &ProtocolCommand) -> anyhow::Result<Status> {
    match command {
        ProtocolCommand::Show { name } => {
            let names = || Protocol::BUILT_IN_NAMES.join(", ");
            let Some(text) = Protocol::built_in_text(name) else {
                anyhow::bail!(
                    "{} is not a built-in protocol (built in: {}); `protocol check FILE` reads a file",
                    rewardlab::quoted(name),
                    names()
                );
            };
            out!("{text}");
        }
        ProtocolCommand::Check { file } => {
            let p = Protocol::load(file)?;
            checked_words(&p.file.text).with_context(|| format!("protocol file {file}"))?;
            out!("{}", printable(&outline(&p)));
            if !p.file.text.is_empty() {
                let left = untranslated(&p.file.text);
                if left.is_empty() {
                    outln!("every word of the program is translated");
                } else {
                    outln!(
                        "{} of the program's {} words left in English: {}",
                        left.len(),
                        catalogue().len(),
                        left.join(", ")
                    );
                }
            }
        }
        ProtocolCommand::Strings => out!("{}", strings_json()),
    }
    Ok(Status::Done)
}

/// The protocol's order in lines: what a participant meets, one place per line.
fn outline(p: &Protocol) -> String {
    let f = &p.file;
    let mut out = format!(
        "protocol {}: valid; {} phases, {} steps, {} evaluation starts, learner {}\n",
        f.name,
        f.phases.len(),
        f.steps.len(),
        f.evaluation.starts,
        f.learner.name()
    );
    for (n, place) in p.sequence.iter().enumerate() {
        let line = match *place {
            Place::Welcome => "welcome screen".to_string(),
            Place::Phase(i) => phase_line(p, i),
            Place::Step(j) => step_line(p, j),
        };
        out += &format!("{:>3}. {line}\n", n + 1);
    }
    out += &match &f.completion {
        None => "no completion code\n".to_string(),
        Some(c) => match (&c.code, c.random_chars) {
            (Some(code), _) => format!("completion code {code}, the same for everyone\n"),
            (None, Some(n)) => {
                format!("completion code of {n} characters, drawn per participant\n")
            }
            (None, None) => String::new(),
        },
    };
    out
}

fn phase_line(p: &Protocol, i: usize) -> String {
    let ph = &p.phases[i];
    let s = &ph.spec;
    let kind = match s.kind {
        PhaseKind::Test => "test",
        PhaseKind::Training => "training",
    };
    let teach = match s.teach {
        TeachMode::Rewards => "rewards",
        TeachMode::Actions => "demonstrated moves",
    };
    let groups = |g: &[rewardlab::study::Group]| {
        if g.is_empty() {
            "nobody".to_string()
        } else {
            g.iter().map(|g| g.name()).collect::<Vec<_>>().join(" and ")
        }
    };
    let when = match s.show_ideal {
        ShowIdeal::After => "after each answer",
        ShowIdeal::Before => "while answering",
    };
    let mut line = format!(
        "{} {kind} \"{}\": skill {}, {} pairs, {teach}; the ideal shown to {} ({when})",
        s.id,
        s.title,
        s.skill,
        ph.pairs.len(),
        groups(&s.guidance)
    );
    if !s.targeted_feedback.is_empty() {
        line += &format!("; targeted feedback to {}", groups(&s.targeted_feedback));
    }
    line
}

fn step_line(p: &Protocol, j: usize) -> String {
    let s = &p.file.steps[j];
    let chars = s.text.chars().count();
    match s.kind {
        StepKind::Consent => format!(
            "consent {} \"{}\": {chars} characters, SHA-256 {}",
            s.id,
            s.title,
            &text_sha256(&s.text)[..16]
        ),
        StepKind::Message | StepKind::Debrief => {
            format!(
                "{} {} \"{}\": {chars} characters",
                s.kind.name(),
                s.id,
                s.title
            )
        }
        StepKind::Questionnaire => {
            let items: Vec<String> = s
                .items
                .iter()
                .map(|i| {
                    let what = match &i.answer {
                        ItemKind::Likert { points, .. } => format!("likert 1-{points}"),
                        ItemKind::Choice { options } => format!("choice of {}", options.len()),
                        ItemKind::Multi { options } => format!("any of {}", options.len()),
                        ItemKind::Number { min, max, .. } => format!("number {min}-{max}"),
                        ItemKind::Text { max_chars } => format!("text up to {max_chars}"),
                    };
                    let optional = if i.required { "" } else { ", optional" };
                    format!("{} ({what}{optional})", i.id)
                })
                .collect();
            format!(
                "questionnaire {} \"{}\": {} items: {}",
                s.id,
                s.title,
                s.items.len(),
                items.join("; ")
            )
        }
    }
}
