//! Where a field is in a dataset's text: the line of the value at a path such as
//! `pairs[2].state`, so that a check that fails after parsing still names the line of a
//! pretty-printed input. A small scanner over JSON that serde_json has already accepted.

/// One step of a path: an object's key or an array's index.
#[derive(Debug, Clone, PartialEq)]
enum Step {
    Key(String),
    Index(usize),
}

/// `pairs[2].state` → `[Key(pairs), Index(2), Key(state)]`.
fn steps(path: &str) -> Vec<Step> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let (key, rest) = part.split_once('[').unwrap_or((part, ""));
        if !key.is_empty() {
            out.push(Step::Key(key.to_string()));
        }
        for index in rest.split('[') {
            if let Ok(i) = index.trim_end_matches(']').parse() {
                out.push(Step::Index(i));
            }
        }
    }
    out
}

struct Scanner<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl Scanner<'_> {
    fn skip_space(&mut self) {
        while self.bytes.get(self.at).is_some_and(u8::is_ascii_whitespace) {
            self.at += 1;
        }
    }

    fn peek(&self) -> Option<u8> {
        self.bytes.get(self.at).copied()
    }

    /// A string's contents (escapes kept as written: keys of this format have none).
    fn string(&mut self) -> String {
        self.at += 1;
        let begin = self.at;
        while let Some(b) = self.peek() {
            self.at += 1;
            match b {
                b'\\' => self.at += 1,
                b'"' => break,
                _ => {}
            }
        }
        String::from_utf8_lossy(&self.bytes[begin..self.at.saturating_sub(1)]).into_owned()
    }

    /// Skips a value, or finds `target` inside it; returns the byte where the target's value
    /// starts.
    fn value(&mut self, target: &[Step]) -> Option<usize> {
        self.skip_space();
        if target.is_empty() {
            return Some(self.at);
        }
        match self.peek()? {
            b'{' => {
                self.at += 1;
                loop {
                    self.skip_space();
                    match self.peek()? {
                        b'}' => {
                            self.at += 1;
                            return None;
                        }
                        b',' => self.at += 1,
                        b'"' => {
                            let key = self.string();
                            self.skip_space();
                            self.at += 1; // the colon
                            let here = matches!(&target[0], Step::Key(k) if *k == key);
                            let found = self.value(if here {
                                &target[1..]
                            } else {
                                &[Step::Index(usize::MAX)]
                            });
                            if here {
                                return found;
                            }
                        }
                        _ => return None,
                    }
                }
            }
            b'[' => {
                self.at += 1;
                let mut index = 0;
                loop {
                    self.skip_space();
                    match self.peek()? {
                        b']' => {
                            self.at += 1;
                            return None;
                        }
                        b',' => {
                            self.at += 1;
                            index += 1;
                        }
                        _ => {
                            let here = target[0] == Step::Index(index);
                            let found = self.value(if here {
                                &target[1..]
                            } else {
                                &[Step::Index(usize::MAX)]
                            });
                            if here {
                                return found;
                            }
                        }
                    }
                }
            }
            b'"' => {
                self.string();
                None
            }
            _ => {
                // A number or a literal.
                while self
                    .peek()
                    .is_some_and(|b| !matches!(b, b',' | b'}' | b']') && !b.is_ascii_whitespace())
                {
                    self.at += 1;
                }
                None
            }
        }
    }
}

/// The 1-based line, within `text`, of the value at `path`; `None` when it is not there.
pub fn line_of(text: &str, path: &str) -> Option<usize> {
    let mut s = Scanner {
        bytes: text.as_bytes(),
        at: 0,
    };
    let at = s.value(&steps(path))?;
    Some(
        1 + text.as_bytes()[..at]
            .iter()
            .filter(|&&b| b == b'\n')
            .count(),
    )
}

#[cfg(test)]
mod tests {
    use super::line_of;

    #[test]
    fn fields_of_a_pretty_printed_dataset_are_found_on_their_lines() {
        let text = "{\n  \"skill\": \"S1\",\n  \"pairs\": [\n    {\"state\": [1, 2], \"action\": [3, 4]},\n    {\n      \"state\": [90, 0],\n      \"action\": [0, 0]\n    }\n  ],\n  \"starts\": [[0, 0]]\n}";
        assert_eq!(line_of(text, "skill"), Some(2));
        assert_eq!(line_of(text, "pairs"), Some(3));
        assert_eq!(line_of(text, "pairs[0].action"), Some(4));
        assert_eq!(line_of(text, "pairs[1].state"), Some(6));
        assert_eq!(line_of(text, "pairs[1].action"), Some(7));
        assert_eq!(line_of(text, "starts[0]"), Some(10));
        assert_eq!(line_of(text, "pairs[5]"), None);
        assert_eq!(line_of(text, "nothing"), None);
    }
}
