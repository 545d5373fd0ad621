//! Atomic file writes: write to a temporary file in the same directory, flush it to
//! disk, then rename over the target. A reader (or a crash) sees either the old file
//! or the complete new one, never a partial write.
//!
//! Every error names the operation and the path it failed on (issue 18: "File exists",
//! "Read-only file system" or "No space left on device" alone do not say which file), and
//! keeps the OS error's kind. A temporary file left by a failed write is removed.

use std::fs::{self, File};
use std::io::{self, Write};
use std::path::Path;

/// `source` with the operation and the path in its message, same kind.
pub fn with_path(operation: &str, path: &Path, source: io::Error) -> io::Error {
    io::Error::new(
        source.kind(),
        format!("cannot {operation} {}: {source}", path.display()),
    )
}

/// `fs::create_dir_all` whose error names the directory.
pub fn create_dir_all(dir: &Path) -> io::Result<()> {
    fs::create_dir_all(dir).map_err(|e| with_path("create directory", dir, e))
}

/// Writes `bytes` to `path` atomically, creating parent directories as needed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> io::Result<()> {
    write_atomic_with(path, bytes, |file, bytes| file.write_all(bytes))
}

/// [`write_atomic`] with the writing step given (the tests inject a failing one).
fn write_atomic_with(
    path: &Path,
    bytes: &[u8],
    write: impl FnOnce(&mut File, &[u8]) -> io::Result<()>,
) -> io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    create_dir_all(dir)?;
    let name = path.file_name().ok_or_else(|| {
        with_path(
            "write",
            path,
            io::Error::new(io::ErrorKind::InvalidInput, "path has no file name"),
        )
    })?;
    let tmp = dir.join(format!(
        ".{}.tmp{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let written = (|| {
        let mut file = File::create(&tmp).map_err(|e| with_path("create", &tmp, e))?;
        write(&mut file, bytes).map_err(|e| with_path("write", &tmp, e))?;
        file.sync_all().map_err(|e| with_path("flush", &tmp, e))?;
        fs::rename(&tmp, path)
            .map_err(|e| with_path(&format!("rename {} to", tmp.display()), path, e))
    })();
    if written.is_err() {
        let _ = fs::remove_file(&tmp);
    }
    written
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_content_and_leaves_no_temporary() {
        let dir = std::env::temp_dir().join(format!("capdem-atomic-{}", std::process::id()));
        let path = dir.join("sub/out.txt");
        write_atomic(&path, b"first").unwrap();
        write_atomic(&path, b"second").unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"second");
        let leftovers: Vec<_> = fs::read_dir(path.parent().unwrap())
            .unwrap()
            .filter(|e| {
                e.as_ref()
                    .unwrap()
                    .file_name()
                    .to_string_lossy()
                    .contains(".tmp")
            })
            .collect();
        assert!(leftovers.is_empty());
        fs::remove_dir_all(&dir).unwrap();
    }

    /// A write that fails half-way (as on a full disk) removes its temporary file and names
    /// the path; the old content stays.
    #[test]
    fn failed_write_removes_temporary_and_names_path() {
        let dir = std::env::temp_dir().join(format!("capdem-atomic-fail-{}", std::process::id()));
        let path = dir.join("out.txt");
        write_atomic(&path, b"old").unwrap();
        let err = write_atomic_with(&path, b"new", |file, bytes| {
            file.write_all(&bytes[..1])?;
            Err(io::Error::new(
                io::ErrorKind::StorageFull,
                "No space left on device",
            ))
        })
        .unwrap_err();
        assert_eq!(err.kind(), io::ErrorKind::StorageFull);
        let msg = err.to_string();
        assert!(
            msg.contains("cannot write") && msg.contains(".out.txt.tmp"),
            "{msg}"
        );
        assert_eq!(fs::read(&path).unwrap(), b"old");
        let names: Vec<String> = fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        assert_eq!(names, vec!["out.txt".to_string()]);
        fs::remove_dir_all(&dir).unwrap();
    }

    /// A directory where the file should go, or a file where a directory should: the error
    /// names the path and the operation.
    #[test]
    fn errors_name_path_and_operation() {
        let dir = std::env::temp_dir().join(format!("capdem-atomic-names-{}", std::process::id()));
        let blocker = dir.join("file");
        write_atomic(&blocker, b"x").unwrap();
        let err = write_atomic(&blocker.join("below.txt"), b"y").unwrap_err();
        let msg = err.to_string();
        assert!(
            msg.contains("cannot create directory") && msg.contains("file"),
            "{msg}"
        );
        let err = create_dir_all(&blocker).unwrap_err().to_string();
        assert!(err.contains(&blocker.display().to_string()), "{err}");
        fs::remove_dir_all(&dir).unwrap();
    }
}
