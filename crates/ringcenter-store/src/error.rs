//! What can go wrong with a results store, each error naming the file and what to do.

use std::path::{Path, PathBuf};

#[derive(Debug, thiserror::Error)]
pub enum StoreError {
    /// The store cannot be created or opened for writing (read-only place, missing folder, a
    /// file that is no database).
    #[error("cannot open the results store {path}: {detail}")]
    Open { path: PathBuf, detail: String },
    /// Asked to read a store that does not exist.
    #[error("no results store at {path} (record cycles into it with `ringcenter run --db {path}` or `ringcenter batch --db {path}`)")]
    Missing { path: PathBuf },
    /// The file was written by a newer ringcenter.
    #[error("the results store {path} has schema version {found}, newer than this ringcenter's {supported}: use a newer ringcenter to read it")]
    TooNew { path: PathBuf, found: i64, supported: i64 },
    /// The disk (or the database's page limit) is full: the cycle was not recorded.
    #[error("the results store {path} is full ({detail}): the cycle was not recorded; free space or record into another file with --db")]
    Full { path: PathBuf, detail: String },
    /// Any other database failure.
    #[error("results store {path}: {detail}")]
    Database { path: PathBuf, detail: String },
    /// A cycle id that is not in the store (or not an id at all).
    #[error("no cycle {id} in {path}")]
    NoSuchCycle { path: PathBuf, id: String },
    /// A record that cannot be decoded: written by another version, or damaged.
    #[error("cycle {id} in {path}: {detail}")]
    Record { path: PathBuf, id: String, detail: String },
    /// Bad input to a query or a record (a filter value, a serial number).
    #[error("{0}")]
    Input(String),
}

impl StoreError {
    /// A rusqlite error in `path`, a full disk told apart.
    pub(crate) fn db(path: &Path, e: rusqlite::Error) -> StoreError {
        let full = matches!(&e, rusqlite::Error::SqliteFailure(f, _) if f.code == rusqlite::ErrorCode::DiskFull);
        if full {
            StoreError::Full { path: path.to_path_buf(), detail: e.to_string() }
        } else {
            StoreError::Database { path: path.to_path_buf(), detail: e.to_string() }
        }
    }
}
