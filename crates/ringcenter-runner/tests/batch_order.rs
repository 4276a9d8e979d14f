//! A part's cycles do not depend on the batch around it (issue 11, item 5): a cycle's seed
//! comes from the batch seed, the part's name and the cycle index, so a part batched alone or
//! beside others, in any order, runs the same cycles.

mod common;

use ringcenter_runner::{run_batch_cycles, BatchSpec};

#[test]
fn a_parts_cycles_are_the_same_alone_or_beside_others() {
    let station = common::station();
    let p1 = common::part("thesis-part-1");
    let p2 = common::part("thesis-part-2");
    let spec = |parts: Vec<ringcenter_presets::PartPreset>| BatchSpec {
        station: station.clone(),
        parts: parts.into_iter().map(|p| (p.clone(), common::config(&p))).collect(),
        cycles: 3,
        seed: 1234,
        offset_min: 1e-3,
        offset_max: 20e-3,
        start_parked: false,
    };
    let alone = run_batch_cycles(&spec(vec![p2.clone()]), &|| {}).unwrap();
    let beside = run_batch_cycles(&spec(vec![p1, p2]), &|| {}).unwrap();
    let a = &alone[0];
    let b = beside.iter().find(|r| r.stats.part == "thesis-part-2").unwrap();
    let key = |r: &ringcenter_runner::CycleRecord| format!("{} {:.9} {:.9} {} {:.9}", r.seed, r.offset, r.direction, r.pushes, r.cycle_time);
    let (ka, kb): (Vec<_>, Vec<_>) = (a.cycles.iter().map(key).collect(), b.cycles.iter().map(key).collect());
    assert_eq!(ka, kb);
}
