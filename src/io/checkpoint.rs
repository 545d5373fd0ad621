//! Versioned binary checkpoints.
//!
//! Layout (all integers little-endian):
//! | bytes | content |
//! | --- | --- |
//! | 8 | magic `CAPDEMCK` |
//! | 4 | format version ([`FORMAT_VERSION`]) |
//! | 8 | payload length in bytes |
//! | 8 | FNV-1a 64 checksum of the payload |
//! | n | payload: the state, bincode 2 (standard config) |
//!
//! f64 values are stored as their raw bits, so a resumed run is bit-identical to the
//! uninterrupted one. Files are written atomically; a truncated, corrupted or foreign
//! file is refused with a [`CheckpointError`] that says which.

use serde::{Serialize, de::DeserializeOwned};
use std::path::{Path, PathBuf};
use thiserror::Error;

const MAGIC: &[u8; 8] = b"CAPDEMCK";
/// Bumped whenever the serialised state changes shape.
pub const FORMAT_VERSION: u32 = 1;
const HEADER_LEN: usize = 8 + 4 + 8 + 8;

/// Why a checkpoint could not be written or read.
#[derive(Debug, Error)]
pub enum CheckpointError {
    /// The file could not be read or written.
    #[error("cannot read or write checkpoint {path}: {source}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// The file does not start with capdem's magic bytes.
    #[error("{path} is not a capdem checkpoint (bad magic bytes)")]
    Foreign {
        /// The file.
        path: PathBuf,
    },
    /// A checkpoint of another format version ([`FORMAT_VERSION`]).
    #[error("{path} has checkpoint format version {found}; this capdem reads version {expected}")]
    Version {
        /// The file.
        path: PathBuf,
        /// Its version.
        found: u32,
        /// The version this build reads.
        expected: u32,
    },
    /// The payload is shorter than the header says.
    #[error("{path} is truncated: header says {expected} payload bytes, file holds {found}")]
    Truncated {
        /// The file.
        path: PathBuf,
        /// Payload length the header gives, in bytes.
        expected: u64,
        /// Payload length the file holds, in bytes.
        found: u64,
    },
    /// The payload's FNV-1a checksum does not match the header's.
    #[error("{path} is corrupted: payload checksum mismatch")]
    Corrupted {
        /// The file.
        path: PathBuf,
    },
    /// The payload passed its checksum but does not decode (or exceeds the decode limit).
    #[error("{path}: cannot decode checkpoint payload: {message}")]
    Decode {
        /// The file.
        path: PathBuf,
        /// The decoder's message.
        message: String,
    },
}

/// FNV-1a, 64 bit: detects corruption, not tampering.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ b as u64).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Serialises `state` and writes it to `path` atomically.
pub fn save<T: Serialize>(path: &Path, state: &T) -> Result<(), CheckpointError> {
    let payload =
        bincode::serde::encode_to_vec(state, bincode::config::standard()).map_err(|e| {
            CheckpointError::Decode {
                path: path.into(),
                message: e.to_string(),
            }
        })?;
    crate::io::atomic::write_atomic(path, &frame(&payload)).map_err(|source| CheckpointError::Io {
        path: path.into(),
        source,
    })
}

/// The file bytes of a payload: header (magic, version, length, checksum), then the payload.
pub fn frame(payload: &[u8]) -> Vec<u8> {
    let mut bytes = Vec::with_capacity(HEADER_LEN + payload.len());
    bytes.extend_from_slice(MAGIC);
    bytes.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
    bytes.extend_from_slice(&fnv1a(payload).to_le_bytes());
    bytes.extend_from_slice(payload);
    bytes
}

/// Reads a checkpoint written by [`save`], refusing foreign, truncated or corrupted files.
pub fn load<T: DeserializeOwned>(path: &Path) -> Result<T, CheckpointError> {
    let bytes = std::fs::read(path).map_err(|source| CheckpointError::Io {
        path: path.into(),
        source,
    })?;
    decode(path, &bytes)
}

/// [`load`] of bytes already read; `path` names them in errors.
pub fn decode<T: DeserializeOwned>(path: &Path, bytes: &[u8]) -> Result<T, CheckpointError> {
    if bytes.len() < 8 || &bytes[..8] != MAGIC {
        return Err(CheckpointError::Foreign { path: path.into() });
    }
    if bytes.len() < HEADER_LEN {
        return Err(CheckpointError::Truncated {
            path: path.into(),
            expected: HEADER_LEN as u64,
            found: bytes.len() as u64,
        });
    }
    let word = |at: usize| u64::from_le_bytes(bytes[at..at + 8].try_into().unwrap());
    let version = u32::from_le_bytes(bytes[8..12].try_into().unwrap());
    if version != FORMAT_VERSION {
        return Err(CheckpointError::Version {
            path: path.into(),
            found: version,
            expected: FORMAT_VERSION,
        });
    }
    let (length, checksum) = (word(12), word(20));
    let payload = &bytes[HEADER_LEN..];
    if payload.len() as u64 != length {
        return Err(CheckpointError::Truncated {
            path: path.into(),
            expected: length,
            found: payload.len() as u64,
        });
    }
    if fnv1a(payload) != checksum {
        return Err(CheckpointError::Corrupted { path: path.into() });
    }
    // The limit bounds what a (mutated) length prefix may make the decoder allocate: without
    // it a 5 kB file asked for 5e17 bytes and aborted (verification/fixtures/fuzz/agglomerate/
    // huge_length_prefix). Encoding needs no limit; the format is the same.
    let config = bincode::config::standard().with_limit::<DECODE_LIMIT_BYTES>();
    let (state, _) = bincode::serde::decode_from_slice(payload, config).map_err(|e| {
        CheckpointError::Decode {
            path: path.into(),
            message: match e {
                bincode::error::DecodeError::LimitExceeded => format!(
                    "a length in the file claims more than the decode limit of \
                     {DECODE_LIMIT_BYTES} bytes"
                ),
                e => e.to_string(),
            },
        }
    })?;
    Ok(state)
}

/// Largest memory a decoded checkpoint may claim \[bytes\]: 8 GiB, above a million-particle state
/// with its contacts (a 4000-particle agglomerate decodes to a few MB), below this machine's.
pub const DECODE_LIMIT_BYTES: usize = 8 << 30;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::state::{Particles, Vec3};

    fn sample() -> Particles {
        let mut p = Particles::default();
        p.push(Vec3::new(1e-6, -2e-6, 0.1 + 0.2), 11e-6, 2500.0, 0);
        p.push(
            Vec3::new(f64::MIN_POSITIVE, 1.0 / 3.0, -0.0),
            44e-6,
            2500.0,
            1,
        );
        p.velocity[1] = Vec3::new(std::f64::consts::PI, 1e-300, -7.5);
        p
    }

    fn temp(name: &str) -> PathBuf {
        std::env::temp_dir().join(format!("capdem-ck-{}-{name}", std::process::id()))
    }

    #[test]
    fn round_trip_is_bit_identical() {
        let path = temp("roundtrip");
        save(&path, &sample()).unwrap();
        let back: Particles = load(&path).unwrap();
        let bits = |p: &Particles| -> Vec<u64> {
            p.position
                .iter()
                .chain(&p.velocity)
                .flat_map(|v| v.iter().map(|x| x.to_bits()))
                .collect()
        };
        assert_eq!(bits(&back), bits(&sample()));
        assert_eq!(back, sample());
        std::fs::remove_file(path).unwrap();
    }

    #[test]
    fn refuses_truncated_foreign_and_corrupted_files() {
        let path = temp("bad");
        save(&path, &sample()).unwrap();
        let good = std::fs::read(&path).unwrap();

        std::fs::write(&path, &good[..good.len() - 5]).unwrap();
        assert!(matches!(
            load::<Particles>(&path),
            Err(CheckpointError::Truncated { .. })
        ));

        std::fs::write(&path, b"ITEM: TIMESTEP\n0\n").unwrap();
        assert!(matches!(
            load::<Particles>(&path),
            Err(CheckpointError::Foreign { .. })
        ));

        let mut flipped = good.clone();
        *flipped.last_mut().unwrap() ^= 1;
        std::fs::write(&path, &flipped).unwrap();
        assert!(matches!(
            load::<Particles>(&path),
            Err(CheckpointError::Corrupted { .. })
        ));

        let mut newer = good;
        newer[8] = 99;
        std::fs::write(&path, &newer).unwrap();
        let err = load::<Particles>(&path).unwrap_err().to_string();
        assert!(err.contains("format version 99"), "{err}");
        std::fs::remove_file(path).unwrap();
    }
}
