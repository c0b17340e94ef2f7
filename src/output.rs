//! Output files: every file is written to a temporary file in its folder and renamed into place,
//! so an interrupted command leaves the previous results intact and never a half-written file.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::{Error, InputError};

/// Write `bytes` to `path` atomically (temp file in the same folder, then rename).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), Error> {
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let mut builder = tempfile::Builder::new();
    builder.prefix(".gravcomp-").suffix(".tmp");
    // A temp file is 0600; results are meant to be shared, so give them the mode (and umask)
    // of an ordinary new file.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o666));
    }
    let mut tmp = builder
        .tempfile_in(dir)
        .map_err(|e| Error::io(path, "write the output file", &e))?;
    tmp.write_all(bytes)
        .and_then(|_| tmp.as_file().sync_all())
        .map_err(|e| Error::io(path, "write the output file", &e))?;
    tmp.persist(path)
        .map_err(|e| Error::io(path, "write the output file", &e.error))?;
    Ok(())
}

/// An output folder that exists and is writable.
#[derive(Debug, Clone)]
pub struct OutputDir {
    pub path: PathBuf,
}

impl OutputDir {
    /// Create the folder (and its parents) and check that a file can be written in it, before
    /// any work is done.
    pub fn create(path: &Path) -> Result<OutputDir, Error> {
        if path.exists() && !path.is_dir() {
            return Err(InputError::new(path, "--out", "exists and is not a folder").into());
        }
        std::fs::create_dir_all(path).map_err(|e| {
            Error::from(InputError::new(
                path,
                "--out",
                format!("cannot create the output folder: {e}"),
            ))
        })?;
        tempfile::Builder::new()
            .prefix(".gravcomp-probe-")
            .tempfile_in(path)
            .map_err(|e| {
                Error::from(InputError::new(
                    path,
                    "--out",
                    format!("cannot write in the output folder: {e}"),
                ))
            })?;
        Ok(OutputDir {
            path: path.to_path_buf(),
        })
    }

    pub fn file(&self, name: &str) -> PathBuf {
        self.path.join(name)
    }

    pub fn write(&self, name: &str, bytes: &[u8]) -> Result<PathBuf, Error> {
        let p = self.file(name);
        write_atomic(&p, bytes)?;
        Ok(p)
    }
}

/// Pretty JSON, refusing NaN and infinities (serde_json would write them as null).
pub fn to_json<T: serde::Serialize>(value: &T) -> Result<String, Error> {
    let v = serde_json::to_value(value).map_err(|e| Error::Internal(e.to_string()))?;
    fn check(v: &serde_json::Value, path: &str) -> Result<(), Error> {
        match v {
            serde_json::Value::Null => {
                Err(Error::Internal(format!("{path} is not a finite number")))
            }
            serde_json::Value::Array(a) => a
                .iter()
                .enumerate()
                .try_for_each(|(i, x)| check(x, &format!("{path}[{i}]"))),
            serde_json::Value::Object(o) => o
                .iter()
                .try_for_each(|(k, x)| check(x, &format!("{path}.{k}"))),
            _ => Ok(()),
        }
    }
    check(&v, "output")?;
    serde_json::to_string_pretty(value).map_err(|e| Error::Internal(e.to_string()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_replaces_and_leaves_no_temp_file() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("a.json");
        write_atomic(&p, b"one").unwrap();
        write_atomic(&p, b"two").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names.len(), 1, "{names:?}");
    }

    #[cfg(unix)]
    #[test]
    fn written_files_get_the_mode_of_an_ordinary_file() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let ordinary = dir.path().join("ordinary");
        std::fs::write(&ordinary, b"x").unwrap();
        let ours = dir.path().join("ours");
        write_atomic(&ours, b"x").unwrap();
        let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&ours), mode(&ordinary));
    }

    #[test]
    fn output_dir_under_a_file_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("file");
        std::fs::write(&f, b"x").unwrap();
        assert!(matches!(
            OutputDir::create(&f.join("sub")),
            Err(Error::Input(_))
        ));
        assert!(matches!(OutputDir::create(&f), Err(Error::Input(_))));
    }
}
