//! Pass 3, final grids: each instant's (fused, possibly filtered) observation
//! grid combined with the refined background map by the map-priority rule.
//!
//! The rule is conjunctive, except that a conflicting product
//! m_map(B)·m_obs(C) with B ∩ C = ∅ goes to the map's B
//! ([`cogrid_dst_core::rules::MapPriority`] with the map first). So O on P → D,
//! F on P → F, O on I → I, F on I → I, Θ on P → P, anything on Θ → itself;
//! the observation's own conflict ∅ (B ∩ ∅ = ∅) also goes to the map's B
//! (on an unknown map cell it becomes Θ), hence a map without ∅ gives final
//! grids without mass on ∅.
//!
//! Output is over the **map's geometry**: the pipeline needs one full-map
//! final grid per frame. Cells outside the observation window are the refined
//! map itself (the observation is vacuous there). Two paths:
//!
//! - categorical (binary masses, the paper's default): one byte per cell,
//!   dst-core's vectorised slice kernel
//!   ([`map_priority_slice`]: `z = B & C; z == ∅ ? B : z`), rows in parallel;
//! - dense: the map is categorical (one set B per cell), so the rule reduces
//!   to out(A) = Σ_{C ∩ B = A} m_obs(C) for ∅ ≠ A ⊆ B, plus the mass of the
//!   sets disjoint from B added to B — [`MapPriority`] specialised to a
//!   categorical first argument ([`map_priority_categorical_map`](crate::map_priority_categorical_map), tested
//!   equal to the rule), rows in parallel.
//!
//! The `_into` variants reuse an output buffer (no 4 MB / 256 MB allocation
//! per frame).

use cogrid_dst_core::decision::label as decide;
use cogrid_dst_core::rules::categorical::map_priority_slice;
#[cfg(doc)]
use cogrid_dst_core::rules::MapPriority;
use cogrid_dst_core::{decision, FocalSet, Mass};
use cogrid_grid::convert::refine_map;
use cogrid_grid::{CategoricalGrid, GridGeometry, MapGrid, MassGrid, Raster};
use rayon::prelude::*;

use crate::extent::Placement;
use crate::{BgmapError, Observation};
use cogrid_dst_core::rules::one_set::map_priority as map_priority_categorical_map;

/// The refined background map, ready to fuse with observation grids.
///
/// ```
/// use cogrid_bgmap::MapFusion;
/// use cogrid_dst_core::{FocalSet, MapSet};
/// use cogrid_grid::{CategoricalGrid, GridGeometry, Raster};
/// let g = GridGeometry::new(0.0, 0.0, 0.2, 4, 1).unwrap();
/// let mut map = Raster::filled(g, MapSet::P);
/// map[(3, 0)] = MapSet::I;
/// let fusion = MapFusion::new(&map);
/// // An observation window of 2 cells at column 2: occupancy on P and on I.
/// let obs = CategoricalGrid::filled(GridGeometry::new(0.4, 0.0, 0.2, 2, 1).unwrap(), FocalSet::O);
/// let fin = fusion.fuse_categorical(&obs).unwrap();
/// assert_eq!(fin.cells(), &[FocalSet::P, FocalSet::P, FocalSet::D, FocalSet::I]);
/// ```
#[derive(Debug, Clone)]
pub struct MapFusion {
    refined: CategoricalGrid,
}

impl MapFusion {
    /// Refines `map` (Θ_M → Θ, typed: [`MapSet::refine`](cogrid_dst_core::MapSet::refine)) once for all frames.
    pub fn new(map: &MapGrid) -> Self {
        MapFusion {
            refined: refine_map(map),
        }
    }

    /// The map geometry (that of every final grid).
    pub fn geometry(&self) -> &GridGeometry {
        self.refined.geometry()
    }

    /// The refined map: one focal set of Θ per cell.
    pub fn refined(&self) -> &CategoricalGrid {
        &self.refined
    }

    /// The final grid of a categorical observation (fast path).
    ///
    /// # Errors
    ///
    /// [`BgmapError::LatticeMismatch`] if `obs` is not on the map's lattice.
    pub fn fuse_categorical(&self, obs: &CategoricalGrid) -> Result<CategoricalGrid, BgmapError> {
        let mut out = Raster::filled(*self.geometry(), FocalSet::EMPTY);
        self.fuse_categorical_into(obs, &mut out)?;
        Ok(out)
    }

    /// [`MapFusion::fuse_categorical`] into a map-sized buffer `out`, which
    /// is fully overwritten.
    ///
    /// # Errors
    ///
    /// [`BgmapError::GeometryMismatch`] if `out` does not have the map's
    /// geometry; [`BgmapError::LatticeMismatch`] if `obs` is not on the map's
    /// lattice.
    pub fn fuse_categorical_into(
        &self,
        obs: &CategoricalGrid,
        out: &mut CategoricalGrid,
    ) -> Result<(), BgmapError> {
        self.check_out(out.geometry())?;
        let p = Placement::of(self.geometry(), obs.geometry())?;
        let w = self.geometry().width.max(1);
        out.cells_mut()
            .par_chunks_mut(w)
            .zip(self.refined.cells().par_chunks(w))
            .enumerate()
            .try_for_each(|(r, (o, m))| {
                if !p.covers_row(r) {
                    o.copy_from_slice(m);
                    return Ok(());
                }
                let (c0, c1) = (p.map_col, p.map_col + p.width);
                o[..c0].copy_from_slice(&m[..c0]);
                o[c1..].copy_from_slice(&m[c1..]);
                let src = &obs.row(p.obs_row_of(r))[p.obs_col..p.obs_col + p.width];
                map_priority_slice(&m[c0..c1], src, &mut o[c0..c1])
            })?;
        Ok(())
    }

    /// The final grid of any observation, dense: the map-priority rule per
    /// cell on the map's categorical mass and the observation's mass.
    ///
    /// # Errors
    ///
    /// [`BgmapError::LatticeMismatch`] if `obs` is not on the map's lattice.
    pub fn fuse_mass<O: Observation + ?Sized>(&self, obs: &O) -> Result<MassGrid, BgmapError> {
        let mut out = Raster::filled(*self.geometry(), Mass::vacuous());
        self.fuse_mass_into(obs, &mut out)?;
        Ok(out)
    }

    /// [`MapFusion::fuse_mass`] into a map-sized buffer `out`, fully
    /// overwritten.
    ///
    /// # Errors
    ///
    /// As [`MapFusion::fuse_categorical_into`].
    pub fn fuse_mass_into<O: Observation + ?Sized>(
        &self,
        obs: &O,
        out: &mut MassGrid,
    ) -> Result<(), BgmapError> {
        self.check_out(out.geometry())?;
        let p = Placement::of(self.geometry(), obs.geometry())?;
        let w = self.geometry().width.max(1);
        out.cells_mut()
            .par_chunks_mut(w)
            .zip(self.refined.cells().par_chunks(w))
            .enumerate()
            .try_for_each_init(
                || {
                    (
                        vec![FocalSet::THETA; p.width],
                        vec![Mass::vacuous(); p.width],
                    )
                },
                |(sets, buf), (r, (o, m))| -> Result<(), BgmapError> {
                    let categorical = |o: &mut [Mass], m: &[FocalSet]| {
                        for (oc, &mc) in o.iter_mut().zip(m) {
                            *oc = Mass::categorical(mc);
                        }
                    };
                    if !p.covers_row(r) {
                        categorical(o, m);
                        return Ok(());
                    }
                    let (c0, c1) = (p.map_col, p.map_col + p.width);
                    categorical(&mut o[..c0], &m[..c0]);
                    categorical(&mut o[c1..], &m[c1..]);
                    let (orow, ocol) = (p.obs_row_of(r), p.obs_col);
                    if obs.sets(orow, ocol, sets) {
                        // Binary observation: the result is binary too.
                        for ((oc, &mc), &c) in o[c0..c1].iter_mut().zip(&m[c0..c1]).zip(sets.iter())
                        {
                            let z = mc & c;
                            *oc = Mass::categorical(if z.is_empty() { mc } else { z });
                        }
                        return Ok(());
                    }
                    obs.masses(orow, ocol, buf);
                    for ((oc, &mc), z) in o[c0..c1].iter_mut().zip(&m[c0..c1]).zip(buf.iter()) {
                        *oc = map_priority_categorical_map(mc, z);
                    }
                    Ok(())
                },
            )
    }

    /// The final grid's decision layer and its dynamic mask, in one pass,
    /// without materialising the dense final grid: with `fin` the result of
    /// [`MapFusion::fuse_mass`]`(obs)`, fills `decided[i] =
    /// cogrid_dst_core::decision::label(&fin[i])` (what
    /// [`cogrid_grid::decision::decisions`] gives) and `dynamic[i] =
    /// cogrid_dst_core::decision::mostly(&fin[i], FocalSet::D)` — Bel(D) > 0.5,
    /// i.e. m(D) > 0.5, the "mostly dynamic" test of the object extraction.
    /// Both buffers are map-sized and fully overwritten; the per-cell final
    /// mass is the same as `fuse_mass`'s, so the results are identical.
    ///
    /// # Errors
    ///
    /// [`BgmapError::GeometryMismatch`] if `decided` or `dynamic` does not
    /// have the map's geometry; [`BgmapError::LatticeMismatch`] if `obs` is
    /// not on the map's lattice.
    ///
    /// # Examples
    ///
    /// ```
    /// use cogrid_bgmap::MapFusion;
    /// use cogrid_dst_core::{FocalSet, MapSet, Mass};
    /// use cogrid_grid::{CategoricalGrid, GridGeometry, MassGrid, Raster};
    /// let g = GridGeometry::new(0.0, 0.0, 0.2, 2, 1).unwrap();
    /// let fusion = MapFusion::new(&Raster::filled(g, MapSet::P));
    /// let car = Mass::from_pairs([(FocalSet::O, 0.8), (FocalSet::THETA, 0.2)]).unwrap();
    /// let obs: MassGrid = Raster::from_vec(g, vec![car, Mass::categorical(FocalSet::F)]).unwrap();
    /// let mut decided = CategoricalGrid::filled(g, FocalSet::EMPTY);
    /// let mut dynamic = Raster::filled(g, false);
    /// fusion.fuse_decide_into(&obs, &mut decided, &mut dynamic).unwrap();
    /// assert_eq!(decided.cells(), &[FocalSet::D, FocalSet::F]);
    /// assert_eq!(dynamic.cells(), &[true, false]);
    /// ```
    pub fn fuse_decide_into<O: Observation + ?Sized>(
        &self,
        obs: &O,
        decided: &mut CategoricalGrid,
        dynamic: &mut Raster<bool>,
    ) -> Result<(), BgmapError> {
        self.check_out(decided.geometry())?;
        self.check_out(dynamic.geometry())?;
        let p = Placement::of(self.geometry(), obs.geometry())?;
        let w = self.geometry().width.max(1);
        // Decision and mask of each categorical final mass, from the same
        // functions as the dense cells.
        let mut cat = [(FocalSet::EMPTY, false); 16];
        for (a, slot) in FocalSet::subsets().zip(cat.iter_mut()) {
            let m = Mass::categorical(a);
            *slot = (decide(&m), decision::mostly(&m, FocalSet::D));
        }
        let categorical = |d: &mut [FocalSet], y: &mut [bool], m: &[FocalSet]| {
            for ((dc, yc), &mc) in d.iter_mut().zip(y.iter_mut()).zip(m) {
                (*dc, *yc) = cat[mc.index() & 15];
            }
        };
        decided
            .cells_mut()
            .par_chunks_mut(w)
            .zip(dynamic.cells_mut().par_chunks_mut(w))
            .zip(self.refined.cells().par_chunks(w))
            .enumerate()
            .for_each_init(
                || {
                    (
                        vec![FocalSet::THETA; p.width],
                        vec![Mass::vacuous(); p.width],
                    )
                },
                |(sets, buf), (r, ((d, y), m))| {
                    if !p.covers_row(r) {
                        categorical(d, y, m);
                        return;
                    }
                    let (c0, c1) = (p.map_col, p.map_col + p.width);
                    categorical(&mut d[..c0], &mut y[..c0], &m[..c0]);
                    categorical(&mut d[c1..], &mut y[c1..], &m[c1..]);
                    let (orow, ocol) = (p.obs_row_of(r), p.obs_col);
                    let (d, y, m) = (&mut d[c0..c1], &mut y[c0..c1], &m[c0..c1]);
                    if obs.sets(orow, ocol, sets) {
                        for (((dc, yc), &mc), &c) in
                            d.iter_mut().zip(y.iter_mut()).zip(m).zip(sets.iter())
                        {
                            let z = mc & c;
                            (*dc, *yc) = cat[if z.is_empty() { mc } else { z }.index() & 15];
                        }
                        return;
                    }
                    obs.masses(orow, ocol, buf);
                    for (((dc, yc), &mc), z) in
                        d.iter_mut().zip(y.iter_mut()).zip(m).zip(buf.iter())
                    {
                        let fin = map_priority_categorical_map(mc, z);
                        *dc = decide(&fin);
                        // Bel(D) = m(D): D's only non-empty subset is D.
                        *yc = fin.get(FocalSet::D) > decision::MOSTLY_THRESHOLD;
                    }
                },
            );
        Ok(())
    }

    fn check_out(&self, g: &GridGeometry) -> Result<(), BgmapError> {
        if g != self.geometry() {
            return Err(BgmapError::GeometryMismatch {
                expected: format!("{:?}", self.geometry()),
                found: format!("{g:?}"),
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cogrid_dst_core::MapSet;

    #[test]
    fn out_buffer_of_wrong_size_is_an_error() {
        let g = GridGeometry::new(0.0, 0.0, 1.0, 3, 3).unwrap();
        let f = MapFusion::new(&Raster::filled(g, MapSet::P));
        let small = GridGeometry::new(0.0, 0.0, 1.0, 2, 3).unwrap();
        let mut out = CategoricalGrid::filled(small, FocalSet::THETA);
        let obs = CategoricalGrid::filled(g, FocalSet::O);
        assert!(matches!(
            f.fuse_categorical_into(&obs, &mut out),
            Err(BgmapError::GeometryMismatch { .. })
        ));
    }
}
