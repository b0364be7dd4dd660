//! What the keys do in each situation of a session, as data: the footer and the help are both
//! built from this table, and a test holds every entry to the key table (`keymap`), so neither
//! can promise a key that does nothing there.

use super::command::Command;

/// Where in a session the participant is, as far as the keys are concerned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Situation {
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
    /// The arm moving.
    ArmMoving,
    /// Every part done.
    Done,
}

use Situation::*;

impl Situation {
    /// Every situation.
    pub const ALL: [Situation; 7] = [
        Reading,
        Rewarding,
        Demonstrating,
        Feedback,
        RobotDrawn,
        ArmMoving,
        Done,
    ];
}

/// One line of help: the keys, what they do, and the commands they send (held to the key table
/// by a test).
#[derive(Debug, Clone, Copy)]
pub struct Hint {
    /// The keys, as the help writes them.
    pub keys: &'static str,
    /// What they do, in the help.
    pub what: &'static str,
    /// The footer's short form; `None` to leave it to the help.
    pub short: Option<&'static str>,
    /// Where it applies.
    pub when: &'static [Situation],
    /// The commands behind it.
    pub commands: &'static [Command],
}

const ANSWERING: &[Situation] = &[Rewarding, Demonstrating];
const ALL_BUT_DONE: &[Situation] = &[
    Reading,
    Rewarding,
    Demonstrating,
    Feedback,
    RobotDrawn,
    ArmMoving,
];

/// The table, in the order the help lists it.
pub const HINTS: &[Hint] = &[
    Hint {
        keys: "Left / Right",
        what: "slider −1 / +1",
        short: Some("←→ ±1"),
        when: &[Rewarding],
        commands: &[Command::SlideFine(-1), Command::SlideFine(1)],
    },
    Hint {
        keys: "PageDown / PageUp",
        what: "slider −10 / +10 (also Shift+Left / Shift+Right)",
        short: Some("PgDn/PgUp ±10"),
        when: &[Rewarding],
        commands: &[Command::SlideCoarse(-1), Command::SlideCoarse(1)],
    },
    Hint {
        keys: "Home / End",
        what: "slider to the lowest / highest reward",
        short: Some("Home/End"),
        when: &[Rewarding],
        commands: &[Command::SlideMin, Command::SlideMax],
    },
    Hint {
        keys: "Arrow keys",
        what: "move the arrowhead 1 mm",
        short: Some("←→↑↓ 1 mm"),
        when: &[Demonstrating],
        commands: &[
            Command::SlideFine(-1),
            Command::SlideFine(1),
            Command::RaiseFine(1),
            Command::RaiseFine(-1),
        ],
    },
    Hint {
        keys: "Shift+arrows",
        what: "move the arrowhead 10 mm",
        short: Some("Shift ×10"),
        when: &[Demonstrating],
        commands: &[
            Command::SlideCoarse(-1),
            Command::SlideCoarse(1),
            Command::RaiseCoarse(1),
            Command::RaiseCoarse(-1),
        ],
    },
    Hint {
        keys: "Enter",
        what: "confirm this answer",
        short: Some("Enter confirm"),
        when: ANSWERING,
        commands: &[Command::Confirm],
    },
    Hint {
        keys: "Backspace",
        what: "back to the previous move of this part",
        short: Some("Backspace back"),
        when: ANSWERING,
        commands: &[Command::Back],
    },
    Hint {
        keys: "Enter",
        what: "the next move",
        short: Some("Enter next"),
        when: &[Feedback],
        commands: &[Command::Confirm],
    },
    Hint {
        keys: "Backspace",
        what: "change this answer",
        short: Some("Backspace change it"),
        when: &[Feedback],
        commands: &[Command::Back],
    },
    Hint {
        keys: "Enter",
        what: "continue",
        short: Some("Enter continue"),
        when: &[Reading],
        commands: &[Command::Confirm],
    },
    Hint {
        keys: "Enter",
        what: "show the robot's whole path",
        short: Some("Enter whole path"),
        when: &[RobotDrawn],
        commands: &[Command::Confirm],
    },
    Hint {
        keys: "Space / Esc",
        what: "stop the robot at once",
        short: Some("Space/Esc stop the robot"),
        when: &[RobotDrawn, ArmMoving],
        commands: &[Command::StopRobot],
    },
    Hint {
        keys: "p",
        what: "polar / Cartesian grid",
        short: None,
        when: ALL_BUT_DONE,
        commands: &[Command::TogglePolar],
    },
    Hint {
        keys: "?",
        what: "this help",
        short: Some("? help"),
        when: ALL_BUT_DONE,
        commands: &[Command::Help],
    },
    Hint {
        keys: "q",
        what: "quit (asks first; your answers are saved)",
        short: Some("q quit"),
        when: ALL_BUT_DONE,
        commands: &[Command::Quit],
    },
    Hint {
        keys: "Enter or q",
        what: "leave",
        short: Some("Enter or q leave"),
        when: &[Done],
        commands: &[Command::Confirm, Command::Quit],
    },
    Hint {
        keys: "Ctrl+C",
        what: "quit at once (your answers are saved)",
        short: None,
        when: &Situation::ALL,
        commands: &[Command::Interrupt],
    },
    Hint {
        keys: "Ctrl+L",
        what: "redraw the whole screen",
        short: None,
        when: &Situation::ALL,
        commands: &[Command::Redraw],
    },
];

/// The hints that apply in a situation.
pub fn hints(situation: Situation) -> impl Iterator<Item = &'static Hint> {
    HINTS.iter().filter(move |h| h.when.contains(&situation))
}

/// The footer for a situation: the short forms, in order.
pub fn footer(situation: Situation) -> String {
    let parts: Vec<&str> = hints(situation).filter_map(|h| h.short).collect();
    format!(" {}", parts.join("  "))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::keymap::{Mode, bindings};

    #[test]
    fn every_hint_names_commands_the_session_keys_send() {
        let bound: Vec<Command> = bindings(Mode::Session)
            .iter()
            .chain(crate::tui::keymap::EVERY_MODE)
            .map(|b| b.1)
            .collect();
        for h in HINTS {
            for c in h.commands {
                assert!(
                    bound.contains(c),
                    "{} promises {c:?}, which no key sends",
                    h.keys
                );
            }
        }
    }

    #[test]
    fn every_footer_fits_80_columns_and_names_only_what_works_there() {
        for s in Situation::ALL {
            let f = footer(s);
            assert!(f.chars().count() <= 80, "{s:?}: {f}");
        }
        assert!(
            !footer(Reading).contains("±1"),
            "no slider keys while reading"
        );
        assert!(!footer(Done).contains("±1"));
        assert!(footer(RobotDrawn).contains("Space/Esc stop"));
        assert!(footer(ArmMoving).contains("Space/Esc stop"));
        assert!(
            !footer(ArmMoving).contains("whole path"),
            "Enter does nothing while the arm moves"
        );
        assert!(
            !footer(Rewarding).contains("1 mm"),
            "no arrowhead keys in a reward phase"
        );
        assert!(!footer(Demonstrating).contains("Home/End"));
    }

    #[test]
    fn every_situations_help_fits_an_80_by_24_terminal_with_how_to_close_it() {
        // The help box: a title line, a blank, a line per hint, a blank, the pointer line, the
        // closing line, and its two borders (ui::help).
        for s in Situation::ALL {
            let rows = 2 + hints(s).count() + 1 + 1 + 1 + 2;
            assert!(rows <= 24, "{s:?}: {rows} rows");
        }
    }
}
