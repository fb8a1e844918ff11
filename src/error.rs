//! Typed errors of the pipeline; each names the frame, source or file concerned.

use std::path::PathBuf;

/// What stopped the pipeline.
#[derive(Debug, thiserror::Error)]
pub enum PipelineError {
    /// A bad configuration value.
    #[error("configuration: {0}")]
    Config(String),
    /// A configuration file that does not parse.
    #[error("{path}: {message}")]
    ConfigFile {
        /// The file.
        path: PathBuf,
        /// The parser's message.
        message: String,
    },
    /// A frame that could not be read or processed.
    #[error("frame {frame} (t = {time:.3} s), source {source_name}: {message}")]
    BadFrame {
        /// Frame index.
        frame: usize,
        /// Frame time (s).
        time: f64,
        /// The source concerned.
        source_name: String,
        /// What went wrong.
        message: String,
    },
    /// The recording holds nothing to process.
    #[error("nothing to process: {0}")]
    Empty(String),
    /// Reading the recording or its truth failed.
    #[error(transparent)]
    Lidar(#[from] cogrid_lidar::LidarError),
    /// Observation step failure.
    #[error(transparent)]
    Observe(#[from] cogrid_lidar::observe::ObserveError),
    /// Background-map failure.
    #[error(transparent)]
    Bgmap(#[from] cogrid_bgmap::BgmapError),
    /// Grid failure (lattice, files, pictures).
    #[error(transparent)]
    Grid(#[from] cogrid_grid::GridError),
    /// Evaluation failure.
    #[error(transparent)]
    Eval(#[from] cogrid_eval::EvalError),
    /// Simulation failure.
    #[error(transparent)]
    Sim(#[from] cogrid_sim::SimError),
    /// Object-level failure (tracking, smoothing, tracks files).
    #[error(transparent)]
    Track(#[from] cogrid_track::TrackError),
    /// Writing an output failed.
    #[error("{}: I/O error", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A chain prints each cause once: no message repeats its cause's text.
    #[test]
    fn io_errors_name_the_file_and_leave_the_cause_to_the_chain() {
        let e = PipelineError::Io {
            path: PathBuf::from("out/metrics.json"),
            source: std::io::Error::other("disk full"),
        };
        assert_eq!(e.to_string(), "out/metrics.json: I/O error");
        let cause = std::error::Error::source(&e).unwrap().to_string();
        assert_eq!(cause, "disk full");
    }
}
