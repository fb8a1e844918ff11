//! Pins the simulator's output bit for bit: a hash over every point's xyz,
//! intensity, ring, label and instance (and the points' order), per source,
//! for a few frames of a few scenarios. The expected values were computed on
//! the code before the speed work; a change that moves a single bit (or the
//! random stream's alignment) fails here.

use std::path::PathBuf;

use cogrid_sim::{Scenario, Simulator};

/// FNV-1a, 64 bit.
struct Fnv(u64);

impl Fnv {
    fn new() -> Fnv {
        Fnv(0xcbf2_9ce4_8422_2325)
    }
    fn bytes(&mut self, b: &[u8]) {
        for &x in b {
            self.0 ^= u64::from(x);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
}

fn load(name: &str) -> Scenario {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("scenarios")
        .join(name);
    Scenario::from_toml_str(&std::fs::read_to_string(&p).unwrap()).unwrap()
}

/// One hash over the frames' scans (all sources) and their return counts.
fn hash_frames(sc: &Scenario, frames: &[usize]) -> (u64, usize) {
    let sim = Simulator::new(sc).unwrap();
    let mut h = Fnv::new();
    let mut points = 0;
    for &k in frames {
        let f = sim.simulate_frame(k);
        for s in &f.scans {
            let c = &s.cloud;
            points += c.len();
            h.bytes(&(c.len() as u64).to_le_bytes());
            for p in &c.xyz {
                for v in [p.x, p.y, p.z] {
                    h.bytes(&v.to_bits().to_le_bytes());
                }
            }
            for v in &c.intensity {
                h.bytes(&v.to_bits().to_le_bytes());
            }
            for v in c.ring.iter().chain(&c.label).chain(&c.instance) {
                h.bytes(&v.to_le_bytes());
            }
        }
        for r in &f.truth.returns {
            h.bytes(&r.id.to_le_bytes());
            h.bytes(&(r.source as u64).to_le_bytes());
            h.bytes(&r.returns.to_le_bytes());
        }
    }
    (h.0, points)
}

#[test]
fn default_scenario_is_pinned() {
    let got = hash_frames(&Scenario::default(), &[0, 240, 431]);
    assert_eq!(
        got,
        (0x5ffc_3796_b3de_9c3e, 1_067_230),
        "got ({:#x}, {})",
        got.0,
        got.1
    );
}

#[test]
fn slope_scenario_is_pinned() {
    let got = hash_frames(&load("slope.toml"), &[10, 300]);
    assert_eq!(
        got,
        (0xedeb_9f6d_b3a5_a24d, 704_316),
        "got ({:#x}, {})",
        got.0,
        got.1
    );
}

#[test]
fn parked_rows_scenario_is_pinned() {
    let got = hash_frames(&load("parked_rows.toml"), &[150]);
    assert_eq!(
        got,
        (0xd9ae_0a77_4ab8_79f6, 367_163),
        "got ({:#x}, {})",
        got.0,
        got.1
    );
}
