//! Nothing lost: a writing process killed with SIGKILL at random points, again and again, leaves
//! a store that passes SQLite's integrity check, holds every cycle it reported finished whole,
//! and shows no partial cycle; readers read while the writer writes; places that cannot be
//! written are a clear error at start, a full store one at the cycle's end.

mod common;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use ringcenter_store::record::{phases, push_rows};
use ringcenter_store::{export, Filter, NewCycle, Prepared, Store, StoreError};
use std::collections::BTreeSet;
use std::io::{BufRead, BufReader};
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const CHILD: &str = "RINGCENTER_STORE_KILL_CHILD";
const KILLS: usize = 50;

/// Run as the writing process when the parent test starts this binary with `CHILD` set: record
/// the source store's cycle again and again, saying `begin N` before it encodes a cycle,
/// `writing` before its transaction and `done ID` once that is committed.
#[test]
fn kill_child_writer() {
    let Ok(args) = std::env::var(CHILD) else { return };
    let (source, target, first) = {
        let mut a = args.split('|');
        (a.next().unwrap().to_string(), a.next().unwrap().to_string(), a.next().unwrap().parse::<i64>().unwrap())
    };
    let src = Store::open_existing(Path::new(&source)).unwrap();
    let row = src.cycles(&Filter::default()).unwrap().remove(0);
    let (spec, out) = src.load(&row.id).unwrap().run().unwrap();
    let mut store = Store::open(Path::new(&target)).unwrap();
    for i in 0.. {
        println!("begin {i}");
        let serial = format!("K{}", first + i);
        let prepared = Prepared::new(&NewCycle::of_run(&spec, &out, Some(&serial), common::CLOCK + first + i)).unwrap();
        println!("writing");
        let id = store.insert(&prepared).unwrap();
        println!("done {id}");
    }
}

/// Every cycle in the store is whole (all its rows, decodable, consistent with its event stream)
/// and no row belongs to a cycle that is not there.
fn check_whole(store: &Store, checked: &mut BTreeSet<String>) -> usize {
    assert_eq!(store.integrity_check().unwrap(), "ok");
    for table in ["pushes", "phases", "feedforward", "roundness", "harmonics", "events", "sim_truth", "sim_pushes"] {
        let orphans: i64 =
            store.connection().query_row(&format!("SELECT count(*) FROM {table} WHERE cycle_id NOT IN (SELECT id FROM cycles)"), [], |r| r.get(0)).unwrap();
        assert_eq!(orphans, 0, "rows of a cycle that is not there in {table}");
    }
    let rows = store.cycles(&Filter::default()).unwrap();
    for r in &rows {
        if checked.insert(r.id.clone()) {
            let c = store.load(&r.id).unwrap();
            assert_eq!(c.pushes, push_rows(&c.log), "{}", r.id);
            assert_eq!(c.phases, phases(&c.log), "{}", r.id);
            assert_eq!(c.pushes.len(), r.pushes);
            assert!(c.simulation.is_some() && r.ront.is_some());
        }
    }
    rows.len()
}

#[test]
fn a_writer_killed_at_random_points_loses_nothing_it_reported_and_leaves_nothing_partial() {
    let dir = common::scratch();
    let source = dir.path().join("source.sqlite");
    let target = dir.path().join("target.sqlite");
    {
        let spec = common::spec("thesis-part-1", 1);
        let out = common::run(&spec);
        Store::open(&source).unwrap().record(&NewCycle::of_run(&spec, &out, None, common::CLOCK)).unwrap();
    }
    let mut rng = ChaCha8Rng::seed_from_u64(16);
    let mut reported: BTreeSet<String> = BTreeSet::new();
    let mut checked = BTreeSet::new();
    let (mut inside_transaction, mut reads) = (0, 0);
    let mut next = 0i64;
    for _ in 0..KILLS {
        let mut child = Command::new(std::env::current_exe().unwrap())
            .args(["--exact", "kill_child_writer", "--nocapture", "--test-threads=1"])
            .env(CHILD, format!("{}|{}|{next}", source.display(), target.display()))
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        // Kill once the writer is writing, a random while into it.
        let lines = BufReader::new(child.stdout.take().unwrap());
        let wait = Duration::from_millis(rng.gen_range(0..60));
        let (tx, rx) = std::sync::mpsc::channel();
        let reader = std::thread::spawn(move || {
            for l in lines.lines().map_while(Result::ok) {
                if tx.send(l).is_err() {
                    break;
                }
            }
        });
        let mut seen = Vec::new();
        let start = Instant::now();
        let mut begun: Option<Instant> = None;
        loop {
            match rx.recv_timeout(Duration::from_millis(1)) {
                Ok(l) => {
                    if begun.is_none() && l.starts_with("begin") {
                        begun = Some(Instant::now());
                    }
                    seen.push(l);
                }
                Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {}
                Err(_) => break,
            }
            if begun.is_some_and(|b| b.elapsed() >= wait) {
                break;
            }
            assert!(start.elapsed() < Duration::from_secs(60), "the writer never started writing");
            // Readers work while the writer writes.
            if target.exists() && seen.len() % 4 == 1 {
                if let Ok(store) = Store::open_existing(&target) {
                    let rows = store.cycles(&Filter::default()).unwrap();
                    let _ = export::json::document(&rows);
                    reads += 1;
                }
            }
        }
        child.kill().unwrap(); // SIGKILL
        child.wait().unwrap();
        reader.join().unwrap();
        seen.extend(rx.try_iter());
        let done: Vec<&str> = seen.iter().filter_map(|l| l.strip_prefix("done ")).collect();
        // Killed between `writing` and `done`: inside the transaction or its commit.
        let in_transaction = seen.last().is_some_and(|l| l == "writing");
        inside_transaction += usize::from(in_transaction);
        let before = checked.len();
        reported.extend(done.iter().map(|s| s.to_string()));
        next += seen.iter().filter(|l| l.starts_with("begin")).count() as i64;
        let store = Store::open_existing(&target).unwrap();
        let n = check_whole(&store, &mut checked);
        let ids: BTreeSet<String> = store.cycles(&Filter::default()).unwrap().into_iter().map(|r| r.id).collect();
        assert!(reported.is_subset(&ids), "a cycle reported finished is missing");
        // Besides the reported ones, at most the cycle whose transaction the kill interrupted is
        // there: whole if its commit got through, else not at all.
        let unreported = n - reported.len();
        assert!(unreported == 0 || (in_transaction && unreported == 1 && n == before + done.len() + 1), "{n} cycles, {} reported", reported.len());
        reported.extend(ids.difference(&reported.clone()).cloned().collect::<Vec<_>>());
    }
    eprintln!(
        "{KILLS} kills: {} cycles recorded, every one reported finished there and whole, none partial; {inside_transaction} kills inside a transaction; {reads} reads by another process while it wrote",
        reported.len()
    );
    assert!(inside_transaction >= KILLS / 5, "only {inside_transaction} of {KILLS} kills landed inside a transaction");
}

#[test]
fn places_that_cannot_be_written_are_a_clear_error_at_start() {
    let dir = common::scratch();
    let cases = [
        (Path::new("/proc/ringcenter-store-test.sqlite").to_path_buf(), "/proc/ringcenter-store-test.sqlite"),
        (dir.path().join("no/such/folder/c.sqlite"), "does not exist"),
        (dir.path().to_path_buf(), "is a folder"),
    ];
    for (path, says) in cases {
        let e = Store::open(&path).err().unwrap_or_else(|| panic!("{} opened", path.display()));
        assert!(matches!(e, StoreError::Open { .. }), "{e:?}");
        assert!(e.to_string().contains(says), "{e}");
    }
    let junk = dir.path().join("junk.sqlite");
    std::fs::write(&junk, "not a database, a text file that happens to end in .sqlite\n".repeat(100)).unwrap();
    let e = Store::open(&junk).err().unwrap();
    assert!(matches!(e, StoreError::Open { .. }) && e.to_string().contains("junk.sqlite"), "{e}");
    let e = Store::open_existing(&dir.path().join("absent.sqlite")).err().unwrap();
    assert!(matches!(e, StoreError::Missing { .. }) && e.to_string().contains("absent.sqlite"), "{e}");
}

#[test]
fn a_full_store_is_a_clear_error_at_the_cycles_end_and_keeps_what_it_had() {
    let dir = common::scratch();
    let path = dir.path().join("full.sqlite");
    let spec = common::spec("thesis-part-1", 2);
    let out = common::run(&spec);
    let mut store = Store::open(&path).unwrap();
    store.record(&NewCycle::of_run(&spec, &out, None, common::CLOCK)).unwrap();
    // SQLite's own limit on the file's pages is the disk-full condition SQLite reports
    // (SQLITE_FULL) on every platform: hold the file at its size.
    let pages: i64 = store.connection().query_row("PRAGMA page_count", [], |r| r.get(0)).unwrap();
    store.connection().query_row(&format!("PRAGMA max_page_count = {pages}"), [], |r| r.get::<_, i64>(0)).unwrap();
    let e = store.record(&NewCycle::of_run(&spec, &out, None, common::CLOCK + 1)).err().unwrap();
    assert!(matches!(e, StoreError::Full { .. }), "{e:?}");
    assert!(e.to_string().contains("full.sqlite") && e.to_string().contains("not recorded"), "{e}");
    drop(store);
    let store = Store::open_existing(&path).unwrap();
    assert_eq!(check_whole(&store, &mut BTreeSet::new()), 1);
}

#[test]
fn readers_read_while_writers_write() {
    let dir = common::scratch();
    let path = dir.path().join("rw.sqlite");
    let spec = common::spec("thesis-part-1", 3);
    let out = common::run(&spec);
    Store::open(&path).unwrap();
    let stop = std::sync::atomic::AtomicBool::new(false);
    std::thread::scope(|s| {
        let writer = s.spawn(|| {
            let mut store = Store::open(&path).unwrap();
            for i in 0..40 {
                store.record(&NewCycle::of_run(&spec, &out, None, common::CLOCK + i)).unwrap();
            }
            stop.store(true, std::sync::atomic::Ordering::SeqCst);
        });
        let reader = s.spawn(|| {
            let store = Store::open_existing(&path).unwrap();
            let (mut reads, mut last) = (0, 0);
            while !stop.load(std::sync::atomic::Ordering::SeqCst) {
                let rows = store.cycles(&Filter::default()).unwrap();
                assert!(rows.len() >= last, "a reader saw cycles vanish");
                last = rows.len();
                if let Some(r) = rows.last() {
                    store.load(&r.id).unwrap();
                }
                let _ = export::dfq::dfq(&rows, &store.part_descriptions(&rows).unwrap());
                reads += 1;
            }
            reads
        });
        writer.join().unwrap();
        let reads = reader.join().unwrap();
        assert!(reads > 0);
    });
    assert_eq!(Store::open_existing(&path).unwrap().cycles(&Filter::default()).unwrap().len(), 40);
}
