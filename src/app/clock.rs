//! The frame-time readout: how far apart the window's frames are, averaged over the last few.

use std::collections::VecDeque;

/// Frames averaged by the readout.
const FRAMES: usize = 30;

#[derive(Default)]
pub struct FrameClock {
    /// The readout is on (it then keeps the window repainting, so it measures drawing and not
    /// the idle time between events).
    pub shown: bool,
    /// Seconds between the last frames, newest last.
    gaps: VecDeque<f32>,
    /// The time the previous frame's UI code took, seconds (eframe's measure).
    cpu: Option<f32>,
    /// The readout was on in the last frame too: the gap before this one is a frame's, not
    /// the idle time before the readout was turned on.
    counting: bool,
}

impl FrameClock {
    /// Records one frame: `gap` seconds after the one before, the previous one's UI code having
    /// taken `cpu` seconds.
    pub fn tick(&mut self, gap: f32, cpu: Option<f32>) {
        if !self.shown {
            self.gaps.clear();
            self.counting = false;
            return;
        }
        if !std::mem::replace(&mut self.counting, true) {
            return;
        }
        if self.gaps.len() == FRAMES {
            self.gaps.pop_front();
        }
        self.gaps.push_back(gap);
        self.cpu = cpu;
    }

    /// The mean gap between frames over the last frames, seconds.
    pub fn mean_gap(&self) -> Option<f32> {
        let n = self.gaps.len();
        (n > 0).then(|| self.gaps.iter().sum::<f32>() / n as f32)
    }

    /// "33.3 ms/frame · 30 fps · UI 2.1 ms", or a word while there is nothing to average.
    pub fn readout(&self) -> String {
        let Some(gap) = self.mean_gap().filter(|g| *g > 0.0) else {
            return "measuring…".into();
        };
        let mut text = format!("{:.1} ms/frame · {:.0} fps", gap * 1e3, 1.0 / gap);
        if let Some(cpu) = self.cpu {
            text += &format!(" · UI {:.1} ms", cpu * 1e3);
        }
        text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_readout_averages_the_last_frames() {
        let mut clock = FrameClock::default();
        clock.tick(0.5, None);
        assert_eq!(clock.mean_gap(), None, "off: nothing is kept");
        clock.shown = true;
        // The gap before the first frame shown is idle time, not counted.
        clock.tick(9.0, None);
        assert_eq!(clock.mean_gap(), None);
        for _ in 0..100 {
            clock.tick(0.010, None);
        }
        for _ in 0..FRAMES {
            clock.tick(0.040, Some(0.002));
        }
        assert!((clock.mean_gap().unwrap() - 0.040).abs() < 1e-6);
        assert_eq!(clock.readout(), "40.0 ms/frame · 25 fps · UI 2.0 ms");
    }
}
