//! The default scene on a 6 % slope (`slope.toml`, shortened to 10 s): the
//! roadside unit sees the parked car at (−25, 4.5), which leaves, 10° below
//! its horizon, as strips of its roof. The object level makes it one track
//! (`adopt_fragments`); without that the strips were three tracks, two of
//! them false positives.

mod common;

use cogrid::sim::Simulator;
use cogrid::{Pipeline, SimFrames, Truth, TruthBoxes};

fn track_fp(sim: &Simulator, truth: &Truth<'_>, adopt_fragments: bool) -> usize {
    let mut config = common::quiet_config();
    config.track.adopt_fragments = adopt_fragments;
    let out = tempfile::tempdir().unwrap();
    let report = Pipeline::new(config)
        .unwrap()
        .with_progress(false)
        .run(&SimFrames::new(sim), Some(truth), out.path())
        .unwrap();
    report.tracks.unwrap().dynamic_objects.unwrap().total.fp
}

#[test]
fn a_parked_car_seen_as_roof_strips_is_one_track() {
    let mut sc = common::scenario("slope.toml");
    // Shortened: the car leaves at 3 s instead of 18 s, so that 10 s show
    // its place free long enough (t_f) for the map to learn it passable.
    sc.duration_s = 10.0;
    let car = sc
        .parked_cars
        .iter_mut()
        .find(|c| c.center == [-25.0, 4.5])
        .expect("the departing parked car");
    car.present_to = Some(3.0);
    let sim = Simulator::new(&sc).unwrap();
    let truth = Truth::from_sim(&sim, TruthBoxes::Keyframes).unwrap();
    let (on, off) = (track_fp(&sim, &truth, true), track_fp(&sim, &truth, false));
    println!("track false positives: {off} without, {on} with adopt_fragments");
    assert!(off >= 20, "the strips no longer split: {off}");
    assert_eq!(on, 0);
}
