//! Output files written whole or not at all, and the CSV formats of the
//! trace, the final state and the velocity histogram.

use std::fs::{self, File};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};

use thiserror::Error;

use super::run::TraceRow;
use crate::analysis::histogram::Histogram;
use crate::physics::GasState;

/// A file could not be written or read.
#[derive(Debug, Error)]
pub enum FileError {
    /// The output's folder is missing or not writable, or the path is a folder.
    #[error("cannot write {path}: {reason}")]
    Unwritable {
        /// The path.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// An I/O error while writing or reading.
    #[error("{path}: {source}")]
    Io {
        /// The path.
        path: PathBuf,
        /// The error.
        source: io::Error,
    },
    /// A file's content is not what the format says.
    #[error("{path}, line {line}: {reason}")]
    Format {
        /// The path.
        path: PathBuf,
        /// Line number, from 1.
        line: usize,
        /// What is wrong.
        reason: String,
    },
}

/// Checks, before a long run, that `path` can be written: its folder exists
/// and accepts a new file, and the path is not a folder. Writes nothing
/// that stays.
pub fn check_writable(path: &Path) -> Result<(), FileError> {
    let fail = |reason: String| FileError::Unwritable {
        path: path.to_path_buf(),
        reason,
    };
    if path.is_dir() {
        return Err(fail("it is a folder".into()));
    }
    let dir = parent_of(path);
    if !dir.is_dir() {
        return Err(fail(format!("the folder {} does not exist", dir.display())));
    }
    let probe = temporary_path(path);
    File::create(&probe).map_err(|e| fail(e.to_string()))?;
    let _ = fs::remove_file(&probe);
    Ok(())
}

fn parent_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

fn temporary_path(path: &Path) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    parent_of(path).join(format!(".{name}.tmp-{}", std::process::id()))
}

/// Writes a file atomically: `write` fills a temporary file beside `path`,
/// which is synced and renamed over `path` only if everything succeeded.
/// On failure nothing is left behind and an existing `path` is untouched.
pub fn write_atomically(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> io::Result<()>,
) -> Result<(), FileError> {
    let tmp = temporary_path(path);
    let io_err = |source| FileError::Io {
        path: path.to_path_buf(),
        source,
    };
    let result = (|| -> io::Result<()> {
        let file = File::create(&tmp)?;
        let mut w = BufWriter::new(file);
        write(&mut w)?;
        let file = w.into_inner().map_err(|e| e.into_error())?;
        file.sync_all()?;
        fs::rename(&tmp, path)
    })();
    if let Err(e) = result {
        let _ = fs::remove_file(&tmp);
        return Err(io_err(e));
    }
    sync_folder(path)
}

/// Forces the folder entry of `path` (a rename into it) onto the disk, so
/// that after a power cut the name points at the whole new file. Where a
/// folder cannot be opened for this (not a Unix system), nothing is done.
pub fn sync_folder(path: &Path) -> Result<(), FileError> {
    #[cfg(unix)]
    {
        let folder = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p,
            _ => Path::new("."),
        };
        File::open(folder)
            .and_then(|f| f.sync_all())
            .map_err(|source| FileError::Io {
                path: folder.to_path_buf(),
                source,
            })?;
    }
    #[cfg(not(unix))]
    let _ = path;
    Ok(())
}

/// Writes `value` as pretty-printed JSON (with a final newline),
/// atomically ([`write_atomically`]).
pub fn write_json(path: &Path, value: &impl serde::Serialize) -> Result<(), FileError> {
    write_atomically(path, |w| {
        serde_json::to_writer_pretty(&mut *w, value)?;
        writeln!(w)
    })
}

/// Writes the temperature trace:
/// `t,T,collisions,T_mf_ode,T_interval,crystal_fraction,E_kin,E_dissipated,E_injected`
/// (energies in J, cumulative since switch-on).
pub fn write_trace(path: &Path, trace: &[TraceRow]) -> Result<(), FileError> {
    write_atomically(path, |w| {
        writeln!(
            w,
            "t,T,collisions,T_mf_ode,T_interval,crystal_fraction,E_kin,E_dissipated,E_injected"
        )?;
        for r in trace {
            writeln!(
                w,
                "{},{},{},{},{},{},{},{},{}",
                r.t,
                r.temperature,
                r.collisions,
                r.t_mf_ode,
                r.t_interval,
                // Not taken at this sample: NaN, which CSV readers take as
                // missing.
                r.crystal_fraction.unwrap_or(f64::NAN),
                r.kinetic_energy,
                r.dissipated,
                r.injected
            )?;
        }
        Ok(())
    })
}

/// Writes the final state: header comments with the box side, then
/// `x,y,vx,vy` in SI units, one row per disk.
pub fn write_dump(path: &Path, state: &GasState) -> Result<(), FileError> {
    write_atomically(path, |w| {
        writeln!(w, "# granular-gas state")?;
        writeln!(w, "# box_side_m = {}", state.side)?;
        writeln!(w, "# radius_m = {}", state.radius)?;
        writeln!(w, "# time_s = {}", state.time)?;
        writeln!(w, "x,y,vx,vy")?;
        for (p, v) in state.positions.iter().zip(&state.velocities) {
            writeln!(w, "{},{},{},{}", p[0], p[1], v[0], v[1])?;
        }
        Ok(())
    })
}

/// Reads a state written by [`write_dump`] ([`parse_dump`] of the file's
/// text).
pub fn read_dump(path: &Path) -> Result<GasState, FileError> {
    let text = fs::read_to_string(path).map_err(|source| FileError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    parse_dump(&text, path)
}

/// The state in the text of a dump ([`write_dump`]'s format; `path` names
/// it in messages), checked as every state read from a file is
/// ([`GasState::check`]). A missing radius defaults to 1 mm (the paper's),
/// a missing time to 0.
pub fn parse_dump(text: &str, path: &Path) -> Result<GasState, FileError> {
    let bad = |line: usize, reason: String| FileError::Format {
        path: path.to_path_buf(),
        line,
        reason,
    };
    let mut side = None;
    let mut radius = 1e-3;
    let mut time = 0.0;
    let mut header_seen = false;
    let mut positions = Vec::new();
    let mut velocities = Vec::new();
    let mut data_lines = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let no = k + 1;
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        if let Some(comment) = line.strip_prefix('#') {
            if let Some((key, value)) = comment.split_once('=') {
                let key = key.trim();
                if !matches!(key, "box_side_m" | "radius_m" | "time_s") {
                    continue;
                }
                let value: f64 = value
                    .trim()
                    .parse()
                    .map_err(|_| bad(no, format!("{key} = {:?} is not a number", value.trim())))?;
                match key {
                    "box_side_m" => side = Some(value),
                    "radius_m" => radius = value,
                    _ => time = value,
                }
            }
            continue;
        }
        if !header_seen {
            if line.replace(' ', "") != "x,y,vx,vy" {
                return Err(bad(
                    no,
                    format!("expected the header x,y,vx,vy, found {line:?}"),
                ));
            }
            header_seen = true;
            continue;
        }
        let values: Vec<f64> = line
            .split(',')
            .map(|f| f.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| bad(no, format!("not a number: {e}")))?;
        if values.len() != 4 || values.iter().any(|v| !v.is_finite()) {
            return Err(bad(no, "expected four finite numbers x,y,vx,vy".into()));
        }
        positions.push([values[0], values[1]]);
        velocities.push([values[2], values[3]]);
        data_lines.push(no);
    }
    let side = side.ok_or_else(|| bad(1, "no '# box_side_m = ...' header comment".into()))?;
    let state = GasState {
        side,
        radius,
        time,
        positions,
        velocities,
    };
    // the checks every state read from a file passes; a disk's line is
    // its number after the header lines
    state.check().map_err(|reason| {
        let line = reason
            .strip_prefix("disk ")
            .and_then(|r| r.split(':').next()?.parse::<usize>().ok())
            .and_then(|i| data_lines.get(i).copied())
            .unwrap_or(1);
        bad(line, reason)
    })?;
    Ok(state)
}

/// Writes `image` as a PNG file, atomically, as small as its content
/// allows: grey when every pixel is grey (the uniform colour mode, the
/// paper's black and white), else RGB; an alpha channel is dropped (every
/// picture this program makes is opaque). The one PNG writer of the
/// program: snapshots, screenshots and charts.
pub fn write_png(path: &Path, image: &image::DynamicImage) -> Result<(), FileError> {
    let rgb = image.to_rgb8();
    let grey = rgb.pixels().all(|p| p.0[0] == p.0[1] && p.0[1] == p.0[2]);
    let converted = if grey {
        image::DynamicImage::ImageLuma8(image.to_luma8())
    } else {
        image::DynamicImage::ImageRgb8(rgb)
    };
    let mut png = Vec::new();
    converted
        .write_to(&mut io::Cursor::new(&mut png), image::ImageFormat::Png)
        .map_err(|e| FileError::Io {
            path: path.to_path_buf(),
            source: io::Error::other(e),
        })?;
    write_atomically(path, |w| w.write_all(&png))
}

/// Writes the velocity histogram: `v_lo,v_hi,count,density` (m/s, s/m).
pub fn write_histogram(path: &Path, h: &Histogram) -> Result<(), FileError> {
    write_atomically(path, |w| {
        let (below, above) = h.outside();
        writeln!(
            w,
            "# samples = {}, below range = {below}, above range = {above}",
            h.total()
        )?;
        writeln!(w, "v_lo,v_hi,count,density")?;
        for (k, (c, d)) in h.counts().iter().zip(h.density()).enumerate() {
            let (lo, hi) = h.edges(k);
            writeln!(w, "{lo},{hi},{c},{d}")?;
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tmpdir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("gg-files-{name}-{}", std::process::id()));
        fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn dump_round_trips() {
        let d = tmpdir("dump");
        let s = GasState {
            side: 0.05,
            radius: 1e-3,
            time: 2.5,
            positions: vec![[0.01, 0.02], [0.03, 0.04]],
            velocities: vec![[0.1, -0.2], [-0.1, 0.2]],
        };
        let p = d.join("s.csv");
        write_dump(&p, &s).unwrap();
        assert_eq!(read_dump(&p).unwrap(), s);
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn failed_write_leaves_old_file_and_no_temporary() {
        let d = tmpdir("atomic");
        let p = d.join("out.csv");
        fs::write(&p, "old").unwrap();
        let r = write_atomically(&p, |w| {
            writeln!(w, "partial")?;
            Err(io::Error::other("boom"))
        });
        assert!(r.is_err());
        assert_eq!(fs::read_to_string(&p).unwrap(), "old");
        assert_eq!(fs::read_dir(&d).unwrap().count(), 1);
        fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn unwritable_paths_are_reported() {
        assert!(check_writable(Path::new("/nonexistent-folder/x.csv")).is_err());
        assert!(check_writable(&std::env::temp_dir()).is_err());
    }
}
