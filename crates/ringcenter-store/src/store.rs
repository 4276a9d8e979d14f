//! The store itself: one SQLite file in WAL mode (readers never wait for the writer), every
//! cycle written in one immediate transaction (all of its rows or none), queries for history,
//! exports and drift, and the whole record read back.

use crate::codec;
use crate::error::StoreError;
use crate::id::CycleId;
use crate::record::{NewCycle, Plausibility, Prepared, PushRow};
use crate::schema;
use crate::utc::{self, UnixMs};
use ringcenter_presets::{PartPreset, StationPreset};
use ringcenter_runner::{PushTruth, RunOutcome, RunSpec, SafetyRecord};
use ringcenter_sim::{Injection, Oracle};
use ringcenter_station::executor::{ExecutorStats, Pacing};
use ringcenter_station::form::FormMap;
use ringcenter_station::policy::verdict::Evaluation;
use ringcenter_station::{CycleConfig, CycleResult, EventLog};
use rusqlite::{params, Connection, OpenFlags, OptionalExtension, TransactionBehavior};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// How long a writer waits for another writer's transaction (a batch's workers, `serve` and a
/// `run --db` on one file), and a reader for a checkpoint: a cycle's transaction takes
/// milliseconds.
const BUSY_TIMEOUT: Duration = Duration::from_secs(10);

/// The file name in the default data directory.
pub const DEFAULT_FILE: &str = "cycles.sqlite";

/// The default store: `cycles.sqlite` in the platform's data directory for ringcenter
/// (`$XDG_DATA_HOME/ringcenter` or `~/.local/share/ringcenter` on Linux, `~/Library/Application
/// Support/ringcenter` on macOS, `%APPDATA%\ringcenter\data` on Windows).
pub fn default_path() -> Result<PathBuf, StoreError> {
    directories::ProjectDirs::from("", "", "ringcenter")
        .map(|d| d.data_dir().join(DEFAULT_FILE))
        .ok_or_else(|| StoreError::Input("no home directory to keep the results store in: give one with --db PATH".into()))
}

pub struct Store {
    conn: Connection,
    path: PathBuf,
}

/// Which cycles a query returns: all of the filters, the newest `limit` of them, oldest first.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Filter {
    pub station: Option<String>,
    pub part: Option<String>,
    /// Cycles that ended at or after this.
    pub since: Option<UnixMs>,
    pub verdict: Option<Evaluation>,
    pub limit: Option<usize>,
}

/// One cycle's figures, as history, exports and drift read them (SI units).
#[derive(Debug, Clone, PartialEq)]
pub struct CycleRow {
    pub id: String,
    pub station: String,
    pub part: String,
    /// SHA-256 of the part preset's text (the `presets` table holds it).
    pub part_preset: String,
    pub serial: Option<String>,
    pub started_utc: String,
    pub ended_utc: String,
    /// Station time to the verdict, and until retracted and spun down, s.
    pub cycle_time: f64,
    pub total_time: f64,
    /// Wall-clock time the cycle took, s.
    pub wall_time: f64,
    pub software: String,
    pub config_hash: String,
    pub tolerance: f64,
    /// The part's nominal radius (its preset), m.
    pub part_radius: f64,
    pub timeout: f64,
    pub max_pushes: usize,
    pub simulated: bool,
    pub seed: Option<u64>,
    pub verdict: Evaluation,
    pub decided_by: String,
    pub fault: Option<String>,
    /// The first valid model's offset and the fit's standard uncertainty of it, m.
    pub initial_offset: Option<f64>,
    pub initial_offset_std: Option<f64>,
    /// The last valid model's offset and its expanded uncertainty (k = 2), m.
    pub final_offset: Option<f64>,
    pub final_direction: Option<f64>,
    pub final_offset_u: Option<f64>,
    pub pushes: usize,
    /// Mean of the cycle's live friction estimates; the adaptation's offset P after its last
    /// judged push, m.
    pub friction: Option<f64>,
    pub adaptation_p: Option<f64>,
    /// The feed-forward record: RONt about the least-squares circle (ISO 12181's default
    /// reference) and the MMC radius about the axis, m.
    pub ront: Option<f64>,
    pub mmc_radius: Option<f64>,
    /// The twin's true final offset, m (simulated cycles).
    pub final_offset_true: Option<f64>,
}

const ROW_COLUMNS: &str = "c.id, c.station, c.part, c.part_preset, c.part_serial, c.started_utc, c.ended_utc, c.cycle_time_s, c.total_time_s,
    c.wall_time_s, c.software, c.config_hash, c.tolerance_m, c.part_radius_m, c.timeout_s, c.max_pushes, c.simulated, c.seed, c.verdict,
    c.decided_by, c.fault, c.initial_offset_m, c.initial_offset_std_m, c.final_offset_m, c.final_direction_rad,
    c.final_offset_u_m, c.pushes, c.friction_mu_static, c.adaptation_p_m, r.ront_m, f.mmc_radius_m, t.final_offset_true_m";
const ROW_JOINS: &str = "FROM cycles c
    LEFT JOIN roundness r ON r.cycle_id = c.id AND r.reference = 'LSC'
    LEFT JOIN feedforward f ON f.cycle_id = c.id
    LEFT JOIN sim_truth t ON t.cycle_id = c.id";

fn verdict_of(name: &str) -> Option<Evaluation> {
    [Evaluation::Ok, Evaluation::NotOk, Evaluation::NotDecidable].into_iter().find(|v| v.name() == name)
}

fn cycle_row(r: &rusqlite::Row) -> rusqlite::Result<CycleRow> {
    let bad = |what: String| rusqlite::Error::FromSqlConversionFailure(0, rusqlite::types::Type::Text, what.into());
    let verdict: String = r.get("verdict")?;
    let seed: Option<String> = r.get("seed")?;
    Ok(CycleRow {
        id: r.get("id")?,
        station: r.get("station")?,
        part: r.get("part")?,
        part_preset: r.get("part_preset")?,
        serial: r.get("part_serial")?,
        started_utc: r.get("started_utc")?,
        ended_utc: r.get("ended_utc")?,
        cycle_time: r.get("cycle_time_s")?,
        total_time: r.get("total_time_s")?,
        wall_time: r.get("wall_time_s")?,
        software: r.get("software")?,
        config_hash: r.get("config_hash")?,
        tolerance: r.get("tolerance_m")?,
        part_radius: r.get("part_radius_m")?,
        timeout: r.get("timeout_s")?,
        max_pushes: r.get::<_, i64>("max_pushes")? as usize,
        simulated: r.get::<_, i64>("simulated")? != 0,
        seed: seed.map(|s| s.parse().map_err(|_| bad(format!("seed {s:?} is not a number")))).transpose()?,
        verdict: verdict_of(&verdict).ok_or_else(|| bad(format!("unknown verdict {verdict:?}")))?,
        decided_by: r.get("decided_by")?,
        fault: r.get("fault")?,
        initial_offset: r.get("initial_offset_m")?,
        initial_offset_std: r.get("initial_offset_std_m")?,
        final_offset: r.get("final_offset_m")?,
        final_direction: r.get("final_direction_rad")?,
        final_offset_u: r.get("final_offset_u_m")?,
        pushes: r.get::<_, i64>("pushes")? as usize,
        friction: r.get("friction_mu_static")?,
        adaptation_p: r.get("adaptation_p_m")?,
        ront: r.get("ront_m")?,
        mmc_radius: r.get("mmc_radius_m")?,
        final_offset_true: r.get("final_offset_true_m")?,
    })
}

impl Store {
    /// Open the store at `path` to record cycles, creating it if it is not there and bringing
    /// its schema up to date. Whether the place can be written is found out here, at start:
    /// a read-only folder or file, a missing folder, a file that is no database, a full disk.
    pub fn open(path: &Path) -> Result<Store, StoreError> {
        let open_err = |detail: String| StoreError::Open { path: path.to_path_buf(), detail };
        match path.parent() {
            Some(dir) if !dir.as_os_str().is_empty() && !dir.is_dir() => {
                return Err(open_err(format!("the folder {} does not exist", dir.display())));
            }
            _ => {}
        }
        if path.is_dir() {
            return Err(open_err("it is a folder; give a file name".into()));
        }
        let flags = OpenFlags::SQLITE_OPEN_READ_WRITE | OpenFlags::SQLITE_OPEN_CREATE | OpenFlags::SQLITE_OPEN_NO_MUTEX;
        let conn = Connection::open_with_flags(path, flags).map_err(|e| open_err(e.to_string()))?;
        let mut store = Store::configure(conn, path)?;
        // Prove the file can be written now: take the write lock and write the version page.
        store.upgrade(true)?;
        Ok(store)
    }

    /// Open the default store ([`default_path`]) to record cycles, creating its folder and the
    /// store if they are not there: what a station service does at start.
    pub fn open_default() -> Result<Store, StoreError> {
        let path = default_path()?;
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir)
                .map_err(|e| StoreError::Open { path: path.clone(), detail: format!("cannot create the folder {}: {e}", dir.display()) })?;
        }
        Store::open(&path)
    }

    /// Open an existing store to read it (history, show, export, drift, replay), while a writer
    /// may be writing. A store of an older schema is brought up to date first.
    pub fn open_existing(path: &Path) -> Result<Store, StoreError> {
        if !path.is_file() {
            return Err(StoreError::Missing { path: path.to_path_buf() });
        }
        let flags = OpenFlags::SQLITE_OPEN_READ_WRITE | OpenFlags::SQLITE_OPEN_NO_MUTEX;
        let conn = Connection::open_with_flags(path, flags).map_err(|e| StoreError::Open { path: path.to_path_buf(), detail: e.to_string() })?;
        let mut store = Store::configure(conn, path)?;
        store.upgrade(false)?;
        Ok(store)
    }

    fn configure(conn: Connection, path: &Path) -> Result<Store, StoreError> {
        let open_err = |e: rusqlite::Error| StoreError::Open { path: path.to_path_buf(), detail: e.to_string() };
        conn.busy_timeout(BUSY_TIMEOUT).map_err(open_err)?;
        // Fails on a file that is no database ("file is not a database").
        let mode: String = conn.query_row("PRAGMA journal_mode = WAL", [], |r| r.get(0)).map_err(open_err)?;
        if !mode.eq_ignore_ascii_case("wal") {
            return Err(StoreError::Open { path: path.to_path_buf(), detail: format!("the file cannot use write-ahead logging (journal mode {mode})") });
        }
        // FULL: a committed cycle survives a power cut, not only a crash (docs/records.md has
        // its cost: a sync per cycle).
        conn.execute_batch("PRAGMA synchronous = FULL; PRAGMA foreign_keys = ON;").map_err(open_err)?;
        Ok(Store { conn, path: path.to_path_buf() })
    }

    /// Migrate to [`schema::VERSION`]; with `probe`, write the version even when it is current,
    /// so a store that cannot be written fails here rather than at a cycle's end.
    fn upgrade(&mut self, probe: bool) -> Result<(), StoreError> {
        let found = schema::version(&self.conn).map_err(|e| self.err(e))?;
        if found > schema::VERSION {
            return Err(StoreError::TooNew { path: self.path.clone(), found, supported: schema::VERSION });
        }
        if found == schema::VERSION && !probe {
            return Ok(());
        }
        let path = self.path.clone();
        let err = |e| StoreError::db(&path, e);
        let tx = self.conn.transaction_with_behavior(TransactionBehavior::Immediate).map_err(err)?;
        // Read again under the lock: another process may have migrated meanwhile.
        let found = schema::version(&tx).map_err(err)?;
        if found > schema::VERSION {
            return Err(StoreError::TooNew { path: path.clone(), found, supported: schema::VERSION });
        }
        schema::migrate(&tx, found, schema::VERSION).map_err(err)?;
        tx.commit().map_err(err)
    }

    fn err(&self, e: rusqlite::Error) -> StoreError {
        StoreError::db(&self.path, e)
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The store's schema version.
    pub fn schema_version(&self) -> Result<i64, StoreError> {
        schema::version(&self.conn).map_err(|e| self.err(e))
    }

    /// Record one finished cycle; returns its id once the transaction is committed.
    pub fn record(&mut self, cycle: &NewCycle) -> Result<CycleId, StoreError> {
        let prepared = Prepared::new(cycle).map_err(StoreError::Input)?;
        self.insert(&prepared)
    }

    /// Write a prepared cycle in one transaction.
    pub fn insert(&mut self, p: &Prepared) -> Result<CycleId, StoreError> {
        let path = self.path.clone();
        let err = |e| StoreError::db(&path, e);
        let tx = self.conn.transaction_with_behavior(TransactionBehavior::Immediate).map_err(err)?;
        let id = write(&tx, p).map_err(err)?;
        tx.commit().map_err(err)?;
        Ok(id)
    }

    /// The cycles that pass `filter`, oldest first.
    pub fn cycles(&self, filter: &Filter) -> Result<Vec<CycleRow>, StoreError> {
        let mut clauses = Vec::new();
        let mut args: Vec<Box<dyn rusqlite::ToSql>> = Vec::new();
        if let Some(s) = &filter.station {
            clauses.push("c.station = ?");
            args.push(Box::new(s.clone()));
        }
        if let Some(p) = &filter.part {
            clauses.push("c.part = ?");
            args.push(Box::new(p.clone()));
        }
        if let Some(t) = filter.since {
            clauses.push("c.ended_utc >= ?");
            args.push(Box::new(utc::format(t)));
        }
        if let Some(v) = filter.verdict {
            clauses.push("c.verdict = ?");
            args.push(Box::new(v.name()));
        }
        let mut sql = format!("SELECT {ROW_COLUMNS} {ROW_JOINS}");
        if !clauses.is_empty() {
            sql += &format!(" WHERE {}", clauses.join(" AND "));
        }
        sql += " ORDER BY c.id DESC";
        if let Some(n) = filter.limit {
            sql += &format!(" LIMIT {n}");
        }
        let mut stmt = self.conn.prepare(&sql).map_err(|e| self.err(e))?;
        let mut rows = stmt
            .query_map(rusqlite::params_from_iter(args.iter().map(|a| a.as_ref())), cycle_row)
            .map_err(|e| self.err(e))?
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| self.err(e))?;
        rows.reverse();
        Ok(rows)
    }

    /// The figures of cycle `id`.
    pub fn load_row(&self, id: &str) -> Result<CycleRow, StoreError> {
        let cid = CycleId::parse(id).map_err(StoreError::Input)?.to_string();
        self.conn
            .query_row(&format!("SELECT {ROW_COLUMNS} {ROW_JOINS} WHERE c.id = ?1"), [&cid], cycle_row)
            .optional()
            .map_err(|e| self.err(e))?
            .ok_or(StoreError::NoSuchCycle { path: self.path.clone(), id: cid })
    }

    /// Everything recorded of cycle `id`.
    pub fn load(&self, id: &str) -> Result<StoredCycle, StoreError> {
        let cid = CycleId::parse(id).map_err(StoreError::Input)?.to_string();
        let rec = |detail: String| StoreError::Record { path: self.path.clone(), id: cid.clone(), detail };
        let row = self.load_row(&cid)?;
        type Blobs = (String, String, Vec<u8>, Vec<u8>, Vec<u8>, Vec<u8>, Option<Vec<u8>>);
        let (station_toml, part_toml, config, result, form, executor, plausibility): Blobs = self
            .conn
            .query_row(
                "SELECT s.toml, p.toml, c.config, c.result, c.form, c.executor, c.plausibility FROM cycles c
                 JOIN presets s ON s.hash = c.station_preset JOIN presets p ON p.hash = c.part_preset WHERE c.id = ?1",
                [&cid],
                |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?, r.get(3)?, r.get(4)?, r.get(5)?, r.get(6)?)),
            )
            .map_err(|e| self.err(e))?;
        let (encoding, raw_bytes, data): (String, i64, Vec<u8>) = self
            .conn
            .query_row("SELECT encoding, raw_bytes, data FROM events WHERE cycle_id = ?1", [&cid], |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?)))
            .map_err(|e| self.err(e))?;
        if encoding != codec::EVENTS_ENCODING {
            return Err(rec(format!("its event stream is encoded as {encoding:?}, which this ringcenter does not read")));
        }
        let events_cbor = codec::decompress(&data, raw_bytes.max(0) as usize, "event stream").map_err(rec)?;
        let station = StationPreset::parse(&station_toml, &format!("the station preset of cycle {cid}")).map_err(|e| rec(e.to_string()))?;
        let part = PartPreset::parse(&part_toml, &format!("the part preset of cycle {cid}")).map_err(|e| rec(e.to_string()))?;
        let pushes = self.push_rows(&cid)?;
        let mut stmt = self.conn.prepare_cached("SELECT t_s, phase FROM phases WHERE cycle_id = ?1 ORDER BY seq").map_err(|e| self.err(e))?;
        let phases =
            stmt.query_map([&cid], |r| Ok((r.get(0)?, r.get(1)?))).map_err(|e| self.err(e))?.collect::<Result<Vec<_>, _>>().map_err(|e| self.err(e))?;
        let simulation = self.simulation(&cid, &rec)?;
        Ok(StoredCycle {
            station,
            part,
            config: codec::from_cbor(&config, "configuration").map_err(rec)?,
            result: codec::from_cbor(&result, "result").map_err(rec)?,
            log: codec::from_cbor(&events_cbor, "event stream").map_err(rec)?,
            form: codec::from_cbor(&form, "form map").map_err(rec)?,
            executor: codec::from_cbor(&executor, "executor figures").map_err(rec)?,
            plausibility: plausibility.map(|b| codec::from_cbor(&b, "plausibility figures")).transpose().map_err(rec)?,
            events_cbor,
            pushes,
            phases,
            simulation,
            row,
        })
    }

    fn push_rows(&self, cid: &str) -> Result<Vec<PushRow>, StoreError> {
        let mut stmt = self
            .conn
            .prepare_cached(
                "SELECT number, rule, planned_t_s, offset_before_m, direction_before_rad, distance_m, velocity_m_per_s, lead_angle_rad,
                 aim_off_axis_rad, detour_m, adaptation_planned_m, done_t_s, peak_force_n, remaining_gap_m, stroke_error_m, judged_t_s,
                 offset_after_m, direction_after_rad, angular_error_rad, mu_static, mu_static_planning, free_slide_m, adaptation_event,
                 adaptation_p_m FROM pushes WHERE cycle_id = ?1 ORDER BY number",
            )
            .map_err(|e| self.err(e))?;
        let rows = stmt
            .query_map([cid], |r| {
                Ok(PushRow {
                    number: r.get::<_, i64>(0)? as usize,
                    rule: r.get(1)?,
                    planned_t: r.get(2)?,
                    offset_before: r.get(3)?,
                    direction_before: r.get(4)?,
                    distance: r.get(5)?,
                    velocity: r.get(6)?,
                    lead_angle: r.get(7)?,
                    aim_off_axis: r.get(8)?,
                    detour: r.get(9)?,
                    adaptation_planned: r.get(10)?,
                    done_t: r.get(11)?,
                    peak_force: r.get(12)?,
                    remaining_gap: r.get(13)?,
                    stroke_error: r.get(14)?,
                    judged_t: r.get(15)?,
                    offset_after: r.get(16)?,
                    direction_after: r.get(17)?,
                    angular_error: r.get(18)?,
                    mu_static: r.get(19)?,
                    mu_static_planning: r.get(20)?,
                    free_slide: r.get(21)?,
                    adaptation_event: r.get(22)?,
                    adaptation_p: r.get(23)?,
                })
            })
            .map_err(|e| self.err(e))?
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| self.err(e))?;
        Ok(rows)
    }

    fn simulation(&self, cid: &str, rec: &dyn Fn(String) -> StoreError) -> Result<Option<StoredSimulation>, StoreError> {
        type Truth = (Option<String>, f64, f64, String, Vec<u8>, Vec<u8>, Option<Vec<u8>>, Option<String>);
        let truth: Option<Truth> = self
            .conn
            .query_row(
                "SELECT p.toml, t.placed_offset_m, t.placed_direction_rad, t.injections, t.initial_oracle, t.last_oracle, t.safety, c.seed
                 FROM sim_truth t JOIN cycles c ON c.id = t.cycle_id LEFT JOIN presets p ON p.hash = t.true_part_preset WHERE t.cycle_id = ?1",
                [cid],
                |r| Ok((r.get(0)?, r.get(1)?, r.get(2)?, r.get(3)?, r.get(4)?, r.get(5)?, r.get(6)?, r.get(7)?)),
            )
            .optional()
            .map_err(|e| self.err(e))?;
        let Some((true_part, offset, direction, injections, initial, last, safety, seed)) = truth else { return Ok(None) };
        let mut stmt = self
            .conn
            .prepare_cached(
                "SELECT number, before_x_m, before_y_m, after_x_m, after_y_m, overshoot, angular_error_rad FROM sim_pushes WHERE cycle_id = ?1 ORDER BY number",
            )
            .map_err(|e| self.err(e))?;
        let pushes = stmt
            .query_map([cid], |r| {
                Ok(PushTruth {
                    number: r.get::<_, i64>(0)? as usize,
                    before: [r.get(1)?, r.get(2)?],
                    after: [r.get(3)?, r.get(4)?],
                    overshoot: r.get::<_, i64>(5)? != 0,
                    angular_error: r.get(6)?,
                })
            })
            .map_err(|e| self.err(e))?
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| self.err(e))?;
        let seed = seed.ok_or_else(|| rec("a simulated cycle without its seed".into()))?;
        Ok(Some(StoredSimulation {
            seed: seed.parse().map_err(|_| rec(format!("seed {seed:?} is not a number")))?,
            offset,
            direction,
            true_part: true_part.map(|t| PartPreset::parse(&t, &format!("the true part preset of cycle {cid}"))).transpose().map_err(|e| rec(e.to_string()))?,
            injections: injections.split_whitespace().map(|s| s.parse::<Injection>()).collect::<Result<Vec<_>, _>>().map_err(rec)?,
            initial: codec::from_cbor(&initial, "initial truth").map_err(rec)?,
            last: codec::from_cbor(&last, "final truth").map_err(rec)?,
            pushes,
            safety: safety.map(|s| codec::from_cbor(&s, "safety record")).transpose().map_err(rec)?,
        }))
    }

    /// The description of each part preset `rows` refer to, by the preset's hash.
    pub fn part_descriptions(&self, rows: &[CycleRow]) -> Result<std::collections::HashMap<String, String>, StoreError> {
        let mut out = std::collections::HashMap::new();
        for r in rows {
            if out.contains_key(&r.part_preset) {
                continue;
            }
            let toml: String = self.conn.query_row("SELECT toml FROM presets WHERE hash = ?1", [&r.part_preset], |q| q.get(0)).map_err(|e| self.err(e))?;
            let part = PartPreset::parse(&toml, &format!("the part preset {}", r.part)).map_err(|e| StoreError::Record {
                path: self.path.clone(),
                id: r.id.clone(),
                detail: e.to_string(),
            })?;
            out.insert(r.part_preset.clone(), part.description);
        }
        Ok(out)
    }

    /// `PRAGMA integrity_check`: "ok", or what is wrong.
    pub fn integrity_check(&self) -> Result<String, StoreError> {
        let mut stmt = self.conn.prepare("PRAGMA integrity_check").map_err(|e| self.err(e))?;
        let lines = stmt.query_map([], |r| r.get::<_, String>(0)).map_err(|e| self.err(e))?.collect::<Result<Vec<_>, _>>().map_err(|e| self.err(e))?;
        Ok(lines.join("; "))
    }

    /// The connection, for queries this module does not offer (tests, tools).
    pub fn connection(&self) -> &Connection {
        &self.conn
    }
}

/// Every row of `p` inside `tx`; the cycle's id is allotted here, under the write lock.
fn write(tx: &rusqlite::Transaction, p: &Prepared) -> rusqlite::Result<CycleId> {
    let ms = p.ended as u64;
    let last: Option<String> = tx.query_row(
        "SELECT max(id) FROM cycles WHERE id >= ?1 AND id < ?2",
        params![CycleId::first_of(ms).to_string(), CycleId::first_of(ms + 1).to_string()],
        |r| r.get(0),
    )?;
    let sequence = match last.as_deref().map(CycleId::parse) {
        None => 0,
        Some(Ok(id)) => {
            id.sequence().checked_add(1).ok_or_else(|| rusqlite::Error::ToSqlConversionFailure("more than 65536 cycles ended in one millisecond".into()))?
        }
        Some(Err(e)) => return Err(rusqlite::Error::ToSqlConversionFailure(e.into())),
    };
    let id = CycleId::new(ms, sequence, p.content_hash);
    let ids = id.to_string();
    let mut preset = tx.prepare_cached("INSERT OR IGNORE INTO presets (hash, kind, name, toml) VALUES (?1, ?2, ?3, ?4)")?;
    for row in [Some(&p.station), Some(&p.part), p.truth.as_ref().and_then(|t| t.true_part.as_ref())].into_iter().flatten() {
        preset.execute(params![row.hash, row.kind, row.name, row.toml])?;
    }
    let (initial_offset, initial_direction, initial_std) = match p.initial {
        Some((o, d, s)) => (Some(o), Some(d), Some(s)),
        None => (None, None, None),
    };
    tx.prepare_cached(
        "INSERT INTO cycles (id, station, station_preset, part, part_preset, part_serial, started_utc, ended_utc, cycle_time_s,
         total_time_s, wall_time_s, software, config_hash, config, tolerance_m, part_radius_m, timeout_s, max_pushes, simulated, seed,
         verdict, decided_by, fault, initial_offset_m, initial_direction_rad, initial_offset_std_m, final_offset_m, final_direction_rad,
         final_offset_u_m, pushes, result, form, executor, plausibility)
         VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20, ?21, ?22, ?23, ?24, ?25,
                 ?26, ?27, ?28, ?29, ?30, ?31, ?32, ?33, ?34)",
    )?
    .execute(params![
        ids,
        p.station.name,
        p.station.hash,
        p.part.name,
        p.part.hash,
        p.serial,
        utc::format(p.started),
        utc::format(p.ended),
        p.cycle_time,
        p.total_time,
        p.wall_time,
        p.software,
        p.config_hash,
        p.config,
        p.tolerance,
        p.part_radius,
        p.timeout,
        p.max_pushes as i64,
        i64::from(p.truth.is_some()),
        p.seed.map(|s| s.to_string()),
        p.verdict,
        p.decided_by,
        p.fault,
        initial_offset,
        initial_direction,
        initial_std,
        p.final_offset,
        p.final_direction,
        p.final_u,
        p.pushes as i64,
        p.result,
        p.form,
        p.executor,
        p.plausibility,
    ])?;
    let mut push = tx.prepare_cached(
        "INSERT INTO pushes VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20, ?21, ?22,
         ?23, ?24, ?25)",
    )?;
    for r in &p.push_rows {
        push.execute(params![
            ids,
            r.number as i64,
            r.rule,
            r.planned_t,
            r.offset_before,
            r.direction_before,
            r.distance,
            r.velocity,
            r.lead_angle,
            r.aim_off_axis,
            r.detour,
            r.adaptation_planned,
            r.done_t,
            r.peak_force,
            r.remaining_gap,
            r.stroke_error,
            r.judged_t,
            r.offset_after,
            r.direction_after,
            r.angular_error,
            r.mu_static,
            r.mu_static_planning,
            r.free_slide,
            r.adaptation_event,
            r.adaptation_p,
        ])?;
    }
    let mut phase = tx.prepare_cached("INSERT INTO phases VALUES (?1, ?2, ?3, ?4)")?;
    for (i, (t, name)) in p.phases.iter().enumerate() {
        phase.execute(params![ids, i as i64, t, name])?;
    }
    if let Some(f) = &p.feedforward {
        tx.prepare_cached("INSERT INTO feedforward VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)")?.execute(params![
            ids,
            f.error,
            f.points.map(|n| n as i64),
            f.filter,
            f.mmc_radius,
            f.mmc_about_centre,
            f.runout_amplitude,
            f.runout_upr
        ])?;
        let mut round = tx.prepare_cached("INSERT INTO roundness VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9)")?;
        for (name, v) in &f.roundness {
            round.execute(params![ids, name, v[0], v[1], v[2], v[3], v[4], v[5], v[6]])?;
        }
        let mut harm = tx.prepare_cached("INSERT INTO harmonics VALUES (?1, ?2, ?3, ?4)")?;
        for (upr, a, ph) in &f.harmonics {
            harm.execute(params![ids, *upr as i64, a, ph])?;
        }
    }
    tx.prepare_cached("INSERT INTO events VALUES (?1, ?2, ?3, ?4, ?5)")?.execute(params![
        ids,
        codec::EVENTS_ENCODING,
        p.event_count as i64,
        p.events_raw_bytes as i64,
        p.events
    ])?;
    if let Some(t) = &p.truth {
        tx.prepare_cached("INSERT INTO sim_truth VALUES (?1, 1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11)")?.execute(params![
            ids,
            t.true_part.as_ref().map(|r| r.hash.clone()),
            t.placed_offset,
            t.placed_direction,
            t.injections,
            t.final_offset_true,
            t.max_radius_true,
            t.overshoots as i64,
            t.initial_oracle,
            t.last_oracle,
            t.safety,
        ])?;
        let mut sp = tx.prepare_cached("INSERT INTO sim_pushes VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8)")?;
        for q in &t.pushes {
            sp.execute(params![ids, q.number as i64, q.before[0], q.before[1], q.after[0], q.after[1], i64::from(q.overshoot), q.angular_error])?;
        }
    }
    tx.execute(schema::DRIFT_FIGURES, [&ids])?;
    Ok(id)
}

/// A simulated cycle's inputs and truth, read back.
#[derive(Debug, Clone, PartialEq)]
pub struct StoredSimulation {
    pub seed: u64,
    pub offset: f64,
    pub direction: f64,
    pub true_part: Option<PartPreset>,
    pub injections: Vec<Injection>,
    pub initial: Oracle,
    pub last: Oracle,
    pub pushes: Vec<PushTruth>,
    pub safety: Option<SafetyRecord>,
}

/// Everything a store keeps of one cycle.
#[derive(Debug, Clone)]
pub struct StoredCycle {
    pub row: CycleRow,
    pub station: StationPreset,
    pub part: PartPreset,
    pub config: CycleConfig,
    pub result: CycleResult,
    pub log: EventLog,
    /// The event stream's CBOR as recorded (what replay compares byte for byte).
    pub events_cbor: Vec<u8>,
    pub form: FormMap,
    pub executor: ExecutorStats,
    /// None for a cycle kept before schema version 3.
    pub plausibility: Option<Plausibility>,
    pub pushes: Vec<PushRow>,
    pub phases: Vec<(f64, String)>,
    pub simulation: Option<StoredSimulation>,
}

impl StoredCycle {
    /// What ran on the twin and what it produced, rebuilt from the record alone (the run
    /// report renders from these). None for a cycle of a real station.
    pub fn run(&self) -> Option<(RunSpec, RunOutcome)> {
        let s = self.simulation.as_ref()?;
        let spec = RunSpec {
            station: self.station.clone(),
            part: self.part.clone(),
            true_part: s.true_part.clone(),
            config: self.config.clone(),
            seed: s.seed,
            offset: s.offset,
            direction: s.direction,
            pacing: Pacing::default(),
            injections: s.injections.clone(),
        };
        let out = RunOutcome {
            result: self.result.clone(),
            log: self.log.clone(),
            pushes: s.pushes.clone(),
            initial: s.initial,
            last: s.last,
            form: self.form.clone(),
            wall_time: self.row.wall_time,
            executor: self.executor,
            // Not recorded before schema version 3: zeros there stand for "not recorded" (a
            // replay computes them again).
            plausibility: self.plausibility.unwrap_or_default().margins,
            probe_spikes: self.plausibility.unwrap_or_default().probe_spikes,
            safety: s.safety.clone(),
        };
        Some((spec, out))
    }
}

#[cfg(test)]
pub(crate) mod tests_support {
    use super::*;

    /// A cycle's figures for unit tests.
    pub fn row() -> CycleRow {
        CycleRow {
            id: "01MA1RWDN3000235SM2C6GAE5Y".into(),
            station: "thesis-prototype".into(),
            part: "thesis-part-1".into(),
            part_preset: String::new(),
            serial: Some("SN-1".into()),
            started_utc: "2026-12-17T10:31:04.717Z".into(),
            ended_utc: "2026-12-17T10:31:05.123Z".into(),
            cycle_time: 10.96,
            total_time: 14.51,
            wall_time: 0.41,
            software: "ringcenter 0.1.0".into(),
            config_hash: "0a13e70d2151".into(),
            tolerance: 2.5e-6,
            part_radius: 0.06195,
            timeout: 60.0,
            max_pushes: 60,
            simulated: true,
            seed: Some(1),
            verdict: Evaluation::Ok,
            decided_by: "centred_within_tolerance".into(),
            fault: None,
            initial_offset: Some(7.8e-3),
            initial_offset_std: Some(5.3e-6),
            final_offset: Some(3.0e-7),
            final_direction: Some(-1.65),
            final_offset_u: Some(2.4e-7),
            pushes: 3,
            friction: Some(0.155),
            adaptation_p: Some(4.4e-7),
            ront: Some(2.7e-6),
            mmc_radius: Some(0.0619513),
            final_offset_true: Some(3.5e-7),
        }
    }
}
