//! The SPEC §6 metrics, computed on the true pose (what the platform really did), and the
//! tracking metrics (RMS and largest error per axis) of every run: the pulse run over all its
//! records, the sine run from 10 s, a reference of one's own from where its caller says.

use serde::Serialize;

use super::experiment::{Run, PULSE_METRICS_FROM, PULSE_PLATEAU_ENDS, SINE_METRICS_FROM};
use super::Record;

/// Plateau windows are the last 0.5 s of each plateau.
const PLATEAU_WINDOW: f64 = 0.5;

/// One value per task axis, in SI units (rad, rad, m).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct AxisErrors {
    pub roll: f64,
    pub pitch: f64,
    pub heave: f64,
}

impl AxisErrors {
    pub fn from_array(a: [f64; 3]) -> Self {
        Self {
            roll: a[0],
            pitch: a[1],
            heave: a[2],
        }
    }

    pub fn to_array(self) -> [f64; 3] {
        [self.roll, self.pitch, self.heave]
    }
}

/// The metrics of one run; fields that do not apply to the run are `None`.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct RunMetrics {
    pub run: String,
    pub mode: String,
    /// Largest over the six plateaus of the mean |task error| in each plateau's last 0.5 s.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub plateau_error: Option<AxisErrors>,
    /// The same for the joint errors |q_ref − q|, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub joint_plateau_error: Option<[f64; 3]>,
    /// The start of the window of `rms_error` and `max_error`, s: 0 for the pulse run, 10 for
    /// the sine run, what [`RunMetrics::tracking`] was given for any other reference; the
    /// window ends with the run.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub metrics_from: Option<f64>,
    /// RMS task error over t ≥ `metrics_from`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rms_error: Option<AxisErrors>,
    /// Largest |task error| over t ≥ `metrics_from`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_error: Option<AxisErrors>,
}

fn task_error(r: &Record) -> [f64; 3] {
    [
        r.reference.roll - r.true_pose.roll,
        r.reference.pitch - r.true_pose.pitch,
        r.reference.heave - r.true_pose.heave,
    ]
}

fn joint_error(r: &Record) -> [f64; 3] {
    std::array::from_fn(|i| r.q_ref[i] - r.measured.strokes[i])
}

/// Largest over the plateaus of the windowed mean of |error(r)|, per component. NaN when a
/// plateau has no record (a truncated run), so that no minimum result can pass on it.
fn plateau_maximum(records: &[Record], error: fn(&Record) -> [f64; 3]) -> [f64; 3] {
    let mut worst = [0.0f64; 3];
    for end in PULSE_PLATEAU_ENDS {
        let window = records
            .iter()
            .filter(|r| r.time >= end - PLATEAU_WINDOW && r.time < end);
        let mut sum = [0.0; 3];
        let mut count = 0usize;
        for r in window {
            let e = error(r);
            for i in 0..3 {
                sum[i] += e[i].abs();
            }
            count += 1;
        }
        if count == 0 {
            return [f64::NAN; 3];
        }
        for i in 0..3 {
            worst[i] = worst[i].max(sum[i] / count as f64);
        }
    }
    worst
}

impl RunMetrics {
    pub fn compute(run: Run, mode: &str, records: &[Record]) -> Self {
        let mut metrics = RunMetrics {
            run: run.name().to_string(),
            mode: mode.to_string(),
            ..Default::default()
        };
        match run {
            Run::Pulse => {
                metrics.plateau_error =
                    Some(AxisErrors::from_array(plateau_maximum(records, task_error)));
                metrics.joint_plateau_error = Some(plateau_maximum(records, joint_error));
                metrics.set_tracking(records, PULSE_METRICS_FROM);
            }
            Run::Sine => metrics.set_tracking(records, SINE_METRICS_FROM),
        }
        metrics
    }

    /// The metrics of a run of any reference, named `run`: RMS and largest task error per
    /// axis over the records at t ≥ `from`.
    pub fn tracking(run: &str, mode: &str, records: &[Record], from: f64) -> Self {
        let mut metrics = RunMetrics {
            run: run.to_string(),
            mode: mode.to_string(),
            ..Default::default()
        };
        metrics.set_tracking(records, from);
        metrics
    }

    fn set_tracking(&mut self, records: &[Record], from: f64) {
        let mut sum_sq = [0.0; 3];
        let mut max = [0.0f64; 3];
        let mut count = 0usize;
        for r in records.iter().filter(|r| r.time >= from) {
            let e = task_error(r);
            for i in 0..3 {
                sum_sq[i] += e[i] * e[i];
                max[i] = max[i].max(e[i].abs());
            }
            count += 1;
        }
        // No record in the window (a truncated run) gives NaN, never a passing 0.
        let n = if count == 0 { f64::NAN } else { count as f64 };
        if count == 0 {
            max = [f64::NAN; 3];
        }
        self.metrics_from = Some(from);
        self.rms_error = Some(AxisErrors::from_array(sum_sq.map(|s| (s / n).sqrt())));
        self.max_error = Some(AxisErrors::from_array(max));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::Pose;
    use crate::sensors::Measurement;

    fn record(time: f64, reference: Pose, true_pose: Pose, q_ref: [f64; 3], q: [f64; 3]) -> Record {
        Record {
            time,
            reference,
            measured: Measurement {
                pose: true_pose,
                strokes: q,
            },
            true_pose,
            q_ref,
            u: [0.0; 3],
        }
    }

    #[test]
    fn plateau_error_is_the_worst_windowed_mean() {
        // Two records per plateau window, heave errors chosen by hand: the window ending at
        // 14 s has the largest mean |error|, (0.002 + 0.004) / 2 = 0.003.
        let mut records = Vec::new();
        for (i, end) in PULSE_PLATEAU_ENDS.iter().enumerate() {
            let errors = if *end == 14.0 {
                [0.002, -0.004]
            } else {
                [0.001, 0.0]
            };
            for (k, e) in errors.iter().enumerate() {
                let t = end - 0.4 + 0.1 * k as f64;
                let q = [0.25 + 1e-5 * i as f64; 3];
                records.push(record(t, Pose::new(0.0, 0.0, *e), Pose::HOME, [0.25; 3], q));
            }
            // Outside the window: ignored.
            records.push(record(
                end - 1.0,
                Pose::new(0.0, 0.0, 1.0),
                Pose::HOME,
                [0.25; 3],
                [0.25; 3],
            ));
        }
        let m = RunMetrics::compute(Run::Pulse, "test", &records);
        let e = m.plateau_error.unwrap();
        assert!((e.heave - 0.003).abs() < 1e-15, "{e:?}");
        assert_eq!(e.roll, 0.0);
        let j = m.joint_plateau_error.unwrap();
        assert!((j[0] - 5e-5).abs() < 1e-15, "{j:?}");
    }

    #[test]
    fn sine_metrics_are_rms_and_max_after_ten_seconds() {
        let records = vec![
            record(
                5.0,
                Pose::new(9.0, 0.0, 0.0),
                Pose::HOME,
                [0.0; 3],
                [0.0; 3],
            ),
            record(
                10.0,
                Pose::new(3.0, 0.0, 0.0),
                Pose::HOME,
                [0.0; 3],
                [0.0; 3],
            ),
            record(
                11.0,
                Pose::new(-4.0, 0.0, 0.0),
                Pose::HOME,
                [0.0; 3],
                [0.0; 3],
            ),
        ];
        let m = RunMetrics::compute(Run::Sine, "test", &records);
        assert!((m.rms_error.unwrap().roll - 12.5f64.sqrt()).abs() < 1e-15);
        assert_eq!(m.max_error.unwrap().roll, 4.0);
    }

    #[test]
    fn tracking_metrics_start_where_asked() {
        let records = vec![
            record(
                0.0,
                Pose::new(0.0, 0.0, 5.0),
                Pose::HOME,
                [0.0; 3],
                [0.0; 3],
            ),
            record(
                1.0,
                Pose::new(0.0, 0.0, 3.0),
                Pose::HOME,
                [0.0; 3],
                [0.0; 3],
            ),
            record(
                2.0,
                Pose::new(0.0, 0.0, -4.0),
                Pose::HOME,
                [0.0; 3],
                [0.0; 3],
            ),
        ];
        let all = RunMetrics::tracking("own", "cascade", &records, 0.0);
        assert_eq!(all.max_error.unwrap().heave, 5.0);
        assert!((all.rms_error.unwrap().heave - (50.0f64 / 3.0).sqrt()).abs() < 1e-15);
        let late = RunMetrics::tracking("own", "cascade", &records, 1.0);
        assert_eq!(late.max_error.unwrap().heave, 4.0);
        assert_eq!(late.metrics_from, Some(1.0));
        assert_eq!(late.run, "own");
    }

    #[test]
    fn a_truncated_run_gives_nan_not_a_passing_zero() {
        let records = vec![record(1.0, Pose::HOME, Pose::HOME, [0.25; 3], [0.25; 3])];
        let pulse = RunMetrics::compute(Run::Pulse, "test", &records);
        assert!(pulse.plateau_error.unwrap().heave.is_nan());
        let sine = RunMetrics::compute(Run::Sine, "test", &records);
        assert!(sine.rms_error.unwrap().heave.is_nan());
    }

    #[test]
    fn pulse_metrics_include_rms_and_max_over_every_record() {
        // Heave errors 0.001 (at 0 s, before the first edge), -0.003, 0.002: the pulse window
        // starts at 0, so the first record counts as well.
        let records: Vec<Record> = [(0.0, 0.001), (3.0, -0.003), (5.9, 0.002)]
            .iter()
            .map(|&(t, e)| record(t, Pose::new(0.0, 0.0, e), Pose::HOME, [0.25; 3], [0.25; 3]))
            .collect();
        let m = RunMetrics::compute(Run::Pulse, "test", &records);
        assert_eq!(m.metrics_from, Some(0.0));
        let rms = m.rms_error.unwrap();
        assert!(
            (rms.heave - (14e-6f64 / 3.0).sqrt()).abs() < 1e-18,
            "{rms:?}"
        );
        assert_eq!(rms.roll, 0.0);
        assert_eq!(m.max_error.unwrap().heave, 0.003);
    }
}
