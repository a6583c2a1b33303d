//! Guessing which of a log's channels carries each roadid signal, from common names.
//!
//! Contract:
//! - Names are compared normalised: lower case, letters and digits only
//!   (`v_wheel_fl`, `V-Wheel FL` and `vWheelFL` are all `vwheelfl`).
//! - Per-wheel signals match a known stem with a wheel position before or after it:
//!   `fl fr rl rr`, or the German `vl vr hl hr`, or `lf rf lr rr` (`WhlSpdFL`, `FL_WheelSpeed`).
//! - A channel named exactly as the roadid signal (`omega_fl`) always wins; otherwise the
//!   first channel that matches, in log order. [`guess`] never fails: an unmatched signal
//!   is `None`, and the caller decides whether it is required.

use roadid_core::input::SIGNALS;

use crate::table::Table;

/// Lower case, letters and digits only.
pub fn normalise(name: &str) -> String {
    name.chars()
        .filter(char::is_ascii_alphanumeric)
        .map(|c| c.to_ascii_lowercase())
        .collect()
}

/// Stems of the whole-vehicle signals (normalised, matched exactly).
fn vehicle_stems(signal: &str) -> &'static [&'static str] {
    match signal {
        "time" => &["time", "t", "timestamp", "times", "zeit", "mastertime"],
        "vx" => &[
            "vx",
            "vehiclespeed",
            "vehspd",
            "vehspeed",
            "vveh",
            "vref",
            "speed",
            "velocity",
            "vfzg",
            "vehiclevelocity",
            "vxveh",
            "vehvel",
        ],
        "ax" => &[
            "ax",
            "accx",
            "accelx",
            "longaccel",
            "longacc",
            "acclong",
            "axveh",
            "longitudinalacceleration",
            "vehaccx",
            "alongitudinal",
        ],
        "engine_torque" => &[
            "enginetorque",
            "engtrq",
            "engtorque",
            "tqeng",
            "engtq",
            "torqueengine",
            "meng",
        ],
        "gear" => &[
            "gear",
            "gearpos",
            "gearposition",
            "currentgear",
            "gearact",
            "gang",
        ],
        "master_pressure" => &[
            "masterpressure",
            "mastercylinderpressure",
            "pmc",
            "mcpressure",
            "brkpressmc",
            "pmaster",
            "mcylpressure",
        ],
        "throttle" => &[
            "throttle",
            "pedal",
            "accpedal",
            "throttlepos",
            "aps",
            "acceleratorpedal",
        ],
        _ => &[],
    }
}

/// Stems of the per-wheel signals, by the signal's prefix.
fn wheel_stems(prefix: &str) -> &'static [&'static str] {
    match prefix {
        "omega" => &[
            "omega",
            "whlspd",
            "wheelspeed",
            "wheelspd",
            "vwheel",
            "wheelvel",
            "vwhl",
            "whlvel",
            "nwheel",
            "wheelrpm",
            "ws",
            "wss",
            "vrad",
        ],
        "torque" => &[
            "torque",
            "trq",
            "tq",
            "wheeltorque",
            "whltrq",
            "whltorque",
            "mwheel",
            "drivetorque",
        ],
        "brake_pressure" => &[
            "brakepressure",
            "brkpress",
            "brkpressure",
            "pbrake",
            "pwheel",
            "pwhl",
            "wheelpressure",
            "brakepress",
        ],
        _ => &[],
    }
}

/// `fl`/`fr`/`rl`/`rr` for the spellings of a wheel position.
fn position(code: &str) -> Option<&'static str> {
    match code {
        "fl" | "vl" | "lf" => Some("fl"),
        "fr" | "vr" | "rf" => Some("fr"),
        "rl" | "hl" | "lr" => Some("rl"),
        "rr" | "hr" => Some("rr"),
        _ => None,
    }
}

/// Does normalised `name` carry `signal`?
fn matches(name: &str, signal: &str) -> bool {
    if let Some((prefix, wheel)) = signal
        .rsplit_once('_')
        .filter(|(_, w)| position(w).is_some())
    {
        let stems = wheel_stems(prefix);
        let split = |n: &str, at: usize| -> bool {
            let (a, b) = n.split_at(at);
            (stems.contains(&a) && position(b) == Some(wheel))
                || (stems.contains(&b) && position(a) == Some(wheel))
        };
        return name.len() > 2 && (split(name, name.len() - 2) || split(name, 2));
    }
    vehicle_stems(signal).contains(&name)
}

/// The index of the channel that carries `signal`, if any.
pub fn guess(table: &Table, signal: &str) -> Option<usize> {
    let exact = normalise(signal);
    let names: Vec<String> = table.channels.iter().map(|c| normalise(&c.name)).collect();
    names
        .iter()
        .position(|n| *n == exact)
        .or_else(|| names.iter().position(|n| matches(n, signal)))
}

/// Fragments of the names loggers give a signal's channels, for suggesting candidates
/// where no name matched (`Trq_Front` for a wheel torque, `Radgeschw_HR` for a wheel
/// speed).
fn fragments(signal: &str) -> &'static [&'static str] {
    match signal.split('_').next() {
        Some("time") => &["time", "zeit"],
        Some("omega") => &["whl", "wheel", "rad", "omega", "wspd"],
        Some("torque") => &["trq", "torque", "tq", "moment"],
        Some("vx") => &["speed", "spd", "vel", "geschw"],
        Some("ax") => &["acc", "beschl"],
        _ => &[],
    }
}

/// Up to five channels whose names hold a fragment of `signal`'s usual names, in log
/// order, leaving out those [`guess`] gives another signal: the candidates to map it to
/// when [`guess`] found none. The table's unread channels are candidates too.
pub fn candidates(table: &Table, signal: &str) -> Vec<String> {
    let fragments = fragments(signal);
    // By name: `guess` indexes the read channels, the candidates are every channel.
    let taken: Vec<&str> = (SIGNALS.iter())
        .filter(|s| **s != signal)
        .filter_map(|s| guess(table, s))
        .map(|i| table.channels[i].name.as_str())
        .collect();
    (table.names().into_iter())
        .filter(|name| {
            let normalised = normalise(name);
            !taken.contains(name) && fragments.iter().any(|f| normalised.contains(f))
        })
        .take(5)
        .map(str::to_string)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::Channel;

    #[test]
    fn candidates_hold_a_fragment_of_the_usual_names() {
        let t = table(&[
            "time",
            "Trq_Front",
            "Radgeschw_HR",
            "GearPos",
            "TQ",
            "WhlSpdFL",
        ]);
        assert_eq!(candidates(&t, "torque_fl"), ["Trq_Front", "TQ"]);
        // WhlSpdFL is the front left's: not a candidate for the rear right.
        assert_eq!(candidates(&t, "omega_rr"), ["Radgeschw_HR"]);
        assert!(candidates(&t, "ax").is_empty());
        // With channels left unread in between (a big file read in its mapped channels),
        // the guessed ones are still left out, and the unread ones are candidates.
        let mut t = table(&["time", "WhlSpdFL", "TQ"]);
        t.unread = ["Trq_Front", "Radgeschw_HR"]
            .iter()
            .enumerate()
            .map(|(i, n)| crate::table::UnreadChannel {
                name: n.to_string(),
                unit: String::new(),
                position: i + 1,
            })
            .collect();
        assert_eq!(
            t.names(),
            ["time", "Trq_Front", "Radgeschw_HR", "WhlSpdFL", "TQ"]
        );
        assert_eq!(candidates(&t, "torque_fl"), ["Trq_Front", "TQ"]);
        assert_eq!(candidates(&t, "omega_rr"), ["Radgeschw_HR"]);
    }

    fn table(names: &[&str]) -> Table {
        Table {
            channels: names
                .iter()
                .map(|n| Channel::number(*n, "", vec![0.0]))
                .collect(),
            time_base: None,
            notes: Vec::new(),
            unread: Vec::new(),
        }
    }

    #[test]
    fn common_names_are_recognised() {
        let t = table(&[
            "Zeit",
            "WhlSpdFL",
            "v_wheel_fr",
            "HL_WheelSpeed",
            "Radgeschw_HR",
            "VehSpd",
            "LongAccel",
            "EngTrq",
            "GearPos",
            "BrkPress_VL",
            "TQ_RR",
        ]);
        let name = |signal: &str| guess(&t, signal).map(|i| t.channels[i].name.as_str());
        assert_eq!(name("time"), Some("Zeit"));
        assert_eq!(name("omega_fl"), Some("WhlSpdFL"));
        assert_eq!(name("omega_fr"), Some("v_wheel_fr"));
        assert_eq!(name("omega_rl"), Some("HL_WheelSpeed"));
        assert_eq!(name("omega_rr"), None, "Radgeschw is not a known stem");
        assert_eq!(name("vx"), Some("VehSpd"));
        assert_eq!(name("ax"), Some("LongAccel"));
        assert_eq!(name("engine_torque"), Some("EngTrq"));
        assert_eq!(name("gear"), Some("GearPos"));
        assert_eq!(name("brake_pressure_fl"), Some("BrkPress_VL"));
        assert_eq!(name("torque_rr"), Some("TQ_RR"));
        assert_eq!(name("torque_fl"), None);
    }

    #[test]
    fn roadid_names_win_over_guesses() {
        let t = table(&["WhlSpdFL", "omega_fl"]);
        assert_eq!(guess(&t, "omega_fl"), Some(1));
        // A wheel position alone is not a wheel speed.
        assert_eq!(guess(&table(&["fl"]), "omega_fl"), None);
    }
}
