//! ZMTP and Pupil message parsing on hostile input: typed errors, never a panic.
//! The broken peers here are plain TCP servers on loopback that send bytes by hand.

use gazegrammar::perception::eyetracker::pupil_datum::{DatumError, PupilMapping};
use gazegrammar::perception::eyetracker::zmtp::{
    FrameDecoder, GREETING_LEN, MessageAssembler, SocketType, check_greeting, check_ready,
    encode_message,
};
use gazegrammar::perception::scene::SceneSize;
use proptest::prelude::*;

fn mapping() -> PupilMapping {
    PupilMapping {
        scene: SceneSize {
            width_px: 1280.0,
            height_px: 720.0,
        },
        clock_offset_s: 0.0,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn the_frame_decoder_survives_any_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..512),
                                            chunk in 1usize..64) {
        let mut decoder = FrameDecoder::new(256);
        let mut assembler = MessageAssembler::default();
        'outer: for piece in bytes.chunks(chunk) {
            decoder.push(piece);
            loop {
                match decoder.next_frame() {
                    Ok(Some(frame)) if frame.command => { let _ = check_ready(SocketType::Sub, &frame.body); }
                    Ok(Some(frame)) => {
                        if let Some(message) = assembler.push(frame) {
                            let _ = mapping().parse(&message);
                        }
                    }
                    Ok(None) => break,
                    Err(_) => break 'outer,
                }
            }
        }
    }

    #[test]
    fn messages_round_trip(parts in proptest::collection::vec(proptest::collection::vec(any::<u8>(), 0..400), 1..5),
                           chunk in 1usize..100) {
        let refs: Vec<&[u8]> = parts.iter().map(|p| p.as_slice()).collect();
        let bytes = encode_message(&refs);
        let mut decoder = FrameDecoder::new(1 << 16);
        let mut assembler = MessageAssembler::default();
        let mut got = None;
        for piece in bytes.chunks(chunk) {
            decoder.push(piece);
            while let Some(frame) = decoder.next_frame().unwrap() {
                prop_assert!(got.is_none());
                got = assembler.push(frame);
            }
        }
        prop_assert_eq!(got, Some(parts));
    }

    #[test]
    fn greetings_and_ready_never_panic(greeting in proptest::collection::vec(any::<u8>(), GREETING_LEN),
                                       body in proptest::collection::vec(any::<u8>(), 0..64)) {
        let mut g = [0u8; GREETING_LEN];
        g.copy_from_slice(&greeting);
        let _ = check_greeting(&g);
        let _ = check_ready(SocketType::Req, &body);
        let mut ready = b"\x05READY".to_vec();
        ready.extend_from_slice(&body);
        let _ = check_ready(SocketType::Sub, &ready);
    }

    #[test]
    fn any_payload_is_a_sample_or_a_typed_error(payload in proptest::collection::vec(any::<u8>(), 0..128)) {
        match mapping().parse(&[b"gaze.3d.0.".to_vec(), payload]) {
            Ok(sample) => prop_assert!(sample.is_well_formed()),
            Err(DatumError::Payload(_) | DatumError::NotFinite | DatumError::Confidence(_)) => {}
            Err(other) => prop_assert!(false, "unexpected {other:?}"),
        }
    }
}

#[cfg(feature = "pupil")]
mod broken_peers {
    use std::io::{Read, Write};
    use std::net::TcpListener;
    use std::thread;
    use std::time::Duration;

    use gazegrammar::perception::eyetracker::zmtp::{
        GREETING_LEN, SocketType, ZmtpError, encode_frame, greeting, ready,
    };
    use gazegrammar::perception::eyetracker::zmtp_socket::{ZmtpIoError, ZmtpSocket};

    /// Serves one connection on loopback: reads the client's greeting, sends `bytes`, closes.
    fn serve(bytes: Vec<u8>) -> std::net::SocketAddr {
        let listener = TcpListener::bind("127.0.0.1:0").unwrap();
        let addr = listener.local_addr().unwrap();
        thread::spawn(move || {
            let (mut stream, _) = listener.accept().unwrap();
            let mut theirs = [0u8; GREETING_LEN];
            let _ = stream.read_exact(&mut theirs);
            let _ = stream.write_all(&bytes);
            // Close our side, then drain the client's bytes so the close is a clean FIN.
            let _ = stream.shutdown(std::net::Shutdown::Write);
            let _ = stream.set_read_timeout(Some(Duration::from_millis(500)));
            let mut sink = [0u8; 256];
            while matches!(stream.read(&mut sink), Ok(n) if n > 0) {}
        });
        addr
    }

    fn handshake(peer: SocketType) -> Vec<u8> {
        let mut bytes = greeting().to_vec();
        bytes.extend(ready(peer));
        bytes
    }

    fn connect(bytes: Vec<u8>) -> Result<ZmtpSocket, ZmtpIoError> {
        ZmtpSocket::connect(serve(bytes), SocketType::Sub, Duration::from_secs(5))
    }

    #[test]
    fn a_peer_that_is_not_zmtp_is_refused() {
        let mut http = b"HTTP/1.1 200 OK\r\n".to_vec();
        http.resize(GREETING_LEN, b' ');
        assert!(matches!(
            connect(http),
            Err(ZmtpIoError::Protocol(ZmtpError::Signature))
        ));
        assert!(matches!(
            connect(b"short".to_vec()),
            Err(ZmtpIoError::Closed)
        ));
    }

    #[test]
    fn a_peer_of_the_wrong_type_is_refused() {
        assert!(matches!(
            connect(handshake(SocketType::Rep)),
            Err(ZmtpIoError::Protocol(ZmtpError::SocketType { .. }))
        ));
    }

    #[test]
    fn a_message_cut_short_is_reported_as_truncated() {
        let mut bytes = handshake(SocketType::XPub);
        let mut frames = Vec::new();
        encode_frame(&mut frames, b"gaze.3d.0.", true, false);
        encode_frame(&mut frames, &[0x80; 40], false, false);
        bytes.extend_from_slice(&frames[..frames.len() - 10]);
        let mut socket = connect(bytes).unwrap();
        assert_eq!(socket.peer_type(), "XPUB");
        assert!(matches!(socket.recv(), Err(ZmtpIoError::Truncated)));

        // Cut between the two frames of a message: also truncated.
        let mut bytes = handshake(SocketType::Pub);
        bytes.extend_from_slice(&frames[..12]);
        let mut socket = connect(bytes).unwrap();
        assert!(matches!(socket.recv(), Err(ZmtpIoError::Truncated)));
    }

    #[test]
    fn an_oversized_frame_is_refused_before_it_is_read() {
        let mut bytes = handshake(SocketType::Pub);
        bytes.push(0x02);
        bytes.extend_from_slice(&u64::MAX.to_be_bytes());
        let mut socket = connect(bytes).unwrap();
        assert!(matches!(
            socket.recv(),
            Err(ZmtpIoError::Protocol(ZmtpError::FrameTooLarge { .. }))
        ));
    }
}
