//! The JSON body extractor and response of the API. Its rejections are [`ApiError`]s, so a bad
//! body gets the same problem+json answer as any other error:
//! not declared as JSON → 415, over the size limit → 413, not JSON at all (invalid UTF-8
//! included) → 400, JSON that does not fit the schema (missing field, wrong type, number out of
//! range) → 422 with the path of the value. An integer may be written with a zero fraction
//! (`864.0`), as JSON Schema's `integer` allows.

use axum::body::Bytes;
use axum::extract::{FromRequest, Request};
use axum::http::{HeaderMap, StatusCode, header};
use axum::response::{IntoResponse, Response};
use serde::Serialize;
use serde::de::{DeserializeOwned, IgnoredAny};
use serde_json::{Number, Value};

use super::ApiError;

/// A JSON request body (extractor) or response body.
#[derive(Debug, Clone, Copy, Default)]
pub struct Json<T>(pub T);

impl<S, T> FromRequest<S> for Json<T>
where
    T: DeserializeOwned,
    S: Send + Sync,
{
    type Rejection = ApiError;

    async fn from_request(req: Request, state: &S) -> Result<Self, Self::Rejection> {
        check_content_type(req.headers())?;
        let bytes = Bytes::from_request(req, state).await.map_err(|rejection| {
            if rejection.status() == StatusCode::PAYLOAD_TOO_LARGE {
                // The limit itself is only known to the layer; its own 413 carries it, and a
                // streamed body that crosses it lands here.
                ApiError::PayloadTooLarge { limit_bytes: None }
            } else {
                ApiError::MalformedJson {
                    detail: format!("cannot read the request body: {}", rejection.body_text()),
                }
            }
        })?;
        parse(&bytes).map(Json)
    }
}

impl<T: Serialize> IntoResponse for Json<T> {
    fn into_response(self) -> Response {
        axum::Json(self.0).into_response()
    }
}

/// Accepts `application/json` and any `application/*+json`, with parameters (`charset`).
pub(crate) fn check_content_type(headers: &HeaderMap) -> Result<(), ApiError> {
    let Some(value) = headers.get(header::CONTENT_TYPE) else {
        return Err(ApiError::UnsupportedMediaType {
            detail: "the request has no Content-Type; send the body as application/json".to_owned(),
        });
    };
    let essence = value
        .to_str()
        .unwrap_or_default()
        .split(';')
        .next()
        .unwrap_or_default()
        .trim()
        .to_ascii_lowercase();
    let is_json = essence == "application/json"
        || (essence.starts_with("application/") && essence.ends_with("+json"));
    if is_json {
        Ok(())
    } else {
        Err(ApiError::UnsupportedMediaType {
            detail: format!(
                "Content-Type {:?} is not supported; send the body as application/json",
                value.to_str().unwrap_or("(not text)")
            ),
        })
    }
}

/// Parses a JSON body: bytes that are not UTF-8 or a syntax error are a 400; a body that is not
/// an object, or a value that does not fit `T`, a 422 naming the value.
pub fn parse<T: DeserializeOwned>(bytes: &[u8]) -> Result<T, ApiError> {
    // JSON text is UTF-8 (RFC 8259 §8.1). The syntax pass below skips over strings without
    // decoding them, so a bad byte inside one would otherwise surface as a 422 on its field.
    if let Err(err) = std::str::from_utf8(bytes) {
        return Err(ApiError::MalformedJson {
            detail: format!(
                "the request body is not valid UTF-8: invalid byte at offset {}",
                err.valid_up_to()
            ),
        });
    }
    // Skipping over the document checks the syntax only: numbers are not converted, so 1e999
    // passes here and is reported below, with its path, as a value out of range.
    serde_json::from_slice::<IgnoredAny>(bytes).map_err(|err| ApiError::MalformedJson {
        detail: format!("the request body is not valid JSON: {err}"),
    })?;
    // Every body of this API is an object; serde would also take an array as a struct's fields
    // in order, which only confuses.
    if bytes.iter().find(|byte| !byte.is_ascii_whitespace()) != Some(&b'{') {
        return Err(ApiError::Validation {
            field: String::new(),
            detail: "the request body must be a JSON object".to_owned(),
        });
    }
    let mut deserializer = serde_json::Deserializer::from_slice(bytes);
    match serde_path_to_error::deserialize(&mut deserializer) {
        Ok(value) => Ok(value),
        Err(err) if err.inner().to_string().starts_with(FLOAT_FOR_INTEGER) => {
            // An integer written as `864.0`. Only such a body is read a second time, as a tree
            // whose integral numbers are integers; a number out of range keeps its first error.
            let Ok(mut tree) = serde_json::from_slice::<Value>(bytes) else {
                return Err(validation(err));
            };
            if !integral_numbers_as_integers(&mut tree) {
                return Err(validation(err));
            }
            serde_path_to_error::deserialize(tree).map_err(validation)
        }
        Err(err) => Err(validation(err)),
    }
}

/// How serde refuses a number with a fraction where it expects an integer.
const FLOAT_FOR_INTEGER: &str = "invalid type: floating point";

/// Turns every number of `value` that has a zero fraction and fits an `i64` or a `u64` into
/// that integer (`864.0` → `864`); a field of type `f64` reads either the same. True when a
/// number changed.
pub(crate) fn integral_numbers_as_integers(value: &mut Value) -> bool {
    // 2^63 and 2^64, exactly representable as f64.
    const I64_END: f64 = 9_223_372_036_854_775_808.0;
    const U64_END: f64 = 18_446_744_073_709_551_616.0;
    match value {
        Value::Number(number) => {
            if let Some(float) = number.as_f64().filter(|_| number.is_f64())
                && float.fract() == 0.0
            {
                if (-I64_END..I64_END).contains(&float) {
                    *number = Number::from(float as i64);
                    return true;
                } else if (0.0..U64_END).contains(&float) {
                    *number = Number::from(float as u64);
                    return true;
                }
            }
            false
        }
        // Every member is visited: no short-circuit.
        Value::Array(items) => items.iter_mut().fold(false, |changed, item| {
            integral_numbers_as_integers(item) | changed
        }),
        Value::Object(members) => members.values_mut().fold(false, |changed, item| {
            integral_numbers_as_integers(item) | changed
        }),
        Value::Null | Value::Bool(_) | Value::String(_) => false,
    }
}

/// A value that does not fit the body's type, as a 422 naming its path.
fn validation(err: serde_path_to_error::Error<serde_json::Error>) -> ApiError {
    let path = err.path().to_string();
    let path = if path == "." { String::new() } else { path };
    let message = err.inner().to_string();
    // The path of a missing field ends at the object that lacks it; an unknown field's path
    // already includes it.
    let field = match missing_field(&message) {
        Some(name) if path.is_empty() => name.to_owned(),
        Some(name) => format!("{path}.{name}"),
        None => path,
    };
    let detail = if field.is_empty() {
        message
    } else {
        format!("{field}: {message}")
    };
    ApiError::Validation { field, detail }
}

/// The name of the missing field in serde's "missing field `name`" message.
fn missing_field(message: &str) -> Option<&str> {
    message.strip_prefix("missing field `")?.split('`').next()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cell::CellSpec;

    #[test]
    fn overflowing_number_is_a_validation_error_with_its_path() {
        let body = br#"{"name": "c", "robot": {"kind": "independent_axes", "axes": []},
            "thermal": {"a": [], "b": [], "gamma": [1e999], "ambient_temperature_c": 25,
            "max_temperature_c": []}}"#;
        let err = parse::<CellSpec>(body).unwrap_err();
        match err {
            ApiError::Validation { field, .. } => assert_eq!(field, "thermal.gamma[0]"),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn missing_field_is_named() {
        let err = parse::<CellSpec>(br#"{"name": "c"}"#).unwrap_err();
        match err {
            ApiError::Validation { field, .. } => assert_eq!(field, "robot"),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn invalid_utf8_inside_a_string_is_malformed_json() {
        let body = b"{\"name\": \"c\xff\"}";
        assert!(matches!(
            parse::<CellSpec>(body),
            Err(ApiError::MalformedJson { .. })
        ));
    }

    #[test]
    fn integral_floats_read_as_integers_and_fractions_are_refused() {
        #[derive(Debug, serde::Deserialize)]
        struct Counts {
            cycle: u64,
            offset: i64,
            scale: f64,
        }
        let counts: Counts = parse(br#"{"cycle": 864.0, "offset": -3e0, "scale": 2.0}"#).unwrap();
        assert_eq!((counts.cycle, counts.offset, counts.scale), (864, -3, 2.0));
        match parse::<Counts>(br#"{"cycle": 864.5, "offset": 0, "scale": 1}"#).unwrap_err() {
            ApiError::Validation { field, .. } => assert_eq!(field, "cycle"),
            other => panic!("{other:?}"),
        }
        match parse::<Counts>(br#"{"cycle": 1e30, "offset": 0, "scale": 1}"#).unwrap_err() {
            ApiError::Validation { field, .. } => assert_eq!(field, "cycle"),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn syntax_error_is_malformed_json() {
        assert!(matches!(
            parse::<CellSpec>(br#"{"name": "c",,}"#),
            Err(ApiError::MalformedJson { .. })
        ));
    }
}
