//! Sensor models: the plant's truth turned into one [`SensorFrame`] per FSW period.
//!
//! One model per sensor ([`Imu`], [`Barometer`], [`RotorTachometer`], [`Gnss`],
//! [`Altimeter`], [`PitchFeedback`], [`DeploySwitch`]), each a small struct
//! with a `sample` method from [`Truth`] to its reading (`None`: invalid this
//! frame). They are ideal for now; noise, bias and dropouts (issue 5) replace
//! the body of one model without touching the others or the frame assembly in
//! [`SensorSuite::frame`]. Frames are NED / body FRD, SI units; sim time is the
//! integer `step * dt_ns`.

use crate::plant::forces::ForceReport;
use crate::vehicle::VehicleState;
use fsw_interface::SensorFrame;
use fsw_interface::messages::{
    DEPLOY_SWITCH_DEPLOYED, DEPLOY_SWITCH_STOWED, VALID_ALTIMETER, VALID_BARO, VALID_DEPLOY_SWITCH,
    VALID_GNSS, VALID_IMU, VALID_PITCH_FEEDBACK, VALID_ROTOR_SPEED,
};

/// Largest height above ground at which the altimeter has a valid range, m.
pub const ALTIMETER_MAX_RANGE_M: f64 = 100.0;

/// The true quantities the sensors measure, at one instant.
#[derive(Clone, Copy, Debug)]
pub struct Truth<'a> {
    /// Vehicle state (NED position relative to the ground point below the start).
    pub state: &'a VehicleState,
    /// Loads at that state (atmosphere, specific force).
    pub report: &'a ForceReport,
    /// Collective pitch actuator position, rad.
    pub collective_rad: f64,
    /// True once the rotor is released.
    pub deployed: bool,
}

/// IMU at the CG: body specific force (non-gravitational, m/s^2) and body rates (rad/s).
#[derive(Clone, Copy, Debug, Default)]
pub struct Imu;

impl Imu {
    /// (specific force body m/s^2, rates body rad/s).
    pub fn sample(&mut self, truth: &Truth<'_>) -> Option<([f64; 3], [f64; 3])> {
        let f = truth.report.specific_force_body_mps2;
        let w = truth.state.body_rates_radps;
        finite3([f.x, f.y, f.z]).zip(finite3([w.x, w.y, w.z]))
    }
}

/// Barometer: static pressure at the vehicle, Pa.
#[derive(Clone, Copy, Debug, Default)]
pub struct Barometer;

impl Barometer {
    /// Static pressure, Pa (None without an atmosphere sample).
    pub fn sample(&mut self, truth: &Truth<'_>) -> Option<f64> {
        truth
            .report
            .air
            .map(|a| a.pressure_pa)
            .filter(|p| p.is_finite())
    }
}

/// Rotor tachometer: rotor speed, rad/s.
#[derive(Clone, Copy, Debug, Default)]
pub struct RotorTachometer;

impl RotorTachometer {
    /// Rotor speed, rad/s.
    pub fn sample(&mut self, truth: &Truth<'_>) -> Option<f64> {
        Some(truth.state.rotor_speed_radps).filter(|w| w.is_finite())
    }
}

/// GNSS receiver: NED position (m) and velocity (m/s).
#[derive(Clone, Copy, Debug, Default)]
pub struct Gnss;

impl Gnss {
    /// (position NED m, velocity NED m/s).
    pub fn sample(&mut self, truth: &Truth<'_>) -> Option<([f64; 3], [f64; 3])> {
        let p = truth.state.position_ned_m;
        let v = truth.state.velocity_ned_mps;
        finite3([p.x, p.y, p.z]).zip(finite3([v.x, v.y, v.z]))
    }
}

/// Radar/laser altimeter: height above ground, valid below [`ALTIMETER_MAX_RANGE_M`].
#[derive(Clone, Copy, Debug, Default)]
pub struct Altimeter;

impl Altimeter {
    /// Range to the ground, m (None above the maximum range).
    pub fn sample(&mut self, truth: &Truth<'_>) -> Option<f64> {
        let height_m = truth.state.altitude_m();
        (height_m.is_finite() && height_m <= ALTIMETER_MAX_RANGE_M).then_some(height_m.max(0.0))
    }
}

/// Collective pitch feedback: the actuator position, rad.
#[derive(Clone, Copy, Debug, Default)]
pub struct PitchFeedback;

impl PitchFeedback {
    /// Collective pitch, rad.
    pub fn sample(&mut self, truth: &Truth<'_>) -> Option<f64> {
        Some(truth.collective_rad).filter(|c| c.is_finite())
    }
}

/// Deploy switch: closed once the rotor is released.
#[derive(Clone, Copy, Debug, Default)]
pub struct DeploySwitch;

impl DeploySwitch {
    /// [`DEPLOY_SWITCH_DEPLOYED`] or [`DEPLOY_SWITCH_STOWED`].
    pub fn sample(&mut self, truth: &Truth<'_>) -> Option<u32> {
        Some(if truth.deployed {
            DEPLOY_SWITCH_DEPLOYED
        } else {
            DEPLOY_SWITCH_STOWED
        })
    }
}

/// Every sensor of the vehicle.
#[derive(Clone, Copy, Debug, Default)]
pub struct SensorSuite {
    /// IMU.
    pub imu: Imu,
    /// Barometer.
    pub baro: Barometer,
    /// Rotor speed sensor.
    pub rotor_speed: RotorTachometer,
    /// GNSS receiver.
    pub gnss: Gnss,
    /// Altimeter.
    pub altimeter: Altimeter,
    /// Collective pitch feedback.
    pub pitch: PitchFeedback,
    /// Deploy switch.
    pub deploy_switch: DeploySwitch,
}

impl SensorSuite {
    /// Ideal sensors.
    pub fn ideal() -> Self {
        Self::default()
    }

    /// Frame `sequence` at sim time `sim_time_ns` from `truth`; an invalid
    /// reading has its `VALID_*` bit clear and its fields zero. The wall-clock
    /// publish stamp is left 0 (the link sets it when publishing).
    pub fn frame(&mut self, sequence: u64, sim_time_ns: u64, truth: &Truth<'_>) -> SensorFrame {
        let mut frame = SensorFrame {
            sequence,
            sim_time_ns,
            ..SensorFrame::default()
        };
        if let Some((force, rates)) = self.imu.sample(truth) {
            frame.imu_specific_force_body_mps2 = force;
            frame.imu_rate_body_radps = rates;
            frame.valid_mask |= VALID_IMU;
        }
        if let Some(p) = self.baro.sample(truth) {
            frame.baro_pressure_pa = p;
            frame.valid_mask |= VALID_BARO;
        }
        if let Some(w) = self.rotor_speed.sample(truth) {
            frame.rotor_speed_radps = w;
            frame.valid_mask |= VALID_ROTOR_SPEED;
        }
        if let Some((p, v)) = self.gnss.sample(truth) {
            frame.gnss_position_ned_m = p;
            frame.gnss_velocity_ned_mps = v;
            frame.valid_mask |= VALID_GNSS;
        }
        if let Some(h) = self.altimeter.sample(truth) {
            frame.altimeter_range_m = h;
            frame.valid_mask |= VALID_ALTIMETER;
        }
        if let Some(c) = self.pitch.sample(truth) {
            frame.collective_pitch_feedback_rad = c;
            frame.valid_mask |= VALID_PITCH_FEEDBACK;
        }
        if let Some(s) = self.deploy_switch.sample(truth) {
            frame.deploy_switch_state = s;
            frame.valid_mask |= VALID_DEPLOY_SWITCH;
        }
        frame
    }
}

fn finite3(v: [f64; 3]) -> Option<[f64; 3]> {
    v.iter().all(|x| x.is_finite()).then_some(v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::atmosphere::us76;
    use fsw_interface::messages::VALID_ALL;
    use nalgebra::{UnitQuaternion, Vector3};

    fn state_at(height_m: f64) -> VehicleState {
        VehicleState {
            position_ned_m: Vector3::new(1.0, 2.0, -height_m),
            velocity_ned_mps: Vector3::new(0.5, 0.0, 30.0),
            attitude_body_to_ned: UnitQuaternion::identity(),
            body_rates_radps: Vector3::new(0.1, -0.2, 0.3),
            rotor_speed_radps: 80.0,
        }
    }

    #[test]
    fn frame_carries_truth_and_validity() {
        let state = state_at(50.0);
        let report = ForceReport {
            air: Some(us76(50.0).unwrap()),
            specific_force_body_mps2: Vector3::new(0.0, 0.0, -9.0),
            ..ForceReport::default()
        };
        let truth = Truth {
            state: &state,
            report: &report,
            collective_rad: -0.1,
            deployed: true,
        };
        let frame = SensorSuite::ideal().frame(7, 70_000_000, &truth);
        assert_eq!((frame.sequence, frame.sim_time_ns), (7, 70_000_000));
        assert_eq!(frame.valid_mask, VALID_ALL);
        assert_eq!(frame.imu_specific_force_body_mps2, [0.0, 0.0, -9.0]);
        assert_eq!(frame.imu_rate_body_radps, [0.1, -0.2, 0.3]);
        assert_eq!(frame.baro_pressure_pa, us76(50.0).unwrap().pressure_pa);
        assert_eq!(frame.gnss_position_ned_m, [1.0, 2.0, -50.0]);
        assert_eq!(frame.gnss_velocity_ned_mps, [0.5, 0.0, 30.0]);
        assert_eq!(frame.altimeter_range_m, 50.0);
        assert_eq!(frame.collective_pitch_feedback_rad, -0.1);
        assert_eq!(frame.deploy_switch_state, DEPLOY_SWITCH_DEPLOYED);
    }

    #[test]
    fn altimeter_invalid_above_its_range_and_baro_without_air() {
        let state = state_at(ALTIMETER_MAX_RANGE_M + 1.0);
        let report = ForceReport::default();
        let truth = Truth {
            state: &state,
            report: &report,
            collective_rad: 0.0,
            deployed: false,
        };
        let frame = SensorSuite::ideal().frame(0, 0, &truth);
        assert!(!frame.is_valid(VALID_ALTIMETER));
        assert!(!frame.is_valid(VALID_BARO));
        assert!(frame.is_valid(VALID_GNSS | VALID_IMU));
        assert_eq!(frame.deploy_switch_state, DEPLOY_SWITCH_STOWED);
    }
}
