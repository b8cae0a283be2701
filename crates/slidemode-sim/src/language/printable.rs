//! Text from users' files and arguments, made safe to show: a message that quotes a file name
//! or a value must not move the cursor, recolour or clear the terminal (an ANSI escape in a
//! file name), nor start a line that looks like another message.

/// `text` with every control character but the line break and the tab escaped as `\u{1b}`
/// (`\n` inside a quoted value is written `\n`, see [`printable_line`]).
pub fn printable(text: &str) -> String {
    escape(text, |c| c == '\n' || c == '\t')
}

/// As [`printable`], with line breaks escaped too: for text that must stay on one line (a
/// value, a file name, a comment line of a recorded scenario).
pub fn printable_line(text: &str) -> String {
    escape(text, |c| c == '\t')
}

fn escape(text: &str, keep: impl Fn(char) -> bool) -> String {
    if !text.chars().any(|c| c.is_control() && !keep(c)) {
        return text.to_string();
    }
    let mut out = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        match c {
            c if !c.is_control() || keep(c) => out.push(c),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            c => out.push_str(&format!("\\u{{{:x}}}", c as u32)),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn control_characters_are_escaped() {
        assert_eq!(printable("plain text\n\tnext"), "plain text\n\tnext");
        assert_eq!(printable("a\x1b[2Jb"), "a\\u{1b}[2Jb");
        assert_eq!(printable("cr\rbell\x07"), "cr\\rbell\\u{7}");
        assert_eq!(printable_line("1.0\nseed = 99"), "1.0\\nseed = 99");
        assert_eq!(printable("\u{9b}31m"), "\\u{9b}31m");
    }
}
