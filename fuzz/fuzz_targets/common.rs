//! Shared by the fuzz targets: the input cap and the one-line error check.

#![allow(dead_code)]

/// Inputs longer than this are skipped: every target's work is bounded by its input size.
pub const MAX_INPUT: usize = 4096;

/// The input as text, when it is short enough and UTF-8.
pub fn text(data: &[u8]) -> Option<&str> {
    if data.len() > MAX_INPUT {
        return None;
    }
    std::str::from_utf8(data).ok()
}

/// The CLI contract: every failure is one line.
pub fn assert_one_line(message: &str) {
    assert!(!message.is_empty(), "empty error message");
    assert!(
        !message.contains('\n'),
        "error message spans lines: {message:?}"
    );
}
