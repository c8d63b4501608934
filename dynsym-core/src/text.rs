//! Text helpers shared by the emitters of code and of LaTeX (a leaf: it takes nothing from the
//! rest of the crate).

/// Text on one line: every control character (newlines included) becomes a space.
pub(crate) fn one_line(text: &str) -> String {
    text.chars()
        .map(|c| {
            if c.is_control() || matches!(c, '\u{2028}' | '\u{2029}') {
                ' '
            } else {
                c
            }
        })
        .collect()
}
