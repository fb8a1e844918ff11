//! Stage 2, ground height of every polar cell: a Markov random field over the
//! cells (4-neighbours: inner, outer, both sides), solved by loopy belief
//! propagation, made robust by reweighting rounds.
//!
//! Each cell's ground height `h` (residual above the near-field plane) has a
//! Gaussian measurement term from its stage-1 ground candidates (weight grows with
//! their count), a weak prior at the plane, and, for cells whose lowest return is
//! an obstacle, a one-sided term keeping the ground below that return. Neighbours
//! are coupled by `λ (h_i − h_j)²`, with `λ = smoothness / distance²`. Messages are
//! Gaussian (precision, mean), so an update is a few flops and heights are
//! continuous. Messages are passed in four directional sweeps per iteration
//! (outward, inward, counter-clockwise, clockwise), each sequential so information
//! crosses the grid in one sweep. Between rounds, measurements that disagree with
//! what the neighbours predict by more than `outlier_height` lose weight as
//! `(τ/residual)²`, couplings across a jump larger than `discontinuity` relax the
//! same way, and the one-sided terms switch on where the estimate rises above a
//! cell's lowest return — truncated potentials, reached by iterative reweighting.

/// Direction a message comes from, relative to the receiving cell.
const INNER: usize = 0;
const OUTER: usize = 1;
const PREV: usize = 2;
const NEXT: usize = 3;

/// Parameters of the field, in the solver's units.
#[derive(Debug, Clone, Copy)]
pub(crate) struct MrfParams {
    pub prior_weight: f32,
    pub upper_bound_weight: f32,
    pub iterations: usize,
    pub rounds: usize,
    pub outlier: f32,
    pub discontinuity: f32,
}

/// Messages into one cell, stored together: precision `p[d]` and precision ×
/// mean `e[d]` of the message from direction `d`, plus the cell's current
/// measurement as weight `w` and weight × height `wmu`.
#[derive(Debug, Default, Clone, Copy)]
struct Node {
    p: [f32; 4],
    e: [f32; 4],
    w: f32,
    wmu: f32,
}

/// The field and its message buffers, reused scan after scan.
#[derive(Debug, Default, Clone)]
pub(crate) struct Mrf {
    sectors: usize,
    bins: usize,
    /// Measured height and weight of each cell (weight 0: no measurement).
    pub mu0: Vec<f32>,
    pub w0: Vec<f32>,
    /// Upper bound of each cell (NaN: none).
    pub ub: Vec<f32>,
    /// Coupling of bin `b` to bin `b + 1` (radial) and of neighbouring sectors in bin `b`.
    lam_r: Vec<f32>,
    lam_a: Vec<f32>,
    /// Robust factors of the edge from cell `c` outward and to the next sector.
    rho_r: Vec<f32>,
    rho_a: Vec<f32>,
    nodes: Vec<Node>,
    /// Estimated height of each cell.
    pub h: Vec<f32>,
}

/// Weight factor of a residual: 1 within `tau`, `(tau/res)²` up to `3 tau`, 0 beyond
/// (a truncated quadratic reached by reweighting).
#[inline]
fn robust(res: f32, tau: f32) -> f32 {
    let a = res.abs();
    if a <= tau {
        1.0
    } else if a <= 3.0 * tau {
        let q = tau / a;
        q * q
    } else {
        0.0
    }
}

impl Mrf {
    /// Resizes for a grid of `bins` range bins and clears measurements and
    /// messages; `lam_r`, `lam_a` per bin (at least `bins` long).
    pub fn reset(&mut self, sectors: usize, bins: usize, lam_r: &[f32], lam_a: &[f32]) {
        let n = sectors * bins;
        self.sectors = sectors;
        self.bins = bins;
        for v in [&mut self.mu0, &mut self.w0, &mut self.h] {
            v.clear();
            v.resize(n, 0.0);
        }
        self.ub.clear();
        self.ub.resize(n, f32::NAN);
        for v in [&mut self.rho_r, &mut self.rho_a] {
            v.clear();
            v.resize(n, 1.0);
        }
        self.nodes.clear();
        self.nodes.resize(n, Node::default());
        self.lam_r.clear();
        self.lam_r.extend_from_slice(&lam_r[..bins]);
        self.lam_a.clear();
        self.lam_a.extend_from_slice(&lam_a[..bins]);
    }

    /// Sends cell `c`'s message (all but what came from `skip`) to `tgt`, which
    /// receives it from direction `dir`.
    #[inline(always)]
    fn send(&mut self, c: usize, skip: usize, tgt: usize, dir: usize, lam: f32, prior: f32) {
        let n = &self.nodes[c];
        let a = n.w + prior + (n.p[0] + n.p[1]) + (n.p[2] + n.p[3]) - n.p[skip];
        let eta = n.wmu + (n.e[0] + n.e[1]) + (n.e[2] + n.e[3]) - n.e[skip];
        let d = lam / (a + lam);
        let t = &mut self.nodes[tgt];
        t.p[dir] = a * d;
        t.e[dir] = eta * d;
    }

    fn iterate(&mut self, prior: f32) {
        let (s_n, b_n) = (self.sectors, self.bins);
        // Outward.
        for b in 0..b_n.saturating_sub(1) {
            let lam = self.lam_r[b];
            for s in 0..s_n {
                let c = b * s_n + s;
                let l = lam * self.rho_r[c];
                self.send(c, OUTER, c + s_n, INNER, l, prior);
            }
        }
        // Inward.
        for b in (1..b_n).rev() {
            let lam = self.lam_r[b - 1];
            for s in 0..s_n {
                let c = b * s_n + s;
                let l = lam * self.rho_r[c - s_n];
                self.send(c, INNER, c - s_n, OUTER, l, prior);
            }
        }
        // Around, both ways. Rows are independent here: four at a time, so
        // their chains of dependent messages overlap (same messages, same order
        // within a row).
        let mut b = 0;
        while b + 4 <= b_n {
            self.around::<4>(b, prior);
            b += 4;
        }
        while b < b_n {
            self.around::<1>(b, prior);
            b += 1;
        }
    }

    /// The two azimuthal sweeps of rows `b0..b0 + R`, interleaved.
    #[inline(always)]
    fn around<const R: usize>(&mut self, b0: usize, prior: f32) {
        let s_n = self.sectors;
        let lam: [f32; R] = std::array::from_fn(|k| self.lam_a[b0 + k]);
        let row: [usize; R] = std::array::from_fn(|k| (b0 + k) * s_n);
        for s in 0..s_n {
            for k in 0..R {
                let c = row[k] + s;
                let t = if s + 1 == s_n { row[k] } else { c + 1 };
                let l = lam[k] * self.rho_a[c];
                self.send(c, NEXT, t, PREV, l, prior);
            }
        }
        for s in (0..s_n).rev() {
            for k in 0..R {
                let c = row[k] + s;
                let t = if s == 0 { row[k] + s_n - 1 } else { c - 1 };
                let l = lam[k] * self.rho_a[t];
                self.send(c, PREV, t, NEXT, l, prior);
            }
        }
    }

    fn beliefs(&mut self, prior: f32) {
        for (h, n) in self.h.iter_mut().zip(&self.nodes) {
            let a = n.w + prior + (n.p[0] + n.p[1]) + (n.p[2] + n.p[3]);
            let eta = n.wmu + (n.e[0] + n.e[1]) + (n.e[2] + n.e[3]);
            *h = eta / a;
        }
    }

    fn reweight(&mut self, prm: &MrfParams) {
        let (s_n, b_n) = (self.sectors, self.bins);
        for c in 0..self.h.len() {
            let n = &mut self.nodes[c];
            if self.w0[c] > 0.0 {
                // What the neighbours predict, without the cell's own measurement.
                let a = prm.prior_weight + (n.p[0] + n.p[1]) + (n.p[2] + n.p[3]);
                let eta = (n.e[0] + n.e[1]) + (n.e[2] + n.e[3]);
                let w = self.w0[c] * robust(self.mu0[c] - eta / a, prm.outlier);
                n.w = w;
                n.wmu = w * self.mu0[c];
            } else if self.ub[c].is_finite() && self.h[c] > self.ub[c] {
                n.w = prm.upper_bound_weight;
                n.wmu = n.w * self.ub[c];
            }
        }
        for b in 0..b_n {
            for s in 0..s_n {
                let c = b * s_n + s;
                if b + 1 < b_n {
                    self.rho_r[c] = robust(self.h[c + s_n] - self.h[c], prm.discontinuity);
                }
                let t = b * s_n + if s + 1 == s_n { 0 } else { s + 1 };
                self.rho_a[c] = robust(self.h[t] - self.h[c], prm.discontinuity);
            }
        }
    }

    /// Runs the rounds of belief propagation; heights end in `h`.
    pub fn solve(&mut self, prm: &MrfParams) {
        for (c, n) in self.nodes.iter_mut().enumerate() {
            n.w = self.w0[c];
            n.wmu = self.w0[c] * self.mu0[c];
        }
        let prior = prm.prior_weight;
        for round in 0..prm.rounds {
            for _ in 0..prm.iterations {
                self.iterate(prior);
            }
            self.beliefs(prior);
            if round + 1 < prm.rounds {
                self.reweight(prm);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> MrfParams {
        MrfParams {
            prior_weight: 1e-3,
            upper_bound_weight: 2.0,
            iterations: 3,
            rounds: 3,
            outlier: 0.3,
            discontinuity: 0.5,
        }
    }

    #[test]
    fn fills_gaps_rejects_an_outlier_and_respects_upper_bounds() {
        let (s, b) = (8, 10);
        let mut f = Mrf::default();
        f.reset(s, b, &vec![1.0; b], &vec![2.0; b]);
        for c in 0..s * b {
            f.mu0[c] = 0.5;
            f.w0[c] = 30.0;
        }
        // A hole, an outlier (a car roof taken as ground), and a cell with only an
        // obstacle whose lowest return is at 0.3.
        f.w0[3 * s + 2] = 0.0;
        f.mu0[5 * s + 4] = 2.0;
        f.w0[5 * s + 4] = 30.0;
        f.w0[7 * s + 6] = 0.0;
        f.mu0[7 * s + 6] = 0.0;
        f.ub[7 * s + 6] = 0.3;
        f.solve(&params());
        assert!(
            (f.h[3 * s + 2] - 0.5).abs() < 0.01,
            "hole {}",
            f.h[3 * s + 2]
        );
        assert!(
            (f.h[5 * s + 4] - 0.5).abs() < 0.1,
            "outlier {}",
            f.h[5 * s + 4]
        );
        assert!(f.h[7 * s + 6] < 0.45, "upper bound {}", f.h[7 * s + 6]);
    }

    #[test]
    fn without_reweighting_it_converges_to_the_exact_map() {
        // Gaussian BP on this attractive field converges to the least-squares
        // solution; check it against a dense solve.
        let (s, b) = (6, 8);
        let n = s * b;
        let lam_r: Vec<f32> = (0..b).map(|k| 0.5 + 0.1 * k as f32).collect();
        let lam_a: Vec<f32> = (0..b).map(|k| 3.0 / (1.0 + k as f32)).collect();
        let mut f = Mrf::default();
        f.reset(s, b, &lam_r, &lam_a);
        for c in 0..n {
            // Deterministic pseudo-random data; some cells without measurement.
            let x = ((c * 7919) % 101) as f32 / 101.0;
            f.mu0[c] = x - 0.5;
            f.w0[c] = if c % 3 == 0 { 0.0 } else { 1.0 + 5.0 * x };
        }
        let prm = MrfParams {
            rounds: 1,
            iterations: 60,
            ..params()
        };
        f.solve(&prm);
        let mut a = nalgebra::DMatrix::<f64>::zeros(n, n);
        let mut rhs = nalgebra::DVector::<f64>::zeros(n);
        let mut edge = |i: usize, j: usize, l: f64| {
            a[(i, i)] += l;
            a[(j, j)] += l;
            a[(i, j)] -= l;
            a[(j, i)] -= l;
        };
        for bb in 0..b {
            for ss in 0..s {
                let c = bb * s + ss;
                if bb + 1 < b {
                    edge(c, c + s, lam_r[bb] as f64);
                }
                edge(c, bb * s + (ss + 1) % s, lam_a[bb] as f64);
            }
        }
        for c in 0..n {
            a[(c, c)] += (f.w0[c] + prm.prior_weight) as f64;
            rhs[c] = (f.w0[c] * f.mu0[c]) as f64;
        }
        let exact = a.lu().solve(&rhs).unwrap();
        for c in 0..n {
            assert!(
                (f.h[c] as f64 - exact[c]).abs() < 1e-3,
                "cell {c}: {} vs {}",
                f.h[c],
                exact[c]
            );
        }
    }
}
