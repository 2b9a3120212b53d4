//! JSON an instructor writes (scenes, task manifests), parsed so that every error names the
//! field it is about, not only a line and column.

use std::fmt;

/// A JSON document that does not fit its type: where (the field's path, e.g.
/// `camera.position[1]`) and what.
#[derive(Debug)]
pub struct JsonError {
    pub field: String,
    pub source: serde_json::Error,
}

impl fmt::Display for JsonError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.field.as_str() {
            "" | "." => write!(f, "{}", self.source),
            field => write!(f, "field `{field}`: {}", self.source),
        }
    }
}

impl std::error::Error for JsonError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&self.source)
    }
}

/// `text` as a `T`, or the first field that does not fit.
pub fn parse<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, JsonError> {
    let mut deserializer = serde_json::Deserializer::from_str(text);
    let value = serde_path_to_error::deserialize(&mut deserializer)
        .map_err(|e| JsonError { field: e.path().to_string(), source: e.into_inner() })?;
    deserializer.end().map_err(|source| JsonError { field: String::new(), source })?;
    Ok(value)
}

#[cfg(test)]
mod tests {
    #[derive(Debug, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Outer {
        #[allow(dead_code)]
        inner: Inner,
    }
    #[derive(Debug, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    struct Inner {
        #[allow(dead_code)]
        values: Vec<f64>,
    }

    #[test]
    fn errors_name_the_field() {
        let e = super::parse::<Outer>(r#"{"inner": {"values": [1, "two"]}}"#).unwrap_err().to_string();
        assert!(e.starts_with("field `inner.values[1]`: invalid type: string"), "{e}");
        let e = super::parse::<Outer>(r#"{"inner": {"values": [], "extra": 1}}"#).unwrap_err().to_string();
        assert!(e.starts_with("field `inner.extra`: unknown field `extra`"), "{e}");
        let e = super::parse::<Outer>(r#"{"inner": {"values": []}} trailing"#).unwrap_err().to_string();
        assert!(e.contains("trailing characters"), "{e}");
    }
}
