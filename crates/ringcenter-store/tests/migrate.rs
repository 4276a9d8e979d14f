//! The schema from an empty file and from each older version, and a store newer than the
//! software refused untouched.

mod common;

use ringcenter_store::schema::{self, VERSION};
use ringcenter_store::{Filter, NewCycle, Store, StoreError};
use rusqlite::Connection;
use std::path::Path;

fn tables(path: &Path) -> Vec<String> {
    let c = Connection::open(path).unwrap();
    let mut s = c.prepare("SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name").unwrap();
    s.query_map([], |r| r.get(0)).unwrap().collect::<Result<_, _>>().unwrap()
}

#[test]
fn a_new_file_and_an_empty_database_get_the_current_schema() {
    let dir = common::scratch();
    let fresh = dir.path().join("new.sqlite");
    assert_eq!(Store::open(&fresh).unwrap().schema_version().unwrap(), VERSION);
    let empty = dir.path().join("empty.sqlite");
    Connection::open(&empty).unwrap().execute_batch("CREATE TABLE unrelated (x); DROP TABLE unrelated;").unwrap();
    assert_eq!(Store::open_existing(&empty).unwrap().schema_version().unwrap(), VERSION);
    assert_eq!(tables(&fresh), tables(&empty));
    assert!(tables(&fresh).contains(&"sim_truth".to_string()));
}

/// A store at `version` holding what a writer of that version wrote: the current store's rows,
/// each table's columns that the older schema has.
fn older_copy(current: &Path, older: &Path, version: i64) {
    let mut c = Connection::open(older).unwrap();
    let tx = c.transaction().unwrap();
    schema::migrate(&tx, 0, version).unwrap();
    tx.commit().unwrap();
    c.execute("ATTACH DATABASE ?1 AS cur", [current.to_str().unwrap()]).unwrap();
    let names: Vec<String> = {
        let mut s = c.prepare("SELECT name FROM main.sqlite_master WHERE type = 'table'").unwrap();
        s.query_map([], |r| r.get(0)).unwrap().collect::<Result<_, _>>().unwrap()
    };
    // Parents before children (foreign keys).
    let order = |n: &str| match n {
        "presets" => 0,
        "cycles" => 1,
        _ => 2,
    };
    let mut names = names;
    names.sort_by_key(|n| order(n));
    for t in names {
        let cols: Vec<String> = {
            let mut s = c.prepare(&format!("PRAGMA main.table_info({t})")).unwrap();
            s.query_map([], |r| r.get(1)).unwrap().collect::<Result<_, _>>().unwrap()
        };
        let cols = cols.join(", ");
        c.execute_batch(&format!("INSERT INTO main.{t} ({cols}) SELECT {cols} FROM cur.{t}")).unwrap();
    }
}

#[test]
fn each_older_version_migrates_with_its_cycles_whole() {
    let dir = common::scratch();
    let current = dir.path().join("current.sqlite");
    {
        let mut store = Store::open(&current).unwrap();
        for (k, seed) in [1u64, 6].into_iter().enumerate() {
            let spec = common::spec("thesis-part-1", seed);
            let out = common::run(&spec);
            store.record(&NewCycle::of_run(&spec, &out, None, common::CLOCK + k as i64)).unwrap();
        }
    }
    let now = Store::open_existing(&current).unwrap().cycles(&Filter::default()).unwrap();
    assert!(now.iter().all(|r| r.friction.is_some() && r.adaptation_p.is_some()));
    for version in 1..VERSION {
        let older = dir.path().join(format!("v{version}.sqlite"));
        older_copy(&current, &older, version);
        assert_eq!(schema::version(&Connection::open(&older).unwrap()).unwrap(), version);
        let store = Store::open_existing(&older).unwrap();
        assert_eq!(store.schema_version().unwrap(), VERSION);
        // Version 2's drift figures are filled in from the cycles' pushes, as recorded ones are.
        assert_eq!(store.cycles(&Filter::default()).unwrap(), now, "from version {version}");
        for r in &now {
            let cycle = store.load(&r.id).unwrap();
            assert_eq!(cycle.pushes.len(), r.pushes);
        }
        assert_eq!(store.integrity_check().unwrap(), "ok");
    }
}

#[test]
fn a_store_of_a_newer_schema_is_refused_and_left_as_it_is() {
    let dir = common::scratch();
    let path = dir.path().join("newer.sqlite");
    drop(Store::open(&path).unwrap());
    Connection::open(&path).unwrap().execute_batch(&format!("PRAGMA user_version = {}", VERSION + 7)).unwrap();
    for e in [Store::open(&path).err().unwrap(), Store::open_existing(&path).err().unwrap()] {
        assert!(matches!(e, StoreError::TooNew { found, .. } if found == VERSION + 7), "{e}");
        assert!(e.to_string().contains("newer ringcenter"), "{e}");
    }
    assert_eq!(schema::version(&Connection::open(&path).unwrap()).unwrap(), VERSION + 7);
}
