//! Where the model is, as far as the keys are concerned: which layer takes them (the window too
//! small, a failed save, the robot's fault, a question, the help, the ID screen) or, on the
//! session's own screen, what the participant is doing there. The key list (`tui::keys`) is
//! written against these.

use super::{Model, Overlay, Screen};
use crate::study::{ItemKind, Stage, StepKind};
use crate::tui::layout;

/// Which layer takes the keys.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// Typing the participant ID.
    IdEntry,
    /// The session's own screen, doing this.
    Session(OnScreen),
    /// The quit question is open.
    QuitQuestion,
    /// The question whether to decline for good is open.
    DeclineQuestion,
    /// The question whether to take over a session open elsewhere.
    TakeOverQuestion,
    /// The help overlay is open.
    Help,
    /// The robot failed: the experimenter chooses how to go on.
    RobotFault,
    /// A save failed: the session takes no more answers.
    SaveFailed,
    /// The window is too small to show the session: nothing but quitting works.
    TooSmall,
}

/// What the participant is doing on the session's own screen.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OnScreen {
    /// Reading: the welcome, instructions, the robot's finished run, advice.
    Reading,
    /// Rating a move with the slider.
    Rewarding,
    /// Showing a move with the arrow (action phases).
    Demonstrating,
    /// The ideal answer beside the given one, after Enter.
    Feedback,
    /// The simulated robot's run being drawn.
    RobotDrawn,
    /// The arm moving (or asked to move, before its driver has answered).
    ArmMoving,
    /// Every part done (or consent declined).
    Done,
    /// Reading the consent form, to agree or decline.
    Consenting,
    /// Reading a message or the debrief.
    Document,
    /// A question answered by choosing one (a Likert point, an option).
    Choosing,
    /// A question answered by choosing several options.
    ChoosingSeveral,
    /// A question answered by typing (a number, words).
    Typing,
}

impl OnScreen {
    /// Every one.
    pub const ALL: [OnScreen; 12] = [
        OnScreen::Reading,
        OnScreen::Rewarding,
        OnScreen::Demonstrating,
        OnScreen::Feedback,
        OnScreen::RobotDrawn,
        OnScreen::ArmMoving,
        OnScreen::Done,
        OnScreen::Consenting,
        OnScreen::Document,
        OnScreen::Choosing,
        OnScreen::ChoosingSeveral,
        OnScreen::Typing,
    ];
}

impl Mode {
    /// Every mode.
    pub const ALL: [Mode; 20] = [
        Mode::Session(OnScreen::Reading),
        Mode::Session(OnScreen::Rewarding),
        Mode::Session(OnScreen::Demonstrating),
        Mode::Session(OnScreen::Feedback),
        Mode::Session(OnScreen::RobotDrawn),
        Mode::Session(OnScreen::ArmMoving),
        Mode::Session(OnScreen::Done),
        Mode::Session(OnScreen::Consenting),
        Mode::Session(OnScreen::Document),
        Mode::Session(OnScreen::Choosing),
        Mode::Session(OnScreen::ChoosingSeveral),
        Mode::Session(OnScreen::Typing),
        Mode::IdEntry,
        Mode::QuitQuestion,
        Mode::DeclineQuestion,
        Mode::TakeOverQuestion,
        Mode::Help,
        Mode::RobotFault,
        Mode::SaveFailed,
        Mode::TooSmall,
    ];

    /// Whether Enter here only goes on, choosing nothing: where a script's `Next` is Enter.
    /// A rating, a demonstration, the consent form, a question, the ID and every question over
    /// the screen ask for a choice, which `Next` never makes.
    pub fn goes_on_without_a_choice(self) -> bool {
        matches!(
            self,
            Mode::Session(
                OnScreen::Reading
                    | OnScreen::Feedback
                    | OnScreen::RobotDrawn
                    | OnScreen::ArmMoving
                    | OnScreen::Done
                    | OnScreen::Document
            )
        )
    }
}

/// What can cover the session's screen, in the order one covers another: a failed save (which
/// ends everything) over the robot's fault, the fault (waiting for the experimenter) over any
/// question or the help.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Layer {
    /// A question or the help ([`Overlay`]).
    Question,
    /// The engine's robot turn is faulted.
    RobotFault,
    /// A save failed.
    SaveFailed,
}

impl Model {
    /// Which layer takes the keys now.
    pub fn mode(&self) -> Mode {
        let (width, height) = self.size;
        if !layout::fits(ratatui::layout::Rect::new(0, 0, width, height)) {
            return Mode::TooSmall;
        }
        self.layer().unwrap_or(match self.on_screen() {
            Some(on) => Mode::Session(on),
            None => Mode::IdEntry,
        })
    }

    /// The layer over the screen, if one is open, whatever the window's size: the highest of
    /// those open ([`Layer`]). The keys follow it ([`Model::mode`]) and so does the drawing.
    pub fn layer(&self) -> Option<Mode> {
        let fault = self.session().and_then(|s| s.fault());
        let fault = fault.map(|_| (Layer::RobotFault, Mode::RobotFault));
        let overlay = self.overlay.as_ref().map(|o| match o {
            Overlay::Help => (Layer::Question, Mode::Help),
            Overlay::QuitQuestion => (Layer::Question, Mode::QuitQuestion),
            Overlay::DeclineQuestion => (Layer::Question, Mode::DeclineQuestion),
            Overlay::TakeOver(_) => (Layer::Question, Mode::TakeOverQuestion),
            Overlay::SaveFailed(_) => (Layer::SaveFailed, Mode::SaveFailed),
        });
        let open = [fault, overlay].into_iter().flatten();
        open.max_by_key(|(layer, _)| *layer).map(|(_, mode)| mode)
    }

    /// What the participant is doing on the session's screen (under any overlay); `None` on the
    /// ID screen.
    pub fn on_screen(&self) -> Option<OnScreen> {
        let Screen::Session(s) = &self.screen else {
            return None;
        };
        Some(match s.stage() {
            Stage::Rating { phase, .. } if s.demonstrating(phase) => OnScreen::Demonstrating,
            Stage::Rating { .. } => OnScreen::Rewarding,
            Stage::Feedback { .. } => OnScreen::Feedback,
            // Asked for and not yet answered, the run is the arm's until the driver says otherwise.
            Stage::Learnt { .. } if self.arm_moving() => OnScreen::ArmMoving,
            Stage::Learnt { .. } if self.drawing() => OnScreen::RobotDrawn,
            Stage::Done | Stage::Declined => OnScreen::Done,
            Stage::Step { step, item } => {
                let spec = &s.protocol().file.steps[step];
                match (spec.kind, spec.items.get(item).map(|i| &i.answer)) {
                    (StepKind::Consent, _) => OnScreen::Consenting,
                    (_, Some(ItemKind::Number { .. } | ItemKind::Text { .. })) => OnScreen::Typing,
                    (_, Some(ItemKind::Multi { .. })) => OnScreen::ChoosingSeveral,
                    (StepKind::Questionnaire, _) => OnScreen::Choosing,
                    _ => OnScreen::Document,
                }
            }
            Stage::Welcome
            | Stage::Instructions { .. }
            | Stage::Learnt { .. }
            | Stage::Advice { .. } => OnScreen::Reading,
        })
    }
}
