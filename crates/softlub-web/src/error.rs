//! Errors of the API as HTTP responses: `{"error": {"field", "message"}}`.

use crate::limits::Limit;
use axum::http::StatusCode;
use axum::response::{IntoResponse, Response};
use serde_json::json;

/// An error answer: status, the request key it concerns (if any), a message
/// in words and, for a limit, the limit's name.
#[derive(Debug, Clone, PartialEq)]
pub struct ApiError {
    /// HTTP status (422 for invalid input, 413 for an oversized body, 503 when
    /// busy or over the time limit, ...).
    pub status: StatusCode,
    /// The request key the error is about (`xi`, `t_end`, ...), if one.
    pub field: Option<String>,
    /// What is wrong, naming the value and the allowed range.
    pub message: String,
    /// The server limit that was exceeded (`max_t_end`, ...), if one.
    pub limit: Option<&'static str>,
}

impl ApiError {
    /// 422: invalid input about `field`.
    pub fn invalid(field: Option<String>, message: impl Into<String>) -> Self {
        Self {
            status: StatusCode::UNPROCESSABLE_ENTITY,
            field,
            message: message.into(),
            limit: None,
        }
    }

    /// 422: request key `field` is over limit `l`.
    pub fn over_limit(field: &str, l: Limit, message: String) -> Self {
        Self {
            status: StatusCode::UNPROCESSABLE_ENTITY,
            field: Some(field.to_string()),
            message,
            limit: Some(l.name),
        }
    }

    /// A server-side limit (busy, time, body size) with its own status.
    pub fn limit(status: StatusCode, l: Limit, message: String) -> Self {
        Self {
            status,
            field: None,
            message,
            limit: Some(l.name),
        }
    }

    /// 500: something that should not happen (a caught panic).
    pub fn internal(message: impl Into<String>) -> Self {
        Self {
            status: StatusCode::INTERNAL_SERVER_ERROR,
            field: None,
            message: message.into(),
            limit: None,
        }
    }

    /// The JSON body.
    pub fn body(&self) -> serde_json::Value {
        let mut e = json!({ "field": self.field, "message": self.message });
        if let Some(l) = self.limit {
            e["limit"] = json!(l);
        }
        json!({ "error": e })
    }
}

impl From<softlub::Error> for ApiError {
    /// Bad input from the library: 422 naming the field (as the CLI prints it).
    fn from(e: softlub::Error) -> Self {
        let field = match &e {
            softlub::Error::InvalidParameter { field, .. } => Some(field.to_string()),
            softlub::Error::Missing { field, .. } => Some(field.to_string()),
            softlub::Error::UnknownChoice { field, .. } => Some(field.to_string()),
            _ => None,
        };
        ApiError::invalid(field, e.to_string())
    }
}

impl IntoResponse for ApiError {
    fn into_response(self) -> Response {
        (self.status, axum::Json(self.body())).into_response()
    }
}

/// Parse a JSON request body into `T`, naming the offending key on error.
///
/// # Errors
/// 400 for a body that is not JSON; 422 for a wrong type or unknown key, with
/// `field` the key's path (`xi`, `axes[0].n`).
pub fn parse_json<T: serde::de::DeserializeOwned>(value: serde_json::Value) -> Result<T, ApiError> {
    serde_path_to_error::deserialize::<_, T>(value).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner().to_string();
        // The path names the key (for an unknown key too); at the top level
        // of a missing key it is "." and the message names it.
        let field = match (path.as_str(), inner.strip_prefix("unknown field `")) {
            (".", Some(rest)) => rest.split('`').next().map(str::to_string),
            (".", None) => None,
            _ => Some(path),
        };
        let message = match &field {
            Some(f) if !inner.starts_with("unknown field") => format!("{f}: {inner}"),
            _ => inner,
        };
        ApiError::invalid(field, message)
    })
}

/// The body as a JSON object.
///
/// # Errors
/// 400 when it is not JSON, 422 when it is JSON but not an object.
pub fn parse_object(bytes: &[u8]) -> Result<serde_json::Map<String, serde_json::Value>, ApiError> {
    let v: serde_json::Value = serde_json::from_slice(bytes).map_err(|e| ApiError {
        status: StatusCode::BAD_REQUEST,
        field: None,
        message: format!("the request body is not valid JSON: {e}"),
        limit: None,
    })?;
    match v {
        serde_json::Value::Object(m) => Ok(m),
        other => Err(ApiError::invalid(
            None,
            format!(
                "the request body must be a JSON object of run-config keys, not {}",
                match other {
                    serde_json::Value::Array(_) => "an array",
                    serde_json::Value::String(_) => "a string",
                    serde_json::Value::Number(_) => "a number",
                    serde_json::Value::Bool(_) => "a boolean",
                    _ => "null",
                }
            ),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct T {
        xi: Option<f64>,
        inner: Option<Inner>,
    }
    #[derive(Debug, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    #[allow(dead_code)]
    struct Inner {
        n: Option<u64>,
    }

    #[test]
    fn wrong_types_and_unknown_keys_name_the_key() {
        let e = parse_json::<T>(json!({"xi": "big"})).unwrap_err();
        assert_eq!(e.status, StatusCode::UNPROCESSABLE_ENTITY);
        assert_eq!(e.field.as_deref(), Some("xi"));
        assert!(
            e.message.starts_with("xi: invalid type: string"),
            "{}",
            e.message
        );
        let e = parse_json::<T>(json!({"zeta": 1})).unwrap_err();
        assert_eq!(e.field.as_deref(), Some("zeta"));
        assert!(
            e.message.starts_with("unknown field `zeta`"),
            "{}",
            e.message
        );
        let e = parse_json::<T>(json!({"inner": {"m": 1}})).unwrap_err();
        assert_eq!(e.field.as_deref(), Some("inner.m"));
        let e = parse_json::<T>(json!({"inner": {"n": -1}})).unwrap_err();
        assert_eq!(e.field.as_deref(), Some("inner.n"));
    }

    #[test]
    fn non_json_is_400_and_non_objects_are_422() {
        assert_eq!(
            parse_object(b"{xi: 1").unwrap_err().status,
            StatusCode::BAD_REQUEST
        );
        let e = parse_object(b"[1]").unwrap_err();
        assert_eq!(e.status, StatusCode::UNPROCESSABLE_ENTITY);
        assert!(e.message.contains("not an array"));
    }

    #[test]
    fn library_errors_keep_the_cli_message() {
        let e: ApiError = softlub::Params::new(0.0, -1.0, 0.1, 0.1)
            .unwrap_err()
            .into();
        assert_eq!(e.field.as_deref(), Some("xi"));
        assert_eq!(e.message, "invalid xi = -1: allowed range is (0, inf)");
        assert_eq!(
            e.body(),
            json!({"error": {"field": "xi", "message": "invalid xi = -1: allowed range is (0, inf)"}})
        );
    }
}
