//! Same seed → the same bytes on disk, whatever the thread count; another seed → other noise.

mod common;

use std::collections::BTreeMap;
use std::path::Path;

use cogrid_sim::{write_recording, Simulator};

fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).unwrap().to_string_lossy().into_owned();
                out.insert(rel, std::fs::read(&p).unwrap());
            }
        }
    }
    out
}

#[test]
fn same_seed_same_bytes_across_thread_counts() {
    let sc = common::short_default(3, 180);
    let sim = Simulator::new(&sc).unwrap();
    let (a, b) = (common::tmp("det-a"), common::tmp("det-b"));
    write_recording(&sim, &a).unwrap();
    // Again, from a fresh simulator, on a single thread.
    let sim2 = Simulator::new(&sc).unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    pool.install(|| write_recording(&sim2, &b)).unwrap();
    let (fa, fb) = (files(&a), files(&b));
    assert!(fa.len() > 4 * 3 * 2, "{} files", fa.len());
    assert_eq!(fa.keys().collect::<Vec<_>>(), fb.keys().collect::<Vec<_>>());
    for (k, v) in &fa {
        assert!(v == &fb[k], "{k} differs");
    }
    std::fs::remove_dir_all(&a).unwrap();
    std::fs::remove_dir_all(&b).unwrap();
}

#[test]
fn another_seed_gives_other_noise_but_the_same_truth() {
    let sc = common::short_default(1, 120);
    let mut other = sc.clone();
    other.seed += 1;
    let f1 = Simulator::new(&sc).unwrap().simulate_frame(0);
    let f2 = Simulator::new(&other).unwrap().simulate_frame(0);
    // The boxes are the same; the return counts follow the noise (dropouts).
    assert_eq!(f1.truth.boxes, f2.truth.boxes);
    assert_eq!(
        (f1.truth.frame, f1.truth.time),
        (f2.truth.frame, f2.truth.time)
    );
    assert_ne!(f1.scans[0].cloud.xyz, f2.scans[0].cloud.xyz);
    assert_eq!(f1.scans[0].true_pose, f2.scans[0].true_pose);
    assert_ne!(f1.scans[0].pose, f2.scans[0].pose);
}

#[test]
fn frames_do_not_depend_on_the_order_they_are_asked_in() {
    let sc = common::short_default(5, 90);
    let sim = Simulator::new(&sc).unwrap();
    let late = sim.simulate_frame(4);
    let _ = sim.simulate_frame(1);
    assert_eq!(sim.simulate_frame(4), late);
}
