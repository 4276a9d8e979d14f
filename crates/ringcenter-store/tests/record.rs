//! A cycle recorded and read back whole; ids; replay; the exports against the record.

mod common;

use ringcenter_store::export::{self, json::ResultsDocument, CycleLine};
use ringcenter_store::record::{phases, push_rows};
use ringcenter_store::{codec, replay::replay, CycleId, Filter, NewCycle, Store};

#[test]
fn a_cycle_reads_back_as_it_was_recorded_and_replays_exactly() {
    let spec = common::spec("thesis-part-1", 1);
    let out = common::run(&spec);
    let dir = common::scratch();
    let mut store = Store::open(&dir.path().join("c.sqlite")).unwrap();
    let id = store.record(&NewCycle::of_run(&spec, &out, Some("SN-1"), common::CLOCK)).unwrap();
    let back = store.load(&id.to_string()).unwrap();
    assert_eq!(back.log, out.log);
    assert_eq!(back.events_cbor, codec::to_cbor(&out.log).unwrap());
    assert_eq!(back.result, out.result);
    assert_eq!((&back.config, &back.station, &back.part, &back.form), (&spec.config, &spec.station, &spec.part, &out.form));
    assert_eq!(back.pushes, push_rows(&out.log));
    assert_eq!(back.phases, phases(&out.log));
    assert_eq!(back.pushes.len(), out.result.pushes);
    let (s2, o2) = back.run().unwrap();
    assert_eq!((s2.seed, s2.offset, s2.direction, &s2.injections), (spec.seed, spec.offset, spec.direction, &spec.injections));
    assert_eq!((&o2.pushes, o2.initial, o2.last, &o2.safety), (&out.pushes, out.initial, out.last, &out.safety));
    let r = &back.row;
    assert_eq!(
        (r.serial.as_deref(), r.ended_utc.as_str(), r.verdict, r.pushes),
        (Some("SN-1"), "2026-12-17T10:31:05.123Z", out.result.verdict, out.result.pushes)
    );
    assert_eq!((r.final_offset, r.final_offset_u), (out.result.final_offset_estimated, out.result.final_offset_uncertainty));
    assert_eq!(r.final_offset_true, Some(out.final_offset_true()));
    let rerun = replay(&back).unwrap();
    assert!(rerun.identical(), "{rerun:?}");
    assert_eq!(rerun.replayed_events, out.log.events.len());
}

#[test]
fn a_cycle_with_its_truth_apart_and_an_injected_fault_replays_exactly() {
    // The twin's part slides harder than the preset says, the probe is mis-calibrated by 6 um,
    // and the probe sticks at 9 s: the record keeps the true part, the configuration and the
    // injection, and the replay runs all three again.
    let mut spec = common::spec("thesis-part-1", 5);
    let mut truth = spec.part.clone();
    truth.mu_static *= 1.3;
    spec.true_part = Some(truth);
    spec.config.face_extension += 6e-6;
    spec.injections = vec!["probe-stuck@9".parse().unwrap()];
    let out = common::run(&spec);
    assert!(out.result.fault.is_some(), "the injection should stop the cycle");
    let dir = common::scratch();
    let mut store = Store::open(&dir.path().join("c.sqlite")).unwrap();
    let id = store.record(&NewCycle::of_run(&spec, &out, None, common::CLOCK)).unwrap();
    let back = store.load(&id.to_string()).unwrap();
    let sim = back.simulation.as_ref().unwrap();
    assert_eq!((&sim.true_part, &sim.injections), (&spec.true_part, &spec.injections));
    assert_eq!(back.row.fault.as_deref(), out.result.fault.as_ref().map(|f| f.name()));
    assert!(out.safety.is_some() && sim.safety == out.safety);
    let rerun = replay(&back).unwrap();
    assert!(rerun.identical(), "{rerun:?}");
}

#[test]
fn ids_sort_by_end_time_and_are_unique_and_deterministic() {
    let spec = common::spec("thesis-part-1", 3);
    let out = common::run(&spec);
    let dir = common::scratch();
    let (mut a, mut b) = (Store::open(&dir.path().join("a.sqlite")).unwrap(), Store::open(&dir.path().join("b.sqlite")).unwrap());
    let cycle = |t| NewCycle::of_run(&spec, &out, None, t);
    let first = a.record(&cycle(common::CLOCK)).unwrap();
    let same_ms = a.record(&cycle(common::CLOCK)).unwrap();
    let later = a.record(&cycle(common::CLOCK + 1)).unwrap();
    assert_eq!((first.time_ms(), first.sequence(), same_ms.sequence()), (common::CLOCK as u64, 0, 1));
    assert!(first < same_ms && same_ms < later);
    assert!(first.to_string() < same_ms.to_string() && same_ms.to_string() < later.to_string());
    // The same record at the same clock in another store gets the same id.
    assert_eq!(b.record(&cycle(common::CLOCK)).unwrap(), first);
    assert_eq!(CycleId::parse(&first.to_string()), Ok(first));
    assert_eq!(a.cycles(&Filter::default()).unwrap().iter().map(|r| r.id.clone()).collect::<Vec<_>>(), [first, same_ms, later].map(|i| i.to_string()));
}

#[test]
fn exports_carry_the_recorded_figures() {
    let dir = common::scratch();
    let mut store = Store::open(&dir.path().join("c.sqlite")).unwrap();
    for (k, seed) in [2u64, 4].into_iter().enumerate() {
        let spec = common::spec("thesis-part-1", seed);
        let out = common::run(&spec);
        store.record(&NewCycle::of_run(&spec, &out, Some(&format!("SN-{seed}")), common::CLOCK + 1000 * k as i64)).unwrap();
    }
    let rows = store.cycles(&Filter::default()).unwrap();
    // JSON: record -> export -> text -> parsed, the same figures (f64 exact).
    let text = serde_json::to_string(&export::json::document(&rows)).unwrap();
    let doc: ResultsDocument = serde_json::from_str(&text).unwrap();
    assert_eq!(doc, export::json::document(&rows));
    for (r, obj) in rows.iter().zip(&doc.results) {
        let m = &obj.result_meta_data;
        assert_eq!((&m.result_id, &m.part_id, &m.product_id, &m.creation_time), (&r.id, &r.serial, &r.part, &r.ended_utc));
        let value = |id: &str| obj.result_content.iter().find(|c| c.characteristic_identifier == id).unwrap();
        let ecc = value("final_eccentricity");
        assert_eq!(ecc.result_value, r.final_offset.map(|d| d * 1e3));
        assert_eq!(ecc.upper_tolerance_limit, Some(r.tolerance * 1e3));
        assert_eq!(value("ront_lsc").result_value, r.ront.map(|d| d * 1e3));
        assert_eq!(value("mmc_radius").result_value, r.mmc_radius.map(|d| d * 1e3));
        assert_eq!(value("cycle_time").result_value, Some(r.cycle_time));
        assert_eq!(value("push_count").result_value, Some(r.pushes as f64));
        assert!(obj.result_content.iter().all(|c| c.is_valid));
    }
    // CSV: one line per cycle with the same values.
    let mut csv = Vec::new();
    export::csv(&rows, &mut csv).unwrap();
    let lines: Vec<CycleLine> = csv::Reader::from_reader(&csv[..]).deserialize().collect::<Result<_, _>>().unwrap();
    assert_eq!(lines, rows.iter().map(CycleLine::from).collect::<Vec<_>>());
    // DFQ: the K-fields parsed back give the figures to their decimals.
    let dfq = export::dfq::dfq(&rows, &store.part_descriptions(&rows).unwrap());
    assert!(dfq.ends_with("\r\n") && dfq.is_ascii());
    let fields: Vec<(&str, &str)> = dfq.split("\r\n").filter(|l| !l.is_empty()).map(|l| l.split_once(' ').unwrap()).collect();
    let get = |k: &str| fields.iter().filter(|(key, _)| *key == k).map(|(_, v)| *v).collect::<Vec<_>>();
    assert_eq!(get("K0100"), ["5"]);
    assert_eq!(get("K1001/1"), ["thesis-part-1"]);
    assert!(get("K1002/1")[0].starts_with("Thesis part 1"));
    assert_eq!(get("K2001/1"), ["final_eccentricity"]);
    assert_eq!(get("K2142/1"), ["mm"]);
    assert_eq!(get("K2111/1"), ["0.00250"]);
    assert_eq!(get("K2120/1"), ["3"]);
    let ecc: Vec<f64> = get("K0001/1").iter().map(|v| v.parse().unwrap()).collect();
    assert_eq!(ecc.len(), 2);
    for (v, r) in ecc.iter().zip(&rows) {
        assert!((v - r.final_offset.unwrap() * 1e3).abs() <= 0.5e-5, "{v}");
    }
    assert_eq!(get("K0001/5"), rows.iter().map(|r| r.pushes.to_string()).collect::<Vec<_>>());
    assert_eq!(get("K0002/1"), ["0", "0"]);
    assert_eq!(get("K0004/1")[0], "17.12.2026/10:31:05");
    assert_eq!(get("K0009/1"), rows.iter().map(|r| r.id.as_str()).collect::<Vec<_>>());
    assert_eq!(get("K0014/1"), ["SN-2", "SN-4"]);
}
