//! A simulated log as a table in roadid's log format (the columns of `roadid identify`'s
//! input), with truth and driveline signals after the required channels.

use roadid_core::Wheel;
use roadid_io::{Channel, Table};

use crate::run::SimLog;

impl SimLog {
    pub fn to_table(&self) -> Table {
        let mut ch = vec![
            Channel::number("time", "s", self.log.time_s.clone()),
            Channel::number("vx", "m/s", self.log.vehicle_speed_m_s.clone()),
            Channel::number("ax", "m/s^2", self.log.longitudinal_accel_m_s2.clone()),
        ];
        for w in Wheel::ALL {
            ch.push(Channel::number(
                format!("omega_{}", w.code()),
                "rad/s",
                self.log.wheel_speed_rad_s[w as usize].clone(),
            ));
        }
        for w in Wheel::ALL {
            ch.push(Channel::number(
                format!("torque_{}", w.code()),
                "Nm",
                self.log.wheel_torque_nm[w as usize].clone(),
            ));
        }
        let fl = &self.truth[0];
        ch.push(Channel::number("mu_max_true", "", fl.mu_max.clone()));
        ch.push(Channel::text("road_true", self.road_names(0)));
        for w in Wheel::ALL {
            let (t, c) = (&self.truth[w as usize], w.code());
            ch.push(Channel::number(
                format!("mu_max_true_{c}"),
                "",
                t.mu_max.clone(),
            ));
            ch.push(Channel::number(
                format!("s_op_true_{c}"),
                "",
                t.optimal_slip.clone(),
            ));
            ch.push(Channel::text(
                format!("road_true_{c}"),
                self.road_names(w as usize),
            ));
            ch.push(Channel::number(
                format!("slip_true_{c}"),
                "",
                t.slip.clone(),
            ));
            ch.push(Channel::number(format!("fx_true_{c}"), "N", t.fx_n.clone()));
            ch.push(Channel::number(format!("fz_true_{c}"), "N", t.fz_n.clone()));
            ch.push(Channel::number(
                format!("brake_pressure_{c}"),
                "bar",
                self.aux.brake_pressure_bar[w as usize].clone(),
            ));
        }
        ch.push(Channel::number(
            "engine_torque",
            "Nm",
            self.aux.engine_torque_nm.clone(),
        ));
        ch.push(Channel::number(
            "engine_speed",
            "rad/s",
            self.aux.engine_speed_rad_s.clone(),
        ));
        ch.push(Channel::number("gear", "", self.aux.gear.clone()));
        ch.push(Channel::number("throttle", "", self.aux.throttle.clone()));
        Table { channels: ch }
    }

    /// The true road's name under one wheel, sample by sample.
    pub fn road_names(&self, wheel: usize) -> Vec<String> {
        self.truth[wheel]
            .surface
            .iter()
            .map(|&i| self.surface_names.get(i).cloned().unwrap_or_default())
            .collect()
    }
}
