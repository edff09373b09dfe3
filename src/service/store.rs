//! Stored blade and rotor definitions.

use sqlx::Row;

use super::db::{Backend, DbRow, Pool};

use super::engine::Definition;

/// One stored definition.
#[derive(Debug, Clone)]
pub struct DefinitionRow {
    pub id: String,
    pub name: Option<String>,
    pub definition: String,
    pub created_at: i64,
}

fn row(r: &DbRow) -> Result<DefinitionRow, sqlx::Error> {
    Ok(DefinitionRow {
        id: r.try_get("id")?,
        name: r.try_get("name")?,
        definition: r.try_get("definition")?,
        created_at: r.try_get("created_at")?,
    })
}

pub async fn insert(pool: &Pool, kind: Definition, new: &DefinitionRow) -> Result<(), sqlx::Error> {
    let sql = match kind {
        Definition::Blade => {
            "INSERT INTO blades (id, name, definition, created_at) VALUES ($1, $2, $3, $4)"
        }
        Definition::Rotor => {
            "INSERT INTO rotors (id, name, definition, created_at) VALUES ($1, $2, $3, $4)"
        }
    };
    sqlx::query(sql)
        .bind(&new.id)
        .bind(&new.name)
        .bind(&new.definition)
        .bind(new.created_at)
        .execute(pool)
        .await?;
    Ok(())
}

pub async fn get(
    pool: &Pool,
    kind: Definition,
    id: &str,
) -> Result<Option<DefinitionRow>, sqlx::Error> {
    // the id as it is stored (hyphenated, lower case), from any form a UUID is read in (upper
    // case, braces, `urn:uuid:`, no hyphens), so that a document's reference finds what the
    // same id in a URL finds
    let Ok(id) = uuid::Uuid::parse_str(id).map(|u| u.hyphenated().to_string()) else {
        return Ok(None);
    };
    let sql = match kind {
        Definition::Blade => "SELECT id, name, definition, created_at FROM blades WHERE id = $1",
        Definition::Rotor => "SELECT id, name, definition, created_at FROM rotors WHERE id = $1",
    };
    sqlx::query(sql)
        .bind(&id)
        .fetch_optional(pool)
        .await?
        .as_ref()
        .map(row)
        .transpose()
}

/// What a list shows of a stored definition: never the definition itself (a definition may be
/// as large as the body limit; one page of them would be a hundred times that).
#[derive(Debug, Clone)]
pub struct DefinitionSummary {
    pub id: String,
    /// At most [`MAX_NAME_CHARS`] characters.
    pub name: Option<String>,
    /// The stored definition's size in bytes (UTF-8).
    pub size_bytes: i64,
    pub created_at: i64,
}

/// The longest name a definition may have, in characters; a list shows at most this many.
pub const MAX_NAME_CHARS: usize = 200;

/// Newest first; `before` is the id of the last item of the previous page.
pub async fn list(
    pool: &Pool,
    kind: Definition,
    before: Option<&str>,
    limit: i64,
) -> Result<Vec<DefinitionSummary>, sqlx::Error> {
    let table = match kind {
        Definition::Blade => "blades",
        Definition::Rotor => "rotors",
    };
    let size = match Backend::of(pool) {
        Backend::Sqlite => "CAST(LENGTH(CAST(definition AS BLOB)) AS INTEGER)",
        Backend::Postgres => "CAST(OCTET_LENGTH(definition) AS BIGINT)",
    };
    // a name stored before names were bounded is cut to the bound here
    let columns =
        format!("id, SUBSTR(name, 1, {MAX_NAME_CHARS}) AS name, {size} AS size_bytes, created_at");
    let sql = match before {
        Some(_) => format!("SELECT {columns} FROM {table} WHERE id < $1 ORDER BY id DESC LIMIT $2"),
        None => format!("SELECT {columns} FROM {table} ORDER BY id DESC LIMIT $1"),
    };
    let query = match before {
        Some(before) => sqlx::query(sqlx::AssertSqlSafe(sql)).bind(before),
        None => sqlx::query(sqlx::AssertSqlSafe(sql)),
    };
    let rows = query.bind(limit).fetch_all(pool).await?;
    rows.iter()
        .map(|r| {
            Ok(DefinitionSummary {
                id: r.try_get("id")?,
                name: r.try_get("name")?,
                size_bytes: r.try_get("size_bytes")?,
                created_at: r.try_get("created_at")?,
            })
        })
        .collect()
}
