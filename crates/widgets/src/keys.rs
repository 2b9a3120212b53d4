//! The original lab's keys: W/S, D/A, E/Q fly the camera (held), R puts it back, Space plays
//! and pauses, and each lab switch has its key (P, T, M, I).

use egui::Key;
use shadelab_workbench::{Event, Session};

/// The events of the keys pressed or held this frame; none while a text field has the keys.
pub fn lab_keys(ctx: &egui::Context, session: &Session) -> Vec<Event> {
    if ctx.egui_wants_keyboard_input() {
        return Vec::new();
    }
    let controls = session.lab().spec().controls;
    ctx.input(|i| {
        let held = |k| f64::from(u8::from(i.key_down(k)));
        let axis = |plus, minus| held(plus) - held(minus);
        let mut events = Vec::new();
        let (forward, right, up) = (axis(Key::W, Key::S), axis(Key::D, Key::A), axis(Key::E, Key::Q));
        if forward != 0.0 || right != 0.0 || up != 0.0 {
            events.push(Event::Fly { forward, right, up, seconds: f64::from(i.stable_dt) });
        }
        let toggled =
            controls.iter().copied().filter(|c| c.key().and_then(Key::from_name).is_some_and(|k| i.key_pressed(k)));
        events.extend(toggled.map(Event::Toggle));
        if i.key_pressed(Key::R) {
            events.push(Event::ResetCamera);
        }
        if i.key_pressed(Key::Space) {
            events.push(Event::TogglePlay);
        }
        events
    })
}
