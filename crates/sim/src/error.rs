//! Typed errors of scenario parsing, validation and recording output.

use std::path::PathBuf;

/// What went wrong building or writing a simulation.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// The scenario TOML does not parse.
    #[error("scenario TOML does not parse")]
    Toml(#[from] toml::de::Error),
    /// The scenario parses but is not usable (the message says which field and why).
    #[error("invalid scenario: {0}")]
    Invalid(String),
    /// An I/O error on a file.
    #[error("{path}: I/O error")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// A malformed truth file (CSV or JSON), with the line where it helps.
    #[error("{path}: {what}")]
    Malformed {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        what: String,
    },
    /// An error of the LiDAR formats (scans, labels, poses, times, source folders).
    #[error(transparent)]
    Lidar(#[from] cogrid_lidar::LidarError),
}

impl SimError {
    pub(crate) fn io(path: impl Into<PathBuf>, source: std::io::Error) -> Self {
        SimError::Io {
            path: path.into(),
            source,
        }
    }
    pub(crate) fn malformed(path: impl Into<PathBuf>, what: impl Into<String>) -> Self {
        SimError::Malformed {
            path: path.into(),
            what: what.into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cogrid_dst_core::testing::assert_each_cause_once;

    #[test]
    fn each_cause_is_printed_once() {
        let toml = SimError::from(toml::from_str::<toml::Value>("a = ").unwrap_err());
        let io = SimError::Io {
            path: "s/truth/boxes.csv".into(),
            source: std::io::Error::other("full"),
        };
        for e in [&toml, &io] {
            assert_each_cause_once(e);
            assert!(std::error::Error::source(e).is_some());
        }
        assert!(io.to_string().contains("boxes.csv"));
    }
}
