//! Pupil's network messages: ZMTP 3.0 framing and the gaze datum.

use gazegrammar::perception::eyetracker::pupil_datum::PupilMapping;
use gazegrammar::perception::eyetracker::zmtp::{
    FrameDecoder, GREETING_LEN, MessageAssembler, SocketType, check_greeting, check_ready,
};
use gazegrammar::perception::scene::SceneSize;

/// The largest frame the decoder takes here.
pub const MAX_FRAME: usize = 1 << 16;

/// The topic of Pupil's 3D gaze.
pub const TOPIC: &[u8] = b"gaze.3d.01.";

fn mapping() -> PupilMapping {
    PupilMapping {
        scene: SceneSize {
            width_px: 1280.0,
            height_px: 720.0,
        },
        clock_offset_s: 0.0,
    }
}

/// A byte stream from a peer, arriving in pieces of `piece` bytes: no panic, frames within
/// the limit, every gaze sample well formed.
pub fn check_stream(bytes: &[u8], piece: usize) {
    let (head, rest) = bytes.split_at(GREETING_LEN.min(bytes.len()));
    if let Ok(head) = <&[u8; GREETING_LEN]>::try_from(head) {
        let _ = check_greeting(head);
    }
    let mut decoder = FrameDecoder::new(MAX_FRAME);
    let mut assembler = MessageAssembler::default();
    for chunk in rest.chunks(piece.max(1)) {
        decoder.push(chunk);
        loop {
            match decoder.next_frame() {
                Ok(Some(frame)) => {
                    assert!(frame.body.len() <= MAX_FRAME);
                    if frame.command {
                        let _ = check_ready(SocketType::Sub, &frame.body);
                    } else if let Some(message) = assembler.push(frame) {
                        check_message(&message);
                    }
                }
                Ok(None) => break,
                Err(_) => return,
            }
        }
    }
}

/// One message (topic, payload): no panic; a sample is well formed.
pub fn check_message(frames: &[Vec<u8>]) {
    if let Ok(sample) = mapping().parse(frames) {
        assert!(sample.is_well_formed(), "{sample:?}");
    }
}
