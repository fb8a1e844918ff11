//! The ground: the slope plane and the class of each ground point (road,
//! sidewalk, terrain), looked up in a raster whose cells are either pure (no
//! polygon edge crosses them) or resolved exactly by point-in-polygon.

use crate::polygon;
use crate::scenario::{Area, AreaKind, Ground};

/// SemanticKITTI road.
pub const ROAD: u16 = 40;
/// SemanticKITTI sidewalk.
pub const SIDEWALK: u16 = 48;
/// SemanticKITTI terrain.
pub const TERRAIN: u16 = 72;

const MIXED: u8 = 255;

/// Ground classes over the areas' bounds; outside is terrain.
#[derive(Debug, Clone)]
pub(crate) struct GroundMap {
    ground: Ground,
    areas: Vec<Area>,
    /// Per area: `[min_y, max_y, max_x + margin]`, outside which its polygon
    /// test is false (see [`GroundMap::exact`]).
    reject: Vec<[f64; 3]>,
    origin: [f64; 2],
    res: f64,
    w: usize,
    h: usize,
    cells: Vec<u8>,
}

/// `[min_y, max_y, max_x + margin]` of a polygon (see [`GroundMap::exact`]).
fn reject_bounds(poly: &[[f64; 2]]) -> [f64; 3] {
    let [x0, y0, x1, y1] = polygon::points_bounds(poly);
    [y0, y1, x1 + 1e-6 * (1.0 + x0.abs() + x1.abs())]
}

fn code(kind: Option<AreaKind>) -> u8 {
    match kind {
        None => 0,
        Some(AreaKind::Road) => 1,
        Some(AreaKind::Sidewalk) => 2,
    }
}

impl GroundMap {
    pub(crate) fn new(ground: Ground, areas: &[Area]) -> GroundMap {
        let res = 0.5;
        let b = polygon::points_bounds(areas.iter().flat_map(|a| &a.polygon));
        let (w, h, origin) = if areas.is_empty() {
            (0, 0, [0.0, 0.0])
        } else {
            let origin = [b[0] - res, b[1] - res];
            (
                ((b[2] - origin[0]) / res).ceil() as usize + 2,
                ((b[3] - origin[1]) / res).ceil() as usize + 2,
                origin,
            )
        };
        let mut m = GroundMap {
            ground,
            areas: areas.to_vec(),
            reject: areas.iter().map(|a| reject_bounds(&a.polygon)).collect(),
            origin,
            res,
            w,
            h,
            cells: vec![0; w * h],
        };
        for j in 0..h {
            for i in 0..w {
                let x = origin[0] + (i as f64 + 0.5) * res;
                let y = origin[1] + (j as f64 + 0.5) * res;
                m.cells[j * w + i] = code(m.exact(x, y));
            }
        }
        // Cells crossed by an edge (and their neighbours) are resolved exactly.
        for a in areas {
            let n = a.polygon.len();
            for k in 0..n {
                let [x0, y0] = a.polygon[k];
                let [x1, y1] = a.polygon[(k + 1) % n];
                let len = (x1 - x0).hypot(y1 - y0);
                let steps = (len / (res / 4.0)).ceil() as usize + 1;
                for s in 0..=steps {
                    let f = s as f64 / steps as f64;
                    let (x, y) = (x0 + f * (x1 - x0), y0 + f * (y1 - y0));
                    let ci = ((x - origin[0]) / res).floor() as i64;
                    let cj = ((y - origin[1]) / res).floor() as i64;
                    for dj in -1..=1 {
                        for di in -1..=1 {
                            let (i, j) = (ci + di, cj + dj);
                            if i >= 0 && j >= 0 && (i as usize) < w && (j as usize) < h {
                                m.cells[j as usize * w + i as usize] = MIXED;
                            }
                        }
                    }
                }
            }
        }
        m
    }

    /// The area kind at `(x, y)` by point-in-polygon (later areas win).
    ///
    /// Areas whose polygon test is false for sure are skipped: below its
    /// lowest vertex or at or above its highest one no edge straddles `y`; right
    /// of every vertex (with a margin far above the rounding of the crossing's
    /// x) no crossing lies right of `x`.
    pub(crate) fn exact(&self, x: f64, y: f64) -> Option<AreaKind> {
        self.areas
            .iter()
            .zip(&self.reject)
            .rev()
            .find(|(a, &[y0, y1, x1])| {
                !(y < y0 || y >= y1 || x > x1) && polygon::contains(&a.polygon, x, y)
            })
            .map(|(a, _)| a.kind)
    }

    /// The area kind at `(x, y)`, fast.
    #[inline]
    pub(crate) fn kind_at(&self, x: f64, y: f64) -> Option<AreaKind> {
        let fi = (x - self.origin[0]) / self.res;
        let fj = (y - self.origin[1]) / self.res;
        // Truncation is floor for non-negative values (and avoids a libm call).
        if !(fi >= 0.0 && fj >= 0.0 && fi < self.w as f64 && fj < self.h as f64) {
            return None;
        }
        match self.cells[fj as usize * self.w + fi as usize] {
            0 => None,
            1 => Some(AreaKind::Road),
            2 => Some(AreaKind::Sidewalk),
            _ => self.exact(x, y),
        }
    }

    /// SemanticKITTI class of a ground point at `(x, y)`.
    #[inline]
    pub(crate) fn label_at(&self, x: f64, y: f64) -> u16 {
        match self.kind_at(x, y) {
            Some(AreaKind::Road) => ROAD,
            Some(AreaKind::Sidewalk) => SIDEWALK,
            None => TERRAIN,
        }
    }

    /// The ground plane.
    pub(crate) fn ground(&self) -> Ground {
        self.ground
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn map() -> GroundMap {
        GroundMap::new(
            Ground::default(),
            &[
                Area {
                    kind: AreaKind::Road,
                    polygon: vec![[-50.0, -5.3], [50.0, -4.9], [50.0, 5.0], [-50.0, 5.1]],
                },
                Area {
                    kind: AreaKind::Sidewalk,
                    polygon: vec![[-50.0, 5.1], [50.0, 5.0], [50.0, 8.0], [-50.0, 8.0]],
                },
            ],
        )
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]
        /// The raster lookup equals the exact point-in-polygon everywhere.
        #[test]
        fn fast_lookup_is_exact(x in -60.0f64..60.0, y in -10.0f64..10.0) {
            let m = map();
            prop_assert_eq!(m.kind_at(x, y), m.exact(x, y));
        }

        /// Skipping areas by their bounds changes no answer, on and near the
        /// vertices' coordinates too.
        #[test]
        fn bounds_skip_changes_nothing(x in -60.0f64..60.0, y in -10.0f64..10.0, snap in 0usize..4) {
            let m = map();
            let (x, y) = match snap {
                1 => (x, 8.0),
                2 => (50.0, y),
                3 => (50.0 + 1e-9, 5.0),
                _ => (x, y),
            };
            let plain = m
                .areas
                .iter()
                .rev()
                .find(|a| polygon::contains(&a.polygon, x, y))
                .map(|a| a.kind);
            prop_assert_eq!(m.exact(x, y), plain);
        }
    }

    #[test]
    fn classes() {
        let m = map();
        assert_eq!(m.label_at(0.0, 0.0), ROAD);
        assert_eq!(m.label_at(0.0, 6.0), SIDEWALK);
        assert_eq!(m.label_at(0.0, 9.0), TERRAIN);
        assert_eq!(m.label_at(500.0, 0.0), TERRAIN);
    }
}
