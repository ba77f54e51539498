//! Where a frame's CPU time goes inside the app: physics, each panel, the 3D view's scene, its
//! uploads and draw calls, and the test hook's snapshot, as interquartile means over the last
//! frames (a browser's clock ticks in 0.1 ms, coarser than most parts: a mean of many frames
//! still resolves them). What eframe does after the app (tessellation, the UI's own uploads
//! and draw calls) is the rest of `frame_cpu_ms`.

use std::collections::VecDeque;

use serde::Serialize;
use web_time::Instant;

/// Frames the means are taken over: 10 s at the 3 fps of a software-rendered page, half a
/// second at 60 Hz.
const FRAMES_KEPT: usize = 32;

/// The parts of [`crate::PlaygroundApp`]'s frame, in the order it runs them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FramePart {
    /// Requests from the page, keys, pad, dropped files.
    Input,
    /// Physics steps and the controller (the accumulator's catch-up).
    Physics,
    TopBar,
    LeftPanel,
    /// The plots.
    RightPanel,
    Timeline,
    /// Camera, picking and the scene's instances for the GPU.
    View3d,
    /// The test hook's snapshot (`window.ftcpg.state()`).
    Snapshot,
    /// The 3D view's buffer uploads and draw calls, which eframe runs after the app: the
    /// previous frame's, charged to this one.
    SceneGpu,
}

const PARTS: usize = 9;

/// Interquartile means over the last frames, in ms, per part; `ticks` is physics steps per frame.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct FrameParts {
    pub input: f32,
    pub physics: f32,
    pub top_bar: f32,
    pub left_panel: f32,
    pub right_panel: f32,
    pub timeline: f32,
    pub view_3d: f32,
    pub snapshot: f32,
    pub scene_gpu: f32,
    /// All of the app's own work: the sum of the parts.
    pub app: f32,
    pub ticks: f32,
    pub frames: usize,
}

/// A stopwatch that charges each lap to a part.
#[derive(Debug)]
pub struct FrameProfile {
    mark: Instant,
    current: [f32; PARTS],
    ticks: u64,
    recent: VecDeque<FrameRecord>,
}

/// One frame's ms per part and its physics steps.
type FrameRecord = ([f32; PARTS], u64);

impl Default for FrameProfile {
    fn default() -> Self {
        Self {
            mark: Instant::now(),
            current: [0.0; PARTS],
            ticks: 0,
            recent: VecDeque::with_capacity(FRAMES_KEPT),
        }
    }
}

impl FrameProfile {
    /// Starts a frame: the first lap counts from here.
    pub fn begin(&mut self) {
        self.current = [0.0; PARTS];
        self.ticks = 0;
        self.mark = Instant::now();
    }

    /// Charges the time since the last lap (or [`Self::begin`]) to `part`.
    pub fn lap(&mut self, part: FramePart) {
        let now = Instant::now();
        self.current[part as usize] += now.duration_since(self.mark).as_secs_f32() * 1000.0;
        self.mark = now;
    }

    /// Charges `ms` timed elsewhere to `part`.
    pub fn add(&mut self, part: FramePart, ms: f32) {
        self.current[part as usize] += ms;
    }

    /// Physics steps this frame ran.
    pub fn add_ticks(&mut self, ticks: u64) {
        self.ticks += ticks;
    }

    /// Ends the frame: its parts join the means.
    pub fn end(&mut self) {
        if self.recent.len() == FRAMES_KEPT {
            self.recent.pop_front();
        }
        self.recent.push_back((self.current, self.ticks));
    }

    /// Interquartile means: the middle half of the kept frames, so that a frame that did
    /// something rare (a reset, a seek, a model loaded) does not move the figures.
    pub fn means(&self) -> FrameParts {
        let mean = |f: &dyn Fn(&FrameRecord) -> f32| {
            let mut v: Vec<f32> = self.recent.iter().map(f).collect();
            v.sort_by(f32::total_cmp);
            let (lo, hi) = (v.len() / 4, v.len() - v.len() / 4);
            let middle = &v[lo..hi];
            middle.iter().sum::<f32>() / middle.len().max(1) as f32
        };
        let part = |p: FramePart| mean(&|(parts, _)| parts[p as usize]);
        FrameParts {
            input: part(FramePart::Input),
            physics: part(FramePart::Physics),
            top_bar: part(FramePart::TopBar),
            left_panel: part(FramePart::LeftPanel),
            right_panel: part(FramePart::RightPanel),
            timeline: part(FramePart::Timeline),
            view_3d: part(FramePart::View3d),
            snapshot: part(FramePart::Snapshot),
            scene_gpu: part(FramePart::SceneGpu),
            app: mean(&|(parts, _)| parts.iter().sum()),
            ticks: mean(&|(_, ticks)| *ticks as f32),
            frames: self.recent.len(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn laps_are_charged_to_their_part_and_averaged_over_the_kept_frames() {
        let mut profile = FrameProfile::default();
        for frame in 0..(FRAMES_KEPT + 4) {
            profile.begin();
            // The first frames leave the window, and one slow frame is an outlier.
            let ms = if frame < 4 || frame == 40 { 50 } else { 1 };
            std::thread::sleep(std::time::Duration::from_millis(ms));
            profile.lap(FramePart::Physics);
            profile.add_ticks(3);
            profile.lap(FramePart::RightPanel);
            profile.end();
        }
        let m = profile.means();
        assert_eq!(m.frames, FRAMES_KEPT);
        assert!(m.physics >= 1.0 && m.physics < 5.0, "{m:?}");
        assert!(m.right_panel < 1.0, "{m:?}");
        assert!(m.app >= m.physics, "{m:?}");
        assert_eq!(m.ticks, 3.0);
    }
}
