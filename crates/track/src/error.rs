//! Typed errors of the object level: bad parameters, bad frames, failures of
//! the crates below.

/// What went wrong while building or tracking objects.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum TrackError {
    /// A parameter out of its domain (`[track]` table of the configuration).
    #[error("invalid track parameter {name}: {reason}")]
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// Why it was rejected.
        reason: String,
    },
    /// Frames given out of order or twice.
    #[error("frame {frame} (t = {time} s) comes after frame {previous} (t = {previous_time} s)")]
    FrameOrder {
        /// The frame given.
        frame: usize,
        /// Its time (s).
        time: f64,
        /// The frame before it.
        previous: usize,
        /// The time of the frame before it (s).
        previous_time: f64,
    },
    /// A non-finite number in a frame's input.
    #[error("frame {frame}: non-finite {what}")]
    NonFinite {
        /// The frame.
        frame: usize,
        /// What the value is.
        what: String,
    },
    /// Clustering or assignment failed.
    #[error("evaluation step")]
    Eval(#[source] cogrid_eval::EvalError),
    /// The motion filter failed (a numerical failure on degenerate input).
    #[error("motion filter of track {track}")]
    Motion {
        /// The track id.
        track: u64,
        /// The cause.
        #[source]
        source: crate::motion::MotionError,
    },
    /// A tracks file could not be read or written.
    #[error("{path}: {message}")]
    File {
        /// The file.
        path: std::path::PathBuf,
        /// What went wrong (line and field where known).
        message: String,
    },
}

impl From<cogrid_eval::EvalError> for TrackError {
    fn from(e: cogrid_eval::EvalError) -> Self {
        TrackError::Eval(e)
    }
}

pub(crate) fn param(name: &'static str, reason: impl Into<String>) -> TrackError {
    TrackError::InvalidParameter {
        name,
        reason: reason.into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cogrid_dst_core::testing::assert_each_cause_once;

    #[test]
    fn each_cause_is_printed_once() {
        let eval = TrackError::Eval(cogrid_eval::EvalError::Io {
            path: "t.csv".into(),
            source: std::io::Error::other("gone"),
        });
        assert_each_cause_once(&eval);
        // Two causes below the tracker's own message.
        let c1 = std::error::Error::source(&eval).unwrap();
        assert!(c1.source().is_some());
    }
}
