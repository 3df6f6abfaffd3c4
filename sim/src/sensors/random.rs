//! Seeded random streams: one ChaCha8 stream per sensor, keyed by the scenario
//! seed and a fixed per-sensor constant, so adding or removing a sensor never
//! shifts another sensor's noise and the same seed gives the same bits.

use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::SeedableRng;
use rand_distr::{Distribution, StandardNormal, StandardUniform};

/// Which sensor a stream belongs to (its fixed stream constant).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StreamId {
    /// The IMU's stream.
    Imu,
    /// The barometer's stream.
    Baro,
    /// The rotor tachometer's stream.
    Tach,
    /// The GNSS receiver's stream.
    Gnss,
    /// The altimeter's stream.
    Altimeter,
}

impl StreamId {
    /// The fixed constant mixed into the key of this sensor's stream (ASCII of
    /// its name; never change one, or that sensor's noise changes for every seed).
    pub fn constant(self) -> u64 {
        match self {
            StreamId::Imu => u64::from_le_bytes(*b"imu\0\0\0\0\0"),
            StreamId::Baro => u64::from_le_bytes(*b"baro\0\0\0\0"),
            StreamId::Tach => u64::from_le_bytes(*b"tach\0\0\0\0"),
            StreamId::Gnss => u64::from_le_bytes(*b"gnss\0\0\0\0"),
            StreamId::Altimeter => u64::from_le_bytes(*b"altimetr"),
        }
    }
}

/// A sensor's random stream: ChaCha8 keyed by (scenario seed, sensor constant).
#[derive(Clone, Debug)]
pub struct NoiseStream {
    rng: ChaCha8Rng,
}

impl NoiseStream {
    /// The stream of sensor `id` for scenario seed `seed`: key bytes 0..8 are
    /// the seed, 8..16 the sensor constant (little endian), the rest zero.
    pub fn new(seed: u64, id: StreamId) -> Self {
        let mut key = [0u8; 32];
        key[..8].copy_from_slice(&seed.to_le_bytes());
        key[8..16].copy_from_slice(&id.constant().to_le_bytes());
        Self {
            rng: ChaCha8Rng::from_seed(key),
        }
    }

    /// A normal draw with mean 0 and standard deviation `sigma` (one draw is
    /// consumed whatever `sigma`, so a zero sigma never shifts later draws).
    pub fn gaussian(&mut self, sigma: f64) -> f64 {
        let z: f64 = StandardNormal.sample(&mut self.rng);
        sigma * z
    }

    /// Three independent normal draws with standard deviation `sigma`.
    pub fn gaussian3(&mut self, sigma: f64) -> [f64; 3] {
        [
            self.gaussian(sigma),
            self.gaussian(sigma),
            self.gaussian(sigma),
        ]
    }

    /// A uniform draw in [0, 1).
    pub fn uniform01(&mut self) -> f64 {
        StandardUniform.sample(&mut self.rng)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stream_constants_are_distinct() {
        let ids = [
            StreamId::Imu,
            StreamId::Baro,
            StreamId::Tach,
            StreamId::Gnss,
            StreamId::Altimeter,
        ];
        for (i, a) in ids.iter().enumerate() {
            for b in &ids[i + 1..] {
                assert_ne!(a.constant(), b.constant());
            }
        }
    }

    #[test]
    fn zero_sigma_still_consumes_a_draw() {
        let mut a = NoiseStream::new(3, StreamId::Imu);
        let mut b = NoiseStream::new(3, StreamId::Imu);
        assert_eq!(a.gaussian(0.0), 0.0);
        b.gaussian(1.0);
        assert_eq!(a.gaussian(1.0), b.gaussian(1.0));
    }
}
