//! Repository of access tokens (table `api_token`).
//!
//! A token is a bearer secret `ctk_` + 43 characters (32 random bytes from the operating system,
//! base64url without padding): 256 bits, so that guessing is hopeless and a plain SHA-256 of it
//! is a safe thing to store. The secret is returned once, by [`create`], and never stored; a
//! request's token is found by the hash of what it presents ([`authenticate`]).

use super::StoreError;
use super::db::{Conn, Sql, StoreRow, on};
use super::rows;

/// What a token may do.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// Everything, and managing tokens and reading the audit trail.
    Admin,
    /// Cells, tasks, thermal identification, sessions (start, pause, resume, cancel), and
    /// everything a gateway and a viewer may do.
    Engineer,
    /// One cell's PLC gateway: `next` and `cycles` of that cell's sessions, and reading that
    /// cell; nothing else.
    Gateway,
    /// Reading only, for dashboards and fleet monitors.
    Viewer,
}

impl Role {
    /// Every role, from the most to the least powerful.
    pub const ALL: [Role; 4] = [Role::Admin, Role::Engineer, Role::Gateway, Role::Viewer];

    /// The name of the role, as stored and in the API.
    pub fn as_str(self) -> &'static str {
        match self {
            Self::Admin => "admin",
            Self::Engineer => "engineer",
            Self::Gateway => "gateway",
            Self::Viewer => "viewer",
        }
    }

    /// The role named `name`.
    pub fn parse(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|role| role.as_str() == name)
    }
}

impl std::fmt::Display for Role {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Prefix of every token secret, so that a leaked one is recognisable (secret scanners, logs).
pub const SECRET_PREFIX: &str = "ctk_";

/// Length of a token secret [characters]: the prefix and 43 base64url characters (256 bits).
pub const SECRET_LEN: usize = SECRET_PREFIX.len() + 43;

/// Longest token name [characters].
pub const MAX_NAME_CHARS: usize = 64;

/// A stored token, without its secret.
#[derive(Debug, Clone, PartialEq, Eq, serde::Serialize)]
pub struct TokenRecord {
    /// Key of the token.
    pub token_id: i64,
    /// Who holds it (`plc-line-2`), as the audit trail names them.
    pub name: String,
    /// What it may do.
    pub role: Role,
    /// The cell a gateway token drives; `None` for the other roles.
    pub cell_id: Option<i64>,
    /// Name of the token that created it, or `cli`.
    pub created_by: String,
    /// Creation time, UTC, RFC 3339.
    pub created_at: String,
    /// Expiry time, UTC, RFC 3339; `None` if it never expires.
    pub expires_at: Option<String>,
    /// Revocation time, UTC, RFC 3339; `None` while valid.
    pub revoked_at: Option<String>,
}

/// A token to create.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NewToken {
    /// Who holds it: 1 to [`MAX_NAME_CHARS`] letters, digits, `-`, `_`, `.`, `@`.
    pub name: String,
    /// What it may do.
    pub role: Role,
    /// The cell of a gateway token; required for gateways and refused for the other roles.
    pub cell_id: Option<i64>,
    /// Lifetime from now [s]; `None` for a token that never expires.
    pub expires_in_s: Option<u64>,
}

/// Longest lifetime of a token [s]: ten years.
pub const MAX_LIFETIME_S: u64 = 10 * 366 * 24 * 3600;

/// Why a token cannot be created.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct InvalidToken {
    /// The field at fault (`name`, `cell_id`, `expires_in_s`).
    pub field: &'static str,
    /// What is wrong, naming the value.
    pub detail: String,
}

impl NewToken {
    /// Checks the name, the cell of a gateway and the lifetime.
    pub fn validate(&self) -> Result<(), InvalidToken> {
        let name_ok = !self.name.is_empty()
            && self.name.chars().count() <= MAX_NAME_CHARS
            && self
                .name
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.' | '@'));
        if !name_ok {
            return Err(InvalidToken {
                field: "name",
                detail: format!(
                    "name: {:?} must be 1 to {MAX_NAME_CHARS} letters, digits, '-', '_', '.' or '@'",
                    self.name
                ),
            });
        }
        match (self.role, self.cell_id) {
            (Role::Gateway, None) => {
                return Err(InvalidToken {
                    field: "cell_id",
                    detail: "cell_id: a gateway token drives one cell; name it".to_owned(),
                });
            }
            (Role::Gateway, Some(cell_id)) if cell_id <= 0 => {
                return Err(InvalidToken {
                    field: "cell_id",
                    detail: format!("cell_id: {cell_id} must be a cell key (>= 1)"),
                });
            }
            (role, Some(_)) if role != Role::Gateway => {
                return Err(InvalidToken {
                    field: "cell_id",
                    detail: format!("cell_id: only gateway tokens are bound to a cell, not {role}"),
                });
            }
            _ => {}
        }
        if let Some(lifetime) = self.expires_in_s
            && !(1..=MAX_LIFETIME_S).contains(&lifetime)
        {
            return Err(InvalidToken {
                field: "expires_in_s",
                detail: format!(
                    "expires_in_s: {lifetime} must be a lifetime in [1, {MAX_LIFETIME_S}] seconds"
                ),
            });
        }
        Ok(())
    }
}

/// What a presented secret turns out to be.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Presented {
    /// A valid token.
    Valid(TokenRecord),
    /// A token that was revoked.
    Revoked(TokenRecord),
    /// A token past its expiry.
    Expired(TokenRecord),
    /// No token has this secret.
    Unknown,
}

/// The columns of a [`TokenRecord`], as a literal for `concat!`.
macro_rules! columns {
    () => {
        "token_id, name, role, cell_id, created_by, created_at, expires_at, revoked_at"
    };
}

fn record(row: &impl StoreRow) -> Result<TokenRecord, StoreError> {
    let token_id: i64 = row.try_get("token_id")?;
    let role: String = row.try_get("role")?;
    let role = Role::parse(&role).ok_or_else(|| StoreError::Corrupt {
        table: "api_token",
        id: token_id,
        reason: format!("unknown role {role:?}"),
    })?;
    Ok(TokenRecord {
        token_id,
        name: row.try_get("name")?,
        role,
        cell_id: row.try_get("cell_id")?,
        created_by: row.try_get("created_by")?,
        created_at: row.try_get("created_at")?,
        expires_at: row.try_get("expires_at")?,
        revoked_at: row.try_get("revoked_at")?,
    })
}

/// A fresh secret: the prefix and 32 random bytes of the operating system, base64url.
fn new_secret() -> Result<String, StoreError> {
    let mut bytes = [0u8; 32];
    getrandom::fill(&mut bytes)
        .map_err(|err| StoreError::Encode(format!("no randomness for a token secret: {err}")))?;
    let mut secret = String::with_capacity(SECRET_LEN);
    secret.push_str(SECRET_PREFIX);
    base64url(&bytes, &mut secret);
    Ok(secret)
}

/// Appends the unpadded base64url encoding (RFC 4648 §5) of `bytes` to `out`.
fn base64url(bytes: &[u8], out: &mut String) {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789-_";
    for chunk in bytes.chunks(3) {
        let word = chunk.iter().enumerate().fold(0u32, |word, (i, byte)| {
            word | (u32::from(*byte) << (16 - 8 * i))
        });
        for i in 0..=chunk.len() {
            out.push(char::from(
                ALPHABET[((word >> (18 - 6 * i)) & 0x3f) as usize],
            ));
        }
    }
}

/// SHA-256 of `secret`, lowercase hex: what is stored and looked up.
pub fn secret_hash(secret: &str) -> String {
    use sha2::Digest;
    let digest = sha2::Sha256::digest(secret.as_bytes());
    digest.iter().map(|byte| format!("{byte:02x}")).collect()
}

/// Whether `text` has the shape of a token secret (prefix, length, alphabet); anything else
/// is refused without a database look-up.
pub fn looks_like_secret(text: &str) -> bool {
    text.len() == SECRET_LEN
        && text.starts_with(SECRET_PREFIX)
        && text[SECRET_PREFIX.len()..]
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || b == b'-' || b == b'_')
}

/// Creates the token `new` on behalf of `created_by`; returns it and its secret, which is
/// never available again. `Ok(None)` if an unrevoked token already has that name.
pub async fn create(
    conn: &mut impl Conn,
    new: &NewToken,
    created_by: &str,
) -> Result<Option<(TokenRecord, String)>, StoreError> {
    let secret = new_secret()?;
    let expires_in = new
        .expires_in_s
        .map(|s| i64::try_from(s).unwrap_or(i64::MAX));
    static CREATE: Sql = Sql::new(concat!(
        "insert into api_token (name, role, cell_id, secret_sha256, created_by, expires_at) ",
        "select $1, $2, $3, $4, $5, case when $6 is null then null else {later $6} end ",
        "where not exists (select 1 from api_token where name = $1 and revoked_at is null) ",
        "returning ",
        columns!()
    ));
    let sql = CREATE.on(conn.backend());
    let hash = secret_hash(&secret);
    let created = on!(conn, c => {
        let query = sqlx::query(sql)
            .bind(&new.name)
            .bind(new.role.as_str())
            .bind(new.cell_id)
            .bind(&hash)
            .bind(created_by)
            .bind(expires_in);
        rows::optional(c, query, record).await?
    });
    Ok(created.map(|record| (record, secret)))
}

/// Every token, oldest first.
pub async fn list(conn: &mut impl Conn) -> Result<Vec<TokenRecord>, StoreError> {
    on!(conn, c => {
        let query = sqlx::query(concat!(
            "select ",
            columns!(),
            " from api_token order by token_id"
        ));
        rows::all(c, query, record).await
    })
}

/// The token `token_id`.
pub async fn get(conn: &mut impl Conn, token_id: i64) -> Result<Option<TokenRecord>, StoreError> {
    on!(conn, c => {
        let query = sqlx::query(concat!(
            "select ",
            columns!(),
            " from api_token where token_id = $1"
        ))
        .bind(token_id);
        rows::optional(c, query, record).await
    })
}

/// The unrevoked token named `name`.
pub async fn find_unrevoked(
    conn: &mut impl Conn,
    name: &str,
) -> Result<Option<TokenRecord>, StoreError> {
    on!(conn, c => {
        let query = sqlx::query(concat!(
            "select ",
            columns!(),
            " from api_token where name = $1 and revoked_at is null"
        ))
        .bind(name);
        rows::optional(c, query, record).await
    })
}

/// Revokes the token `token_id` (a revoked one stays as it was); the token afterwards, or
/// `None` if there is no such token.
pub async fn revoke(
    conn: &mut impl Conn,
    token_id: i64,
) -> Result<Option<TokenRecord>, StoreError> {
    static REVOKE: Sql = Sql::new(
        "update api_token set revoked_at = {now} where token_id = $1 and revoked_at is null",
    );
    let sql = REVOKE.on(conn.backend());
    on!(conn, c => {
        sqlx::query(sql).bind(token_id).execute(c).await?;
    });
    get(conn, token_id).await
}

/// What the presented `secret` is: a valid, revoked, expired or unknown token.
pub async fn authenticate(conn: &mut impl Conn, secret: &str) -> Result<Presented, StoreError> {
    if !looks_like_secret(secret) {
        return Ok(Presented::Unknown);
    }
    static AUTHENTICATE: Sql = Sql::new(concat!(
        "select ",
        columns!(),
        ", (expires_at is not null and expires_at <= {now}) as expired ",
        "from api_token where secret_sha256 = $1"
    ));
    let sql = AUTHENTICATE.on(conn.backend());
    let hash = secret_hash(secret);
    let found = on!(conn, c => {
        let query = sqlx::query(sql).bind(&hash);
        rows::optional(c, query, |row| {
            let expired: bool = row.try_get("expired")?;
            Ok((record(row)?, expired))
        })
        .await?
    });
    Ok(match found {
        None => Presented::Unknown,
        Some((token, _)) if token.revoked_at.is_some() => Presented::Revoked(token),
        Some((token, true)) => Presented::Expired(token),
        Some((token, false)) => Presented::Valid(token),
    })
}

/// Whether the token `token_id` exists and is neither revoked nor expired.
pub async fn is_valid(conn: &mut impl Conn, token_id: i64) -> Result<bool, StoreError> {
    static IS_VALID: Sql = Sql::new(
        "select count(*) > 0 from api_token where token_id = $1 and revoked_at is null \
         and (expires_at is null or expires_at > {now})",
    );
    let sql = IS_VALID.on(conn.backend());
    Ok(on!(conn, c => {
        sqlx::query_scalar(sql).bind(token_id).fetch_one(c).await?
    }))
}

/// Number of tokens that are neither revoked nor expired.
pub async fn count_valid(conn: &mut impl Conn) -> Result<i64, StoreError> {
    static COUNT_VALID: Sql = Sql::new(
        "select count(*) from api_token where revoked_at is null \
         and (expires_at is null or expires_at > {now})",
    );
    let sql = COUNT_VALID.on(conn.backend());
    Ok(on!(conn, c => sqlx::query_scalar(sql).fetch_one(c).await?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn base64url_matches_rfc_4648_test_vectors() {
        // RFC 4648 §10, in the URL-safe alphabet and without padding.
        for (input, expected) in [
            ("", ""),
            ("f", "Zg"),
            ("fo", "Zm8"),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg"),
            ("fooba", "Zm9vYmE"),
            ("foobar", "Zm9vYmFy"),
        ] {
            let mut out = String::new();
            base64url(input.as_bytes(), &mut out);
            assert_eq!(out, expected, "{input:?}");
        }
        let mut out = String::new();
        base64url(&[0xfb, 0xff, 0xfe], &mut out);
        assert_eq!(out, "-__-", "the two URL-safe characters");
    }

    #[test]
    fn secrets_are_well_formed_and_distinct() {
        let secrets: Vec<String> = (0..64).map(|_| new_secret().unwrap()).collect();
        for secret in &secrets {
            assert!(looks_like_secret(secret), "{secret}");
        }
        let mut unique = secrets.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(unique.len(), secrets.len());
        assert!(!looks_like_secret("ctk_short"));
        assert!(!looks_like_secret(&secrets[0].replace("ctk_", "xyz_")));
    }

    #[test]
    fn the_hash_is_sha_256() {
        // FIPS 180-2 example "abc".
        assert_eq!(
            secret_hash("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }

    #[test]
    fn gateway_tokens_need_exactly_one_cell() {
        let token = |role, cell_id| NewToken {
            name: "plc-line-2".into(),
            role,
            cell_id,
            expires_in_s: None,
        };
        assert!(token(Role::Gateway, Some(3)).validate().is_ok());
        assert_eq!(
            token(Role::Gateway, None).validate().unwrap_err().field,
            "cell_id"
        );
        assert_eq!(
            token(Role::Viewer, Some(3)).validate().unwrap_err().field,
            "cell_id"
        );
        let mut bad_name = token(Role::Viewer, None);
        bad_name.name = "line 2; drop".into();
        assert_eq!(bad_name.validate().unwrap_err().field, "name");
        let mut forever = token(Role::Viewer, None);
        forever.expires_in_s = Some(0);
        assert_eq!(forever.validate().unwrap_err().field, "expires_in_s");
    }
}
