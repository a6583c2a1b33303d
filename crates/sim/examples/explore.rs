use roadid_core::{identify_log, Config};
use roadid_sim::{scenario, simulate, SimOptions};
fn main() {
    let name = std::env::args().nth(1).unwrap_or("paper-braking".into());
    let sc = scenario(&name).unwrap();
    let t0 = std::time::Instant::now();
    let sim = simulate(&sc, SimOptions::default());
    println!("sim {} samples in {:?}", sim.log.len(), t0.elapsed());
    let mut config = Config {
        vehicle: sim.vehicle.clone(),
        ..Config::default()
    };
    if let Some(c) = std::env::args().nth(2) {
        config.estimator.min_confidence = c.parse().unwrap();
    }
    let roads = config.roads.clone();
    let mut rows = vec![];
    identify_log(&sim.log, &config, |i, e| rows.push((i, e[0]))).unwrap();
    for (i, e) in rows.iter().step_by(rows.len() / 40 + 1) {
        let t = sim.log.time_s[*i];
        let id = e
            .identification
            .map(|d| {
                format!(
                    "{} {:.3} conf {:.2} k {:.3}",
                    roads[d.road].name, d.mu_max, d.confidence, d.scale
                )
            })
            .unwrap_or("-".into());
        println!("t={t:6.3} v={:6.2} s={:?} mu={:?} fx={:?} true_s={:.3} true_fx={:.0} fz={:.0} p={:.0} gear={} | {id}",
            sim.log.vehicle_speed_m_s[*i], e.slip.map(|x| (x*1000.0).round()/1000.0), e.mu.map(|x| (x*1000.0).round()/1000.0), e.fx_n.map(|x| x.round()),
            sim.truth[0].slip[*i], sim.truth[0].fx_n[*i], sim.truth[0].fz_n[*i], sim.aux.brake_pressure_bar[0][*i], sim.aux.gear[*i]);
    }
}
