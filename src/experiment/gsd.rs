//! Trajectories in GSD, the binary format of HOOMD-blue (read by the `gsd`
//! Python package, OVITO, freud, VMD), file layer 2.1 with the `hoomd`
//! schema 1.4.
//!
//! One frame per state: `configuration/step` (the collisions since
//! switch-on: an event-driven run has no time step), `configuration/dimensions`
//! = 2, `configuration/box` = [L, L, 0, 0, 0, 0] (a 2D box, as HOOMD writes
//! one), `particles/N`, `particles/position` and `particles/velocity` as
//! N × 3 float32 with z = 0, positions in HOOMD's box centred on the origin
//! ([−L/2, L/2), this program's [0, L) shifted by L/2), and the time, the
//! temperature (paper's units) and the collisions as `log/time`,
//! `log/temperature`, `log/collisions` (float64, float64, uint64). Frame 0
//! also holds `particles/types` (["A"]), `particles/typeid` (0),
//! `particles/diameter` (2a) and `particles/mass` (m), which readers of the
//! schema take for every later frame. Lengths in m, speeds in m/s, mass in
//! kg, as everywhere in this program.
//!
//! The frames go to `FILE.part`; [`GsdWriter::finish`] writes the name list,
//! the index and the header, forces the file onto the disk and renames it,
//! so a run that fails leaves no half-written `FILE` (and an existing one
//! untouched).

use std::fs::{self, File};
use std::io::{self, BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

use super::files::{self, FileError};
use super::trajectory::part_path;
use crate::physics::GasState;

const MAGIC: u64 = 0x65DF_65DF_65DF_65DF;
const HEADER_BYTES: u64 = 256;
/// The name list is stored in segments of this many bytes.
const NAME_SEGMENT: usize = 64;

/// `major.minor` as GSD stores a version.
const fn version(major: u32, minor: u32) -> u32 {
    (major << 16) | minor
}

/// GSD's type codes.
#[derive(Clone, Copy)]
#[repr(u8)]
enum Type {
    Uint8 = 1,
    Uint32 = 3,
    Uint64 = 4,
    Int8 = 5,
    Float = 9,
    Double = 10,
}

/// The chunks, in the order of their ids (the name list's order; every
/// frame's entries are sorted by id, as the file layer requires).
const NAMES: [&str; 14] = [
    "configuration/step",
    "configuration/dimensions",
    "configuration/box",
    "particles/N",
    "particles/types",
    "particles/typeid",
    "particles/diameter",
    "particles/mass",
    "particles/position",
    "particles/velocity",
    "log/time",
    "log/temperature",
    "log/collisions",
    "log/granular_gas/kinetic_energy",
];

/// Ids of the chunks: their places in [`NAMES`].
const STEP: u16 = 0;
const DIMENSIONS: u16 = 1;
const BOX: u16 = 2;
const N: u16 = 3;
const TYPES: u16 = 4;
const TYPEID: u16 = 5;
const DIAMETER: u16 = 6;
const MASS: u16 = 7;
const POSITION: u16 = 8;
const VELOCITY: u16 = 9;
const TIME: u16 = 10;
const TEMPERATURE: u16 = 11;
const COLLISIONS: u16 = 12;
const KINETIC_ENERGY: u16 = 13;

/// `points` as N × 3 little-endian float32 with z = 0.
fn xyz(points: impl Iterator<Item = [f32; 2]>) -> Vec<u8> {
    points
        .flat_map(|[x, y]| [x, y, 0.0])
        .flat_map(f32::to_le_bytes)
        .collect()
}

/// `value` `n` times, little-endian float32.
fn repeated(value: f32, n: usize) -> Vec<u8> {
    std::iter::repeat_n(value.to_le_bytes(), n)
        .flatten()
        .collect()
}

/// One index entry (32 bytes on the disk).
struct Entry {
    frame: u64,
    n: u64,
    location: u64,
    m: u32,
    id: u16,
    kind: Type,
}

/// What a frame records besides the disks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GsdFrameInfo {
    /// Collisions since switch-on (`configuration/step`, `log/collisions`).
    pub collisions: u64,
    /// Temperature, paper's units.
    pub temperature: f64,
    /// Kinetic energy, J.
    pub kinetic_energy: f64,
}

/// Writes a GSD trajectory frame by frame.
pub struct GsdWriter {
    path: PathBuf,
    part: PathBuf,
    out: BufWriter<File>,
    offset: u64,
    entries: Vec<Entry>,
    frames: u64,
    disks: Option<usize>,
    application: String,
    mass: f64,
}

impl GsdWriter {
    /// Starts a trajectory for `path` in `FILE.part` (made anew); `path`
    /// itself is written by [`GsdWriter::finish`]. `application` names
    /// the program in the header (at most 63 bytes kept); `mass` is the
    /// disks' mass, kg.
    pub fn create(path: &Path, application: &str, mass: f64) -> Result<Self, FileError> {
        let part = part_path(path);
        let io_err = |source| FileError::Io {
            path: part.clone(),
            source,
        };
        let file = File::create(&part).map_err(io_err)?;
        let mut out = BufWriter::new(file);
        out.write_all(&[0; HEADER_BYTES as usize]).map_err(io_err)?;
        Ok(GsdWriter {
            path: path.to_path_buf(),
            part,
            out,
            offset: HEADER_BYTES,
            entries: Vec::new(),
            frames: 0,
            disks: None,
            application: application.to_string(),
            mass,
        })
    }

    /// Frames written so far.
    pub fn frames(&self) -> u64 {
        self.frames
    }

    /// Appends the frame of `state` (every frame of one file has the same
    /// number of disks).
    pub fn write_frame(&mut self, state: &GasState, info: GsdFrameInfo) -> Result<(), FileError> {
        let n = state.positions.len();
        if *self.disks.get_or_insert(n) != n {
            return Err(FileError::Unwritable {
                path: self.path.clone(),
                reason: format!(
                    "a GSD trajectory of {} disks cannot take a frame of {n}",
                    self.disks.unwrap_or(0)
                ),
            });
        }
        let l = state.side;
        let half = 0.5 * l;
        // centred, and kept inside [-L/2, L/2) after rounding to f32
        let centred = |x: f64| {
            let x = (x - half) as f32;
            if x >= half as f32 { -(half as f32) } else { x }
        };
        let positions = xyz(state
            .positions
            .iter()
            .map(|p| [centred(p[0]), centred(p[1])]));
        let velocities = xyz(state.velocities.iter().map(|v| [v[0] as f32, v[1] as f32]));
        let cell: Vec<u8> = [l as f32, l as f32, 0.0, 0.0, 0.0, 0.0]
            .into_iter()
            .flat_map(f32::to_le_bytes)
            .collect();
        let result = (|| -> io::Result<()> {
            let m = n as u64;
            self.chunk(STEP, Type::Uint64, 1, 1, &info.collisions.to_le_bytes())?;
            self.chunk(DIMENSIONS, Type::Uint8, 1, 1, &[2])?;
            self.chunk(BOX, Type::Float, 6, 1, &cell)?;
            self.chunk(N, Type::Uint32, 1, 1, &(n as u32).to_le_bytes())?;
            if self.frames == 0 {
                self.chunk(TYPES, Type::Int8, 1, 2, b"A\0")?;
                self.chunk(TYPEID, Type::Uint32, m, 1, &vec![0; 4 * n])?;
                let diameter = repeated((2.0 * state.radius) as f32, n);
                self.chunk(DIAMETER, Type::Float, m, 1, &diameter)?;
                self.chunk(MASS, Type::Float, m, 1, &repeated(self.mass as f32, n))?;
            }
            self.chunk(POSITION, Type::Float, m, 3, &positions)?;
            self.chunk(VELOCITY, Type::Float, m, 3, &velocities)?;
            self.chunk(TIME, Type::Double, 1, 1, &state.time.to_le_bytes())?;
            self.chunk(
                TEMPERATURE,
                Type::Double,
                1,
                1,
                &info.temperature.to_le_bytes(),
            )?;
            self.chunk(
                COLLISIONS,
                Type::Uint64,
                1,
                1,
                &info.collisions.to_le_bytes(),
            )?;
            self.chunk(
                KINETIC_ENERGY,
                Type::Double,
                1,
                1,
                &info.kinetic_energy.to_le_bytes(),
            )
        })();
        result.map_err(|source| FileError::Io {
            path: self.part.clone(),
            source,
        })?;
        self.frames += 1;
        Ok(())
    }

    /// Writes one chunk of the current frame: `n × m` values of `kind`.
    fn chunk(&mut self, id: u16, kind: Type, n: u64, m: u32, bytes: &[u8]) -> io::Result<()> {
        self.entries.push(Entry {
            frame: self.frames,
            n,
            location: self.offset,
            m,
            id,
            kind,
        });
        self.out.write_all(bytes)?;
        self.offset += bytes.len() as u64;
        Ok(())
    }

    /// Gives the trajectory up: `FILE.part` is removed, `FILE` (if there
    /// is one) left as it was.
    pub fn abandon(self) {
        let part = self.part.clone();
        drop(self);
        let _ = fs::remove_file(part);
    }

    /// Writes the name list, the index and the header, forces the file
    /// onto the disk and renames `FILE.part` to `FILE`. A trajectory of
    /// no frame is refused (readers take an empty index for a damaged
    /// file).
    pub fn finish(self) -> Result<PathBuf, FileError> {
        let GsdWriter {
            path,
            part,
            mut out,
            mut offset,
            entries,
            frames,
            application,
            ..
        } = self;
        let io_err = |source| FileError::Io {
            path: part.clone(),
            source,
        };
        if frames == 0 {
            drop(out);
            let _ = fs::remove_file(&part);
            return Err(FileError::Unwritable {
                path,
                reason: "a GSD trajectory needs at least one frame".into(),
            });
        }
        let result = (|| -> io::Result<File> {
            let mut names: Vec<u8> = NAMES.iter().flat_map(|s| s.bytes().chain([0])).collect();
            // at least one 0 after the last name ends the list; whole segments
            names.push(0);
            names.resize(names.len().div_ceil(NAME_SEGMENT) * NAME_SEGMENT, 0);
            let namelist_location = offset;
            out.write_all(&names)?;
            offset += names.len() as u64;

            let index_location = offset;
            for e in &entries {
                out.write_all(&e.frame.to_le_bytes())?;
                out.write_all(&e.n.to_le_bytes())?;
                out.write_all(&e.location.to_le_bytes())?;
                out.write_all(&e.m.to_le_bytes())?;
                out.write_all(&e.id.to_le_bytes())?;
                out.write_all(&[e.kind as u8, 0])?;
            }
            // one empty entry (location 0) after the last marks the end
            out.write_all(&[0; 32])?;

            let mut header = Vec::with_capacity(HEADER_BYTES as usize);
            header.extend_from_slice(&MAGIC.to_le_bytes());
            header.extend_from_slice(&index_location.to_le_bytes());
            header.extend_from_slice(&(entries.len() as u64 + 1).to_le_bytes());
            header.extend_from_slice(&namelist_location.to_le_bytes());
            header.extend_from_slice(&((names.len() / NAME_SEGMENT) as u64).to_le_bytes());
            header.extend_from_slice(&version(1, 4).to_le_bytes());
            header.extend_from_slice(&version(2, 1).to_le_bytes());
            let text = |s: &str| {
                let mut b = [0u8; 64];
                let s = s.as_bytes();
                let k = s.len().min(63);
                b[..k].copy_from_slice(&s[..k]);
                b
            };
            header.extend_from_slice(&text(&application));
            header.extend_from_slice(&text("hoomd"));
            header.resize(HEADER_BYTES as usize, 0);
            let mut file = out.into_inner().map_err(|e| e.into_error())?;
            file.seek(SeekFrom::Start(0))?;
            file.write_all(&header)?;
            file.sync_all()?;
            Ok(file)
        })();
        match result {
            Ok(file) => {
                drop(file);
                fs::rename(&part, &path).map_err(io_err)?;
                files::sync_folder(&path)?;
                Ok(path)
            }
            Err(e) => {
                let _ = fs::remove_file(&part);
                Err(io_err(e))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn u64_at(b: &[u8], at: usize) -> u64 {
        u64::from_le_bytes(b[at..at + 8].try_into().unwrap())
    }

    /// The layout by the file layer's specification, read back here with
    /// nothing of the writer (the Python tests read it with `gsd` itself).
    #[test]
    fn a_trajectory_has_the_file_layers_header_names_and_sorted_index() {
        let dir = std::env::temp_dir().join(format!("gg-gsd-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t.gsd");
        let state = GasState {
            side: 2.0,
            radius: 0.1,
            time: 0.5,
            positions: vec![[0.5, 1.5], [1.999_999_999, 0.0]],
            velocities: vec![[1.0, -2.0], [0.0, 3.0]],
        };
        let info = GsdFrameInfo {
            collisions: 7,
            temperature: 1.25,
            kinetic_energy: 3.0,
        };
        let mut w = GsdWriter::create(&path, "granular-gas test", 1e-5).unwrap();
        w.write_frame(&state, info).unwrap();
        w.write_frame(&state, info).unwrap();
        assert!(!path.exists() && part_path(&path).exists());
        w.finish().unwrap();
        assert!(path.exists() && !part_path(&path).exists());
        let b = fs::read(&path).unwrap();
        assert_eq!(u64_at(&b, 0), 0x65DF_65DF_65DF_65DF);
        let (index, entries) = (u64_at(&b, 8) as usize, u64_at(&b, 16) as usize);
        let (names_at, segments) = (u64_at(&b, 24) as usize, u64_at(&b, 32) as usize);
        assert_eq!(
            u32::from_le_bytes(b[44..48].try_into().unwrap()),
            0x0002_0001
        );
        assert_eq!(&b[112..118], b"hoomd\0");
        assert_eq!(index + 32 * entries, b.len());
        let names: Vec<&str> = std::str::from_utf8(&b[names_at..names_at + 64 * segments])
            .unwrap()
            .split('\0')
            .take_while(|s| !s.is_empty())
            .collect();
        assert_eq!(names, NAMES);
        // every id is its name's place
        let ids = [
            (STEP, "configuration/step"),
            (DIMENSIONS, "configuration/dimensions"),
            (BOX, "configuration/box"),
            (N, "particles/N"),
            (TYPES, "particles/types"),
            (TYPEID, "particles/typeid"),
            (DIAMETER, "particles/diameter"),
            (MASS, "particles/mass"),
            (POSITION, "particles/position"),
            (VELOCITY, "particles/velocity"),
            (TIME, "log/time"),
            (TEMPERATURE, "log/temperature"),
            (COLLISIONS, "log/collisions"),
            (KINETIC_ENERGY, "log/granular_gas/kinetic_energy"),
        ];
        for (id, name) in ids {
            assert_eq!(NAMES[id as usize], name);
        }
        let mut last = (0, 0);
        let mut positions = Vec::new();
        for k in 0..entries - 1 {
            let e = &b[index + 32 * k..index + 32 * (k + 1)];
            let (frame, n, location) = (u64_at(e, 0), u64_at(e, 8), u64_at(e, 16));
            let id = u16::from_le_bytes([e[28], e[29]]);
            assert!((frame, id) > last || k == 0, "index not sorted at {k}");
            last = (frame, id);
            if names[id as usize] == "particles/position" {
                assert_eq!(n, 2);
                let x = |j: usize| {
                    let at = location as usize + 4 * j;
                    f32::from_le_bytes(b[at..at + 4].try_into().unwrap())
                };
                positions.push([x(0), x(1), x(2), x(3), x(4), x(5)]);
            }
        }
        assert_eq!(last.0, 1, "two frames");
        // centred on the origin; 2 - 1e-9 rounds to L/2 in f32 and wraps
        assert_eq!(positions[0], [-0.5, 0.5, 0.0, -1.0, -1.0, 0.0]);
        assert_eq!(&b[index + 32 * (entries - 1)..], &[0; 32]);
        fs::remove_dir_all(&dir).unwrap();
    }
}
