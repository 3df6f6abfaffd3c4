//! Cost of the warm-started uniform-inflow solve along a governed descent: the
//! baseline scenario under a rotor-speed governor that moves the collective
//! every FSW frame (the case that makes a cold-started solve take tens of
//! iterations). Iteration counts, not times (the machines are noisy).

use sim::actuators::{CollectiveServo, DeployLatch, ServoParams};
use sim::plant::{Plant, build_model};
use sim::scenario::parse_scenario;
use std::path::Path;

/// Plant steps per FSW frame (1 ms plant, 100 Hz FSW, as the baseline).
const STEPS_PER_FRAME: u64 = 10;
/// The reference FSW's default governor tuning (for the +-20 deg actuator below).
fn default_tuning() -> fsw::params::Tuning {
    fsw::params::default_tuning(((-20f64).to_radians(), 20f64.to_radians()))
}
/// The governor set point.
const SETPOINT_RADPS: f64 = 1600.0 * std::f64::consts::PI / 30.0;

fn baseline_plant(inflow: &str) -> Plant {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/baseline.toml");
    let text = std::fs::read_to_string(&path).expect("baseline scenario");
    let text = text.replacen("inflow = \"uniform\"", &format!("inflow = \"{inflow}\""), 1);
    // The quasi-static rotor these counts are about: a rigid hub (BEM inflow has no flapping).
    let text = match (text.find("[rotor.hub]"), text.find("[deployment]")) {
        (Some(hub), Some(next)) if hub < next => format!("{}{}", &text[..hub], &text[next..]),
        _ => text,
    };
    commanded_plant(&text, &path)
}

/// The baseline scenario as shipped (articulated hub, uniform inflow).
fn shipped_baseline_plant() -> Plant {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/baseline.toml");
    let text = std::fs::read_to_string(&path).expect("baseline scenario");
    commanded_plant(&text, &path)
}

fn commanded_plant(text: &str, path: &Path) -> Plant {
    let scenario = parse_scenario(text, path).expect("baseline scenario");
    let plant = Plant::new(build_model(&scenario).expect("model")).expect("plant");
    let servo = CollectiveServo::new(
        ServoParams {
            min_rad: (-20f64).to_radians(),
            max_rad: 20f64.to_radians(),
            rate_limit_radps: 60f64.to_radians(),
            time_constant_s: 0.05,
        },
        plant.model().dt_s,
        plant.collective_rad(),
    )
    .unwrap();
    plant.into_commanded(servo, DeployLatch::new(50)).unwrap()
}

/// Steps a governed descent of `seconds` and returns (loads calls seen, sum of
/// their inflow iterations) over the first RK4 stage of every step after the
/// rotor opened.
fn governed_descent(plant: &mut Plant, seconds: f64) -> (u64, u64) {
    let hold_rad = (-8f64).to_radians();
    let mut integrator_rad = 0.0;
    plant.command_deploy();
    let (mut calls, mut iterations) = (0u64, 0u64);
    let steps = (seconds / plant.model().dt_s).round() as u64;
    for k in 0..steps {
        if k % STEPS_PER_FRAME == 0 {
            let w = plant.state().rotor_speed_radps;
            let error = w - SETPOINT_RADPS;
            let period_s = STEPS_PER_FRAME as f64 * plant.model().dt_s;
            integrator_rad = (integrator_rad
                + default_tuning().rpm_ki_rad_per_rad * error * period_s)
                .clamp(-0.1, 0.1);
            let command =
                (hold_rad + default_tuning().rpm_kp_rad_per_radps * error + integrator_rad)
                    .clamp((-8f64).to_radians(), (-2f64).to_radians());
            plant.command_collective_rad(command).unwrap();
        }
        plant.step().unwrap();
        if let Some(rotor) = plant.report().rotor {
            calls += 1;
            iterations += u64::from(rotor.inflow_iterations);
        }
    }
    (calls, iterations)
}

#[test]
fn warm_started_uniform_inflow_averages_at_most_three_evaluations_per_call() {
    let mut plant = baseline_plant("uniform");
    let (calls, iterations) = governed_descent(&mut plant, 30.0);
    assert!(calls > 20_000, "{calls}");
    let mean = iterations as f64 / calls as f64;
    eprintln!("uniform inflow: {calls} calls, {mean:.3} residual evaluations per call");
    assert!(mean <= 3.0, "{mean} residual evaluations per call");
    // The rotor was governed (the collective moved), not parked at a stop.
    assert!(plant.collective_rad() > (-8f64).to_radians());
}

#[test]
fn every_stage_of_the_shipped_baseline_averages_at_most_three_evaluations_per_solve() {
    let mut plant = shipped_baseline_plant();
    assert!(
        plant
            .model()
            .rotor
            .as_ref()
            .is_some_and(|r| r.flap_hub().is_some())
    );
    governed_descent(&mut plant, 30.0);
    let counts = plant.inflow_counts();
    // Four RK4 stages per step from the release on.
    assert!(counts.evaluations > 4 * 20_000, "{counts:?}");
    let mean = counts.inflow_iterations as f64 / counts.evaluations as f64;
    eprintln!(
        "articulated baseline: {} solves, {mean:.3} residual evaluations per solve",
        counts.evaluations
    );
    assert!(mean <= 3.0, "{mean} residual evaluations per solve");
}
