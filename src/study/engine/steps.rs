//! The steps around the phases in the session: moving through the protocol's order (the
//! welcome, phases and steps), consent agreed to or declined, messages read, and questionnaire
//! answers drafted, checked and confirmed one item at a time.

use super::{Effect, Session, Stage};
use crate::study::protocol::{ItemKind, ItemSpec, Place, StepKind};
use crate::study::record::{
    AnswerRevision, AnswerValue, Assignment, Consent, Status, push_bounded, text_sha256,
};

/// A questionnaire answer being written, before it is confirmed: what the screen shows.
#[derive(Debug, Clone, PartialEq)]
pub enum Draft {
    /// Nothing to draft (not on a question).
    None,
    /// A Likert point or a choice, by position; none chosen yet.
    One(Option<usize>),
    /// Several options: the one the cursor is on, and which are chosen.
    Several {
        /// The option the cursor is on.
        cursor: usize,
        /// Which options are chosen.
        chosen: Vec<bool>,
    },
    /// Typed characters (a number or words).
    Typed(String),
}

/// An edit of the draft.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Edit {
    /// The option before (or the point below).
    Prev,
    /// The option after (or the point above).
    Next,
    /// Choose or unchoose the option under the cursor (several options).
    Toggle,
    /// Choose the option at this position (a digit key: 0 = the first).
    Pick(usize),
    /// Type a character.
    Char(char),
    /// Delete the last character.
    Erase,
}

/// Why a draft cannot be confirmed yet; the screen says it in words.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AnswerProblem {
    /// The question must be answered.
    Unanswered,
    /// The typed text is not a number.
    NotANumber,
    /// The number is outside the item's range.
    OutOfRange {
        /// The lowest answer.
        min: f64,
        /// The highest answer.
        max: f64,
    },
    /// The item takes whole numbers only.
    NotWhole,
    /// More significant digits than a number is kept with exactly ([`MAX_DIGITS`]).
    TooManyDigits,
    /// A key that cannot go into a number was typed (a letter): it was not taken.
    NotTypable,
    /// The text is as long as the item takes: the key was not taken.
    TooLong {
        /// The most characters the item takes.
        max: usize,
    },
}

/// Longest typed number, in characters.
const MAX_NUMBER_CHARS: usize = 24;

impl Session {
    /// The draft of the question on screen.
    pub fn draft(&self) -> &Draft {
        &self.draft
    }

    /// Why the last confirm of a question was refused, until the draft changes.
    pub fn problem(&self) -> Option<AnswerProblem> {
        self.problem
    }

    /// Goes to the first place of the protocol's order.
    pub(super) fn begin(&mut self, now_ms: u64) {
        let first = self.protocol.sequence[0];
        self.enter(first, now_ms);
    }

    /// Goes on from `place` to the next place of the protocol's order, or to the end.
    pub(super) fn after(&mut self, place: Place, now_ms: u64) -> Vec<Effect> {
        let seq = &self.protocol.sequence;
        let next = seq
            .iter()
            .position(|&p| p == place)
            .and_then(|k| seq.get(k + 1).copied());
        match next {
            Some(p) => {
                self.enter(p, now_ms);
                vec![]
            }
            None => {
                self.stage = Stage::Done;
                self.record.status = Status::Complete;
                vec![Effect::Save]
            }
        }
    }

    /// Shows a place: the welcome, a phase's instructions, or a step at its first item not
    /// answered yet.
    pub(super) fn enter(&mut self, place: Place, now_ms: u64) {
        match place {
            Place::Welcome => self.stage = Stage::Welcome,
            Place::Phase(phase) => self.stage = Stage::Instructions { phase },
            Place::Step(step) => {
                let rec = &mut self.record.steps[step];
                rec.shown_ms.get_or_insert(now_ms);
                let item = rec.answers.iter().position(|a| !a.answered()).unwrap_or(0);
                self.show_item(step, item, now_ms);
            }
        }
    }

    /// Shows item `item` of step `step` (item 0 for a step without items), its draft the
    /// confirmed answer if there is one.
    fn show_item(&mut self, step: usize, item: usize, now_ms: u64) {
        // What was written on the question left and not confirmed is kept for coming back to
        // it (a long text answer is never lost by going back to look at the question before).
        if let Stage::Step {
            step: was,
            item: at,
        } = self.stage
            && self.draft != Draft::None
        {
            let draft = std::mem::replace(&mut self.draft, Draft::None);
            self.unconfirmed.insert((was, at), draft);
        }
        self.stage = Stage::Step { step, item };
        self.problem = None;
        self.draft = match self.protocol.file.steps[step].items.get(item) {
            Some(spec) => {
                let answer = &mut self.record.steps[step].answers[item];
                if !answer.answered() {
                    answer.shown_ms = Some(now_ms);
                }
                self.showing_since = now_ms;
                let kept = self.unconfirmed.remove(&(step, item));
                kept.unwrap_or_else(|| draft_of(spec, answer.value.as_ref()))
            }
            None => Draft::None,
        };
    }

    /// Applies an input on a step.
    pub(super) fn on_step(
        &mut self,
        step: usize,
        item: usize,
        input: super::Input,
        now_ms: u64,
    ) -> Vec<Effect> {
        use super::Input;
        let kind = self.protocol.file.steps[step].kind;
        match (kind, input) {
            (StepKind::Consent, Input::Agree) => {
                let text = &self.protocol.file.steps[step].text;
                let rec = &mut self.record.steps[step];
                rec.consent = Some(Consent {
                    agreed_ms: now_ms,
                    text_sha256: text_sha256(text),
                });
                rec.done_ms = Some(now_ms);
                let mut effects = self.save_and_go_on(step, now_ms);
                // Allocated once consent is given: the group is drawn before the save that
                // records the agreement, so the record never holds consent without a group.
                if self.record.assignment == Assignment::Pending {
                    effects.insert(0, Effect::Allocate);
                }
                effects
            }
            (StepKind::Consent, Input::Decline) => self.decline(now_ms),
            (StepKind::Message | StepKind::Debrief, Input::Confirm) => {
                self.record.steps[step].done_ms = Some(now_ms);
                self.save_and_go_on(step, now_ms)
            }
            (StepKind::Questionnaire, Input::Edit(e)) => {
                let spec = &self.protocol.file.steps[step].items[item];
                match edit(&mut self.draft, spec, e) {
                    Edited::Changed => self.problem = None,
                    Edited::Refused(why) => self.problem = Some(why),
                    Edited::Unchanged => {}
                }
                vec![]
            }
            (StepKind::Questionnaire, Input::Confirm) => self.confirm_item(step, item, now_ms),
            (StepKind::Questionnaire, Input::Back) if item > 0 => {
                self.show_item(step, item - 1, now_ms);
                vec![]
            }
            _ => vec![],
        }
    }

    fn save_and_go_on(&mut self, step: usize, now_ms: u64) -> Vec<Effect> {
        let mut effects = vec![Effect::Save];
        effects.extend(self.after(Place::Step(step), now_ms));
        effects.dedup();
        effects
    }

    fn confirm_item(&mut self, step: usize, item: usize, now_ms: u64) -> Vec<Effect> {
        let spec = &self.protocol.file.steps[step].items[item];
        let value = match answer_of(spec, &self.draft) {
            // A simulated teacher does not answer questions (nothing says how one would): its
            // answers are missing, never a placeholder that reads as a person's.
            Err(AnswerProblem::Unanswered) if self.record.simulated() => None,
            Ok(v) => v,
            Err(p) => {
                self.problem = Some(p);
                return vec![];
            }
        };
        self.unconfirmed.remove(&(step, item));
        let answer = &mut self.record.steps[step].answers[item];
        // An answer confirmed again unchanged stands as it was: no revision, the same times.
        if !answer.answered() || answer.value != value {
            if let Some(confirmed_ms) = answer.confirmed_ms {
                let earlier = AnswerRevision {
                    value: answer.value.take(),
                    confirmed_ms,
                };
                push_bounded(
                    &mut answer.revisions,
                    &mut answer.revisions_dropped,
                    earlier,
                );
            }
            answer.value = value;
            answer.confirmed_ms = Some(now_ms);
            answer.shown_ms = Some(self.showing_since);
        }
        // Items are answered in order (going back only revisits), so the next one is the one
        // after; after the last, the questionnaire is done.
        if item + 1 < self.record.steps[step].answers.len() {
            self.show_item(step, item + 1, now_ms);
            vec![Effect::Save]
        } else {
            self.record.steps[step].done_ms = Some(now_ms);
            self.save_and_go_on(step, now_ms)
        }
    }

    /// The participant declined consent: every answer is dropped and the record says only
    /// that, and when; the session ends.
    fn decline(&mut self, now_ms: u64) -> Vec<Effect> {
        self.record.status = Status::Declined;
        self.record.declined_ms = Some(now_ms);
        // They never took part, so they have no group (CONSORT counts them before allocation);
        // a position drawn before consent stays in `assignment`, for the allocation's account.
        self.record.group = None;
        self.record.phases.clear();
        self.record.steps.clear();
        self.record.completion_code = None;
        self.stage = Stage::Declined;
        self.draft = Draft::None;
        vec![Effect::Save]
    }
}

/// The draft that shows a confirmed answer again (or an empty one).
fn draft_of(spec: &ItemSpec, value: Option<&AnswerValue>) -> Draft {
    match (&spec.answer, value) {
        (ItemKind::Likert { .. }, Some(AnswerValue::Likert(p))) => Draft::One(p.checked_sub(1)),
        (ItemKind::Choice { .. }, Some(AnswerValue::Choice(c))) => Draft::One(Some(*c)),
        (ItemKind::Likert { .. } | ItemKind::Choice { .. }, _) => Draft::One(None),
        (ItemKind::Multi { options }, v) => {
            let mut chosen = vec![false; options.len()];
            if let Some(AnswerValue::Multi(picked)) = v {
                for &i in picked {
                    if let Some(c) = chosen.get_mut(i) {
                        *c = true;
                    }
                }
            }
            Draft::Several { cursor: 0, chosen }
        }
        (ItemKind::Number { .. }, Some(AnswerValue::Number(n))) => Draft::Typed(n.to_string()),
        (ItemKind::Text { .. }, Some(AnswerValue::Text(t))) => Draft::Typed(t.clone()),
        (ItemKind::Number { .. } | ItemKind::Text { .. }, _) => Draft::Typed(String::new()),
    }
}

/// What an edit did.
enum Edited {
    /// The draft changed.
    Changed,
    /// Nothing to change (a move past an end of nothing, a deletion of nothing).
    Unchanged,
    /// A key the answer cannot take, and why: the screen says so.
    Refused(AnswerProblem),
}

/// Applies an edit.
fn edit(draft: &mut Draft, spec: &ItemSpec, e: Edit) -> Edited {
    let n = spec.answer.options();
    let before = draft.clone();
    match (&mut *draft, e) {
        // Moving past either end comes round to the other, as a radio group's arrows do.
        (Draft::One(sel), Edit::Prev) => *sel = Some(sel.map_or(n - 1, |i| (i + n - 1) % n)),
        (Draft::One(sel), Edit::Next) => *sel = Some(sel.map_or(0, |i| (i + 1) % n)),
        (Draft::One(sel), Edit::Pick(i)) if i < n => *sel = Some(i),
        (Draft::Several { cursor, .. }, Edit::Prev) => *cursor = (*cursor + n - 1) % n,
        (Draft::Several { cursor, .. }, Edit::Next) => *cursor = (*cursor + 1) % n,
        (Draft::Several { cursor, chosen }, Edit::Toggle) => chosen[*cursor] = !chosen[*cursor],
        (Draft::Several { cursor, chosen }, Edit::Pick(i)) if i < n => {
            *cursor = i;
            chosen[i] = !chosen[i];
        }
        (Draft::Typed(t), Edit::Char(c)) => {
            let refused = match &spec.answer {
                ItemKind::Number { .. } if !(c.is_ascii_digit() || "-.,".contains(c)) => {
                    Some(AnswerProblem::NotTypable)
                }
                ItemKind::Number { .. } if t.len() >= MAX_NUMBER_CHARS => {
                    Some(AnswerProblem::TooLong {
                        max: MAX_NUMBER_CHARS,
                    })
                }
                ItemKind::Text { max_chars } if t.chars().count() >= *max_chars => {
                    Some(AnswerProblem::TooLong { max: *max_chars })
                }
                ItemKind::Number { .. } | ItemKind::Text { .. } if !c.is_control() => None,
                _ => return Edited::Unchanged,
            };
            if let Some(why) = refused {
                return Edited::Refused(why);
            }
            t.push(c);
        }
        (Draft::Typed(t), Edit::Erase) => {
            t.pop();
        }
        _ => {}
    }
    if *draft != before {
        Edited::Changed
    } else {
        Edited::Unchanged
    }
}

/// The most significant digits a typed number may have: any decimal of 15 significant digits
/// reads back from a double as it was typed; one of 17 (99999999999999999) would be kept as
/// another number (1e17).
pub const MAX_DIGITS: usize = 15;

/// The significant digits of a typed number: its mantissa's digits from the first nonzero one,
/// trailing zeros after a decimal point left out (`0.0500` has 1, `1200` has 4).
fn significant_digits(typed: &str) -> usize {
    let mantissa = typed.split(['e', 'E']).next().unwrap_or("");
    let fraction_zeros = match mantissa.split_once(['.', ',']) {
        Some((_, f)) => f.len() - f.trim_end_matches('0').len(),
        None => 0,
    };
    let digits: String = mantissa.chars().filter(char::is_ascii_digit).collect();
    let significant = digits.trim_start_matches('0').len();
    significant.saturating_sub(fraction_zeros)
}

/// The answer a draft confirms, or why it cannot be confirmed.
fn answer_of(spec: &ItemSpec, draft: &Draft) -> Result<Option<AnswerValue>, AnswerProblem> {
    let value = match (&spec.answer, draft) {
        (ItemKind::Likert { .. }, Draft::One(Some(i))) => Some(AnswerValue::Likert(i + 1)),
        (ItemKind::Choice { .. }, Draft::One(Some(i))) => Some(AnswerValue::Choice(*i)),
        (ItemKind::Multi { .. }, Draft::Several { chosen, .. }) if chosen.contains(&true) => {
            let picked = (0..chosen.len()).filter(|&i| chosen[i]).collect();
            Some(AnswerValue::Multi(picked))
        }
        (
            ItemKind::Number {
                min, max, integer, ..
            },
            Draft::Typed(t),
        ) if !t.trim().is_empty() => {
            let v: f64 = t
                .trim()
                .replace(',', ".")
                .parse()
                .map_err(|_| AnswerProblem::NotANumber)?;
            if !v.is_finite() {
                return Err(AnswerProblem::NotANumber);
            }
            if significant_digits(t.trim()) > MAX_DIGITS {
                return Err(AnswerProblem::TooManyDigits);
            }
            if *integer && v.fract() != 0.0 {
                return Err(AnswerProblem::NotWhole);
            }
            if !(*min..=*max).contains(&v) {
                return Err(AnswerProblem::OutOfRange {
                    min: *min,
                    max: *max,
                });
            }
            Some(AnswerValue::Number(v))
        }
        (ItemKind::Text { .. }, Draft::Typed(t)) if !t.trim().is_empty() => {
            Some(AnswerValue::Text(t.clone()))
        }
        _ => None,
    };
    match value {
        None if spec.required => Err(AnswerProblem::Unanswered),
        v => Ok(v),
    }
}

#[cfg(test)]
mod digits_tests {
    use super::significant_digits;

    #[test]
    fn significant_digits_are_counted_from_the_first_nonzero_one() {
        assert_eq!(significant_digits("99999999999999999"), 17);
        assert_eq!(significant_digits("123456789012345"), 15);
        assert_eq!(significant_digits("-0.0500"), 1);
        assert_eq!(significant_digits("1200"), 4);
        assert_eq!(significant_digits("1,25"), 3);
        assert_eq!(significant_digits("1.5e300"), 2);
        assert_eq!(significant_digits(&"9".repeat(400)), 400);
    }
}
