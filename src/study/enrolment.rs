//! Participant IDs an experimenter issues (`rewardlab enroll`): a running number and a code
//! drawn from the operating system's randomness, so that on a shared study account nobody can
//! continue another participant's session by guessing its ID; and the list `run --enrolled`
//! accepts (docs/ssh.md).

use std::collections::BTreeMap;

use rand::Rng;

use super::store::{MAX_ID_LEN, validate_id};

/// The code's alphabet: Crockford's base 32 (no I, L, O or U, which read as 1, 0 or V).
const ALPHABET: &[u8; 32] = b"0123456789ABCDEFGHJKMNPQRSTVWXYZ";
/// Characters of the code: 40 bits, about 10¹² codes.
pub const CODE_LEN: usize = 8;
/// Most IDs one list may hold.
pub const MAX_IDS: usize = 100_000;

/// The IDs of a study.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Enrolment {
    /// Each ID as issued, by its upper-case spelling (IDs compare without case).
    ids: BTreeMap<String, String>,
}

/// `count` new IDs `<prefix><n>-<code>` (`P07-K3M9-XT4Q`), numbered from 1, codes from `rng`.
pub fn issue(
    prefix: &str,
    count: usize,
    rng: &mut impl Rng,
) -> Result<Vec<String>, EnrolmentError> {
    if !(1..=MAX_IDS).contains(&count) {
        return Err(EnrolmentError::Count);
    }
    let digits = count.to_string().len().max(2);
    let ids: Vec<String> = (1..=count)
        .map(|n| {
            let code: String = (0..CODE_LEN)
                .map(|_| char::from(ALPHABET[rng.random_range(0..ALPHABET.len())]))
                .collect();
            format!("{prefix}{n:0digits$}-{}-{}", &code[..4], &code[4..])
        })
        .collect();
    let longest = ids.last().map_or(0, String::len);
    if longest > MAX_ID_LEN || validate_id(&ids[0]).is_err() {
        return Err(EnrolmentError::Prefix(longest));
    }
    Ok(ids)
}

/// The first line of a list `enroll` writes, up to its count.
const HEADER: &str = "# rewardlab participant IDs: ";
/// The last line of a list `enroll` writes, up to its count: a list cut short has none.
const CLOSING: &str = "# end of the list: ";

/// The text of a list of `ids`: a header with the count, an ID a line, and a closing line with
/// the count again, so that a list cut short (a full disk, a copy interrupted) is refused when it
/// is read. The header names no path: the list is often installed elsewhere (docs/ssh.md, step 4).
pub fn list_text(ids: &[String]) -> String {
    let mut text = format!(
        "{HEADER}{} issued; give each participant one, and run the study with\n# rewardlab run --enrolled <the path of this list, or of its installed copy>\n",
        ids.len()
    );
    for id in ids {
        text += id;
        text.push('\n');
    }
    text + &format!("{CLOSING}{} IDs\n", ids.len())
}

/// The count a line starting with `prefix` gives, if it is such a line.
fn counted(line: &str, prefix: &str) -> Option<usize> {
    let rest = line.trim().strip_prefix(prefix)?;
    rest.split(' ').next()?.parse().ok()
}

/// Why a list of participant IDs cannot be used.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum EnrolmentError {
    /// A line is not an ID.
    #[error("line {line}: {} is not a participant ID (letters, digits, '-' and '_', at most {MAX_ID_LEN})", crate::text::quoted(.id))]
    NotAnId {
        /// The line, from 1.
        line: usize,
        /// What it holds.
        id: String,
    },
    /// More IDs than a list may hold.
    #[error("line {0}: more than {MAX_IDS} IDs")]
    TooMany(usize),
    /// A list `enroll` wrote holds another count than it says.
    #[error(
        "it was written by `rewardlab enroll` for {issued} IDs but holds {found}: it was edited or damaged; use the list as it was written"
    )]
    Edited {
        /// The count its header says.
        issued: usize,
        /// The IDs it holds.
        found: usize,
    },
    /// A list `enroll` wrote ends before its closing line.
    #[error(
        "it was written by `rewardlab enroll` for {issued} IDs but ends after {found} without its closing line (`{CLOSING}{issued} IDs`): it was cut short (a full disk, or a copy interrupted); make a new list"
    )]
    CutShort {
        /// The count its header says.
        issued: usize,
        /// The IDs before the end.
        found: usize,
    },
    /// No ID at all.
    #[error("it holds no IDs")]
    Empty,
    /// IDs to issue: too few or too many.
    #[error("the count must be 1 to {MAX_IDS}")]
    Count,
    /// A prefix that makes no valid ID, or IDs too long.
    #[error(
        "the prefix must be letters, digits, '-' or '_', not starting with '-', and short enough for IDs of at most {MAX_ID_LEN} characters (these would be {0})"
    )]
    Prefix(usize),
}

/// A list `enroll` wrote must hold the count of IDs its header and closing line say.
fn check_whole(text: &str, found: usize) -> Result<(), EnrolmentError> {
    let Some(issued) = text.lines().next().and_then(|l| counted(l, HEADER)) else {
        return Ok(());
    };
    let last = text
        .lines()
        .rev()
        .find(|l| !l.trim().is_empty())
        .unwrap_or("");
    // The closing line whole, to its last letter: a line cut inside it is no closing line.
    let closing = counted(last, CLOSING).filter(|n| last.trim() == format!("{CLOSING}{n} IDs"));
    match closing {
        Some(closing) if closing == issued && issued == found => Ok(()),
        Some(_) => Err(EnrolmentError::Edited { issued, found }),
        None => Err(EnrolmentError::CutShort { issued, found }),
    }
}

impl Enrolment {
    /// The list in a file's text: one ID a line; blank lines and lines starting with `#` are
    /// skipped. A list `enroll` wrote must be whole (its header's count, its closing line). The
    /// error names the line.
    pub fn parse(text: &str) -> Result<Enrolment, EnrolmentError> {
        let mut ids = BTreeMap::new();
        let mut found = 0;
        for (i, line) in text.lines().enumerate() {
            let id = line.trim();
            if id.is_empty() || id.starts_with('#') {
                continue;
            }
            validate_id(id).map_err(|_| EnrolmentError::NotAnId {
                line: i + 1,
                id: id.to_string(),
            })?;
            if ids.len() == MAX_IDS {
                return Err(EnrolmentError::TooMany(i + 1));
            }
            ids.entry(id.to_ascii_uppercase())
                .or_insert_with(|| id.to_string());
            found += 1;
        }
        check_whole(text, found)?;
        if ids.is_empty() {
            return Err(EnrolmentError::Empty);
        }
        Ok(Enrolment { ids })
    }

    /// Whether `id` is on the list (without regard to case, as IDs are).
    pub fn contains(&self, id: &str) -> bool {
        self.issued(id).is_some()
    }

    /// The spelling `id` was issued with, if it is on the list in any case: a session is
    /// stored under the ID as issued, however the participant typed it.
    pub fn issued(&self, id: &str) -> Option<&str> {
        self.ids.get(&id.to_ascii_uppercase()).map(String::as_str)
    }

    /// How many IDs the list holds.
    pub fn len(&self) -> usize {
        self.ids.len()
    }

    /// Whether the list is empty (never, once parsed).
    pub fn is_empty(&self) -> bool {
        self.ids.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;
    use std::collections::BTreeSet;

    #[test]
    fn issued_ids_are_numbered_coded_distinct_and_valid() {
        let ids = issue("P", 120, &mut ChaCha8Rng::seed_from_u64(1)).unwrap();
        assert_eq!(ids.len(), 120);
        assert!(
            ids[0].starts_with("P001-") && ids[119].starts_with("P120-"),
            "{ids:?}"
        );
        let codes: BTreeSet<&str> = ids.iter().map(|id| &id[5..]).collect();
        assert_eq!(codes.len(), 120, "codes repeat");
        for id in &ids {
            assert!(validate_id(id).is_ok(), "{id}");
            let code = id[5..].replace('-', "");
            assert_eq!(code.len(), CODE_LEN);
            assert!(code.bytes().all(|b| ALPHABET.contains(&b)), "{id}");
        }
    }

    #[test]
    fn a_bad_prefix_or_count_is_refused() {
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        assert!(issue("-P", 3, &mut rng).is_err());
        assert!(issue("a b", 3, &mut rng).is_err());
        assert!(issue(&"X".repeat(30), 3, &mut rng).is_err());
        assert!(issue("P", 0, &mut rng).is_err());
    }

    #[test]
    fn the_list_accepts_its_ids_in_any_case_and_nothing_else() {
        let e = Enrolment::parse("# study 3\n\nP01-ABCD-EFGH\n  P02-JKMN-PQRS  \n").unwrap();
        assert_eq!(e.len(), 2);
        assert!(e.contains("p01-abcd-efgh") && e.contains("P02-JKMN-PQRS"));
        assert!(!e.contains("P01") && !e.contains("P03-ABCD-EFGH"));
        assert_eq!(e.issued("p01-abcd-EFGH"), Some("P01-ABCD-EFGH"));
        assert_eq!(e.issued("P03-ABCD-EFGH"), None);
        let bad = Enrolment::parse("P01-ABCD-EFGH\nnot an id\n").unwrap_err();
        assert!(
            matches!(bad, EnrolmentError::NotAnId { line: 2, .. }),
            "{bad}"
        );
        assert!(bad.to_string().starts_with("line 2:"), "{bad}");
        assert!(Enrolment::parse("# nothing\n").is_err());
    }

    #[test]
    fn a_list_enroll_wrote_is_read_only_whole() {
        let ids = issue("P", 12, &mut ChaCha8Rng::seed_from_u64(2)).unwrap();
        let text = list_text(&ids);
        let e = Enrolment::parse(&text).unwrap();
        assert_eq!(e.len(), 12);
        assert!(ids.iter().all(|id| e.contains(id)));
        // Cut short anywhere after the header, even on a line's end or inside the last ID.
        let body = text.find("P01").unwrap();
        for cut in [
            body,
            body + 2,
            text.find("P12").unwrap() + 3,
            text.len() - 4,
        ] {
            let err = Enrolment::parse(&text[..cut]).unwrap_err();
            assert!(
                matches!(
                    err,
                    EnrolmentError::CutShort { issued: 12, .. } | EnrolmentError::Empty
                ),
                "{cut}: {err}"
            );
        }
        // An ID removed or added: the counts disagree.
        let fewer = text.replacen(&format!("{}\n", ids[3]), "", 1);
        let err = Enrolment::parse(&fewer).unwrap_err();
        assert_eq!(
            err,
            EnrolmentError::Edited {
                issued: 12,
                found: 11
            }
        );
        assert!(err.to_string().contains("holds 11"), "{err}");
    }
}
