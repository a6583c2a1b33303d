//! A simulated log as a table in roadid's log format (the columns of `roadid identify`'s
//! input), with truth and driveline signals after the required channels.

use roadid_core::Wheel;
use roadid_io::{Channel, Labels, Table, Truth};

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
        Table {
            channels: ch,
            time_base: None,
            notes: Vec::new(),
            unread: Vec::new(),
        }
    }

    /// The truth as the log reader would give it from [`SimLog::to_table`], without the round trip.
    pub fn truth(&self) -> Truth {
        Truth {
            mu_max: std::array::from_fn(|w| Some(self.truth[w].mu_max.clone())),
            road: std::array::from_fn(|w| Some(Labels::from_texts(&self.road_names(w)))),
        }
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

#[cfg(test)]
mod tests {
    use crate::{scenario, simulate, SimOptions};

    /// The table, read back by the log reader, gives the same log and truth as the
    /// direct accessors (so the workbench can skip the round trip).
    #[test]
    fn table_reads_back_as_log_and_truth() {
        let sim = simulate(
            &scenario("split-mu-braking").unwrap(),
            SimOptions::default(),
        );
        let table = sim.to_table();
        let config = roadid_core::Config::default();
        let loaded = roadid_io::log_from_table(&table, &[], "split", &config).unwrap();
        assert_eq!(loaded.log, sim.log);
        assert_eq!(loaded.truth, sim.truth());
        let right = sim.truth().road[1].clone().unwrap();
        assert_eq!(right.get(0), Some("wet asphalt"));
        assert_eq!(right.get(right.len() - 1), Some("snow"));
    }
}
