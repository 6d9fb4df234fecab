//! Property tests of everything the program reads: what it writes reads
//! back the same, a trajectory cut anywhere reads as exactly its complete
//! frames, and damaged bytes (flipped, cut, or forged behind a right
//! checksum) give an error or a valid state, never a panic. Bounded case
//! counts keep the suite fast; the fuzz targets (docs/reliability.md) go
//! further.

mod common;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use common::preset;
use granular_gas::experiment::checkpoint;
use granular_gas::experiment::files::{parse_dump, write_dump};
use granular_gas::experiment::run::RunState;
use granular_gas::experiment::trajectory::{FrameInfo, TrajectoryWriter, each_frame_of, frame_of};
use granular_gas::physics::{GasState, Params};
use proptest::prelude::*;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("gg-readers-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Gases of 1 to 30 disks in a box of 1 cm to 10 m, positions in the box,
/// velocities up to 10 m/s, any finite time.
fn gas() -> impl Strategy<Value = GasState> {
    (0.01f64..10.0, 1usize..30, 0.0f64..1e3).prop_flat_map(|(side, n, time)| {
        let disk = (0.0..side, 0.0..side, -10.0f64..10.0, -10.0f64..10.0);
        (
            Just(side),
            1e-4 * side..0.05 * side,
            Just(time),
            proptest::collection::vec(disk, n),
        )
            .prop_map(|(side, radius, time, disks)| GasState {
                side,
                radius,
                time,
                positions: disks.iter().map(|d| [d.0, d.1]).collect(),
                velocities: disks.iter().map(|d| [d.2, d.3]).collect(),
            })
    })
}

/// The text of a trajectory of `frames`, as the writer makes it.
fn trajectory_text(frames: &[GasState], dir: &Path) -> String {
    let path = dir.join("t.xyz");
    let mut w = TrajectoryWriter::create(&path).unwrap();
    for (k, f) in frames.iter().enumerate() {
        let info = FrameInfo {
            time: f.time,
            temperature: 1.0,
            collisions: k as u64,
        };
        w.write_frame(f, info).unwrap();
    }
    w.finish().unwrap();
    std::fs::read_to_string(&path).unwrap()
}

/// A small real checkpoint (N = 100, after 0.2 s with kicks).
fn checkpoint_bytes() -> &'static [u8] {
    static BYTES: OnceLock<Vec<u8>> = OnceLock::new();
    BYTES.get_or_init(|| {
        let p = Params {
            n: 100,
            t_end: 0.4,
            ..preset("fig3")
        };
        let mut state = RunState::start(&p, &mut |_| {}).unwrap();
        while state.time() < 0.2 {
            state.step().unwrap();
        }
        checkpoint::encode(&state)
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn a_dump_reads_back_as_written(state in gas()) {
        let path = scratch("dump").join("s.csv");
        write_dump(&path, &state).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        prop_assert_eq!(parse_dump(&text, &path).unwrap(), state);
    }

    #[test]
    fn a_trajectory_reads_back_as_written_and_any_prefix_as_its_whole_frames(
        frames in proptest::collection::vec(gas(), 1..4),
        cut in 0.0f64..1.0,
    ) {
        // the frames of one trajectory share the box and the radius
        let first = frames[0].clone();
        let frames: Vec<GasState> = frames
            .into_iter()
            .enumerate()
            .map(|(k, f)| GasState {
                side: first.side,
                radius: first.radius,
                time: k as f64,
                positions: f.positions.iter().map(|p| [p[0] / f.side * first.side, p[1] / f.side * first.side]).collect(),
                ..f
            })
            .collect();
        let dir = scratch("xyz");
        let text = trajectory_text(&frames, &dir);
        let path = dir.join("t.xyz");
        let mut read = Vec::new();
        each_frame_of(&text, &path, |_, _, s| -> Result<(), granular_gas::experiment::files::FileError> {
            read.push(s);
            Ok(())
        })
        .unwrap();
        prop_assert_eq!(&read, &frames);
        // cut anywhere: exactly the frames that end before the cut
        let at = (cut * text.len() as f64) as usize;
        let prefix = &text[..at];
        let mut ends = Vec::new();
        let mut offset = 0;
        for f in &frames {
            let lines = 2 + f.positions.len();
            let len: usize = text[offset..].split_inclusive('\n').take(lines).map(str::len).sum();
            offset += len;
            ends.push(offset);
        }
        let whole = ends.iter().filter(|&&e| e <= at).count();
        let got = each_frame_of(prefix, &path, |_, _, _| -> Result<(), granular_gas::experiment::files::FileError> { Ok(()) });
        if whole == 0 {
            prop_assert!(got.is_err());
        } else {
            prop_assert_eq!(got.unwrap(), whole);
        }
    }

    #[test]
    fn damaged_dumps_and_trajectories_give_an_error_or_a_valid_state(
        state in gas(),
        flips in proptest::collection::vec((0.0f64..1.0, any::<u8>()), 1..8),
        keep in 0.5f64..1.0,
    ) {
        let dir = scratch("damage");
        let dump = dir.join("s.csv");
        write_dump(&dump, &state).unwrap();
        let xyz = trajectory_text(std::slice::from_ref(&state), &dir);
        for text in [std::fs::read_to_string(&dump).unwrap(), xyz] {
            let mut bytes = text.into_bytes();
            for &(at, b) in &flips {
                let k = ((at * bytes.len() as f64) as usize).min(bytes.len() - 1);
                bytes[k] = b;
            }
            bytes.truncate((keep * bytes.len() as f64) as usize);
            let text = String::from_utf8_lossy(&bytes);
            let reads = [parse_dump(&text, &dump), frame_of(&text, &dump, None)];
            for s in reads.iter().flatten() {
                prop_assert!(s.check().is_ok(), "{:?}", s.check());
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Bytes changed and the checksum made right again (a file forged, or
    /// written by another build): the decoder and the state check give an
    /// error or a state that passes the check and runs on, never a panic.
    /// (Of single-bit changes at every 7th byte, about 88% give a state a
    /// run could make: the trace, the histograms, the generator, low bits
    /// of a position; 11% are refused by the check, 2% by the decoder.)
    #[test]
    fn forged_checkpoints_give_an_error_or_a_valid_state(
        flips in proptest::collection::vec((0.0f64..1.0, any::<u8>()), 1..6),
        cut in proptest::option::of(0.0f64..1.0),
    ) {
        let good = checkpoint_bytes();
        const HEADER: usize = 24;
        let mut payload = good[HEADER..].to_vec();
        for &(at, b) in &flips {
            let k = ((at * payload.len() as f64) as usize).min(payload.len() - 1);
            payload[k] = b;
        }
        if let Some(c) = cut {
            payload.truncate((c * payload.len() as f64) as usize);
        }
        let mut bytes = good[..12].to_vec();
        bytes.extend_from_slice(&(payload.len() as u64).to_le_bytes());
        bytes.extend_from_slice(&crc32fast_hash(&payload).to_le_bytes());
        bytes.extend_from_slice(&payload);
        if let Ok(mut state) = checkpoint::decode(&bytes, Path::new("forged")) {
            prop_assert!(state.check().is_ok());
            // and a run goes on from it, or stops with an error
            for _ in 0..20 {
                if state.step().is_err() {
                    break;
                }
            }
        }
    }
}

/// CRC-32 (IEEE), as the checkpoint header holds it: written here, not
/// taken from the program, so that the test forges files independently.
fn crc32fast_hash(data: &[u8]) -> u32 {
    let mut crc = 0xffff_ffffu32;
    for &b in data {
        crc ^= b as u32;
        for _ in 0..8 {
            crc = if crc & 1 != 0 {
                (crc >> 1) ^ 0xedb8_8320
            } else {
                crc >> 1
            };
        }
    }
    !crc
}

#[test]
fn the_forging_checksum_is_the_one_checkpoints_carry() {
    let good = checkpoint_bytes();
    let stored = u32::from_le_bytes(good[20..24].try_into().unwrap());
    assert_eq!(crc32fast_hash(&good[24..]), stored);
    checkpoint::decode(good, Path::new("good")).unwrap();
}

/// The inputs the fuzz targets found (fuzz/regressions/), through what the
/// targets do: checkpoints that panicked once (an empty histogram range, a
/// collision pair not in neighbouring cells, ...) or ran without end (a
/// sample time beyond the end), a dump whose overlap count built a cell list
/// of 6·10⁶ cells.
#[test]
fn the_inputs_the_fuzzers_found_give_errors_or_valid_states() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/regressions");
    for entry in std::fs::read_dir(dir.join("checkpoint")).unwrap() {
        let path = entry.unwrap().path();
        let data = std::fs::read(&path).unwrap();
        let (mode, rest) = data.split_first().unwrap();
        let bytes = if *mode == 0 {
            rest.to_vec()
        } else {
            let mut b = checkpoint::MAGIC.to_vec();
            b.extend_from_slice(&checkpoint::FORMAT_VERSION.to_le_bytes());
            b.extend_from_slice(&(rest.len() as u64).to_le_bytes());
            b.extend_from_slice(&crc32fast_hash(rest).to_le_bytes());
            b.extend_from_slice(rest);
            b
        };
        let decoded = checkpoint::decode(&bytes, Path::new("found"));
        let refused = [
            // ran for ever towards its 5th sample at 9·10³⁰⁶ s
            "sample-time-beyond-end",
            // overflowed a difference of counts
            "tallies-ahead-of-engine",
            // queued a collision after its time, and ran back in time for ever
            "collision-queued-after-its-time",
            // marked empty while holding events: a debug assertion
            "queue-empty-but-holding",
        ];
        if refused.iter().any(|name| path.ends_with(name)) {
            // each passed every check once (the unit tests of the checks
            // try each rule alone)
            assert!(decoded.is_err(), "{path:?} decoded");
        }
        if let Ok(mut state) = decoded {
            for _ in 0..5 {
                if state.step().is_err() {
                    break;
                }
            }
        }
    }
    for entry in std::fs::read_dir(dir.join("dump")).unwrap() {
        let path = entry.unwrap().path();
        let text = String::from_utf8_lossy(&std::fs::read(&path).unwrap()).into_owned();
        if let Ok(state) = parse_dump(&text, &path) {
            let _ = state.overlapping_pairs(1e-6);
        }
    }
}
