//! The fast column caster against parry3d: same hits on random rays of the
//! default scene, level and on a slope (road users and parked cars then
//! tilted boxes), and the same scans when a whole frame is cast both ways.

mod common;

use cogrid_sim::caster::{ColumnCaster, Hit};
use cogrid_sim::reference::{parry_ground, ParryScene};
use cogrid_sim::{Backend, Simulator, SourceId};
use glam::{Mat3, Vec3};
use rand::{Rng, SeedableRng};

#[test]
fn fast_caster_matches_parry_on_random_rays() {
    rays_agree((0.0, 0.0));
}

#[test]
fn fast_caster_matches_parry_on_random_rays_on_a_slope() {
    rays_agree((0.12, -0.03));
}

fn rays_agree(slope: (f32, f32)) {
    let mut sc = common::short_default(500, 360);
    sc.ground.slope_x = slope.0 as f64;
    sc.ground.slope_y = slope.1 as f64;
    let sim = Simulator::new(&sc).unwrap();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let (mut hits, mut prim_hits, mut total, mut tight, mut mismatches) = (0, 0, 0, 0, 0);
    for t in [3.0, 17.5, 31.2, 44.0] {
        let prims = sim.primitives_at(t);
        let parry = ParryScene::new(&prims);
        for s in 0..sim.sources().len() {
            let pose = sim.true_pose(SourceId(s as u32), t);
            let o = pose.translation.vector;
            let origin = Vec3::new(o.x as f32, o.y as f32, o.z as f32);
            // A sensor yawed at random (culling works in the sensor frame).
            let yaw: f32 = rng.gen_range(-3.1..3.1);
            let rot = Mat3::from_rotation_z(yaw);
            let steps = 720;
            let max = 150.0;
            let exclude = if s < 3 { s as u16 + 1 } else { 0 };
            let fast = ColumnCaster::new(&prims, origin, rot, steps, max, slope, exclude);
            for _ in 0..4000 {
                let col = rng.gen_range(0..steps);
                let el: f32 = rng.gen_range(-0.45..0.3);
                let az = std::f32::consts::TAU * col as f32 / steps as f32;
                let ds = Vec3::new(el.cos() * az.cos(), el.cos() * az.sin(), el.sin());
                let d = fast.world_dir(ds);
                let a = fast.cast(col, el, d);
                let g = parry_ground(origin, d, slope, max);
                let p = parry.cast(origin, d, g.unwrap_or(max), exclude);
                let b = match (g, p) {
                    (_, Some((t, i))) => Some((t, Hit::Primitive(i))),
                    (Some(t), None) => Some((t, Hit::Ground)),
                    (None, None) => None,
                };
                total += 1;
                match (a, b) {
                    (None, None) => {}
                    (Some((ta, ha)), Some((tb, hb))) if (ta - tb).abs() < 2e-3 + 1e-4 * tb => {
                        hits += 1;
                        if (ta - tb).abs() < 1e-3 {
                            tight += 1;
                        }
                        // Another primitive is named only on a tie (equal distance).
                        if ha == hb && matches!(ha, Hit::Primitive(_)) {
                            prim_hits += 1;
                        }
                    }
                    (a, b) => {
                        // Rays grazing an edge (f32 on both sides) may go either way.
                        mismatches += 1;
                        println!("fast {a:?} vs parry {b:?} from {origin:?} along {d:?}");
                    }
                }
            }
        }
    }
    assert!(
        mismatches * 2000 <= total,
        "{mismatches} mismatches in {total} rays"
    );
    assert!(tight * 1000 >= hits * 995, "{tight} of {hits} within 1 mm");
    assert!(
        hits > total / 2 && prim_hits > total / 10,
        "{hits} hits, {prim_hits} on primitives of {total}"
    );
}

#[test]
fn whole_frame_is_the_same_with_either_backend() {
    frames_agree(0.0);
}

#[test]
fn whole_frame_is_the_same_with_either_backend_on_a_slope() {
    frames_agree(0.12);
}

fn frames_agree(slope_x: f64) {
    let mut sc = common::short_default(500, 180);
    sc.ground.slope_x = slope_x;
    let fast = Simulator::new(&sc).unwrap().simulate_frame(123);
    sc.sensing.backend = Backend::Parry;
    let parry = Simulator::new(&sc).unwrap().simulate_frame(123);
    assert_eq!(fast.truth, parry.truth);
    for (a, b) in fast.scans.iter().zip(&parry.scans) {
        let (ca, cb) = (&a.cloud, &b.cloud);
        assert!(
            ca.len().abs_diff(cb.len()) <= ca.len() / 1000,
            "{} vs {}",
            ca.len(),
            cb.len()
        );
        if ca.len() == cb.len() {
            let same = (0..ca.len())
                .filter(|&i| ca.label[i] == cb.label[i] && (ca.xyz[i] - cb.xyz[i]).length() < 5e-3)
                .count();
            assert!(
                same * 1000 >= ca.len() * 999,
                "{same} of {} agree",
                ca.len()
            );
        }
        assert_eq!(a.pose, b.pose);
    }
}
