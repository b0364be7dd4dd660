//! The `eval` input as a stream of datasets, read a line at a time so that memory stays flat in
//! the number of datasets: JSON Lines (one object per line), pretty-printed objects (an object
//! spans lines until its braces close), or both mixed. A line that starts with `{` in its first
//! column always begins a new dataset, so a broken line cannot swallow the ones after it (nested
//! lines of a pretty-printed object are indented by every JSON printer). A line that is not
//! UTF-8, or a dataset over [`MAX_DATASET_BYTES`], is an error of its own line; the rest go on.
//! A line that runs on for [`MAX_DATASET_BYTES`] more without ending (`eval - < /dev/zero`) ends
//! the input with an error: every read is bounded, the end of such a line may never come.

use std::io::{self, BufRead};

/// Largest dataset read, bytes: about 100,000 pairs.
pub const MAX_DATASET_BYTES: usize = 16 << 20;

/// One dataset's text and the line it starts on, or why it could not be read.
#[derive(Debug, Clone, PartialEq)]
pub struct Chunk {
    /// 1-based line of the input where it starts.
    pub line: usize,
    /// Its text, or what was wrong with its bytes.
    pub text: Result<String, ChunkError>,
}

/// What is wrong with a dataset's bytes.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ChunkError {
    /// Longer than a dataset may be.
    #[error("a dataset longer than {MAX_DATASET_BYTES} bytes; split it")]
    TooLong,
    /// Not UTF-8: the first bad byte, from 1.
    #[error("not UTF-8 text (byte {0} of the dataset); save the file as UTF-8")]
    NotUtf8(usize),
}

/// Brace depth outside strings, across lines.
#[derive(Debug, Default, Clone, Copy)]
struct Depth {
    depth: i64,
    in_string: bool,
    escaped: bool,
}

impl Depth {
    /// Feeds bytes (a multi-byte UTF-8 character never contains a quote, a backslash or a
    /// bracket byte, so bytes are enough even for text that is not UTF-8).
    fn feed(&mut self, bytes: &[u8]) {
        for &b in bytes {
            if self.in_string {
                match (self.escaped, b) {
                    (true, _) => self.escaped = false,
                    (false, b'\\') => self.escaped = true,
                    (false, b'"') => self.in_string = false,
                    _ => {}
                }
                continue;
            }
            match b {
                b'"' => self.in_string = true,
                b'{' | b'[' => self.depth += 1,
                b'}' | b']' => self.depth -= 1,
                _ => {}
            }
        }
    }
}

/// The datasets of a reader, in order.
pub struct Datasets<R> {
    reader: R,
    line: usize,
    /// A line read but not yet used: it began the next dataset.
    pending: Option<Vec<u8>>,
    /// A line that ran on without ending: the input stops with an error about it, then ends.
    runaway: Runaway,
}

/// Whether the input stopped at a line that did not end.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Runaway {
    /// No such line yet.
    No,
    /// This line did not end: say so next.
    At(usize),
    /// Said: nothing more is read.
    Said,
}

/// Skips to just past the end of the line, reading at most `limit` bytes: whether the line (or
/// the input) ended within them.
fn skip_line(reader: &mut impl BufRead, limit: usize) -> io::Result<bool> {
    let mut left = limit;
    loop {
        let buf = reader.fill_buf()?;
        if buf.is_empty() {
            return Ok(true);
        }
        let n = buf.len().min(left);
        if let Some(i) = buf[..n].iter().position(|&b| b == b'\n') {
            reader.consume(i + 1);
            return Ok(true);
        }
        reader.consume(n);
        left -= n;
        if left == 0 {
            return Ok(false);
        }
    }
}

impl<R: BufRead> Datasets<R> {
    /// Splits `reader`.
    pub fn new(reader: R) -> Self {
        Datasets {
            reader,
            line: 0,
            pending: None,
            runaway: Runaway::No,
        }
    }

    /// The next line, at most [`MAX_DATASET_BYTES`] long (`Err` with the line's number when it
    /// is longer: the rest of it is skipped).
    fn read_line(&mut self) -> io::Result<Option<Result<Vec<u8>, usize>>> {
        let mut line = Vec::new();
        let limit = MAX_DATASET_BYTES as u64 + 1;
        let n = io::Read::take(&mut self.reader, limit).read_until(b'\n', &mut line)?;
        if n == 0 {
            return Ok(None);
        }
        self.line += 1;
        if line.len() as u64 == limit && line.last() != Some(&b'\n') {
            if !skip_line(&mut self.reader, MAX_DATASET_BYTES)? {
                self.runaway = Runaway::At(self.line);
            }
            return Ok(Some(Err(self.line)));
        }
        if self.line == 1 && line.starts_with(b"\xEF\xBB\xBF") {
            line.drain(..3); // a UTF-8 byte-order mark, as some editors write
        }
        Ok(Some(Ok(line)))
    }
}

fn too_long(line: usize) -> Chunk {
    Chunk {
        line,
        text: Err(ChunkError::TooLong),
    }
}

fn decode(line: usize, mut bytes: Vec<u8>) -> Chunk {
    // A syntax error at the end then points at the dataset's last line, not the one after it.
    while bytes.last().is_some_and(u8::is_ascii_whitespace) {
        bytes.pop();
    }
    let text =
        String::from_utf8(bytes).map_err(|e| ChunkError::NotUtf8(e.utf8_error().valid_up_to() + 1));
    Chunk { line, text }
}

impl<R: BufRead> Iterator for Datasets<R> {
    type Item = io::Result<Chunk>;

    fn next(&mut self) -> Option<io::Result<Chunk>> {
        match self.runaway {
            Runaway::No => {}
            Runaway::At(line) => {
                self.runaway = Runaway::Said;
                return Some(Err(io::Error::new(
                    io::ErrorKind::InvalidData,
                    format!(
                        "line {line} runs on past {} bytes without ending, so nothing after it is read; give datasets one per line (or pretty-printed), each under {MAX_DATASET_BYTES} bytes",
                        2 * MAX_DATASET_BYTES
                    ),
                )));
            }
            Runaway::Said => return None,
        }
        let mut text: Vec<u8> = Vec::new();
        let mut start = 0;
        let mut depth = Depth::default();
        loop {
            let line = match self.pending.take() {
                Some(line) => line,
                None => match self.read_line() {
                    Err(e) => return Some(Err(e)),
                    Ok(None) if text.is_empty() => return None,
                    Ok(None) => return Some(Ok(decode(start, text))),
                    Ok(Some(Err(n))) if text.is_empty() => return Some(Ok(too_long(n))),
                    Ok(Some(Err(_))) => return Some(Ok(too_long(start))),
                    Ok(Some(Ok(line))) => line,
                },
            };
            if text.is_empty() {
                if line.iter().all(u8::is_ascii_whitespace) {
                    continue;
                }
                start = self.line;
            } else if line.first() == Some(&b'{') {
                // A new dataset begins: the one so far never closed.
                self.pending = Some(line);
                return Some(Ok(decode(start, text)));
            }
            depth.feed(&line);
            text.extend_from_slice(&line);
            if text.len() > MAX_DATASET_BYTES {
                return Some(Ok(too_long(start)));
            }
            if depth.depth <= 0 && !depth.in_string {
                return Some(Ok(decode(start, text)));
            }
        }
    }
}

#[cfg(test)]
mod tests;
