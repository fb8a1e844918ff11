//! Kalman filtering and Rauch–Tung–Striebel (RTS) smoothing of tracks in ENU.
//!
//! Two models, both measuring position only (z = [x, y] with a per-measurement
//! 2×2 covariance R):
//! - [`ConstantVelocity`]: state [x, y, vx, vy], linear, continuous white-noise
//!   acceleration of spectral density σ_a² (per axis
//!   Q = σ_a²·[[dt³/3, dt²/2], [dt²/2, dt]]).
//! - [`ConstantTurn`]: CTRV state [x, y, v, ψ, ω] (speed, course, turn rate),
//!   extended Kalman filter with the analytic Jacobian (series forms as
//!   ωdt → 0, so no division by zero), white-noise acceleration along the
//!   course and white-noise yaw acceleration; the extended RTS smoother reuses
//!   the forward Jacobians and wraps course differences.
//!
//! [`Filter`] is the online filter (prediction, gating, update); [`smooth`] and
//! [`filter`] run a whole track given as [`Step`]s. Updates use the Joseph form
//! and covariances are kept symmetric.

use crate::boxfit::wrap_angle;
use nalgebra::{Matrix2, SMatrix, SVector, Vector2};
use std::ops::SubAssign;

/// Initial turn-rate standard deviation of [`ConstantTurn`] (rad/s), with
/// initial turn rate 0.
pub const INITIAL_YAW_RATE_SIGMA: f64 = 1.0;

/// Errors of the filters and smoothers.
#[derive(Debug, thiserror::Error)]
pub enum MotionError {
    /// An input was NaN or infinite.
    #[error("non-finite {what}")]
    NonFinite {
        /// What was not finite.
        what: String,
    },
    /// A time went backwards.
    #[error("time not increasing: {next} after {previous}")]
    TimeNotIncreasing {
        /// The time before.
        previous: f64,
        /// The offending time.
        next: f64,
    },
    /// No steps, or the first step is not a measurement.
    #[error("no measurement to start from")]
    NoMeasurement,
    /// A covariance (or standard deviation) is not positive (semi)definite.
    #[error("not positive definite: {what}")]
    NotPositiveDefinite {
        /// Which matrix.
        what: String,
    },
}

/// A position measurement in ENU.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measurement {
    /// Time (s).
    pub time: f64,
    /// Measured [x, y] (m).
    pub position: [f64; 2],
    /// Measurement covariance R (m², symmetric positive definite).
    pub cov: [[f64; 2]; 2],
}

/// A filtered or smoothed state, in plain types.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct State {
    /// Time (s).
    pub time: f64,
    /// [x, y] (m).
    pub position: [f64; 2],
    /// [vx, vy] (m/s).
    pub velocity: [f64; 2],
    /// Covariance of the position (m²).
    pub cov_position: [[f64; 2]; 2],
    /// Turn rate ω (rad/s, counter-clockwise); 0 for [`ConstantVelocity`].
    pub yaw_rate: f64,
}

/// One step of a track for [`smooth`] and [`filter`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Step {
    /// A measurement: predict to its time, then update.
    Measured(Measurement),
    /// A time without measurement (a gap): predict only.
    Predict(f64),
}

impl Step {
    /// The step's time (s).
    pub fn time(&self) -> f64 {
        match self {
            Step::Measured(m) => m.time,
            Step::Predict(t) => *t,
        }
    }
}

/// Constant-velocity model, state [x, y, vx, vy].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantVelocity {
    /// Acceleration noise σ_a (m/s² per √Hz): spectral density σ_a².
    pub accel_sigma: f64,
}

/// Constant turn rate and velocity (CTRV) model, state [x, y, v, ψ, ω].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantTurn {
    /// Along-course acceleration noise σ_a (spectral density σ_a²).
    pub accel_sigma: f64,
    /// Yaw acceleration noise σ_α (spectral density σ_α², rad/s²).
    pub yaw_accel_sigma: f64,
}

mod sealed {
    /// The concrete models behind [`super::MotionModel`].
    #[derive(Debug, Clone, Copy)]
    pub enum Kind {
        Cv(super::ConstantVelocity),
        Ct(super::ConstantTurn),
    }
    /// Seals [`super::MotionModel`] and names the concrete model.
    pub trait Sealed {
        fn kind(&self) -> Kind;
    }
}
use sealed::Kind;

/// A motion model usable by [`Filter`], [`smooth`] and [`filter`]
/// (implemented by [`ConstantVelocity`] and [`ConstantTurn`]; sealed).
///
/// ```
/// use cogrid_track::motion::{ConstantTurn, ConstantVelocity, MotionModel};
/// assert_eq!(ConstantVelocity { accel_sigma: 1.0 }.state_dim(), 4);
/// assert_eq!(ConstantTurn { accel_sigma: 1.0, yaw_accel_sigma: 0.5 }.name(), "constant turn");
/// ```
pub trait MotionModel: sealed::Sealed + Clone + std::fmt::Debug {
    /// Number of state components.
    fn state_dim(&self) -> usize;
    /// A short human-readable name.
    fn name(&self) -> &'static str;
}

impl sealed::Sealed for ConstantVelocity {
    fn kind(&self) -> Kind {
        Kind::Cv(*self)
    }
}
impl MotionModel for ConstantVelocity {
    fn state_dim(&self) -> usize {
        4
    }
    fn name(&self) -> &'static str {
        "constant velocity"
    }
}
impl sealed::Sealed for ConstantTurn {
    fn kind(&self) -> Kind {
        Kind::Ct(*self)
    }
}
impl MotionModel for ConstantTurn {
    fn state_dim(&self) -> usize {
        5
    }
    fn name(&self) -> &'static str {
        "constant turn"
    }
}

type Vect<const N: usize> = SVector<f64, N>;
type Mat<const N: usize> = SMatrix<f64, N, N>;

/// The model-specific parts of the (extended) Kalman filter in dimension N.
trait Dynamics<const N: usize> {
    /// f(x, dt) and its Jacobian.
    fn transition(&self, x: &Vect<N>, dt: f64) -> (Vect<N>, Mat<N>);
    /// Process noise over dt at x.
    fn noise(&self, x: &Vect<N>, dt: f64) -> Mat<N>;
    /// Initial state and covariance.
    fn init(
        &self,
        z: Vector2<f64>,
        r: Matrix2<f64>,
        vel: [f64; 2],
        vel_sigma: f64,
    ) -> (Vect<N>, Mat<N>);
    /// a − b, with angles wrapped.
    fn diff(&self, a: &Vect<N>, b: &Vect<N>) -> Vect<N>;
    /// Wraps angles in place.
    fn wrap(&self, x: &mut Vect<N>);
    /// Velocity and turn rate of x.
    fn velocity(&self, x: &Vect<N>) -> ([f64; 2], f64);
}

impl Dynamics<4> for ConstantVelocity {
    fn transition(&self, x: &Vect<4>, dt: f64) -> (Vect<4>, Mat<4>) {
        let mut f = Mat::<4>::identity();
        f[(0, 2)] = dt;
        f[(1, 3)] = dt;
        (
            Vect::<4>::new(x[0] + dt * x[2], x[1] + dt * x[3], x[2], x[3]),
            f,
        )
    }
    fn noise(&self, _x: &Vect<4>, dt: f64) -> Mat<4> {
        let q = self.accel_sigma * self.accel_sigma;
        let (a, b, c) = (q * dt * dt * dt / 3.0, q * dt * dt / 2.0, q * dt);
        let mut m = Mat::<4>::zeros();
        for i in 0..2 {
            m[(i, i)] = a;
            m[(i, i + 2)] = b;
            m[(i + 2, i)] = b;
            m[(i + 2, i + 2)] = c;
        }
        m
    }
    fn init(&self, z: Vector2<f64>, r: Matrix2<f64>, vel: [f64; 2], vs: f64) -> (Vect<4>, Mat<4>) {
        let mut p = Mat::<4>::zeros();
        p.fixed_view_mut::<2, 2>(0, 0).copy_from(&r);
        p[(2, 2)] = vs * vs;
        p[(3, 3)] = vs * vs;
        (Vect::<4>::new(z[0], z[1], vel[0], vel[1]), p)
    }
    fn diff(&self, a: &Vect<4>, b: &Vect<4>) -> Vect<4> {
        a - b
    }
    fn wrap(&self, _x: &mut Vect<4>) {}
    fn velocity(&self, x: &Vect<4>) -> ([f64; 2], f64) {
        ([x[2], x[3]], 0.0)
    }
}

/// sin θ/θ, (1 − cos θ)/θ and their derivatives, stable as θ → 0.
fn turn_terms(t: f64) -> (f64, f64, f64, f64) {
    if t.abs() < 1e-3 {
        let t2 = t * t;
        (
            1.0 - t2 / 6.0 + t2 * t2 / 120.0,
            t / 2.0 - t * t2 / 24.0 + t * t2 * t2 / 720.0,
            -t / 3.0 + t * t2 / 30.0,
            0.5 - t2 / 8.0 + t2 * t2 / 144.0,
        )
    } else {
        let (s, c) = t.sin_cos();
        let t2 = t * t;
        (
            s / t,
            (1.0 - c) / t,
            (t * c - s) / t2,
            (t * s - (1.0 - c)) / t2,
        )
    }
}

impl Dynamics<5> for ConstantTurn {
    fn transition(&self, x: &Vect<5>, dt: f64) -> (Vect<5>, Mat<5>) {
        let (v, psi, w) = (x[2], x[3], x[4]);
        let (s1, c1, ds1, dc1) = turn_terms(w * dt);
        let (sp, cp) = psi.sin_cos();
        // x' − x = v dt (cos ψ s1 − sin ψ c1); y' − y = v dt (sin ψ s1 + cos ψ c1).
        let (a, b) = (cp * s1 - sp * c1, sp * s1 + cp * c1);
        let mut f = Mat::<5>::identity();
        f[(0, 2)] = dt * a;
        f[(0, 3)] = -v * dt * b;
        f[(0, 4)] = v * dt * dt * (cp * ds1 - sp * dc1);
        f[(1, 2)] = dt * b;
        f[(1, 3)] = v * dt * a;
        f[(1, 4)] = v * dt * dt * (sp * ds1 + cp * dc1);
        f[(3, 4)] = dt;
        let next = Vect::<5>::new(
            x[0] + v * dt * a,
            x[1] + v * dt * b,
            v,
            wrap_angle(psi + w * dt),
            w,
        );
        (next, f)
    }
    fn noise(&self, x: &Vect<5>, dt: f64) -> Mat<5> {
        // Integrated white noise on (along-course position, v) and on (ψ, ω).
        let (qa, qw) = (self.accel_sigma.powi(2), self.yaw_accel_sigma.powi(2));
        let (d3, d2) = (dt * dt * dt / 3.0, dt * dt / 2.0);
        let (s, c) = x[3].sin_cos();
        let mut m = Mat::<5>::zeros();
        m[(0, 0)] = qa * d3 * c * c;
        m[(0, 1)] = qa * d3 * c * s;
        m[(1, 0)] = m[(0, 1)];
        m[(1, 1)] = qa * d3 * s * s;
        m[(0, 2)] = qa * d2 * c;
        m[(2, 0)] = m[(0, 2)];
        m[(1, 2)] = qa * d2 * s;
        m[(2, 1)] = m[(1, 2)];
        m[(2, 2)] = qa * dt;
        m[(3, 3)] = qw * d3;
        m[(3, 4)] = qw * d2;
        m[(4, 3)] = qw * d2;
        m[(4, 4)] = qw * dt;
        m
    }
    fn init(&self, z: Vector2<f64>, r: Matrix2<f64>, vel: [f64; 2], vs: f64) -> (Vect<5>, Mat<5>) {
        let v = vel[0].hypot(vel[1]);
        let psi = if v > 0.0 { vel[1].atan2(vel[0]) } else { 0.0 };
        let sigma_psi = if v > 0.0 {
            (vs / v).min(std::f64::consts::PI)
        } else {
            std::f64::consts::PI
        };
        let mut p = Mat::<5>::zeros();
        p.fixed_view_mut::<2, 2>(0, 0).copy_from(&r);
        p[(2, 2)] = vs * vs;
        p[(3, 3)] = sigma_psi * sigma_psi;
        p[(4, 4)] = INITIAL_YAW_RATE_SIGMA * INITIAL_YAW_RATE_SIGMA;
        (Vect::<5>::new(z[0], z[1], v, psi, 0.0), p)
    }
    fn diff(&self, a: &Vect<5>, b: &Vect<5>) -> Vect<5> {
        let mut d = a - b;
        d[3] = wrap_angle(d[3]);
        d
    }
    fn wrap(&self, x: &mut Vect<5>) {
        x[3] = wrap_angle(x[3]);
    }
    fn velocity(&self, x: &Vect<5>) -> ([f64; 2], f64) {
        let (s, c) = x[3].sin_cos();
        ([x[2] * c, x[2] * s], x[4])
    }
}

fn symmetrise<const N: usize>(p: &Mat<N>) -> Mat<N> {
    (p + p.transpose()) * 0.5
}

fn check_finite(v: &[f64], what: &str) -> Result<(), MotionError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(MotionError::NonFinite {
            what: what.to_string(),
        })
    }
}

/// Validated z and R of a measurement.
fn measurement(m: &Measurement) -> Result<(Vector2<f64>, Matrix2<f64>), MotionError> {
    check_finite(&[m.time], "measurement time")?;
    check_finite(&m.position, "measurement position")?;
    check_finite(
        &[m.cov[0][0], m.cov[0][1], m.cov[1][0], m.cov[1][1]],
        "measurement covariance",
    )?;
    let off = 0.5 * (m.cov[0][1] + m.cov[1][0]);
    let r = Matrix2::new(m.cov[0][0], off, off, m.cov[1][1]);
    if !(r[(0, 0)] > 0.0 && r[(0, 0)] * r[(1, 1)] - off * off > 0.0) {
        return Err(MotionError::NotPositiveDefinite {
            what: "measurement covariance".into(),
        });
    }
    Ok((Vector2::new(m.position[0], m.position[1]), r))
}

/// Checks the model's parameters, the initial velocity and its σ.
fn check_start(kind: &Kind, velocity: [f64; 2], velocity_sigma: f64) -> Result<(), MotionError> {
    match kind {
        Kind::Cv(m) => check_finite(&[m.accel_sigma], "accel_sigma")?,
        Kind::Ct(m) => check_finite(&[m.accel_sigma, m.yaw_accel_sigma], "model noise")?,
    }
    check_finite(&velocity, "initial velocity")?;
    check_finite(&[velocity_sigma], "velocity sigma")?;
    if velocity_sigma > 0.0 {
        Ok(())
    } else {
        Err(MotionError::NotPositiveDefinite {
            what: "velocity sigma must be > 0".into(),
        })
    }
}

/// The filter state in dimension N.
#[derive(Debug, Clone, Copy)]
struct Kf<const N: usize> {
    time: f64,
    x: Vect<N>,
    p: Mat<N>,
}

impl<const N: usize> Kf<N> {
    fn start<D: Dynamics<N>>(
        d: &D,
        m: &Measurement,
        vel: [f64; 2],
        vs: f64,
    ) -> Result<Self, MotionError> {
        let (z, r) = measurement(m)?;
        let (x, p) = d.init(z, r, vel, vs);
        Ok(Kf { time: m.time, x, p })
    }

    /// Prediction to `time`, with the Jacobian used.
    fn predicted<D: Dynamics<N>>(&self, d: &D, time: f64) -> Result<(Kf<N>, Mat<N>), MotionError> {
        check_finite(&[time], "time")?;
        if time < self.time {
            return Err(MotionError::TimeNotIncreasing {
                previous: self.time,
                next: time,
            });
        }
        let dt = time - self.time;
        let (x, f) = d.transition(&self.x, dt);
        let p = symmetrise(&(f * self.p * f.transpose() + d.noise(&self.x, dt)));
        Ok((Kf { time, x, p }, f))
    }

    /// Innovation y and its covariance S at this (already predicted) state.
    fn innovation(&self, z: &Vector2<f64>, r: &Matrix2<f64>) -> (Vector2<f64>, Matrix2<f64>) {
        let y = z - self.x.fixed_rows::<2>(0);
        let s = self.p.fixed_view::<2, 2>(0, 0) + r;
        (y, symmetrise(&s))
    }

    /// Joseph-form update at this (already predicted) state.
    fn update<D: Dynamics<N>>(
        &mut self,
        d: &D,
        z: &Vector2<f64>,
        r: &Matrix2<f64>,
    ) -> Result<(), MotionError> {
        let (y, s) = self.innovation(z, r);
        let s_inv = s
            .try_inverse()
            .filter(|_| s[(0, 0)] > 0.0 && s.determinant() > 0.0)
            .ok_or_else(|| MotionError::NotPositiveDefinite {
                what: "innovation covariance".into(),
            })?;
        let pht: SMatrix<f64, N, 2> = self.p.fixed_columns::<2>(0).into_owned();
        let k = pht * s_inv;
        self.x += k * y;
        d.wrap(&mut self.x);
        let mut ikh = Mat::<N>::identity();
        ikh.fixed_columns_mut::<2>(0).sub_assign(&k);
        self.p = symmetrise(&(ikh * self.p * ikh.transpose() + k * r * k.transpose()));
        check_finite(self.x.as_slice(), "state after update")
    }

    fn state<D: Dynamics<N>>(&self, d: &D) -> State {
        let (velocity, yaw_rate) = d.velocity(&self.x);
        State {
            time: self.time,
            position: [self.x[0], self.x[1]],
            velocity,
            cov_position: [
                [self.p[(0, 0)], self.p[(0, 1)]],
                [self.p[(1, 0)], self.p[(1, 1)]],
            ],
            yaw_rate,
        }
    }
}

/// The concrete filter behind [`Filter`].
#[derive(Debug, Clone)]
enum Core {
    Cv(ConstantVelocity, Kf<4>),
    Ct(ConstantTurn, Kf<5>),
}

macro_rules! dispatch {
    ($core:expr, $d:ident, $kf:ident => $e:expr) => {
        match $core {
            Core::Cv($d, $kf) => $e,
            Core::Ct($d, $kf) => $e,
        }
    };
}

/// Online (extended) Kalman filter of one track, for association.
///
/// ```
/// use cogrid_track::motion::{ConstantVelocity, Filter, Measurement};
/// let r = [[0.01, 0.0], [0.0, 0.01]];
/// let m0 = Measurement { time: 0.0, position: [0.0, 0.0], cov: r };
/// let mut f = Filter::new(ConstantVelocity { accel_sigma: 1.0 }, &m0, [0.0, 0.0], 10.0).unwrap();
/// for k in 1..=10 {
///     let t = k as f64 * 0.1;
///     f.update(&Measurement { time: t, position: [2.0 * t, 0.0], cov: r }).unwrap();
/// }
/// assert!((f.state().velocity[0] - 2.0).abs() < 0.2);
/// let next = Measurement { time: 1.1, position: [2.2, 0.0], cov: r };
/// assert!(f.mahalanobis2(&next) < 1.0);
/// ```
#[derive(Debug, Clone)]
pub struct Filter<M> {
    model: M,
    core: Core,
}

impl<M: MotionModel> Filter<M> {
    /// Starts at the first measurement with the given initial velocity (m/s)
    /// and its standard deviation per axis (m/s, > 0). For [`ConstantTurn`]
    /// the speed and course come from `velocity`, the turn rate starts at 0
    /// with σ = [`INITIAL_YAW_RATE_SIGMA`].
    ///
    /// # Errors
    ///
    /// [`MotionError::NonFinite`] or [`MotionError::NotPositiveDefinite`] on a
    /// non-finite measurement or velocity, or a `velocity_sigma` that is not > 0.
    pub fn new(
        model: M,
        first: &Measurement,
        velocity: [f64; 2],
        velocity_sigma: f64,
    ) -> Result<Self, MotionError> {
        let kind = model.kind();
        check_start(&kind, velocity, velocity_sigma)?;
        let core = match kind {
            Kind::Cv(d) => Core::Cv(d, Kf::start(&d, first, velocity, velocity_sigma)?),
            Kind::Ct(d) => Core::Ct(d, Kf::start(&d, first, velocity, velocity_sigma)?),
        };
        Ok(Filter { model, core })
    }

    /// The model.
    pub fn model(&self) -> &M {
        &self.model
    }

    /// Time of the current state (s).
    pub fn time(&self) -> f64 {
        dispatch!(&self.core, _d, kf => kf.time)
    }

    /// Predicts to `time` (≥ the current time).
    ///
    /// # Errors
    ///
    /// [`MotionError::TimeNotIncreasing`] if `time` is before the current time,
    /// [`MotionError::NonFinite`] if it is not finite.
    pub fn predict(&mut self, time: f64) -> Result<(), MotionError> {
        dispatch!(&mut self.core, d, kf => {
            *kf = kf.predicted(d, time)?.0;
            Ok(())
        })
    }

    /// Predicts to `m.time` if needed, then updates with `m`. On error the
    /// filter is unchanged.
    ///
    /// # Errors
    ///
    /// [`MotionError::NonFinite`] on a non-finite input, [`MotionError::TimeNotIncreasing`]
    /// if time goes backwards, [`MotionError::NotPositiveDefinite`] on a covariance that
    /// is not positive (semi)definite; the filter is then unchanged.
    pub fn update(&mut self, m: &Measurement) -> Result<(), MotionError> {
        let (z, r) = measurement(m)?;
        dispatch!(&mut self.core, d, kf => {
            let mut next = kf.predicted(d, m.time)?.0;
            next.update(d, &z, &r)?;
            *kf = next;
            Ok(())
        })
    }

    /// The current state.
    pub fn state(&self) -> State {
        dispatch!(&self.core, d, kf => kf.state(d))
    }

    /// The state predicted to `time`, without changing the filter; the
    /// current state if `time` is not after the current time or not finite.
    pub fn predicted_at(&self, time: f64) -> State {
        dispatch!(&self.core, d, kf => match kf.predicted(d, time) {
            Ok((p, _)) => p.state(d),
            Err(_) => kf.state(d),
        })
    }

    /// Squared Mahalanobis distance of `m` to the prediction at `m.time`
    /// (S = HPH' + R); `f64::INFINITY` for an invalid measurement or a time
    /// before the filter's.
    pub fn mahalanobis2(&self, m: &Measurement) -> f64 {
        let Ok((z, r)) = measurement(m) else {
            return f64::INFINITY;
        };
        dispatch!(&self.core, d, kf => {
            let Ok((p, _)) = kf.predicted(d, m.time) else { return f64::INFINITY };
            let (y, s) = p.innovation(&z, &r);
            match s.cholesky() {
                Some(ch) => y.dot(&ch.solve(&y)).max(0.0),
                None => f64::INFINITY,
            }
        })
    }
}

/// One forward step's record for the smoother.
struct Record<const N: usize> {
    filtered: Kf<N>,
    predicted: Kf<N>,
    jacobian: Mat<N>,
}

fn forward<const N: usize, D: Dynamics<N>>(
    d: &D,
    steps: &[Step],
    vel: [f64; 2],
    vs: f64,
) -> Result<Vec<Record<N>>, MotionError> {
    let Some(Step::Measured(first)) = steps.first() else {
        return Err(MotionError::NoMeasurement);
    };
    let start = Kf::start(d, first, vel, vs)?;
    let mut out = Vec::with_capacity(steps.len());
    out.push(Record {
        filtered: start,
        predicted: start,
        jacobian: Mat::<N>::identity(),
    });
    let mut kf = start;
    for step in &steps[1..] {
        let (pred, f) = kf.predicted(d, step.time())?;
        kf = pred;
        if let Step::Measured(m) = step {
            let (z, r) = measurement(m)?;
            kf.update(d, &z, &r)?;
        }
        out.push(Record {
            filtered: kf,
            predicted: pred,
            jacobian: f,
        });
    }
    Ok(out)
}

fn rts<const N: usize, D: Dynamics<N>>(
    d: &D,
    recs: &[Record<N>],
) -> Result<Vec<State>, MotionError> {
    let n = recs.len();
    let mut out = vec![recs[n - 1].filtered.state(d); n];
    let mut next = recs[n - 1].filtered;
    for k in (0..n - 1).rev() {
        let (f, pred) = (&recs[k].filtered, &recs[k + 1].predicted);
        let ch = pred
            .p
            .cholesky()
            .ok_or_else(|| MotionError::NotPositiveDefinite {
                what: "predicted covariance".into(),
            })?;
        // C' = P_pred⁻¹ F P_f.
        let c = ch.solve(&(recs[k + 1].jacobian * f.p)).transpose();
        let mut x = f.x + c * d.diff(&next.x, &pred.x);
        d.wrap(&mut x);
        let p = symmetrise(&(f.p + c * (next.p - pred.p) * c.transpose()));
        next = Kf { time: f.time, x, p };
        out[k] = next.state(d);
    }
    Ok(out)
}

fn run<M: MotionModel>(
    model: &M,
    steps: &[Step],
    vel: [f64; 2],
    vs: f64,
    smoothed: bool,
) -> Result<Vec<State>, MotionError> {
    let kind = model.kind();
    check_start(&kind, vel, vs)?;
    macro_rules! go {
        ($d:expr) => {{
            let recs = forward(&$d, steps, vel, vs)?;
            if smoothed {
                rts(&$d, &recs)
            } else {
                Ok(recs.iter().map(|r| r.filtered.state(&$d)).collect())
            }
        }};
    }
    match kind {
        Kind::Cv(d) => go!(d),
        Kind::Ct(d) => go!(d),
    }
}

/// Forward filter then RTS backward pass over `steps` (time non-decreasing;
/// the first must be [`Step::Measured`]); one smoothed [`State`] per step, in
/// order, gaps ([`Step::Predict`]) filled by the smoother.
///
/// # Errors
///
/// [`MotionError::NoMeasurement`] if `steps` is empty or does not start with a
/// measurement; [`MotionError::NonFinite`] on a non-finite input, [`MotionError::TimeNotIncreasing`]
/// if time goes backwards, [`MotionError::NotPositiveDefinite`] on a covariance that
/// is not positive (semi)definite.
///
/// # Examples
///
/// ```
/// use cogrid_track::motion::{smooth, ConstantVelocity, Measurement, Step};
/// let r = [[1e-4, 0.0], [0.0, 1e-4]];
/// let m = |t: f64| Step::Measured(Measurement { time: t, position: [t, 2.0 * t], cov: r });
/// let steps = [m(0.0), m(1.0), Step::Predict(2.0), m(3.0)];
/// let s = smooth(&ConstantVelocity { accel_sigma: 0.1 }, &steps, [0.0, 0.0], 10.0).unwrap();
/// assert!((s[2].position[0] - 2.0).abs() < 0.01 && (s[2].position[1] - 4.0).abs() < 0.01);
/// ```
pub fn smooth<M: MotionModel>(
    model: &M,
    steps: &[Step],
    initial_velocity: [f64; 2],
    velocity_sigma: f64,
) -> Result<Vec<State>, MotionError> {
    run(model, steps, initial_velocity, velocity_sigma, true)
}

/// The forward (filtered) states of [`smooth`]'s first pass, one per step.
///
/// # Errors
///
/// As [`smooth`].
///
/// # Examples
///
/// ```
/// use cogrid_track::motion::{filter, ConstantVelocity, Measurement, Step};
/// let r = [[1e-4, 0.0], [0.0, 1e-4]];
/// let steps = [Step::Measured(Measurement { time: 0.0, position: [1.0, 1.0], cov: r }), Step::Predict(1.0)];
/// let f = filter(&ConstantVelocity { accel_sigma: 0.1 }, &steps, [1.0, 0.0], 1.0).unwrap();
/// assert_eq!(f[1].position, [2.0, 1.0]);
/// ```
pub fn filter<M: MotionModel>(
    model: &M,
    steps: &[Step],
    initial_velocity: [f64; 2],
    velocity_sigma: f64,
) -> Result<Vec<State>, MotionError> {
    run(model, steps, initial_velocity, velocity_sigma, false)
}
