//! What a key, a mouse click or the clock asks the application to do.

/// One user-level command, whatever produced it: a key, a click, the clock.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Command {
    /// Move the slider by fine steps (negative: toward the minimum).
    SlideFine(i32),
    /// Move the slider by coarse steps.
    SlideCoarse(i32),
    /// Move the arrowhead up (positive) or down by fine steps (action phases).
    RaiseFine(i32),
    /// Move the arrowhead up or down by coarse steps (action phases).
    RaiseCoarse(i32),
    /// Slider to the bottom of the scale.
    SlideMin,
    /// Slider to the top of the scale.
    SlideMax,
    /// A click or drag at a terminal cell (column, row).
    Pointer(u16, u16),
    /// Enter: confirm, or go on.
    Confirm,
    /// A script's `Next`: go on as Enter does where the screen asks for no choice; nothing
    /// where it does (`tui::script`).
    Next,
    /// Backspace: previous pair of the phase (or, typing an ID, delete a character).
    Back,
    /// Ask to quit.
    Quit,
    /// Quit now (Ctrl-C): every confirmed reward is already saved.
    Interrupt,
    /// Show or hide the key help.
    Help,
    /// Switch the workspace grid between Cartesian and polar.
    TogglePolar,
    /// Yes, in a question.
    Yes,
    /// No, in a question (or Esc to close an overlay).
    No,
    /// A character typed into a text field.
    Type(char),
    /// Stop the robot at once (Space or Esc while it moves).
    StopRobot,
    /// After a robot fault: go on with the simulated robot.
    UseSimulation,
    /// After a robot fault: end the session here (everything is saved).
    StopSession,
    /// The terminal changed size, or Ctrl+L: redraw.
    Redraw,
    /// Text was pasted (bracketed paste): it is never an answer.
    Pasted,
    /// A printable key that means nothing where it was typed: nothing happens, but an Enter
    /// right after it is taken for a paste the terminal did not mark (`update` says so).
    Stray,
    /// Time passed: advance an animation.
    Tick,
    /// Scroll a document by lines (negative: up).
    Scroll(i32),
    /// Scroll a document by pages.
    ScrollPage(i32),
    /// Agree to the consent form.
    Agree,
    /// Decline the consent form.
    Decline,
    /// The option before (negative) or after (positive) in a question.
    Move(i32),
    /// Choose the option at this position (a digit key; 0 = the first).
    Pick(usize),
    /// Choose or unchoose the option under the cursor (several options).
    Toggle,
}
