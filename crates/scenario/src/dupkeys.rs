//! Duplicate keys in JSON objects. serde keeps the last copy of a repeated key in a map (and
//! `serde_json::Value` does the same), so a scenario could carry two `astronaut.joints.wrist`
//! entries and silently use the second; every scenario text is checked here first.

use std::collections::HashSet;
use std::fmt;

use serde::de::{DeserializeSeed, Deserializer, Error as _, MapAccess, SeqAccess, Visitor};

/// The first repeated key, as (path of the object, key): `("astronaut.joints", "wrist")`.
/// Text that is not JSON gives `Ok(None)`: the real parse reports it with its own message.
pub fn first_duplicate_key(text: &str) -> Option<(String, String)> {
    let mut de = serde_json::Deserializer::from_str(text);
    let mut found = None;
    let _ = Check {
        path: String::new(),
        found: &mut found,
    }
    .deserialize(&mut de);
    found
}

struct Check<'a> {
    path: String,
    found: &'a mut Option<(String, String)>,
}

fn join(path: &str, seg: &str) -> String {
    if path.is_empty() {
        seg.to_string()
    } else {
        format!("{path}.{seg}")
    }
}

impl<'de> DeserializeSeed<'de> for Check<'_> {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> Visitor<'de> for Check<'_> {
    type Value = ();
    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("any JSON value")
    }
    fn visit_bool<E>(self, _: bool) -> Result<(), E> {
        Ok(())
    }
    fn visit_i64<E>(self, _: i64) -> Result<(), E> {
        Ok(())
    }
    fn visit_u64<E>(self, _: u64) -> Result<(), E> {
        Ok(())
    }
    fn visit_f64<E>(self, _: f64) -> Result<(), E> {
        Ok(())
    }
    fn visit_str<E>(self, _: &str) -> Result<(), E> {
        Ok(())
    }
    fn visit_unit<E>(self) -> Result<(), E> {
        Ok(())
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<(), A::Error> {
        let mut i = 0usize;
        loop {
            let seed = Check {
                path: join(&self.path, &i.to_string()),
                found: &mut *self.found,
            };
            if seq.next_element_seed(seed)?.is_none() {
                return Ok(());
            }
            if self.found.is_some() {
                return Err(A::Error::custom("duplicate key"));
            }
            i += 1;
        }
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<(), A::Error> {
        let mut seen = HashSet::new();
        while let Some(key) = map.next_key::<String>()? {
            if !seen.insert(key.clone()) {
                *self.found = Some((self.path.clone(), key));
                return Err(A::Error::custom("duplicate key"));
            }
            map.next_value_seed(Check {
                path: join(&self.path, &key),
                found: &mut *self.found,
            })?;
            if self.found.is_some() {
                return Err(A::Error::custom("duplicate key"));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn duplicate_keys_are_found_with_their_path() {
        assert_eq!(
            first_duplicate_key(r#"{"a": 1, "b": {"c": [1, {"d": 2}]}}"#),
            None
        );
        assert_eq!(
            first_duplicate_key(r#"{"a": {"joints": {"wrist": 1, "elbow": 2, "wrist": 3}}}"#),
            Some(("a.joints".into(), "wrist".into()))
        );
        assert_eq!(
            first_duplicate_key(r#"{"x": [{"k": 1}, {"k": 1, "k": 2}], "x": 0}"#),
            Some(("x.1".into(), "k".into()))
        );
        assert_eq!(
            first_duplicate_key(r#"{"k": 1, "k": 2}"#),
            Some((String::new(), "k".into()))
        );
        assert_eq!(first_duplicate_key("not json"), None);
    }
}
