//! The hash chain of the folder's append-only logs (the allocation log and the audit log): each
//! line carries `prev`, the SHA-256 of the line before it, so that an edited, removed or moved
//! line is found by the number of the first line whose link no longer holds. A log begun before
//! the chain is read as it is and continued with it; its first linked line says how many lines
//! came before and their SHA-256 (`chain_begun`). What it promises is in `docs/records.md`.

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

/// What the first linked line of a log begun without the chain says of the lines before it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChainBegun {
    /// The lines before this one, none of them linked.
    pub earlier_lines: usize,
    /// The SHA-256 of all the bytes before this line, hex.
    pub earlier_sha256: String,
}

/// The SHA-256 of `bytes`, hex.
pub fn sha256_hex(bytes: &[u8]) -> String {
    format!("{:x}", Sha256::digest(bytes))
}

/// Why a line's link does not hold.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ChainError {
    /// Its link is not the SHA-256 of the line before.
    #[error(
        "its link to the line before does not hold: a line before it was edited, removed or moved, or this one was"
    )]
    Broken,
    /// It has no link, after lines that had.
    #[error("it has no link to the line before (a line rewardlab did not write)")]
    Unlinked,
    /// The first linked line of an older log does not say what came before it, or says it
    /// wrong.
    #[error("the chain begins here without saying so over the {0} lines before it (chain_begun)")]
    BegunUnsaid(usize),
    /// A line says the chain begins, after it began.
    #[error("it says the chain begins here, but it began before")]
    BegunTwice,
}

/// A log that failed its check: the first line that is wrong, and how.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("line {line}: {problem}")]
pub struct LogError<P: std::error::Error> {
    /// The line, from 1.
    pub line: usize,
    /// What is wrong with it.
    pub problem: P,
}

/// The links of a log read line by line from its start: each line is checked against the one
/// before, and what the next line appended must carry is known at the end.
#[derive(Debug, Clone)]
pub struct Chain {
    /// The link the next line must carry: the SHA-256 of the last line (of nothing, at first).
    next: String,
    /// Every byte so far, for a chain begun on an old log.
    all: Sha256,
    lines: usize,
    linked: bool,
}

impl Default for Chain {
    fn default() -> Chain {
        Chain {
            next: sha256_hex(b""),
            all: Sha256::new(),
            lines: 0,
            linked: false,
        }
    }
}

impl Chain {
    /// Takes in the next line (its bytes without the newline that ends it), given the link and
    /// the `chain_begun` it carries, refusing a link that does not hold, a line without one once
    /// the chain has begun, and a chain begun without saying so over the lines before it.
    pub fn take(
        &mut self,
        bytes: &[u8],
        prev: Option<&str>,
        begun: Option<&ChainBegun>,
    ) -> Result<(), ChainError> {
        match prev {
            Some(link) if link != self.next => return Err(ChainError::Broken),
            // The first link of a log begun before the chain must say what came before it.
            Some(_) if !self.linked && self.lines > 0 && begun != Some(&self.begun()) => {
                return Err(ChainError::BegunUnsaid(self.lines));
            }
            Some(_) if !self.linked && self.lines > 0 => {}
            Some(_) if begun.is_some() => return Err(ChainError::BegunTwice),
            Some(_) => {}
            None if self.linked => return Err(ChainError::Unlinked),
            None => {}
        }
        if prev.is_some() {
            self.linked = true;
        }
        self.next = sha256_hex(bytes);
        self.all.update(bytes);
        self.all.update(b"\n");
        self.lines += 1;
        Ok(())
    }

    /// Takes in a line cut short (a write stopped by a full disk or a kill), which carries no
    /// link: the line after it links to its bytes as they are.
    pub fn take_cut(&mut self, bytes: &[u8]) {
        self.next = sha256_hex(bytes);
        self.all.update(bytes);
        self.all.update(b"\n");
        self.lines += 1;
    }

    /// The link the next line must carry.
    pub fn link(&self) -> &str {
        &self.next
    }

    /// What the next line must say of the lines before it, when it is the log's first linked
    /// line after lines without links.
    pub fn begins_here(&self) -> Option<ChainBegun> {
        (!self.linked && self.lines > 0).then(|| self.begun())
    }

    fn begun(&self) -> ChainBegun {
        ChainBegun {
            earlier_lines: self.lines,
            earlier_sha256: format!("{:x}", self.all.clone().finalize()),
        }
    }
}

/// The lines of a log's text, each without the newline that ends it (a carriage return before
/// it is kept: it is one of the line's bytes, and JSON reads it as space); a last line without
/// its newline is one of them.
pub fn lines(text: &str) -> impl Iterator<Item = &str> {
    text.strip_suffix('\n')
        .unwrap_or(text)
        .split('\n')
        .filter(|_| !text.is_empty())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_link_is_the_sha256_of_the_line_before() {
        // The SHA-256 of "abc" is the FIPS 180-2 example value.
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
        let mut chain = Chain::default();
        // The first line of a new log links to nothing: the SHA-256 of no bytes.
        assert_eq!(
            chain.link(),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"
        );
        chain.take(b"abc", Some(&sha256_hex(b"")), None).unwrap();
        assert_eq!(chain.link(), sha256_hex(b"abc"));
        assert!(chain.take(b"x", Some(&sha256_hex(b"ab")), None).is_err());
        assert!(chain.take(b"x", None, None).is_err());
    }

    #[test]
    fn an_old_log_is_continued_by_a_line_that_says_so() {
        let mut chain = Chain::default();
        chain.take(b"one", None, None).unwrap();
        chain.take(b"two\r", None, None).unwrap();
        let begun = chain.begins_here().unwrap();
        assert_eq!(begun.earlier_lines, 2);
        assert_eq!(begun.earlier_sha256, sha256_hex(b"one\ntwo\r\n"));
        let link = chain.link().to_string();
        assert_eq!(link, sha256_hex(b"two\r"));
        assert!(chain.clone().take(b"three", Some(&link), None).is_err());
        let fewer = ChainBegun {
            earlier_lines: 1,
            ..begun.clone()
        };
        assert!(
            chain
                .clone()
                .take(b"three", Some(&link), Some(&fewer))
                .is_err()
        );
        chain.take(b"three", Some(&link), Some(&begun)).unwrap();
        assert_eq!(chain.begins_here(), None);
        let link = chain.link().to_string();
        assert!(
            chain
                .clone()
                .take(b"four", Some(&link), Some(&begun))
                .is_err()
        );
        chain.take(b"four", Some(&link), None).unwrap();
    }
}
