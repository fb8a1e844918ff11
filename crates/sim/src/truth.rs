//! Ground truth: road-user boxes per frame, per-object return counts of each
//! source (visibility), static objects with their presence intervals, and a
//! per-cell truth raster on any lattice.

use crate::shapes::Shape;
use crate::world::World;

/// Codes of [`Simulator::truth_raster`](crate::Simulator::truth_raster) cells.
pub mod code {
    /// Unknown or outside: terrain (neither road nor sidewalk) with nothing on it.
    pub const UNKNOWN: u8 = 0;
    /// Passable: road or sidewalk, free at that instant.
    pub const PASSABLE: u8 = 1;
    /// Immovable: footprint of a building, fence, pole or tree trunk (canopies
    /// are above the obstacle band and do not count).
    pub const IMMOVABLE: u8 = 2;
    /// Static object: a parked car present at that instant.
    pub const STATIC: u8 = 3;
    /// Dynamic: a road user (moving or momentarily stopped, equipped vehicles included).
    pub const DYNAMIC: u8 = 4;
}

/// A road user's bird's-eye box at one instant.
#[derive(Debug, Clone, PartialEq)]
pub struct TruthBox {
    /// Instance id (the `instance` of its points).
    pub id: u32,
    /// `car`, `cyclist` or `pedestrian`.
    pub class: String,
    /// Centre x (ENU m).
    pub x: f64,
    /// Centre y (ENU m).
    pub y: f64,
    /// Heading (rad from +x).
    pub heading: f64,
    /// Length along the heading (m).
    pub length: f64,
    /// Width (m).
    pub width: f64,
    /// Moving at that instant.
    pub moving: bool,
}

/// How many returns one source got on one truth object in one frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ObjectReturns {
    /// Instance id of the object: a road user (equipped vehicles included,
    /// the [`TruthBox::id`]) or a parked car (the [`StaticObject::id`]).
    pub id: u32,
    /// The source: index in [`Simulator::sources`](crate::Simulator::sources).
    pub source: usize,
    /// Points of that source's scan with this instance id (> 0).
    pub returns: u32,
}

/// The truth of one frame.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct FrameTruth {
    /// Frame index.
    pub frame: usize,
    /// Time (s).
    pub time: f64,
    /// Every road user present (equipped vehicles included).
    pub boxes: Vec<TruthBox>,
    /// Visibility: per object (road users, equipped vehicles included, and
    /// parked cars) and source, the number of returns of that source's scan on
    /// it, sorted by `(id, source)`; only nonzero counts, so an object no
    /// sensor sees has no entry.
    ///
    /// Filled by [`Simulator::simulate_frame`](crate::Simulator::simulate_frame)
    /// (`simulate_frame(k).truth.returns`) from the clouds it casts; **empty** in
    /// the cheap [`Simulator::truth`](crate::Simulator::truth) and
    /// [`Simulator::keyframes`](crate::Simulator::keyframes) (no ray casting) and
    /// in [`read_boxes_csv`](crate::read_boxes_csv) (see
    /// [`read_returns_csv`](crate::read_returns_csv) for `truth/returns.csv`).
    pub returns: Vec<ObjectReturns>,
}

impl FrameTruth {
    /// Counts the returns per instance id (0 excluded) of each source's cloud:
    /// `instances[s]` is the `instance` column of source `s`'s scan. The result
    /// is sorted by `(id, source)` with only nonzero counts.
    pub fn count_returns<'a>(instances: impl IntoIterator<Item = &'a [u16]>) -> Vec<ObjectReturns> {
        // Dense per-source histograms over the ids up to the largest seen, then
        // (id, source) order. Id 0 (most points) is skipped before the
        // increment: counting it chained every point on one counter.
        let mut hist: Vec<Vec<u32>> = Vec::new();
        for inst in instances {
            let mut h = vec![0u32; 1];
            for &i in inst {
                if i != 0 {
                    let i = i as usize;
                    if i >= h.len() {
                        h.resize(i + 1, 0);
                    }
                    h[i] += 1;
                }
            }
            hist.push(h);
        }
        let top = hist.iter().map(Vec::len).max().unwrap_or(0);
        let mut out = Vec::new();
        for id in 1..top {
            for (source, h) in hist.iter().enumerate() {
                let n = h.get(id).copied().unwrap_or(0);
                if n > 0 {
                    out.push(ObjectReturns {
                        id: id as u32,
                        source,
                        returns: n,
                    });
                }
            }
        }
        out
    }

    /// Total returns of object `id` over all sources (0 if no sensor sees it).
    pub fn returns_of(&self, id: u32) -> u32 {
        self.returns
            .iter()
            .filter(|r| r.id == id)
            .map(|r| r.returns)
            .sum()
    }
}

/// A static object (parked car) and when it is there.
#[derive(Debug, Clone, PartialEq)]
pub struct StaticObject {
    /// Instance id.
    pub id: u32,
    /// Class (`car`).
    pub class: String,
    /// Centre x (ENU m).
    pub x: f64,
    /// Centre y (ENU m).
    pub y: f64,
    /// Heading (rad from +x).
    pub heading: f64,
    /// Length (m).
    pub length: f64,
    /// Width (m).
    pub width: f64,
    /// Present from this time (s, clamped to the sequence).
    pub present_from: f64,
    /// Present until this time (s, exclusive, clamped to the sequence).
    pub present_to: f64,
}

impl World {
    /// Road-user boxes at `t`.
    pub(crate) fn boxes_at(&self, t: f64) -> Vec<TruthBox> {
        self.users_at(t)
            .into_iter()
            .map(|(u, s)| TruthBox {
                id: u.instance as u32,
                class: u.class.name().to_string(),
                x: s.x,
                y: s.y,
                heading: s.heading,
                length: u.length,
                width: u.width,
                moving: s.moving,
            })
            .collect()
    }

    /// Parked cars as static objects over `[0, duration]`.
    pub(crate) fn static_objects(&self, duration: f64) -> Vec<StaticObject> {
        self.parked
            .iter()
            .map(|p| StaticObject {
                id: p.instance as u32,
                class: "car".into(),
                x: p.car.center[0],
                y: p.car.center[1],
                heading: p.car.heading,
                length: p.car.length,
                width: p.car.width,
                present_from: p.car.present_from.unwrap_or(0.0).clamp(0.0, duration),
                present_to: p.car.present_to.unwrap_or(duration).clamp(0.0, duration),
            })
            .collect()
    }

    /// See [`Simulator::truth_raster`](crate::Simulator::truth_raster).
    pub(crate) fn truth_raster(
        &self,
        origin_x: f64,
        origin_y: f64,
        res: f64,
        width: usize,
        height: usize,
        t: f64,
    ) -> Vec<u8> {
        let mut out = vec![code::UNKNOWN; width * height];
        if !res.is_finite() || res <= 0.0 || width == 0 || height == 0 {
            return out;
        }
        let centre = |i: usize, j: usize| {
            (
                origin_x + (i as f64 + 0.5) * res,
                origin_y + (j as f64 + 0.5) * res,
            )
        };
        for j in 0..height {
            for i in 0..width {
                let (x, y) = centre(i, j);
                if self.ground.kind_at(x, y).is_some() {
                    out[j * width + i] = code::PASSABLE;
                }
            }
        }
        let mut paint = |fp: &Footprint, c: u8| {
            let [x0, y0, x1, y1] = fp.bounds();
            let i0 = (((x0 - origin_x) / res - 0.5).ceil().max(0.0)) as usize;
            let j0 = (((y0 - origin_y) / res - 0.5).ceil().max(0.0)) as usize;
            let i1 = ((x1 - origin_x) / res - 0.5).floor();
            let j1 = ((y1 - origin_y) / res - 0.5).floor();
            if i1 < 0.0 || j1 < 0.0 {
                return;
            }
            let (i1, j1) = ((i1 as usize).min(width - 1), (j1 as usize).min(height - 1));
            for j in j0..=j1 {
                for i in i0..=i1 {
                    let (x, y) = centre(i, j);
                    if fp.contains(x, y) {
                        let v = &mut out[j * width + i];
                        *v = (*v).max(c);
                    }
                }
            }
        };
        for p in &self.statics {
            match p.shape {
                Shape::Box { .. } | Shape::TiltedBox { .. } => {
                    let ([cx, cy], heading, hl, hw) = p.shape.box_footprint().unwrap();
                    paint(
                        &Footprint::Rect {
                            cx: cx as f64,
                            cy: cy as f64,
                            heading: heading as f64,
                            hl: hl as f64,
                            hw: hw as f64,
                        },
                        code::IMMOVABLE,
                    )
                }
                Shape::Cylinder { x, y, radius, .. } => paint(
                    &Footprint::Disc {
                        cx: x as f64,
                        cy: y as f64,
                        r: radius as f64,
                    },
                    code::IMMOVABLE,
                ),
                Shape::Sphere { .. } => {}
            }
        }
        for p in &self.parked {
            if p.car.present_at(t) {
                let c = &p.car;
                paint(
                    &Footprint::Rect {
                        cx: c.center[0],
                        cy: c.center[1],
                        heading: c.heading,
                        hl: c.length / 2.0,
                        hw: c.width / 2.0,
                    },
                    code::STATIC,
                );
            }
        }
        for b in self.boxes_at(t) {
            paint(
                &Footprint::Rect {
                    cx: b.x,
                    cy: b.y,
                    heading: b.heading,
                    hl: b.length / 2.0,
                    hw: b.width / 2.0,
                },
                code::DYNAMIC,
            );
        }
        out
    }
}

/// A bird's-eye footprint.
enum Footprint {
    Rect {
        cx: f64,
        cy: f64,
        heading: f64,
        hl: f64,
        hw: f64,
    },
    Disc {
        cx: f64,
        cy: f64,
        r: f64,
    },
}

impl Footprint {
    fn bounds(&self) -> [f64; 4] {
        match *self {
            Footprint::Rect {
                cx,
                cy,
                heading,
                hl,
                hw,
            } => {
                let (s, c) = heading.sin_cos();
                let ex = hl * c.abs() + hw * s.abs();
                let ey = hl * s.abs() + hw * c.abs();
                [cx - ex, cy - ey, cx + ex, cy + ey]
            }
            Footprint::Disc { cx, cy, r } => [cx - r, cy - r, cx + r, cy + r],
        }
    }

    fn contains(&self, x: f64, y: f64) -> bool {
        match *self {
            Footprint::Rect {
                cx,
                cy,
                heading,
                hl,
                hw,
            } => {
                let (s, c) = heading.sin_cos();
                let (dx, dy) = (x - cx, y - cy);
                (c * dx + s * dy).abs() <= hl && (-s * dx + c * dy).abs() <= hw
            }
            Footprint::Disc { cx, cy, r } => (x - cx).hypot(y - cy) <= r,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(128))]
        /// The same counts as a map over (id, source), ids up to 65535 included.
        #[test]
        fn count_returns_matches_a_map(
            clouds in proptest::collection::vec(
                proptest::collection::vec(prop_oneof![Just(0u16), 1u16..40, Just(u16::MAX)], 0..200),
                0..5,
            )
        ) {
            let mut map = std::collections::BTreeMap::new();
            for (s, c) in clouds.iter().enumerate() {
                for &i in c.iter().filter(|&&i| i != 0) {
                    *map.entry((u32::from(i), s)).or_insert(0u32) += 1;
                }
            }
            let want: Vec<ObjectReturns> = map
                .into_iter()
                .map(|((id, source), returns)| ObjectReturns { id, source, returns })
                .collect();
            let got = FrameTruth::count_returns(clouds.iter().map(|c| &c[..]));
            prop_assert_eq!(got, want);
        }
    }
}
