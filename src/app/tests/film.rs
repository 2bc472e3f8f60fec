//! Export GIF: the replay filmed on its own thread into the path field's name with `.gif`.

use std::io::Cursor;

use egui_kittest::kittest::Queryable;
use image::AnimationDecoder;
use image::codecs::gif::GifDecoder;

use super::{harness, plan_and_pause, scratch, seed, step_until};

#[test]
fn export_gif_films_the_trajectory_to_the_path_field_with_gif() {
    let mut h = harness(seed());
    plan_and_pause(&mut h);
    let dir = scratch("film-export");
    let gif = dir.join("seed.gif");
    h.state_mut().path_text = dir.join("seed.toml").display().to_string();
    h.get_by_label("Film").click();
    h.run();
    h.get_by_label("Frames").set_value_accesskit(3.0);
    h.run();
    h.get_by_label("Export GIF").scroll_to_me();
    h.run();
    h.get_by_label("Export GIF").click();
    // The export ends with a notice: "wrote …" or "film …: why".
    step_until(&mut h, "film", |h| h.state().notice.is_some());
    let notice = &h.state().notice.as_ref().expect("a notice").text;
    assert!(notice.starts_with("wrote"), "{notice}");
    let bytes = std::fs::read(&gif).expect("the GIF is written");
    let frames: Vec<_> = GifDecoder::new(Cursor::new(bytes))
        .expect("a GIF")
        .into_frames()
        .map(|f| f.expect("a frame").into_buffer())
        .collect();
    assert_eq!(frames.len(), 3);
    assert!(frames.iter().all(|f| f.dimensions() == (480, 360)));
    assert_ne!(frames[0], frames[2], "the arm moves");
}
