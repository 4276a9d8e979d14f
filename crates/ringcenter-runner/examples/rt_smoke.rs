use ringcenter_presets::{load_part, load_station};
use ringcenter_runner::run::{random_offset, run_cycle, run_cycle_rt, RunSpec};
use ringcenter_station::executor_rt::{link, RtOptions};
use ringcenter_station::rt::alloc_count::CountingAllocator;
use ringcenter_station::CycleConfig;

#[global_allocator]
static A: CountingAllocator = CountingAllocator;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let part_name = args.first().cloned().unwrap_or("thesis-part-1".into());
    let speed: f64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(20.0);
    let seed: u64 = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1);
    let station = load_station("thesis-prototype").unwrap();
    let part = load_part(&part_name).unwrap();
    let config = CycleConfig::new(&station, &part);
    let (offset, direction) = random_offset(seed, 1e-3, 20e-3);
    let spec = RunSpec { station, part, true_part: None, config, seed, offset, direction, pacing: Default::default(), injections: vec![] };
    let v = run_cycle(&spec).unwrap();
    println!("virtual: {:?} pushes {} t {:.2} wall {:.3}", v.result.verdict, v.result.pushes, v.result.cycle_time, v.wall_time);
    let (_commands, mut host, target) = link(spec.config.servo_rate, speed);
    let (o, run) = run_cycle_rt(&spec, RtOptions { speed, ..Default::default() }, target, |_| {}).unwrap();
    println!(
        "rt: {:?} {:?} pushes {} t {:.2} wall {:.3} stats {:?}",
        o.result.verdict, o.result.fault, o.result.pushes, o.result.cycle_time, o.wall_time, run.stats
    );
    println!("{}", serde_json::to_string_pretty(&host.timing()).unwrap());
    println!("size of Timed {}", std::mem::size_of::<ringcenter_station::Timed>());
}
