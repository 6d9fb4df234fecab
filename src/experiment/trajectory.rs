//! Trajectories in extended XYZ, the format OVITO, ASE and ParaView read:
//! one frame per output time, each a count line, a comment line with the
//! periodic box (`Lattice=`, with the dummy third vector a 2D system needs),
//! `pbc=`, `Time=` and the global values, and one line per disk with the
//! property names OVITO and ASE recognise: `species` (a dummy element
//! `X`, which ASE needs to build atoms), `id`, `pos`, `velo`, `radius`.
//! Lengths in m, velocities in m/s, time in s.
//!
//! Each frame is formatted in memory and handed to the file in one write,
//! then flushed: a run that is killed leaves whole frames (at worst the
//! frame being written is missing, and [`read_frames`] / readers stop at the
//! last complete one).

use std::fmt::Write as _;
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};

use super::dynamics::Dynamics;
use super::files::FileError;
use super::run::{Observer, RunError, RunState, Schedule};
use crate::physics::GasState;

/// An extended-XYZ file being written: into `FILE.part` until the run
/// ends ([`TrajectoryWriter::finish`] renames it to `FILE`), so that a file
/// already at `FILE` stays as it was until it is replaced by a whole one.
pub struct TrajectoryWriter {
    file: File,
    /// `FILE.part`, being written.
    part: PathBuf,
    /// `FILE`, what `finish` renames it to.
    path: PathBuf,
    frames: usize,
}

/// Global values written with a frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameInfo {
    /// Time after switch-on, s.
    pub time: f64,
    /// Temperature (paper's units).
    pub temperature: f64,
    /// Collisions since switch-on.
    pub collisions: u64,
}

/// Where the trajectory for `path` is written until its run ends:
/// `FILE.part` beside it.
pub fn part_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().unwrap_or_default().to_os_string();
    name.push(".part");
    path.with_file_name(name)
}

impl TrajectoryWriter {
    /// Starts a trajectory for `path`: frames go to `FILE.part` (created,
    /// or emptied when a run that was not resumed left one); `path` itself
    /// is not touched before [`TrajectoryWriter::finish`].
    pub fn create(path: &Path) -> Result<Self, FileError> {
        let part = part_path(path);
        let file = File::create(&part).map_err(|source| FileError::Io {
            path: part.clone(),
            source,
        })?;
        Ok(TrajectoryWriter {
            file,
            part,
            path: path.to_path_buf(),
            frames: 0,
        })
    }

    /// Goes on after a resume from a checkpoint at time `t` whose gas is
    /// `state`: with `FILE.part` where the interrupted run left one, else
    /// with a copy of `FILE` (left as it is). Frames after `t` (written
    /// after the checkpoint) and a torn last frame are cut off; the last
    /// frame kept must be of the checkpoint's gas (its number of disks, box
    /// and radius) and, where it is at `t`, at its positions (to the six
    /// digits written). A file with text and no frame, or of another gas,
    /// is refused and left as it is.
    pub fn resume(path: &Path, state: &GasState, t: f64) -> Result<Self, FileError> {
        let part = part_path(path);
        let source = if part.exists() {
            part.clone()
        } else {
            path.to_path_buf()
        };
        let io = |p: &Path| {
            let p = p.to_path_buf();
            move |source| FileError::Io { path: p, source }
        };
        let text = std::fs::read_to_string(&source).map_err(io(&source))?;
        let bad = |line: usize, reason: String| FileError::Format {
            path: source.clone(),
            line,
            reason,
        };
        let all = scan(&text);
        // a file with text and no frame at all is not this run's
        // trajectory: refused, never cut to nothing
        if all.is_empty() && !text.trim().is_empty() {
            return Err(bad(
                1,
                "holds no extended-XYZ frame: not a trajectory to go on with \
                 (left as it is; name another --trajectory file)"
                    .into(),
            ));
        }
        let kept = all
            .iter()
            .take_while(|f| f.time <= t * (1.0 + 1e-12))
            .count();
        if kept > 0 {
            let last = parse_frame(&source, &text, &all, kept - 1)?;
            let line = if kept == 1 {
                1
            } else {
                all[kept - 2].lines + 1
            };
            let same_gas = last.positions.len() == state.positions.len()
                && close(last.side, state.side)
                && close(last.radius, state.radius);
            if !same_gas {
                return Err(bad(
                    line,
                    format!(
                        "its frame at t = {} s holds {} disks in a box of {} m, the checkpoint \
                         {} disks in {} m: not this run's trajectory (left as it is)",
                        all[kept - 1].time,
                        last.positions.len(),
                        last.side,
                        state.positions.len(),
                        state.side
                    ),
                ));
            }
            if (all[kept - 1].time - t).abs() <= 1e-9 * t.abs().max(1e-300) {
                let moved = last
                    .positions
                    .iter()
                    .zip(&state.positions)
                    .any(|(a, b)| !close_in_box(a, b, state.side));
                if moved {
                    return Err(bad(
                        line,
                        format!(
                            "its frame at the checkpoint's time t = {t} s is not at the \
                             checkpoint's positions: not this run's trajectory (left as it is)"
                        ),
                    ));
                }
            }
        }
        let keep = if kept == 0 { 0 } else { all[kept - 1].end };
        if source != part {
            std::fs::write(&part, &text.as_bytes()[..keep]).map_err(io(&part))?;
        }
        let file = OpenOptions::new()
            .write(true)
            .open(&part)
            .map_err(io(&part))?;
        file.set_len(keep as u64).map_err(io(&part))?;
        let mut w = TrajectoryWriter {
            file,
            part: part.clone(),
            path: path.to_path_buf(),
            frames: kept,
        };
        use std::io::Seek;
        w.file.seek(std::io::SeekFrom::End(0)).map_err(io(&part))?;
        Ok(w)
    }

    /// Ends the trajectory: its frames onto the disk, `FILE.part` renamed
    /// to `FILE` (replacing what was there), the folder synced.
    pub fn finish(mut self) -> Result<(), FileError> {
        self.sync()?;
        std::fs::rename(&self.part, &self.path).map_err(|source| FileError::Io {
            path: self.path.clone(),
            source,
        })?;
        super::files::sync_folder(&self.path)
    }

    /// Forces the frames written so far onto the disk (before a checkpoint,
    /// so that a checkpoint never survives frames that came before it).
    pub fn sync(&mut self) -> Result<(), FileError> {
        self.file.sync_data().map_err(|source| FileError::Io {
            path: self.part.clone(),
            source,
        })
    }

    /// Frames in the file.
    pub fn frames(&self) -> usize {
        self.frames
    }

    /// Appends one frame of `state`.
    pub fn write_frame(&mut self, state: &GasState, info: FrameInfo) -> Result<(), FileError> {
        let n = state.positions.len();
        let l = state.side;
        let mut s = String::with_capacity(64 * n + 256);
        let _ = writeln!(s, "{n}");
        let _ = writeln!(
            s,
            "Lattice=\"{l:e} 0 0 0 {l:e} 0 0 0 {z:e}\" Properties=species:S:1:id:I:1:pos:R:3:velo:R:3:radius:R:1 \
             Time={t:e} pbc=\"T T F\" temperature={temp:e} collisions={c}",
            z = 2.0 * state.radius,
            t = info.time,
            temp = info.temperature,
            c = info.collisions
        );
        for (i, (p, v)) in state.positions.iter().zip(&state.velocities).enumerate() {
            let _ = writeln!(
                s,
                "X {i} {:e} {:e} 0 {:e} {:e} 0 {:e}",
                p[0], p[1], v[0], v[1], state.radius
            );
        }
        self.file
            .write_all(s.as_bytes())
            .and_then(|_| self.file.flush())
            .map_err(|source| FileError::Io {
                path: self.part.clone(),
                source,
            })?;
        self.frames += 1;
        Ok(())
    }
}

/// The trajectory as an output of the run driver: a frame at each instant
/// `k·every` after switch-on.
pub struct TrajectoryObserver {
    writer: TrajectoryWriter,
    every: f64,
}

impl TrajectoryObserver {
    /// Frames every `every` seconds into `writer`.
    pub fn new(writer: TrajectoryWriter, every: f64) -> Self {
        TrajectoryObserver { writer, every }
    }

    /// Ends the trajectory after its run ([`TrajectoryWriter::finish`]).
    pub fn finish(self) -> Result<(), FileError> {
        self.writer.finish()
    }
}

/// Whether two lengths agree to the six digits a frame is written with.
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-5 * a.abs().max(b.abs())
}

/// Whether two positions in a periodic box of side `side` agree to the
/// digits a frame is written with.
fn close_in_box(a: &[f64; 2], b: &[f64; 2], side: f64) -> bool {
    a.iter().zip(b).all(|(x, y)| {
        let d = (x - y).abs();
        d.min(side - d) <= 1e-5 * side
    })
}

impl<D: Dynamics> Observer<D> for TrajectoryObserver {
    fn schedule(&self) -> Schedule {
        Schedule::Instants(self.every)
    }

    fn observe(&mut self, run: &mut RunState<D>, _wall_s: f64) -> Result<(), RunError> {
        let info = FrameInfo {
            time: run.time(),
            temperature: run.sim.temperature(),
            collisions: run.collisions(),
        };
        self.writer
            .write_frame(&run.current(), info)
            .map_err(|e| RunError::Output(e.to_string()))
    }

    fn flush(&mut self) -> Result<(), RunError> {
        self.writer
            .sync()
            .map_err(|e| RunError::Output(e.to_string()))
    }
}

/// A frame located in the text of a trajectory.
struct Located {
    /// Byte offset after the frame.
    end: usize,
    /// Lines of the file up to the frame's end (so that a frame's first
    /// line needs no count from the start: reading every frame stays
    /// linear in the file's length).
    lines: usize,
    time: f64,
}

/// The complete frames of `text` (a torn last frame is left out).
fn scan(text: &str) -> Vec<Located> {
    let mut out = Vec::new();
    let mut offset = 0usize;
    let mut line_count = 0usize;
    let mut lines = text.split_inclusive('\n');
    while let Some(count_line) = lines.next() {
        let Ok(n) = count_line.trim().parse::<usize>() else {
            break;
        };
        let Some(comment) = lines.next() else { break };
        let mut end = offset + count_line.len() + comment.len();
        let mut complete = comment.ends_with('\n');
        for _ in 0..n {
            match lines.next() {
                Some(l) if l.ends_with('\n') => end += l.len(),
                _ => {
                    complete = false;
                    break;
                }
            }
        }
        if !complete {
            break;
        }
        let time = global(comment, "Time").unwrap_or(f64::NAN);
        line_count += 2 + n;
        out.push(Located {
            end,
            lines: line_count,
            time,
        });
        offset = end;
    }
    out
}

/// Refuses a file whose complete frames `frames` stop before its end for
/// any reason but one torn last frame (what a killed run leaves): a damaged
/// frame with frames after it, or text that is no frame, is named with its
/// line rather than read around in silence.
fn damaged_middle(path: &Path, text: &str, frames: &[Located]) -> Result<(), FileError> {
    let end = frames.last().map_or(0, |f| f.end);
    let rest = &text[end..];
    let headers = rest.matches("Lattice=").count();
    let starts_a_frame = rest
        .lines()
        .next()
        .is_some_and(|l| l.trim().parse::<usize>().is_ok());
    if headers > 1 || (!rest.trim().is_empty() && !starts_a_frame) {
        return Err(FileError::Format {
            path: path.to_path_buf(),
            line: frames.last().map_or(0, |f| f.lines) + 1,
            reason: format!(
                "after {} complete frames the text is not a frame{}; the file is damaged here",
                frames.len(),
                if headers > 1 {
                    format!(" and {} frame headers follow", headers)
                } else {
                    String::new()
                }
            ),
        });
    }
    Ok(())
}

/// The value of `key=` in an extended-XYZ comment line.
fn global(comment: &str, key: &str) -> Option<f64> {
    comment
        .split_whitespace()
        .find_map(|kv| kv.strip_prefix(key)?.strip_prefix('=')?.parse().ok())
}

/// Reads frame `k` (from 0; `None`: the last complete one) of an extended
/// XYZ file written by [`TrajectoryWriter`] into a state.
pub fn read_frame(path: &Path, k: Option<usize>) -> Result<GasState, FileError> {
    let text = std::fs::read_to_string(path).map_err(|source| FileError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    frame_of(&text, path, k)
}

/// Frame `k` (from 0; `None`: the last complete one) of the text of an
/// extended-XYZ trajectory (`path` names it in messages), checked as every
/// state read from a file is.
pub fn frame_of(text: &str, path: &Path, k: Option<usize>) -> Result<GasState, FileError> {
    let bad = |line: usize, reason: String| FileError::Format {
        path: path.to_path_buf(),
        line,
        reason,
    };
    let frames = scan(text);
    if frames.is_empty() {
        return Err(bad(1, "no complete extended-XYZ frame".into()));
    }
    damaged_middle(path, text, &frames)?;
    let index = k.unwrap_or(frames.len() - 1);
    if index >= frames.len() {
        return Err(bad(
            1,
            format!(
                "frame {index} asked for, the file has frames 0 to {}",
                frames.len() - 1
            ),
        ));
    }
    parse_frame(path, text, &frames, index)
}

/// Every complete frame of an extended-XYZ file written by
/// [`TrajectoryWriter`], in order: `each(k, count, state)` for frame `k`
/// of `count`. The file is read once; an error of `each` stops the walk.
pub fn each_frame<E: From<FileError>>(
    path: &Path,
    each: impl FnMut(usize, usize, GasState) -> Result<(), E>,
) -> Result<usize, E> {
    let text = std::fs::read_to_string(path).map_err(|source| FileError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    each_frame_of(&text, path, each)
}

/// [`each_frame`] over the text of a trajectory (`path` names it in
/// messages).
pub fn each_frame_of<E: From<FileError>>(
    text: &str,
    path: &Path,
    mut each: impl FnMut(usize, usize, GasState) -> Result<(), E>,
) -> Result<usize, E> {
    let frames = scan(text);
    if frames.is_empty() {
        return Err(FileError::Format {
            path: path.to_path_buf(),
            line: 1,
            reason: "no complete extended-XYZ frame".into(),
        }
        .into());
    }
    damaged_middle(path, text, &frames)?;
    for k in 0..frames.len() {
        each(k, frames.len(), parse_frame(path, text, &frames, k)?)?;
    }
    Ok(frames.len())
}

/// Frame `index` of `text` (whose complete frames `scan` found).
fn parse_frame(
    path: &Path,
    text: &str,
    frames: &[Located],
    index: usize,
) -> Result<GasState, FileError> {
    let bad = |line: usize, reason: String| FileError::Format {
        path: path.to_path_buf(),
        line,
        reason,
    };
    let start = if index == 0 { 0 } else { frames[index - 1].end };
    let body = &text[start..frames[index].end];
    let first_line = if index == 0 {
        1
    } else {
        frames[index - 1].lines + 1
    };
    let mut lines = body.lines();
    let n: usize = lines
        .next()
        .unwrap_or("")
        .trim()
        .parse()
        .map_err(|_| bad(first_line, "bad count".into()))?;
    let comment = lines.next().unwrap_or("");
    let lattice = comment
        .split("Lattice=\"")
        .nth(1)
        .and_then(|r| r.split('"').next())
        .ok_or_else(|| bad(first_line + 1, "no Lattice=\"...\"".into()))?;
    let cell: Vec<f64> = lattice
        .split_whitespace()
        .map(|v| v.parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|e| bad(first_line + 1, format!("Lattice: {e}")))?;
    if cell.len() != 9 || (cell[0] - cell[4]).abs() > 1e-12 * cell[0] {
        return Err(bad(first_line + 1, "Lattice must be a square box".into()));
    }
    if !(cell[0].is_finite() && cell[0] > 0.0) {
        return Err(bad(
            first_line + 1,
            format!("box side {} is not in (0, ∞)", cell[0]),
        ));
    }
    let time = match global(comment, "Time") {
        Some(t) => t,
        // a Time= that does not parse is damage, not a missing value
        None if comment.split_whitespace().any(|kv| kv.starts_with("Time=")) => {
            return Err(bad(first_line + 1, "Time= holds no number".into()));
        }
        None => 0.0,
    };
    if !time.is_finite() {
        return Err(bad(first_line + 1, format!("Time = {time} is not finite")));
    }
    let mut positions = Vec::with_capacity(n);
    let mut velocities = Vec::with_capacity(n);
    let mut radius = None;
    for (j, line) in lines.enumerate() {
        let f: Vec<&str> = line.split_whitespace().collect();
        let no = first_line + 2 + j;
        // species id x y z vx vy vz radius
        if f.len() != 9 {
            return Err(bad(no, format!("expected 9 columns, found {}", f.len())));
        }
        let num = |s: &str| s.parse::<f64>().map_err(|e| bad(no, format!("{s:?}: {e}")));
        let finite = |s: &str, what: &str| {
            let v = num(s)?;
            if v.is_finite() {
                Ok(v)
            } else {
                Err(bad(no, format!("{what} {v} is not finite")))
            }
        };
        positions.push([finite(f[2], "position")?, finite(f[3], "position")?]);
        velocities.push([finite(f[5], "velocity")?, finite(f[6], "velocity")?]);
        let r = num(f[8])?;
        if !(r.is_finite() && r > 0.0 && r < cell[0] / 2.0) {
            return Err(bad(
                no,
                format!(
                    "radius {r} is not in (0, half the box side = {})",
                    cell[0] / 2.0
                ),
            ));
        }
        radius.get_or_insert(r);
    }
    if positions.is_empty() || positions.len() != n {
        return Err(bad(
            first_line,
            format!(
                "the frame holds {} disks where its count says {n} (at least 1)",
                positions.len()
            ),
        ));
    }
    let state = GasState {
        side: cell[0],
        radius: radius.unwrap_or(1e-3),
        time,
        positions,
        velocities,
    };
    // the checks every state read from a file passes; a disk's line is
    // its number after the frame's two header lines
    state.check().map_err(|reason| {
        let line = reason
            .strip_prefix("disk ")
            .and_then(|r| r.split(':').next()?.parse::<usize>().ok())
            .map_or(first_line, |i| first_line + 2 + i);
        bad(line, format!("frame {index}: {reason}"))
    })?;
    Ok(state)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn state(t: f64) -> GasState {
        GasState {
            side: 0.1,
            radius: 1e-3,
            time: t,
            positions: vec![[0.01, 0.02], [0.05, 0.06]],
            velocities: vec![[0.1, -0.2], [0.3, 0.4]],
        }
    }

    #[test]
    fn frames_round_trip_and_a_torn_frame_is_ignored_and_cut_on_resume() {
        let dir = std::env::temp_dir().join(format!("gg-xyz-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t.xyz");
        let mut w = TrajectoryWriter::create(&path).unwrap();
        for k in 0..3 {
            let info = FrameInfo {
                time: k as f64,
                temperature: 0.5,
                collisions: 10 * k,
            };
            w.write_frame(&state(k as f64), info).unwrap();
        }
        // nothing at the file's name until the trajectory is finished
        assert!(!path.exists());
        w.finish().unwrap();
        assert!(!part_path(&path).exists());
        let last = read_frame(&path, None).unwrap();
        assert_eq!(last, state(2.0));
        assert_eq!(read_frame(&path, Some(0)).unwrap().time, 0.0);
        // tear the file in the middle of the last frame
        let text = std::fs::read_to_string(&path).unwrap();
        std::fs::write(&path, &text[..text.len() - 20]).unwrap();
        assert_eq!(read_frame(&path, None).unwrap().time, 1.0);
        // resume at t = 0.5: frames 1 and the torn 2 go, frame 0 stays,
        // in FILE.part; FILE is left as it was until the end
        let w = TrajectoryWriter::resume(&path, &state(0.5), 0.5).unwrap();
        assert_eq!(w.frames(), 1);
        assert_eq!(
            std::fs::read_to_string(&path).unwrap(),
            text[..text.len() - 20]
        );
        w.finish().unwrap();
        assert!(read_frame(&path, Some(1)).is_err());
        // a checkpoint at t = 0 whose disks are elsewhere is not this run's
        let mut moved = state(0.0);
        moved.positions[0][0] += 0.02;
        let e = TrajectoryWriter::resume(&path, &moved, 0.0).err().unwrap();
        assert!(
            e.to_string().contains("not at the checkpoint's positions"),
            "{e}"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
