//! Reading a scenario or sweep file: bounded in size, and text.
//!
//! A scenario is a TOML text of some kilobytes; anything beyond [`MAX_INPUT_BYTES`] is refused
//! before it is parsed (so `validate /dev/zero` ends at once instead of reading until memory
//! runs out), and bytes that are not UTF-8 text are reported with their offset instead of
//! being echoed.

use std::io::Read;
use std::path::Path;

/// The largest scenario or sweep file read (16 MiB).
pub const MAX_INPUT_BYTES: usize = 16 * 1024 * 1024;

/// Why an input was not read.
#[derive(Debug, Clone, PartialEq)]
pub enum InputError {
    /// It could not be read (missing, a permission, an I/O error).
    Io(String),
    /// It was read but is no scenario text (too large, binary, not UTF-8).
    Refused(String),
}

impl std::fmt::Display for InputError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            InputError::Io(m) | InputError::Refused(m) => f.write_str(m),
        }
    }
}

/// Reads `path` as a text of at most [`MAX_INPUT_BYTES`]; the error names the path.
pub fn read_text(path: &Path) -> Result<String, InputError> {
    let file = std::fs::File::open(path)
        .map_err(|e| InputError::Io(format!("cannot read {}: {e}", path.display())))?;
    read_text_from(file, &path.display().to_string())
}

/// As [`read_text`], from any reader (standard input); `what` names it in errors.
pub fn read_text_from(reader: impl Read, what: &str) -> Result<String, InputError> {
    let mut bytes = Vec::new();
    reader
        .take(MAX_INPUT_BYTES as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| InputError::Io(format!("cannot read {what}: {e}")))?;
    text_of(bytes, what).map_err(InputError::Refused)
}

/// `bytes` as text: refused when larger than [`MAX_INPUT_BYTES`], when they hold a NUL byte
/// (binary data) or when they are not UTF-8, each with the byte offset.
pub fn text_of(bytes: Vec<u8>, what: &str) -> Result<String, String> {
    if let Some(at) = bytes.iter().position(|b| *b == 0) {
        return Err(format!(
            "{what}: binary data (a NUL byte at byte offset {at}); a scenario is a TOML text"
        ));
    }
    if bytes.len() > MAX_INPUT_BYTES {
        return Err(format!(
            "{what}: larger than {} MiB ({MAX_INPUT_BYTES} bytes), the most a scenario or \
             sweep file may hold",
            MAX_INPUT_BYTES >> 20
        ));
    }
    String::from_utf8(bytes).map_err(|e| {
        format!(
            "{what}: not UTF-8 text (an invalid byte at byte offset {}); a scenario is a TOML \
             text in UTF-8",
            e.utf8_error().valid_up_to()
        )
    })
}

/// Checks a text handed over in memory (Python) against [`MAX_INPUT_BYTES`].
pub fn check_size(text: &str, what: &str) -> Result<(), String> {
    if text.len() > MAX_INPUT_BYTES {
        return Err(format!(
            "{what}: {} bytes, larger than {} MiB ({MAX_INPUT_BYTES} bytes), the most a \
             scenario or sweep may hold",
            text.len(),
            MAX_INPUT_BYTES >> 20
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_binary_and_size() {
        assert_eq!(text_of(b"a = 1\n".to_vec(), "f").unwrap(), "a = 1\n");
        let e = text_of(b"a = 1\n\0\0".to_vec(), "f").unwrap_err();
        assert!(e.contains("byte offset 6"), "{e}");
        let e = text_of(b"a = \"\xff\"".to_vec(), "f").unwrap_err();
        assert!(e.contains("UTF-8") && e.contains("offset 5"), "{e}");
        let big = vec![b' '; MAX_INPUT_BYTES + 1];
        assert!(text_of(big, "f").unwrap_err().contains("16 MiB"));
        // An endless source is read only up to the limit.
        let e = read_text_from(std::io::repeat(b'#'), "stdin").unwrap_err();
        assert!(
            matches!(&e, InputError::Refused(m) if m.contains("larger than 16 MiB")),
            "{e}"
        );
        let e = read_text_from(std::io::repeat(0), "stdin").unwrap_err();
        assert!(e.to_string().contains("byte offset 0"), "{e}");
        let e = read_text(Path::new("/nonexistent/x.toml")).unwrap_err();
        assert!(matches!(e, InputError::Io(_)));
    }
}
