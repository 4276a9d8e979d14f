//! The store's tables and their migrations. The schema version is SQLite's `user_version`; a
//! store is brought from whatever version it has to [`VERSION`] in one transaction when it is
//! opened, and a store newer than this software is refused, never touched. Units are SI and
//! in the column names (docs/records.md has every column).

use rusqlite::{Connection, Transaction};

/// The schema version this software writes.
pub const VERSION: i64 = 3;

/// Migration `k` brings version `k` to `k + 1`.
const MIGRATIONS: [&str; VERSION as usize] = [V1, V2, V3];

/// Version 1: one record per cycle, as the issue that built the store listed it.
const V1: &str = "
CREATE TABLE presets (
    hash TEXT PRIMARY KEY,
    kind TEXT NOT NULL CHECK (kind IN ('station', 'part')),
    name TEXT NOT NULL,
    toml TEXT NOT NULL
) STRICT;

CREATE TABLE cycles (
    id TEXT PRIMARY KEY,
    station TEXT NOT NULL,
    station_preset TEXT NOT NULL REFERENCES presets (hash),
    part TEXT NOT NULL,
    part_preset TEXT NOT NULL REFERENCES presets (hash),
    part_serial TEXT,
    started_utc TEXT NOT NULL,
    ended_utc TEXT NOT NULL,
    cycle_time_s REAL NOT NULL,
    total_time_s REAL NOT NULL,
    wall_time_s REAL NOT NULL,
    software TEXT NOT NULL,
    config_hash TEXT NOT NULL,
    config BLOB NOT NULL,
    tolerance_m REAL NOT NULL,
    part_radius_m REAL NOT NULL,
    timeout_s REAL NOT NULL,
    max_pushes INTEGER NOT NULL,
    simulated INTEGER NOT NULL CHECK (simulated IN (0, 1)),
    seed TEXT,
    verdict TEXT NOT NULL CHECK (verdict IN ('ok', 'not_ok', 'not_decidable')),
    decided_by TEXT NOT NULL,
    fault TEXT,
    initial_offset_m REAL,
    initial_direction_rad REAL,
    initial_offset_std_m REAL,
    final_offset_m REAL,
    final_direction_rad REAL,
    final_offset_u_m REAL,
    pushes INTEGER NOT NULL,
    result BLOB NOT NULL,
    form BLOB NOT NULL,
    executor BLOB NOT NULL
) STRICT;

CREATE INDEX cycles_by_part ON cycles (part, id);
CREATE INDEX cycles_by_end ON cycles (ended_utc);

CREATE TABLE pushes (
    cycle_id TEXT NOT NULL REFERENCES cycles (id),
    number INTEGER NOT NULL,
    rule TEXT NOT NULL,
    planned_t_s REAL NOT NULL,
    offset_before_m REAL NOT NULL,
    direction_before_rad REAL NOT NULL,
    distance_m REAL NOT NULL,
    velocity_m_per_s REAL NOT NULL,
    lead_angle_rad REAL NOT NULL,
    aim_off_axis_rad REAL NOT NULL,
    detour_m REAL NOT NULL,
    adaptation_planned_m REAL NOT NULL,
    done_t_s REAL,
    peak_force_n REAL,
    remaining_gap_m REAL,
    stroke_error_m REAL,
    judged_t_s REAL,
    offset_after_m REAL,
    direction_after_rad REAL,
    angular_error_rad REAL,
    mu_static REAL,
    mu_static_planning REAL,
    free_slide_m REAL,
    adaptation_event TEXT,
    adaptation_p_m REAL,
    PRIMARY KEY (cycle_id, number)
) STRICT, WITHOUT ROWID;

CREATE TABLE phases (
    cycle_id TEXT NOT NULL REFERENCES cycles (id),
    seq INTEGER NOT NULL,
    t_s REAL NOT NULL,
    phase TEXT NOT NULL,
    PRIMARY KEY (cycle_id, seq)
) STRICT, WITHOUT ROWID;

CREATE TABLE feedforward (
    cycle_id TEXT PRIMARY KEY REFERENCES cycles (id),
    error TEXT,
    points INTEGER,
    filter TEXT,
    mmc_radius_m REAL,
    mmc_about_centre_m REAL,
    runout_amplitude_m REAL,
    runout_upr REAL
) STRICT;

CREATE TABLE roundness (
    cycle_id TEXT NOT NULL REFERENCES cycles (id),
    reference TEXT NOT NULL CHECK (reference IN ('LSC', 'MZC', 'MCC', 'MIC')),
    centre_x_m REAL NOT NULL,
    centre_y_m REAL NOT NULL,
    radius_m REAL NOT NULL,
    ront_m REAL NOT NULL,
    ronp_m REAL NOT NULL,
    ronv_m REAL NOT NULL,
    ronq_m REAL NOT NULL,
    PRIMARY KEY (cycle_id, reference)
) STRICT, WITHOUT ROWID;

CREATE TABLE harmonics (
    cycle_id TEXT NOT NULL REFERENCES cycles (id),
    upr INTEGER NOT NULL,
    amplitude_m REAL NOT NULL,
    phase_rad REAL NOT NULL,
    PRIMARY KEY (cycle_id, upr)
) STRICT, WITHOUT ROWID;

CREATE TABLE events (
    cycle_id TEXT PRIMARY KEY REFERENCES cycles (id),
    encoding TEXT NOT NULL,
    count INTEGER NOT NULL,
    raw_bytes INTEGER NOT NULL,
    data BLOB NOT NULL
) STRICT;

CREATE TABLE sim_truth (
    cycle_id TEXT PRIMARY KEY REFERENCES cycles (id),
    simulated_truth INTEGER NOT NULL CHECK (simulated_truth = 1),
    true_part_preset TEXT REFERENCES presets (hash),
    placed_offset_m REAL NOT NULL,
    placed_direction_rad REAL NOT NULL,
    injections TEXT NOT NULL,
    final_offset_true_m REAL NOT NULL,
    max_radius_true_m REAL NOT NULL,
    overshoots INTEGER NOT NULL,
    initial_oracle BLOB NOT NULL,
    last_oracle BLOB NOT NULL,
    safety BLOB
) STRICT;

CREATE TABLE sim_pushes (
    cycle_id TEXT NOT NULL REFERENCES cycles (id),
    number INTEGER NOT NULL,
    before_x_m REAL NOT NULL,
    before_y_m REAL NOT NULL,
    after_x_m REAL NOT NULL,
    after_y_m REAL NOT NULL,
    overshoot INTEGER NOT NULL,
    angular_error_rad REAL NOT NULL,
    PRIMARY KEY (cycle_id, number)
) STRICT, WITHOUT ROWID;
";

/// The per-cycle drift figures from the cycle's pushes: the mean of its live friction
/// estimates and the adaptation's offset P after its last judged push. One text for the
/// version-2 migration and for every cycle recorded since, so both carry the same values.
macro_rules! drift_figures {
    () => {
        "friction_mu_static = (SELECT avg(mu_static) FROM pushes WHERE pushes.cycle_id = cycles.id),
         adaptation_p_m = (SELECT adaptation_p_m FROM pushes
                           WHERE pushes.cycle_id = cycles.id AND adaptation_p_m IS NOT NULL
                           ORDER BY number DESC LIMIT 1)"
    };
}

/// Version 2: the figures drift tracking follows, per cycle, filled in for the cycles already
/// kept; and an index for the per-station, per-part series.
const V2: &str = concat!(
    "ALTER TABLE cycles ADD COLUMN friction_mu_static REAL;
     ALTER TABLE cycles ADD COLUMN adaptation_p_m REAL;
     UPDATE cycles SET ",
    drift_figures!(),
    ";
     CREATE INDEX cycles_by_station_part ON cycles (station, part, id);"
);

/// Version 3: how close the cycle's readings came to each plausibility bound and how many probe
/// readings it rejected (CBOR of `record::Plausibility`). The cycles kept before have none:
/// their readings were not checked against these bounds when they ran.
const V3: &str = "ALTER TABLE cycles ADD COLUMN plausibility BLOB;";

/// Fills in the drift figures of cycle `?1` once its pushes are written.
pub const DRIFT_FIGURES: &str = concat!("UPDATE cycles SET ", drift_figures!(), " WHERE id = ?1");

pub fn version(conn: &Connection) -> rusqlite::Result<i64> {
    conn.query_row("PRAGMA user_version", [], |r| r.get(0))
}

/// Bring the store from `from` to `to` (both at most [`VERSION`]) inside `tx`.
pub fn migrate(tx: &Transaction, from: i64, to: i64) -> rusqlite::Result<()> {
    for v in from..to {
        tx.execute_batch(MIGRATIONS[v as usize])?;
    }
    // PRAGMA takes no parameters; `to` is one of our own constants.
    tx.execute_batch(&format!("PRAGMA user_version = {to}"))
}
