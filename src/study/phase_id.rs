//! A phase's identity, as protocols, records and the analysis name it (`P3`): one type wherever
//! a phase is named, so that a phase id is never confused with another string. (The engine's
//! stages hold a phase's position in its protocol, which this names.)

use std::borrow::Borrow;
use std::fmt;
use std::ops::Deref;

/// A phase's id, such as `P3`.
#[derive(
    Debug,
    Clone,
    PartialEq,
    Eq,
    PartialOrd,
    Ord,
    Hash,
    Default,
    serde::Serialize,
    serde::Deserialize,
)]
#[serde(transparent)]
pub struct PhaseId(String);

impl PhaseId {
    /// The id as written.
    pub fn as_str(&self) -> &str {
        &self.0
    }
}

impl Deref for PhaseId {
    type Target = str;
    fn deref(&self) -> &str {
        &self.0
    }
}

impl Borrow<str> for PhaseId {
    fn borrow(&self) -> &str {
        &self.0
    }
}

impl fmt::Display for PhaseId {
    fn fmt(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl From<&str> for PhaseId {
    fn from(s: &str) -> PhaseId {
        PhaseId(s.to_string())
    }
}

impl From<String> for PhaseId {
    fn from(s: String) -> PhaseId {
        PhaseId(s)
    }
}

impl PartialEq<str> for PhaseId {
    fn eq(&self, other: &str) -> bool {
        self.0 == other
    }
}

impl PartialEq<String> for PhaseId {
    fn eq(&self, other: &String) -> bool {
        &self.0 == other
    }
}

impl PartialEq<&str> for PhaseId {
    fn eq(&self, other: &&str) -> bool {
        self.0 == *other
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_phase_id_is_written_and_read_as_its_string() {
        let id = PhaseId::from("P3");
        assert_eq!(serde_json::to_string(&id).unwrap(), "\"P3\"");
        assert_eq!(serde_json::from_str::<PhaseId>("\"P3\"").unwrap(), id);
        assert!(id == "P3" && id.as_str() == "P3" && format!("{id}") == "P3");
        let map = std::collections::BTreeMap::from([(id, 1)]);
        assert_eq!(map.get("P3"), Some(&1), "looked up by its text");
    }
}
