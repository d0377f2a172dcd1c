//! Writing result files: whole or not at all.
//!
//! Every file goes through [`write_atomic`]: the bytes are written to a temporary file in the target's
//! directory, flushed to disk and then renamed over the target, so a reader (or a crash) never sees a
//! half-written `trace.csv` or plot. Numbers are written so that they read back to the same `f64`.

use std::fs::{self, OpenOptions};
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use crate::{Error, Result};

/// Distinguishes temporary files of concurrent writers within one process.
static TEMP_COUNTER: AtomicU64 = AtomicU64::new(0);

fn io_error(path: &Path, source: io::Error) -> Error {
    Error::Io {
        path: path.display().to_string(),
        source,
    }
}

/// Writes `bytes` to `path` atomically: parent directories are created, the data goes to a temporary
/// file next to the target, is synced, and the temporary file is renamed over the target (replacing
/// an existing file). On failure the temporary file is removed and the target is left untouched.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let file_name = path.file_name().ok_or_else(|| {
        io_error(
            path,
            io::Error::new(io::ErrorKind::InvalidInput, "not a file path"),
        )
    })?;
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    fs::create_dir_all(&dir).map_err(|e| io_error(&dir, e))?;

    // Create a fresh temporary file; `create_new` guarantees we never clobber someone else's.
    let (tmp, mut file) = {
        let mut attempt = 0;
        loop {
            let n = TEMP_COUNTER.fetch_add(1, Ordering::Relaxed);
            let name = format!(
                ".{}.{}-{}.tmp",
                file_name.to_string_lossy(),
                std::process::id(),
                n
            );
            let tmp = dir.join(name);
            match OpenOptions::new().write(true).create_new(true).open(&tmp) {
                Ok(f) => break (tmp, f),
                Err(e) if e.kind() == io::ErrorKind::AlreadyExists && attempt < 100 => attempt += 1,
                Err(e) => return Err(io_error(path, e)),
            }
        }
    };

    let written = file
        .write_all(bytes)
        .and_then(|()| file.sync_all())
        .and_then(|()| {
            drop(file);
            fs::rename(&tmp, path)
        });
    if let Err(e) = written {
        let _ = fs::remove_file(&tmp);
        return Err(io_error(path, e));
    }
    Ok(())
}

/// Formats a finite `f64` so that parsing the text gives back the same number: the shortest
/// round-trip digits, positional for ordinary magnitudes and in exponent form (`1.5e-9`) for very
/// small or very large ones so that a column of pascals or strains stays short.
pub fn format_f64(v: f64) -> String {
    let a = v.abs();
    if a == 0.0 || (1e-4..1e15).contains(&a) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

/// Writes a CSV file of numbers with the given header. Every row must have one value per column and
/// every value must be finite: a NaN or infinity is refused (`Error::Run` naming the column and row)
/// rather than written as text that other tools would misread.
pub fn write_csv(path: &Path, header: &[&str], rows: &[Vec<f64>]) -> Result<()> {
    let header: Vec<String> = header.iter().map(|h| h.to_string()).collect();
    let mut text_rows = Vec::with_capacity(rows.len());
    for (i, row) in rows.iter().enumerate() {
        check_width(path, &header, i, row.len())?;
        let mut text = Vec::with_capacity(row.len());
        for (v, name) in row.iter().zip(&header) {
            if !v.is_finite() {
                return Err(Error::Run(format!(
                    "{}: refusing to write non-finite value {v} in column `{name}` (data row {})",
                    path.display(),
                    i + 1
                )));
            }
            text.push(format_f64(*v));
        }
        text_rows.push(text);
    }
    write_csv_records(path, &header, &text_rows)
}

/// Writes a CSV file of text records (for tables that mix names and numbers). Fields are quoted by
/// the `csv` crate where needed; every row must have one field per column.
pub fn write_csv_records(path: &Path, header: &[String], rows: &[Vec<String>]) -> Result<()> {
    let mut writer = csv::Writer::from_writer(Vec::new());
    let csv_error = |e: csv::Error| Error::Run(format!("{}: {e}", path.display()));
    writer.write_record(header).map_err(csv_error)?;
    for (i, row) in rows.iter().enumerate() {
        check_width(path, header, i, row.len())?;
        writer.write_record(row).map_err(csv_error)?;
    }
    let bytes = writer
        .into_inner()
        .map_err(|e| Error::Run(format!("{}: {e}", path.display())))?;
    write_atomic(path, &bytes)
}

fn check_width(path: &Path, header: &[String], row: usize, len: usize) -> Result<()> {
    if len != header.len() {
        return Err(Error::Run(format!(
            "{}: data row {} has {len} values but the header has {} columns",
            path.display(),
            row + 1,
            header.len()
        )));
    }
    Ok(())
}

/// Writes a JSON value, pretty-printed, with a trailing newline.
pub fn write_json(path: &Path, value: &serde_json::Value) -> Result<()> {
    let mut text = serde_json::to_string_pretty(value)
        .map_err(|e| Error::Run(format!("{}: {e}", path.display())))?;
    text.push('\n');
    write_atomic(path, text.as_bytes())
}

#[cfg(test)]
mod tests {
    use super::format_f64;

    #[test]
    fn floats_round_trip() {
        for v in [
            0.0,
            -0.0,
            1.0,
            0.1,
            1.0 / 3.0,
            2.5e8,
            1.234e-7,
            -5e-300,
            f64::MAX,
            f64::MIN_POSITIVE,
            123456.789,
        ] {
            let s = format_f64(v);
            assert_eq!(s.parse::<f64>().unwrap(), v, "{s}");
        }
        assert_eq!(format_f64(1.5e-9), "1.5e-9");
        assert_eq!(format_f64(0.02), "0.02");
        assert_eq!(format_f64(200e6), "200000000");
    }
}
