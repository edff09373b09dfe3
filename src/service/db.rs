//! The SQLite database: opened (and created) in WAL mode, migrated from `migrations/` at start-up.
//!
//! One process owns a database file: [`lock`] takes an exclusive advisory lock (`flock`) on the
//! sidecar file `<database>.lock` for the life of the process, and a second `rotorflutter serve`
//! on the same file refuses to start. The lock is released by the kernel however the process
//! ends (also `kill -9`), so a crash never leaves a stale lock behind.

use std::fs::{File, OpenOptions, TryLockError};
use std::path::{Path, PathBuf};
use std::time::Duration;

use sqlx::SqlitePool;
use sqlx::sqlite::{SqliteConnectOptions, SqliteJournalMode, SqlitePoolOptions, SqliteSynchronous};

/// Why the database could not be opened.
#[derive(Debug, thiserror::Error)]
pub enum DbError {
    #[error("cannot create the database directory {path}: {source}")]
    Directory {
        path: String,
        source: std::io::Error,
    },
    #[error("cannot open the database {path}: {source}")]
    Open { path: String, source: sqlx::Error },
    #[error(
        "the database {path} is in use by another rotorflutter process (it holds {lock}); \
         stop it or choose another --database"
    )]
    Locked { path: String, lock: String },
    #[error("cannot open the database {path}: cannot lock it through {lock}: {source}")]
    Lock {
        path: String,
        lock: String,
        source: std::io::Error,
    },
    #[error("cannot migrate the database {path}: {source}")]
    Migrate {
        path: String,
        source: sqlx::migrate::MigrateError,
    },
}

/// The exclusive lock on a database file; held until dropped (or the process ends).
#[derive(Debug)]
pub struct DatabaseLock {
    _file: File,
    path: PathBuf,
}

impl DatabaseLock {
    /// The lock file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// The lock file of the database at `database`.
pub fn lock_path(database: &Path) -> PathBuf {
    let mut name = database.as_os_str().to_owned();
    name.push(".lock");
    PathBuf::from(name)
}

/// Takes the exclusive lock on the database at `path` (creating its directory and the lock
/// file), or fails at once with [`DbError::Locked`] when another process holds it.
pub fn lock(path: &Path) -> Result<DatabaseLock, DbError> {
    create_parent(path)?;
    let lock = lock_path(path);
    let shown = || (path.display().to_string(), lock.display().to_string());
    let file = OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(&lock)
        .map_err(|source| {
            let (path, lock) = shown();
            DbError::Lock { path, lock, source }
        })?;
    match file.try_lock() {
        Ok(()) => Ok(DatabaseLock {
            _file: file,
            path: lock,
        }),
        Err(TryLockError::WouldBlock) => {
            let (path, lock) = shown();
            Err(DbError::Locked { path, lock })
        }
        Err(TryLockError::Error(source)) => {
            let (path, lock) = shown();
            Err(DbError::Lock { path, lock, source })
        }
    }
}

fn create_parent(path: &Path) -> Result<(), DbError> {
    if let Some(parent) = path.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|source| DbError::Directory {
            path: parent.display().to_string(),
            source,
        })?;
    }
    Ok(())
}

/// Opens the database at `path` (creating the file and its parent directory), applies the
/// migrations, and returns a pool.
///
/// `synchronous = FULL` makes a committed transaction survive power loss as well as `kill -9`: a
/// `202 Accepted` is only sent after the commit.
pub async fn open(path: &Path) -> Result<SqlitePool, DbError> {
    let shown = path.display().to_string();
    create_parent(path)?;
    let options = SqliteConnectOptions::new()
        .filename(path)
        .create_if_missing(true)
        .journal_mode(SqliteJournalMode::Wal)
        .synchronous(SqliteSynchronous::Full)
        .foreign_keys(true)
        .busy_timeout(Duration::from_secs(10));
    let pool = SqlitePoolOptions::new()
        .max_connections(8)
        .acquire_timeout(Duration::from_secs(10))
        .connect_with(options)
        .await
        .map_err(|source| DbError::Open {
            path: shown.clone(),
            source,
        })?;
    sqlx::migrate!("./migrations")
        .run(&pool)
        .await
        .map_err(|source| DbError::Migrate {
            path: shown,
            source,
        })?;
    Ok(pool)
}

/// The database failed `PRAGMA quick_check` at start-up.
#[derive(Debug, thiserror::Error)]
#[error(
    "the database {path} is damaged ({problems} problem{s} found by quick_check, the first: \
     {first}); move it aside and restore a backup",
    s = if *.problems == 1 { "" } else { "s" }
)]
pub struct Damaged {
    pub path: String,
    pub problems: usize,
    pub first: String,
}

/// `PRAGMA quick_check` (the structure of every b-tree page, without the index-to-table
/// cross-check of `integrity_check`, so linear in the file's size): a damaged database is refused
/// at start-up instead of serving what it holds. Damage inside a stored value is caught on read
/// by the results' checksums.
pub async fn quick_check(pool: &SqlitePool, path: &Path) -> Result<(), Damaged> {
    use sqlx::Row;
    let damaged = |problems, first: String| Damaged {
        path: path.display().to_string(),
        problems,
        // one short line whatever SQLite says
        first: {
            let line = first.split_whitespace().collect::<Vec<_>>().join(" ");
            match line.char_indices().nth(200) {
                Some((cut, _)) => format!("{} ...", &line[..cut]),
                None => line,
            }
        },
    };
    let rows = sqlx::query("PRAGMA quick_check")
        .fetch_all(pool)
        .await
        .map_err(|e| damaged(1, e.to_string()))?;
    // one problem a line (SQLite may put several in one row)
    let messages: Vec<String> = rows
        .iter()
        .filter_map(|r| r.try_get::<String, _>(0).ok())
        .flat_map(|m| m.lines().map(str::to_string).collect::<Vec<_>>())
        // "*** in database main ***" heads the list; it is not a problem
        .filter(|l| !l.trim().is_empty() && !l.starts_with("***"))
        .collect();
    match messages.as_slice() {
        [only] if only == "ok" => Ok(()),
        [] => Err(damaged(1, "quick_check gave no answer".to_string())),
        [first, ..] => Err(damaged(messages.len(), first.clone())),
    }
}
