//! The words of a screen as plain values: runs of text each in a role the theme styles, and
//! the one way numbers are written. What the screens show (`view`, `document`) is made of them
//! and the drawing (`ui`) styles them; they depend on nothing.

/// `-42`, or `-42.5` off the integers: short, so the value is always readable.
pub fn format_value(v: f64) -> String {
    if (v - v.round()).abs() < 1e-9 {
        format!("{}", v.round() as i64)
    } else {
        format!("{v:.1}")
    }
}

/// A value as the slider's scale shows it: the nearest of its steps of `step`, ties away from
/// zero, after float noise is set aside (an ideal of −31.25 computed as −31.25 ± 4e−15 is
/// −31.25 before it is rounded). One value is then always shown, and judged, the same.
pub fn on_the_scale(v: f64, step: f64) -> f64 {
    if step.is_nan() || step <= 0.0 || !v.is_finite() {
        return v;
    }
    let steps = ((v / step) * 1e6).round() / 1e6;
    steps.round() * step
}

/// What a piece of text is; the theme decides how that looks (colour only helps: every role
/// also reads in monochrome).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// Ordinary words.
    Plain,
    /// A heading or what to do now.
    Strong,
    /// The participant's answer and the robot's move (red in the paper).
    You,
    /// The ideal answer (blue in the paper).
    Ideal,
    /// The target's mark.
    Target,
    /// Secondary words.
    Dim,
}

/// A run of text in one role.
#[derive(Debug, Clone, PartialEq)]
pub struct Piece {
    /// What it is.
    pub role: Role,
    /// The words.
    pub text: String,
}

/// One line of the panel beside the workspace.
pub type Row = Vec<Piece>;
