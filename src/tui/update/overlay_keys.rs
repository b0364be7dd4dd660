//! What a command does while something covers the session's screen: a failed save (nothing
//! but ending), the robot's fault (the experimenter's choice), and the questions and the help.

use super::{AppEffect, Model, Overlay, Screen};
use crate::study::{Input, Session};
use crate::tui::command::Command;
use crate::tui::words::Word;

/// A command while an overlay (or the robot's fault) is open: its effects, or `None` when none
/// is open.
pub(super) fn overlay_command(
    m: &mut Model,
    command: Command,
    now_ms: u64,
) -> Option<Vec<AppEffect>> {
    // Nothing is answered after a failed save: only ending the program works.
    if m.save_failure().is_some() {
        return Some(vec![]);
    }
    if let Some(why) = m.session().and_then(Session::fault) {
        return Some(match command {
            // The engine's fault stands until the switch it asks for is recorded.
            Command::UseSimulation => vec![AppEffect::UseSimulation(why.to_string())],
            Command::StopSession => vec![AppEffect::Quit],
            _ => vec![],
        });
    }
    let effects = match m.overlay.as_ref()? {
        Overlay::SaveFailed(_) => vec![],
        Overlay::Help => {
            if matches!(command, Command::No | Command::Help) {
                m.overlay = None;
            }
            vec![]
        }
        Overlay::TakeOver(id) => {
            let id = id.clone();
            match command {
                Command::Yes => {
                    m.overlay = None;
                    vec![AppEffect::TakeOver(id)]
                }
                Command::No => {
                    m.overlay = None;
                    m.screen = Screen::IdEntry {
                        text: String::new(),
                        error: Some(m.words.fill(
                            Word::RefusedTakeOverDeclined,
                            &[("id", &crate::text::printable(&id))],
                        )),
                    };
                    vec![]
                }
                _ => vec![],
            }
        }
        Overlay::DeclineQuestion => match command {
            Command::Yes => {
                m.overlay = None;
                m.input(Input::Decline, now_ms)
            }
            Command::No => {
                m.overlay = None;
                vec![]
            }
            _ => vec![],
        },
        Overlay::QuitQuestion => match command {
            Command::Yes => vec![AppEffect::Quit],
            Command::No => {
                m.overlay = None;
                vec![]
            }
            _ => vec![],
        },
    };
    Some(effects)
}
