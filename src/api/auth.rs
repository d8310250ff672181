//! Who may do what: bearer tokens with a role, checked before every route runs.
//!
//! Every route of [`super::endpoints`] carries an [`Access`] class; [`authorize`] runs before
//! its handler and, in this order:
//! 1. refuses an unsafe method (POST, PUT, DELETE) from another origin (403): the `Origin`
//!    header, when present, must name this host (or an origin of the CORS allow list), and a
//!    `Sec-Fetch-Site` other than `same-origin` or `none` is refused; a request authenticated by
//!    the dashboard's cookie must carry one of the two as positive proof;
//! 2. finds the caller: the token of `Authorization: Bearer …`, else of the dashboard's
//!    `cycletune_token` cookie; an unknown, revoked or expired token is a 401. Without a token
//!    the caller is anonymous, which is allowed only when the service listens on a loopback
//!    address in the `auto` mode and the `Host` header names a loopback host (a DNS-rebinding
//!    page names its own host): anonymous may do what an engineer may. Otherwise, a 401;
//! 3. checks the caller's role against the route's class, and a gateway's cell against the
//!    cell of the path (directly, or through the session of the path): 403 otherwise;
//! 4. takes one write from the caller's token bucket (unsafe methods only): 429 with
//!    `Retry-After` when it is empty;
//! 5. runs the handler with the [`Caller`] in the request's extensions, and records a
//!    successful engineer or admin write in the audit trail.
//!
//! A refused request changes nothing in the database. Secrets never reach the log: the request
//! line is logged without headers, and no error names a presented token.

use std::num::NonZeroU32;

use axum::extract::{FromRequestParts, Query, RawPathParams, Request, State};
use axum::http::{HeaderMap, HeaderValue, Method, StatusCode, header};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};
use governor::clock::{Clock, DefaultClock};
use governor::{DefaultKeyedRateLimiter, Quota, RateLimiter};

use super::{ApiError, AppState};
use crate::store::Store;
use crate::store::audit::{self, NewAuditEvent};
use crate::store::sessions;
use crate::store::tokens::{self, Presented, Role, TokenRecord};

/// Name of the cookie in which the dashboard's login keeps the token.
pub const TOKEN_COOKIE: &str = "cycletune_token";

/// Name the audit trail and the measurements give requests without a token.
pub const ANONYMOUS: &str = "anonymous";

/// Default writes per second and token (POST, PUT, DELETE) before a 429.
pub const DEFAULT_WRITE_RATE_PER_S: u32 = 20;

/// Default burst of writes a token may make at once.
pub const DEFAULT_WRITE_BURST: u32 = 40;

/// Who may call a route.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Access {
    /// Anyone, without a token: liveness, the contract, the dashboard's pages, the login.
    Public,
    /// Any authenticated caller, gateways included (who am I).
    Anyone,
    /// Reading (and computing without storing): viewers, engineers, admins, and a gateway for
    /// what belongs to its cell.
    Read,
    /// The PLC gateway's measurements (`cycles`): the gateway of the session's cell,
    /// engineers and admins.
    Drive,
    /// Changing cells, tasks and sessions: engineers and admins.
    Engineer,
    /// Tokens and the audit trail: admins.
    Admin,
}

impl Access {
    /// Whether a caller with `role` may call a route of this class (a gateway's cell is
    /// checked apart).
    pub fn admits(self, role: Role) -> bool {
        match self {
            Self::Public | Self::Anyone | Self::Read => true,
            Self::Drive => role != Role::Viewer,
            Self::Engineer => matches!(role, Role::Admin | Role::Engineer),
            Self::Admin => role == Role::Admin,
        }
    }
}

/// When a token is needed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum AuthMode {
    /// A token is needed unless the service listens on a loopback address.
    #[default]
    Auto,
    /// A token is needed for everything but the public routes, wherever the service listens.
    Required,
}

/// Access settings of a server.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AuthSettings {
    /// When a token is needed.
    pub mode: AuthMode,
    /// Origins (`https://scada.plant.example`) whose pages may call the API (CORS); empty:
    /// none but the service's own.
    pub cors_origins: Vec<String>,
    /// Writes per second and token; 0 for no limit.
    pub write_rate_per_s: u32,
    /// Writes a token may make at once.
    pub write_burst: u32,
}

impl Default for AuthSettings {
    fn default() -> Self {
        Self {
            mode: AuthMode::Auto,
            cors_origins: Vec::new(),
            write_rate_per_s: DEFAULT_WRITE_RATE_PER_S,
            write_burst: DEFAULT_WRITE_BURST,
        }
    }
}

/// Marks a successful answer to a POST that stored nothing (an identification that is not
/// applied), so that it leaves no audit event.
#[derive(Debug, Clone, Copy)]
pub(crate) struct NothingStored;

/// The caller of a request, as the handlers see it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Caller {
    /// Name of the token, or [`ANONYMOUS`].
    pub name: String,
    /// Key of the token; `None` for an anonymous loopback caller.
    pub token_id: Option<i64>,
    /// What the caller may do (an anonymous loopback caller acts as an engineer).
    pub role: Role,
    /// The cell of a gateway token.
    pub cell_id: Option<i64>,
    /// Whether the token came from the dashboard's cookie rather than a header.
    pub by_cookie: bool,
}

impl Caller {
    fn anonymous() -> Self {
        Self {
            name: ANONYMOUS.to_owned(),
            token_id: None,
            role: Role::Engineer,
            cell_id: None,
            by_cookie: false,
        }
    }

    fn of(token: TokenRecord, by_cookie: bool) -> Self {
        Self {
            name: token.name,
            token_id: Some(token.token_id),
            role: token.role,
            cell_id: token.cell_id,
            by_cookie,
        }
    }
}

/// What the access checks of a running server need.
#[derive(Debug)]
pub(crate) struct Guard {
    settings: AuthSettings,
    /// Whether callers without a token are anonymous engineers (auto mode on loopback).
    anonymous_loopback: bool,
    limiter: Option<DefaultKeyedRateLimiter<i64>>,
}

impl Guard {
    /// The checks for `settings`, on a server that listens on a loopback address or not.
    pub(crate) fn new(settings: &AuthSettings, loopback: bool) -> Self {
        let limiter = NonZeroU32::new(settings.write_rate_per_s).map(|rate| {
            let burst = NonZeroU32::new(settings.write_burst.max(1)).unwrap_or(rate);
            RateLimiter::keyed(Quota::per_second(rate).allow_burst(burst))
        });
        Self {
            settings: settings.clone(),
            anonymous_loopback: loopback && settings.mode == AuthMode::Auto,
            limiter,
        }
    }

    /// Whether callers without a token are let in.
    pub(crate) fn anonymous_loopback(&self) -> bool {
        self.anonymous_loopback
    }
}

/// Refuses to serve on a non-loopback address (or in the required mode) when the database has
/// no valid token: nobody could use the service, and an operator must first create one on the
/// host (`cycletune token create --role admin --name NAME`).
pub async fn check_tokens_exist(
    store: &Store,
    settings: &AuthSettings,
    loopback: bool,
) -> Result<(), String> {
    if loopback && settings.mode == AuthMode::Auto {
        return Ok(());
    }
    let mut conn = store.read().await.map_err(|err| err.to_string())?;
    let valid = tokens::count_valid(&mut conn)
        .await
        .map_err(|err| err.to_string())?;
    if valid == 0 {
        return Err(
            "every request needs a token here and the database has no valid token: create \
             one with `cycletune token create --role admin --name NAME` first"
                .to_owned(),
        );
    }
    Ok(())
}

/// Whether `host` (a `Host` header: name or address, optional port) names this machine's
/// loopback interface.
pub fn is_loopback_host(host: &str) -> bool {
    let name = if let Some(rest) = host.strip_prefix('[') {
        match rest.split_once(']') {
            Some((address, port)) if port.is_empty() || is_port(port) => address,
            _ => return false,
        }
    } else {
        match host.rsplit_once(':') {
            Some((name, port)) if is_port(port) => name,
            Some(_) => return false,
            None => host,
        }
    };
    name.eq_ignore_ascii_case("localhost")
        || name
            .parse::<std::net::IpAddr>()
            .is_ok_and(|address| address.is_loopback())
}

fn is_port(text: &str) -> bool {
    text.strip_prefix(':')
        .unwrap_or(text)
        .parse::<u16>()
        .is_ok()
}

/// The `Host` of a request: its header, or the authority of an absolute URI (HTTP/2).
fn request_host(request: &Request) -> Option<&str> {
    request
        .headers()
        .get(header::HOST)
        .and_then(|value| value.to_str().ok())
        .or_else(|| {
            request
                .uri()
                .authority()
                .map(|authority| authority.as_str())
        })
}

/// Why an unsafe request is refused as cross-site, if it is.
fn cross_site(
    headers: &HeaderMap,
    host: Option<&str>,
    allowed: &[String],
    need_proof: bool,
) -> Option<String> {
    let origin = headers
        .get(header::ORIGIN)
        .map(|value| value.to_str().unwrap_or("(not text)"));
    if let Some(origin) = origin {
        let authority = origin
            .split_once("://")
            .map(|(_, authority)| authority)
            .filter(|authority| !authority.is_empty());
        let same = authority.is_some() && authority == host;
        if same || allowed.iter().any(|allowed| allowed == origin) {
            return None;
        }
        return Some(format!(
            "a request from the origin {origin:?} may not change anything here; only pages of \
             this service (or of a configured CORS origin) may"
        ));
    }
    let site = headers
        .get("sec-fetch-site")
        .and_then(|value| value.to_str().ok());
    match site {
        Some("same-origin" | "none") => None,
        Some(site) => Some(format!(
            "a {site} request from a browser may not change anything here"
        )),
        None if need_proof => Some(
            "a write authenticated by the dashboard's cookie needs an Origin header of this \
             service"
                .to_owned(),
        ),
        None => None,
    }
}

/// The token a request presents: the bearer token of `Authorization`, else the dashboard's
/// cookie. `Err` for an `Authorization` header that is not a bearer token.
fn presented(headers: &HeaderMap) -> Result<Option<(String, bool)>, ApiError> {
    if let Some(value) = headers.get(header::AUTHORIZATION) {
        let text = value.to_str().unwrap_or_default();
        let (scheme, token) = text.split_once(' ').unwrap_or((text, ""));
        if !scheme.eq_ignore_ascii_case("bearer") || token.trim().is_empty() {
            return Err(ApiError::Unauthenticated {
                detail: "the Authorization header must be `Bearer <token>`".to_owned(),
            });
        }
        return Ok(Some((token.trim().to_owned(), false)));
    }
    let cookie = headers
        .get_all(header::COOKIE)
        .iter()
        .filter_map(|value| value.to_str().ok())
        .flat_map(|value| value.split(';'))
        .find_map(|pair| {
            let (name, value) = pair.trim().split_once('=')?;
            (name == TOKEN_COOKIE && !value.is_empty()).then(|| value.to_owned())
        });
    Ok(cookie.map(|token| (token, true)))
}

/// The caller whose token is `secret`, or the 401 that answers it.
pub(crate) async fn caller_of(
    store: &Store,
    secret: &str,
    by_cookie: bool,
) -> Result<Caller, ApiError> {
    let mut conn = store.read().await?;
    match tokens::authenticate(&mut conn, secret).await? {
        Presented::Valid(token) => Ok(Caller::of(token, by_cookie)),
        Presented::Revoked(token) => Err(ApiError::Unauthenticated {
            detail: format!("the token {:?} was revoked", token.name),
        }),
        Presented::Expired(token) => Err(ApiError::Unauthenticated {
            detail: format!("the token {:?} has expired", token.name),
        }),
        Presented::Unknown => Err(ApiError::Unauthenticated {
            detail: "the token is not known here".to_owned(),
        }),
    }
}

/// Whether a gateway of `cell_id` may reach the route of `params` at `uri`.
async fn gateway_reaches(
    state: &AppState,
    params: &RawPathParams,
    uri: &axum::http::Uri,
    cell_id: i64,
) -> Result<bool, ApiError> {
    for (name, value) in params {
        match name {
            "cell_id" => return Ok(value.parse::<i64>() == Ok(cell_id)),
            "session_id" => {
                let session_id = super::parse_id("session", value)?;
                let mut conn = state.store.read().await?;
                return match sessions::cell_of(&mut conn, session_id).await? {
                    Some(cell) => Ok(cell == cell_id),
                    None => Err(ApiError::not_found("session", session_id)),
                };
            }
            _ => {}
        }
    }
    // The listing of sessions is the gateway's only when it is filtered to its cell
    // (`?cell=N`); no other route without a cell or session in its path is. The query is
    // decoded as the handler decodes it, and every `cell` in it must be the gateway's, so
    // that neither a repeated nor a percent-encoded name lists another cell.
    if uri.path() != "/v1/sessions" {
        return Ok(false);
    }
    let Ok(Query(pairs)) = Query::<Vec<(String, String)>>::try_from_uri(uri) else {
        return Ok(false);
    };
    let mut cells = pairs.iter().filter(|(name, _)| name == "cell").peekable();
    Ok(cells.peek().is_some() && cells.all(|(_, value)| value.parse::<i64>() == Ok(cell_id)))
}

/// Runs the checks of the module documentation before the handler of a route of class
/// `access`.
pub(crate) async fn authorize(
    State(state): State<AppState>,
    access: Access,
    request: Request,
    next: Next,
) -> Response {
    match check(&state, access, request).await {
        Ok((request, caller)) => {
            let audited = caller.is_some()
                && is_unsafe(request.method())
                && matches!(access, Access::Engineer | Access::Admin);
            let event = audited.then(|| {
                (
                    request.method().to_string(),
                    request.uri().path().to_owned(),
                    request
                        .headers()
                        .get("x-request-id")
                        .and_then(|value| value.to_str().ok())
                        .map(str::to_owned),
                )
            });
            let response = next.run(request).await;
            if let (Some((method, path, request_id)), Some(caller)) = (event, caller)
                && response.status().is_success()
                && response.extensions().get::<NothingStored>().is_none()
            {
                record(
                    &state.store,
                    &caller,
                    &method,
                    &path,
                    response.status(),
                    request_id,
                )
                .await;
            }
            response
        }
        Err(error) => error.into_response(),
    }
}

fn is_unsafe(method: &Method) -> bool {
    !matches!(*method, Method::GET | Method::HEAD | Method::OPTIONS)
}

/// The checks, in order; the request with its caller in the extensions, or the refusal.
async fn check(
    state: &AppState,
    access: Access,
    request: Request,
) -> Result<(Request, Option<Caller>), ApiError> {
    let guard = state.guard();
    let host = request_host(&request).map(str::to_owned);
    let token = presented(request.headers())?;
    if is_unsafe(request.method()) {
        let by_cookie = matches!(token, Some((_, true)));
        if let Some(detail) = cross_site(
            request.headers(),
            host.as_deref(),
            &guard.settings.cors_origins,
            by_cookie,
        ) {
            return Err(ApiError::Forbidden { detail });
        }
    }
    if access == Access::Public {
        return Ok((request, None));
    }
    let caller = match token {
        Some((secret, by_cookie)) => caller_of(&state.store, &secret, by_cookie).await?,
        None if guard.anonymous_loopback && host.as_deref().is_some_and(is_loopback_host) => {
            Caller::anonymous()
        }
        None => {
            return Err(ApiError::Unauthenticated {
                detail: "this route needs a token: send `Authorization: Bearer <token>`".to_owned(),
            });
        }
    };
    if !access.admits(caller.role) {
        return Err(ApiError::Forbidden {
            detail: format!(
                "a {} token may not {} {}",
                caller.role,
                request.method(),
                request.uri().path()
            ),
        });
    }
    if caller.role == Role::Gateway && access != Access::Anyone {
        let cell_id = caller.cell_id.unwrap_or_default();
        let (mut parts, body) = request.into_parts();
        let params = RawPathParams::from_request_parts(&mut parts, state)
            .await
            .map_err(|_| ApiError::internal("path parameters of a matched route"))?;
        if !gateway_reaches(state, &params, &parts.uri, cell_id).await? {
            return Err(ApiError::Forbidden {
                detail: format!(
                    "the gateway token {:?} drives cell {cell_id} only",
                    caller.name
                ),
            });
        }
        let request = Request::from_parts(parts, body);
        return admit(guard, request, caller);
    }
    admit(guard, request, caller)
}

/// Takes a write from the caller's bucket and hands the caller to the handler.
fn admit(
    guard: &Guard,
    mut request: Request,
    caller: Caller,
) -> Result<(Request, Option<Caller>), ApiError> {
    if let (Some(limiter), Some(token_id)) = (&guard.limiter, caller.token_id)
        && is_unsafe(request.method())
        && let Err(not_until) = limiter.check_key(&token_id)
    {
        let wait = not_until.wait_time_from(DefaultClock::default().now());
        let retry_after_s = wait.as_secs() + u64::from(wait.subsec_nanos() > 0);
        return Err(ApiError::RateLimited {
            detail: format!(
                "the token {:?} made more than {} writes per second; retry in {retry_after_s} s",
                caller.name, guard.settings.write_rate_per_s
            ),
            retry_after_s: retry_after_s.max(1),
        });
    }
    request.extensions_mut().insert(caller.clone());
    Ok((request, Some(caller)))
}

/// Records a successful write; a failure is logged, the write itself stands.
async fn record(
    store: &Store,
    caller: &Caller,
    method: &str,
    path: &str,
    status: StatusCode,
    request_id: Option<String>,
) {
    let event = NewAuditEvent {
        actor: &caller.name,
        token_id: caller.token_id,
        role: caller.role.as_str(),
        method,
        path,
        status: status.as_u16(),
        request_id: request_id.as_deref(),
    };
    let outcome = async {
        let mut conn = store.write().await?;
        audit::insert(&mut conn, &event).await?;
        conn.commit().await?;
        Ok::<_, crate::store::StoreError>(())
    }
    .await;
    if let Err(err) = outcome {
        tracing::error!(%err, actor = %caller.name, %method, %path, "cannot record the audit event");
    }
}

/// The `Set-Cookie` value that keeps `secret` for the dashboard (or, with `None`, removes it);
/// `Secure` when the request came through a TLS proxy.
pub(crate) fn token_cookie(secret: Option<&str>, headers: &HeaderMap) -> HeaderValue {
    let secure = headers
        .get("x-forwarded-proto")
        .is_some_and(|value| value.as_bytes().eq_ignore_ascii_case(b"https"));
    let value = match secret {
        Some(secret) => format!("{TOKEN_COOKIE}={secret}; Path=/; HttpOnly; SameSite=Strict"),
        None => format!("{TOKEN_COOKIE}=; Path=/; HttpOnly; SameSite=Strict; Max-Age=0"),
    };
    let value = if secure {
        format!("{value}; Secure")
    } else {
        value
    };
    HeaderValue::from_str(&value).unwrap_or_else(|_| HeaderValue::from_static(""))
}

/// The CORS layer of the configured origins, or `None` when CORS is closed.
pub(crate) fn cors_layer(settings: &AuthSettings) -> Option<tower_http::cors::CorsLayer> {
    use tower_http::cors::{AllowOrigin, CorsLayer};
    let origins: Vec<HeaderValue> = settings
        .cors_origins
        .iter()
        .filter_map(|origin| HeaderValue::from_str(origin).ok())
        .collect();
    if origins.is_empty() {
        return None;
    }
    Some(
        CorsLayer::new()
            .allow_origin(AllowOrigin::list(origins))
            .allow_methods([Method::GET, Method::POST, Method::PUT, Method::DELETE])
            .allow_headers([header::AUTHORIZATION, header::CONTENT_TYPE])
            .expose_headers([header::LOCATION, header::RETRY_AFTER]),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loopback_hosts_are_recognised() {
        for host in [
            "localhost",
            "LOCALHOST:8080",
            "127.0.0.1",
            "127.0.0.1:8080",
            "127.3.2.1:1",
            "[::1]",
            "[::1]:8080",
        ] {
            assert!(is_loopback_host(host), "{host}");
        }
        for host in [
            "evil.example",
            "evil.example:8080",
            "localhost.evil.example",
            "10.0.0.1:8080",
            "[::2]:8080",
            "127.0.0.1:notaport",
            "[::1]x",
            "",
        ] {
            assert!(!is_loopback_host(host), "{host}");
        }
    }

    fn headers(pairs: &[(&'static str, &'static str)]) -> HeaderMap {
        let mut map = HeaderMap::new();
        for (name, value) in pairs {
            map.insert(*name, HeaderValue::from_static(value));
        }
        map
    }

    #[test]
    fn cross_site_writes_are_refused() {
        let host = Some("127.0.0.1:8080");
        let allowed = vec!["https://scada.plant.example".to_owned()];
        let check = |pairs: &[(&'static str, &'static str)], cookie| {
            cross_site(&headers(pairs), host, &allowed, cookie).is_none()
        };
        assert!(check(&[], false), "curl sends no Origin");
        assert!(check(&[("origin", "http://127.0.0.1:8080")], true));
        assert!(check(&[("origin", "https://scada.plant.example")], false));
        assert!(!check(&[("origin", "http://evil.example")], false));
        assert!(!check(&[("origin", "null")], false));
        assert!(!check(&[("origin", "http://127.0.0.1:8081")], false));
        assert!(check(&[("sec-fetch-site", "same-origin")], true));
        assert!(!check(&[("sec-fetch-site", "cross-site")], false));
        assert!(!check(&[("sec-fetch-site", "same-site")], false));
        assert!(!check(&[], true), "a cookie needs positive proof");
    }

    #[test]
    fn bearer_tokens_come_before_cookies() {
        let both = headers(&[
            ("authorization", "Bearer ctk_header"),
            ("cookie", "theme=dark; cycletune_token=ctk_cookie"),
        ]);
        assert_eq!(
            presented(&both).unwrap(),
            Some(("ctk_header".to_owned(), false))
        );
        let cookie = headers(&[("cookie", "theme=dark; cycletune_token=ctk_cookie")]);
        assert_eq!(
            presented(&cookie).unwrap(),
            Some(("ctk_cookie".to_owned(), true))
        );
        assert_eq!(presented(&HeaderMap::new()).unwrap(), None);
        let basic = headers(&[("authorization", "Basic dXNlcjpwYXNz")]);
        assert!(matches!(
            presented(&basic),
            Err(ApiError::Unauthenticated { .. })
        ));
    }

    #[test]
    fn roles_admit_their_classes() {
        use Access::*;
        assert!(Engineer.admits(Role::Admin) && Engineer.admits(Role::Engineer));
        assert!(!Engineer.admits(Role::Viewer) && !Engineer.admits(Role::Gateway));
        assert!(Admin.admits(Role::Admin) && !Admin.admits(Role::Engineer));
        assert!(Read.admits(Role::Viewer) && Drive.admits(Role::Gateway));
    }
}
