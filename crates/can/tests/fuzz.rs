//! The DBC reader and the frame decoder on input no tool wrote: cut, flipped and random
//! DBC text, and random frames. Each must give a database, an error, or a decoding, and
//! never panic (in the browser a panic would end the page).
#![cfg(not(target_arch = "wasm32"))]

use proptest::prelude::*;
use roadid_can::{decode, Database, FrameId, Frames};

const DBC: &str = r#"VERSION ""

BO_ 291 Brakes: 8 ECU
 SG_ Mux M : 0|8@1+ (1,0) [0|255] "" Vector__XXX
 SG_ PressureFront m1 : 8|16@1+ (0.01,0) [0|250] "bar" Vector__XXX
 SG_ Sub m2M : 8|8@0+ (1,0) [0|255] "" Vector__XXX
 SG_ Deep m3 : 16|48@1- (0.5,-3) [0|1] "" Vector__XXX
 SG_ Fl : 7|32@0- (1,0) [0|1] "" Vector__XXX

BO_ 2364540158 EEC1: 8 Vector__XXX
 SG_ EngineSpeed : 24|16@1+ (0.125,0) [0|8031.875] "rpm" Vector__XXX

SG_MUL_VAL_ 291 Deep Sub 1-3, 7-7;
SIG_VALTYPE_ 291 Fl : 1;
VAL_ 291 Mux 1 "one" 2 "two" ;
"#;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn cut_or_flipped_dbc_text_parses_or_is_refused(cut in 0..DBC.len(), at in 0..DBC.len(), byte: u8) {
        let mut bytes = DBC.as_bytes()[..cut].to_vec();
        if at < bytes.len() {
            bytes[at] = byte;
        }
        let _ = Database::parse(&bytes, "fuzz.dbc");
    }

    #[test]
    fn random_bytes_are_not_a_database(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        let _ = Database::parse(&bytes, "random.dbc");
    }

    #[test]
    fn random_frames_decode_without_panic(
        frames in proptest::collection::vec(
            (any::<bool>(), 0u32..400, proptest::collection::vec(any::<u8>(), 0..70)),
            0..60,
        )
    ) {
        let db = Database::parse(DBC.as_bytes(), "fuzz.dbc").unwrap();
        let mut log = Frames::default();
        for (i, (extended, id, payload)) in frames.iter().enumerate() {
            let id = if *extended { 0x0CF0_04FE } else { *id };
            log.push(i as f64, FrameId { id, extended: *extended }, payload);
        }
        let decoding = decode(&log, &[db]);
        // Every decoded sample has its time, and every group its frames.
        for group in &decoding.groups {
            prop_assert!(group.signals.iter().all(|s| s.values.len() == group.time_s.len()));
        }
        let undefined: usize = decoding.undefined.values().sum();
        prop_assert!(undefined <= log.len());
    }
}
