//! Output files that appear whole or not at all: everything is written to a temporary
//! file beside the destination and renamed over it only once complete. A failed or
//! interrupted write leaves the destination untouched and no temporary behind.

use std::fs::{self, File};
use std::io::{self, BufWriter};
use std::path::{Path, PathBuf};

/// A file being written beside its destination; removed on drop unless committed.
#[derive(Debug)]
pub struct AtomicFile {
    tmp: PathBuf,
    dest: PathBuf,
    committed: bool,
}

impl AtomicFile {
    /// Reserves a temporary path beside `dest` (so the final rename stays on one file
    /// system). Creates nothing yet.
    pub fn new(dest: &Path) -> io::Result<Self> {
        let name = dest.file_name().ok_or_else(|| {
            io::Error::new(io::ErrorKind::InvalidInput, "the output path names no file")
        })?;
        let mut tmp_name = std::ffi::OsString::from(".");
        tmp_name.push(name);
        tmp_name.push(format!(".{}.tmp", std::process::id()));
        Ok(Self { tmp: dest.with_file_name(tmp_name), dest: dest.to_path_buf(), committed: false })
    }

    /// Where to write the content.
    pub fn tmp_path(&self) -> &Path {
        &self.tmp
    }

    /// Moves the finished temporary file onto the destination.
    pub fn commit(mut self) -> io::Result<()> {
        fs::rename(&self.tmp, &self.dest)?;
        self.committed = true;
        Ok(())
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_file(&self.tmp);
        }
    }
}

/// Writes `dest` through `write`, atomically.
pub fn write_with(
    dest: &Path,
    write: impl FnOnce(&mut BufWriter<File>) -> io::Result<()>,
) -> io::Result<()> {
    let file = AtomicFile::new(dest)?;
    let mut out = BufWriter::new(File::create(file.tmp_path())?);
    write(&mut out)?;
    out.into_inner().map_err(io::IntoInnerError::into_error)?.sync_all()?;
    file.commit()
}
