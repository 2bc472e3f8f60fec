//! A film of a plan's replay: the moments of what it plays rendered headless one after
//! another into a looping animated GIF. `armviz film` and the window's Export GIF share it.

use std::time::Duration;

use image::codecs::gif::{GifEncoder, Repeat};
use image::{Delay, Frame};

use super::ghosts::EndGhosts;
use super::timeline::{Moment, Play, Timeline};
use super::{build_frame, default_camera};
use crate::collision::CollisionWorld;
use crate::render::{self, Headless, RenderError};
use crate::scene::Scene;

/// The encoder's quantisation effort, 1 (best) to 30 (fastest): 10 is the gif crate's own
/// compromise.
const QUANTISE_SPEED: i32 = 10;

/// What to film and how.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Film {
    pub play: Play,
    pub frames: usize,
    pub width: u32,
    pub height: u32,
    /// Frames per second.
    pub fps: f64,
}

#[derive(Debug, thiserror::Error)]
pub enum FilmError {
    #[error("the plan has nothing to play")]
    NothingToPlay,
    #[error(transparent)]
    Render(#[from] RenderError),
    #[error("cannot encode the GIF: {0}")]
    Encode(#[from] image::ImageError),
}

impl Film {
    /// The GIF of `timeline` in `scene` seen by the default camera, the arm at the scene's
    /// start where a moment does not place it; `ghosts`, where given, stand in every frame, as
    /// in the window's replay. `progress(done, total)` follows each frame.
    pub fn gif(
        &self,
        headless: &mut Headless,
        scene: &Scene,
        timeline: &Timeline,
        ghosts: Option<EndGhosts>,
        mut progress: impl FnMut(usize, usize),
    ) -> Result<Vec<u8>, FilmError> {
        let moments = timeline.moments(self.play, self.frames);
        if moments.is_empty() {
            return Err(FilmError::NothingToPlay);
        }
        // Encoded in memory: the encoder's writer would swallow an error on its final flush.
        let mut gif = Vec::new();
        let mut encoder = GifEncoder::new_with_speed(&mut gif, QUANTISE_SPEED);
        encoder.set_repeat(Repeat::Infinite)?;
        let delay = Delay::from_saturating_duration(Duration::from_secs_f64(1.0 / self.fps));
        let world = scene.collision_world();
        // The ghosts stand still: posed once for every frame.
        let ghosts = ghosts.map_or(Vec::new(), |ends| ends.cylinders(&world));
        for (done, moment) in moments.iter().enumerate() {
            let frame = film_frame(scene, &world, timeline, *moment, &ghosts);
            let image = headless.render_png(&frame, self.width, self.height)?;
            encoder.encode_frame(Frame::from_parts(image, 0, 0, delay))?;
            progress(done + 1, moments.len());
        }
        drop(encoder);
        Ok(gif)
    }
}

/// One frame of a film: `moment` of `timeline`, and `ghosts` beside the arm.
pub fn film_frame(
    scene: &Scene,
    world: &CollisionWorld,
    timeline: &Timeline,
    moment: Moment,
    ghosts: &[render::CylinderInstance],
) -> render::Frame {
    let shown = timeline.show(moment, &scene.start);
    let mut frame = build_frame(&shown.in_scene(scene, world, default_camera()));
    frame.cylinders.extend_from_slice(ghosts);
    frame
}
