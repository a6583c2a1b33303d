//! A simulated log as a vehicle's CAN bus carries it: raw frames in an MDF4 bus-logging
//! file, and the DBC that decodes them.
//!
//! Contract: [`SimLog::to_raw_can`] samples the log's measured signals (not its truth) at
//! a CAN rate, each message staggered in time as ECUs send them, quantised by the DBC's
//! factors, and gives the MF4 ([`roadid_io::bus_write`]) with its DBC ([`DBC`]):
//! - `WheelSpeeds` (0x1A0, Intel): `WheelSpeedFL`…`RR`, 16 bits, 0.005 rad/s;
//! - `VehicleMotion` (0x1B0, Intel, at a third of the period): `VehicleSpeed`, 16 bits,
//!   0.005 m/s; `LongAccel`, signed 16 bits, 0.001 m/s²;
//! - `WheelTorques` (0x1C0, Motorola, at two thirds): `WheelTorqueFL`…`RR`, signed 16
//!   bits, 0.25 N·m.
//!
//! The signals are named as loggers name them, so the log mapping guesses them; values
//! between simulation samples are interpolated linearly, values past a signal's range
//! saturate at it.

use roadid_can::{FrameId, Frames};
use roadid_core::Wheel;

use crate::params::interpolate as at;
use crate::run::SimLog;

/// The DBC of the messages [`SimLog::to_raw_can`] writes.
pub const DBC: &str = r#"VERSION "roadid simulator"

NS_ :

BS_:

BU_: ABS VCU

BO_ 416 WheelSpeeds: 8 ABS
 SG_ WheelSpeedFL : 0|16@1+ (0.005,0) [0|327.675] "rad/s" VCU
 SG_ WheelSpeedFR : 16|16@1+ (0.005,0) [0|327.675] "rad/s" VCU
 SG_ WheelSpeedRL : 32|16@1+ (0.005,0) [0|327.675] "rad/s" VCU
 SG_ WheelSpeedRR : 48|16@1+ (0.005,0) [0|327.675] "rad/s" VCU

BO_ 432 VehicleMotion: 4 ABS
 SG_ VehicleSpeed : 0|16@1+ (0.005,0) [0|327.675] "m/s" VCU
 SG_ LongAccel : 16|16@1- (0.001,0) [-32.768|32.767] "m/s^2" VCU

BO_ 448 WheelTorques: 8 VCU
 SG_ WheelTorqueFL : 7|16@0- (0.25,0) [-8192|8191.75] "Nm" ABS
 SG_ WheelTorqueFR : 23|16@0- (0.25,0) [-8192|8191.75] "Nm" ABS
 SG_ WheelTorqueRL : 39|16@0- (0.25,0) [-8192|8191.75] "Nm" ABS
 SG_ WheelTorqueRR : 55|16@0- (0.25,0) [-8192|8191.75] "Nm" ABS

CM_ BO_ 416 "Wheel speeds, positive forwards";
CM_ BO_ 448 "Wheel torques, traction positive, braking negative";
"#;

/// A simulated log's raw CAN file and its DBC.
pub struct RawCan {
    pub mf4: Vec<u8>,
    pub dbc: &'static str,
}

/// `value / factor` as an unsigned 16-bit raw value, saturating.
fn unsigned(value: f64, factor: f64) -> [u8; 2] {
    ((value / factor).round().clamp(0.0, 65535.0) as u16).to_le_bytes()
}

/// `value / factor` as a signed 16-bit raw value, saturating.
fn signed(value: f64, factor: f64) -> i16 {
    (value / factor).round().clamp(-32768.0, 32767.0) as i16
}

impl SimLog {
    /// The log as raw CAN frames at `rate_hz` per message, in an MF4 file with its DBC.
    pub fn to_raw_can(&self, rate_hz: f64) -> RawCan {
        let log = &self.log;
        let t = &log.time_s;
        let (start, end) = (
            t.first().copied().unwrap_or(0.0),
            t.last().copied().unwrap_or(0.0),
        );
        let period = 1.0 / rate_hz.max(1.0);
        let cycles = ((end - start) / period).floor().max(0.0) as usize;
        let mut frames = Frames::with_capacity(3 * (cycles + 1));
        let id = |id| FrameId {
            id,
            extended: false,
        };
        for cycle in 0..=cycles {
            let t0 = start + cycle as f64 * period;
            let mut speeds = Vec::with_capacity(8);
            for w in Wheel::ALL {
                let omega = at(t, &log.wheel_speed_rad_s[w as usize], t0);
                speeds.extend_from_slice(&unsigned(omega, 0.005));
            }
            frames.push(t0, id(0x1A0), &speeds);
            let t1 = t0 + period / 3.0;
            if t1 <= end {
                let mut motion = unsigned(at(t, &log.vehicle_speed_m_s, t1), 0.005).to_vec();
                let ax = signed(at(t, &log.longitudinal_accel_m_s2, t1), 0.001);
                motion.extend_from_slice(&ax.to_le_bytes());
                frames.push(t1, id(0x1B0), &motion);
            }
            let t2 = t0 + 2.0 * period / 3.0;
            if t2 <= end {
                let mut torques = Vec::with_capacity(8);
                for w in Wheel::ALL {
                    let torque = at(t, &log.wheel_torque_nm[w as usize], t2);
                    torques.extend_from_slice(&signed(torque, 0.25).to_be_bytes());
                }
                frames.push(t2, id(0x1C0), &torques);
            }
        }
        RawCan {
            mf4: roadid_io::bus_write::write_can_mf4(&frames),
            dbc: DBC,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn raw_values_saturate_at_their_range() {
        assert_eq!(unsigned(1e9, 0.005), [0xFF, 0xFF]);
        assert_eq!(unsigned(-3.0, 0.005), [0, 0]);
        assert_eq!(signed(-1e9, 0.25), i16::MIN);
        assert_eq!(signed(2.5, 0.25), 10);
    }
}
