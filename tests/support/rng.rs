//! The seeded generator of the random-sequence tests of both standards (SplitMix64), and the
//! argument values they draw: a sequence is reproducible from its number alone.
#![allow(dead_code)]

use std::ffi::c_int;

pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    pub fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
    pub fn chance(&mut self, percent: u64) -> bool {
        self.below(100) < percent
    }
    pub fn real(&mut self) -> f64 {
        match self.below(10) {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            3 => 1e300 * if self.chance(50) { 1.0 } else { -1.0 },
            4 => 0.0,
            _ => (self.below(2_000_001) as f64 - 1e6) * 1e-5,
        }
    }
    pub fn integer(&mut self) -> c_int {
        match self.below(10) {
            0 => c_int::MIN,
            1 => c_int::MAX,
            _ => self.below(7) as c_int - 2,
        }
    }
    pub fn step_size(&mut self) -> f64 {
        match self.below(12) {
            0 => 0.0,
            1 => -0.001,
            2 => f64::NAN,
            3 => f64::INFINITY,
            4 => 1e9,
            5 => 0.06,
            6 => 0.0005,
            7 => 0.0025,
            _ => 0.001,
        }
    }
    pub fn status_kind(&mut self) -> c_int {
        self.below(6) as c_int - 1
    }
}
