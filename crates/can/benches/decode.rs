//! DBC decoding rate natively, in frames/s: one million frames of a GNSS/IMU module's
//! bus (the corpus's `canmod-gps.dbc` layout: nine messages, 39 Intel signals, the IMU at
//! ten times the others' rate), as `roadid_can::decode` turns them into signals. See
//! `scripts/bench.sh` and docs/benchmarks.md.

use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use roadid_can::{decode, Database, FrameId, Frames};

/// Nine messages: eight of a few signals at 5 Hz-like shares, one IMU of seven signals.
const DBC: &str = r#"VERSION ""

BO_ 1 gnss_status: 1 X
 SG_ FixType : 0|3@1+ (1,0) [0|5] "" X
 SG_ Satellites : 3|5@1+ (1,0) [0|31] "" X
BO_ 2 gnss_time: 6 X
 SG_ TimeValid : 0|1@1+ (1,0) [0|1] "" X
 SG_ Epoch : 8|40@1+ (0.001,1577840400) [0|0] "sec" X
BO_ 3 gnss_pos: 8 X
 SG_ PositionValid : 0|1@1+ (1,0) [0|1] "" X
 SG_ Latitude : 1|28@1+ (1e-06,-90) [-90|90] "deg" X
 SG_ Longitude : 29|29@1+ (1e-06,-180) [-180|180] "deg" X
 SG_ PositionAccuracy : 58|6@1+ (1,0) [0|63] "m" X
BO_ 7 gnss_speed: 5 X
 SG_ SpeedValid : 0|1@1+ (1,0) [0|1] "" X
 SG_ Speed : 1|20@1+ (0.001,0) [0|1048.575] "m/s" X
 SG_ SpeedAccuracy : 21|19@1+ (0.001,0) [0|524.287] "m/s" X
BO_ 9 gnss_imu: 8 X
 SG_ ImuValid : 0|1@1+ (1,0) [0|1] "" X
 SG_ AccelerationX : 1|10@1+ (0.125,-64) [-64|63.875] "m/s^2" X
 SG_ AccelerationY : 11|10@1+ (0.125,-64) [-64|63.875] "m/s^2" X
 SG_ AccelerationZ : 21|10@1+ (0.125,-64) [-64|63.875] "m/s^2" X
 SG_ AngularRateX : 31|11@1+ (0.25,-256) [-256|255.75] "deg/s" X
 SG_ AngularRateY : 42|11@1+ (0.25,-256) [-256|255.75] "deg/s" X
 SG_ AngularRateZ : 53|11@1+ (0.25,-256) [-256|255.75] "deg/s" X
BO_ 2364540158 EEC1: 8 X
 SG_ EngineSpeed : 24|16@1+ (0.125,0) [0|8031.875] "rpm" X
BO_ 291 Wheels: 8 X
 SG_ WheelFL : 7|16@0+ (0.01,0) [0|655.35] "km/h" X
 SG_ WheelFR : 23|16@0+ (0.01,0) [0|655.35] "km/h" X
 SG_ WheelRL : 39|16@0+ (0.01,0) [0|655.35] "km/h" X
 SG_ WheelRR : 55|16@0+ (0.01,0) [0|655.35] "km/h" X
"#;

fn frames(n: usize) -> Frames {
    let ids = [
        FrameId {
            id: 9,
            extended: false,
        },
        FrameId {
            id: 291,
            extended: false,
        },
        FrameId {
            id: 1,
            extended: false,
        },
        FrameId {
            id: 2,
            extended: false,
        },
        FrameId {
            id: 3,
            extended: false,
        },
        FrameId {
            id: 7,
            extended: false,
        },
        FrameId {
            id: 0x0CF0_04FE,
            extended: true,
        },
        FrameId {
            id: 0x7FF,
            extended: false,
        }, // no message: counted, not decoded
    ];
    let mut frames = Frames::with_capacity(n);
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    for i in 0..n {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        // Half the frames are the IMU's and the wheels', as a chassis bus is.
        let id = if i % 2 == 0 {
            ids[i / 2 % 2]
        } else {
            ids[2 + i / 2 % 6]
        };
        frames.push(i as f64 * 1e-4, id, &state.to_le_bytes());
    }
    frames
}

fn decoding(c: &mut Criterion) {
    let db = Database::parse(DBC.as_bytes(), "bench.dbc").expect("the bench DBC parses");
    let frames = frames(1_000_000);
    let mut group = c.benchmark_group("dbc");
    group.sample_size(10);
    group.throughput(Throughput::Elements(frames.len() as u64));
    group.bench_function("decode/1M frames", |b| {
        b.iter(|| decode(&frames, std::slice::from_ref(&db)).groups.len())
    });
    group.finish();
    c.bench_function("dbc/parse/7 messages", |b| {
        b.iter(|| Database::parse(DBC.as_bytes(), "bench.dbc").map(|d| d.messages.len()))
    });
}

criterion_group!(benches, decoding);
criterion_main!(benches);
