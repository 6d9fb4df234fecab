//! Recording the gas view as an animated GIF. The window reads back the
//! frames the disk renderer draws, at most one per recording interval, and
//! hands them over a bounded channel to an encoder thread, which streams
//! them into `FILE.gif.part` (memory stays bounded however long the
//! recording) and renames it to `FILE.gif` once the recording ends: a
//! recording that fails leaves no `FILE.gif`, only the error.

use std::fs::File;
use std::io::BufWriter;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, SyncSender, TrySendError, sync_channel};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use image::RgbaImage;

/// Frames waiting for the encoder at most; a frame that finds the queue
/// full is dropped (and counted), so a slow encoder never holds the window.
const QUEUE: usize = 4;

/// NeuQuant's sampling factor for frames of more than 256 colours (1 best,
/// 30 fastest); frames of the uniform colours have a handful and are
/// stored exactly.
const QUANTISER_SPEED: i32 = 10;

/// Checks a recording rate, frames per second of wall time: 0.1 to 50 (a
/// GIF counts time in hundredths of a second).
pub fn check_rate(fps: f64) -> Result<(), String> {
    if fps.is_finite() && (0.1..=50.0).contains(&fps) {
        Ok(())
    } else {
        Err(format!(
            "recording rate {fps} frames/s: allowed 0.1 to 50 (a GIF counts time in hundredths of a second)"
        ))
    }
}

/// An animated GIF being written.
pub struct Recorder {
    path: PathBuf,
    part: PathBuf,
    frames: Option<SyncSender<RgbaImage>>,
    thread: Option<JoinHandle<Result<u64, String>>>,
    interval: Duration,
    last: Option<Instant>,
    dropped: u64,
}

/// What a finished recording holds.
#[derive(Clone, Debug, serde::Serialize)]
pub struct Recording {
    /// The GIF written.
    pub path: PathBuf,
    /// Frames in it.
    pub frames: u64,
    /// Frames dropped because the encoder was behind.
    pub dropped: u64,
}

impl Recorder {
    /// Starts a recording into `path` at `fps` frames per second of wall
    /// time (the GIF plays at that rate, so it runs as fast as the window
    /// did).
    pub fn start(path: &Path, fps: f64) -> Result<Recorder, String> {
        check_rate(fps)?;
        let mut name = path.as_os_str().to_owned();
        name.push(".part");
        let part = PathBuf::from(name);
        let file = File::create(&part).map_err(|e| format!("{}: {e}", part.display()))?;
        let (tx, rx) = sync_channel(QUEUE);
        let delay = (100.0 / fps).round().max(2.0) as u16;
        let thread = std::thread::Builder::new()
            .name("recorder".into())
            .spawn(move || encode(rx, BufWriter::new(file), delay))
            .map_err(|e| e.to_string())?;
        Ok(Recorder {
            path: path.to_path_buf(),
            part,
            frames: Some(tx),
            thread: Some(thread),
            interval: Duration::from_secs_f64(1.0 / fps),
            last: None,
            dropped: 0,
        })
    }

    /// Whether the next frame should be recorded.
    pub fn due(&self) -> bool {
        self.last.is_none_or(|t| t.elapsed() >= self.interval)
    }

    /// The file being written.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Hands a frame to the encoder (dropped if the encoder is behind).
    pub fn push(&mut self, frame: RgbaImage) {
        self.last = Some(Instant::now());
        if let Some(tx) = &self.frames {
            match tx.try_send(frame) {
                Ok(()) => {}
                Err(TrySendError::Full(_)) => self.dropped += 1,
                // the encoder stopped on an error: `finish` reports it
                Err(TrySendError::Disconnected(_)) => {}
            }
        }
    }

    /// Ends the recording: waits for the encoder, then moves the finished
    /// file into place. On an error the partial file is removed.
    pub fn finish(mut self) -> Result<Recording, String> {
        self.frames = None;
        let result = self
            .thread
            .take()
            .expect("joined once")
            .join()
            .unwrap_or_else(|_| Err("the recorder crashed".into()));
        let outcome = result.and_then(|frames| {
            if frames == 0 {
                return Err("no frame was recorded".into());
            }
            std::fs::rename(&self.part, &self.path)
                .map_err(|e| format!("{}: {e}", self.path.display()))?;
            Ok(frames)
        });
        match outcome {
            Ok(frames) => Ok(Recording {
                path: self.path.clone(),
                frames,
                dropped: self.dropped,
            }),
            Err(e) => {
                let _ = std::fs::remove_file(&self.part);
                Err(format!("recording {}: {e}", self.path.display()))
            }
        }
    }
}

impl Drop for Recorder {
    fn drop(&mut self) {
        // not finished (the window closed on an error): leave nothing half-written
        if let Some(t) = self.thread.take() {
            self.frames = None;
            let _ = t.join();
            let _ = std::fs::remove_file(&self.part);
        }
    }
}

/// The encoder thread: every frame as it comes, at the size of the first
/// (a frame of another size, after the window was resized, is cropped or
/// padded to it), looping forever.
fn encode(rx: Receiver<RgbaImage>, out: BufWriter<File>, delay: u16) -> Result<u64, String> {
    let fail = |e: gif::EncodingError| e.to_string();
    let Ok(first) = rx.recv() else {
        return Ok(0);
    };
    let (w, h) = (
        first.width().min(u16::MAX as u32),
        first.height().min(u16::MAX as u32),
    );
    let mut encoder = gif::Encoder::new(out, w as u16, h as u16, &[]).map_err(fail)?;
    encoder.set_repeat(gif::Repeat::Infinite).map_err(fail)?;
    let mut count = 0;
    for frame in std::iter::once(first).chain(rx.iter()) {
        let mut pixels = fit(frame, w, h).into_raw();
        let mut gif_frame =
            gif::Frame::from_rgba_speed(w as u16, h as u16, &mut pixels, QUANTISER_SPEED);
        gif_frame.delay = delay;
        encoder.write_frame(&gif_frame).map_err(fail)?;
        count += 1;
    }
    let mut file = encoder.into_inner().map_err(fail)?;
    std::io::Write::flush(&mut file).map_err(|e| e.to_string())?;
    Ok(count)
}

/// `frame` cropped or padded (with its first pixel's colour) to `w × h`.
fn fit(frame: RgbaImage, w: u32, h: u32) -> RgbaImage {
    if frame.dimensions() == (w, h) {
        return frame;
    }
    let fill = frame.get_pixel(0, 0).to_owned();
    let mut out = RgbaImage::from_pixel(w, h, fill);
    image::imageops::replace(&mut out, &frame, 0, 0);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("gg-recorder-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir.join("r.gif")
    }

    #[test]
    fn a_recording_is_a_looping_gif_of_every_frame_it_was_given() {
        let path = scratch("frames");
        let mut r = Recorder::start(&path, 50.0).unwrap();
        let colors = [[255, 255, 255, 255], [0, 0, 0, 255], [30, 120, 200, 255]];
        for c in colors {
            r.push(RgbaImage::from_pixel(40, 30, image::Rgba(c)));
            std::thread::sleep(Duration::from_millis(30));
        }
        // a frame of another size is fitted to the first
        r.push(RgbaImage::from_pixel(50, 20, image::Rgba([0, 255, 0, 255])));
        let done = r.finish().unwrap();
        assert_eq!(done.frames + done.dropped, 4);
        assert!(!path.with_extension("gif.part").exists());
        // decode it again and look at the pixels
        let mut options = gif::DecodeOptions::new();
        options.set_color_output(gif::ColorOutput::RGBA);
        let mut d = options
            .read_info(std::fs::File::open(&path).unwrap())
            .unwrap();
        assert_eq!((d.width(), d.height()), (40, 30));
        let mut seen = Vec::new();
        while let Some(f) = d.read_next_frame().unwrap() {
            assert_eq!(f.delay, 2, "hundredths of a second at 50 frames/s");
            seen.push([f.buffer[0], f.buffer[1], f.buffer[2], f.buffer[3]]);
        }
        assert_eq!(seen.len() as u64, done.frames);
        assert_eq!(seen[0], colors[0]);
        assert!(seen.iter().any(|c| *c == colors[2]), "{seen:?}");
    }

    #[test]
    fn a_recording_without_frames_or_at_a_bad_rate_leaves_no_file() {
        let path = scratch("empty");
        let r = Recorder::start(&path, 10.0).unwrap();
        let e = r.finish().unwrap_err();
        assert!(e.contains("no frame"), "{e}");
        assert!(!path.exists());
        assert!(!path.with_extension("gif.part").exists());
        for bad in [0.0, -1.0, 60.0, f64::NAN] {
            let e = Recorder::start(&path, bad).err().expect("refused");
            assert!(e.contains("0.1 to 50"), "{e}");
        }
    }
}
